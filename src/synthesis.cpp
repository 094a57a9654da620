// This file is part of the stereoview module.
// The functional chain of the paper's Fig. 2 in one object, and the one-call synthesize().
// One driver (runChain) takes the stages in order on either path: the CPU path (Mat, through
// the stage objects) or the device path (UMat, the data kept in device buffers from the input
// images to the views).
#include "disparity_estimation.hpp"
#include "warping.hpp"
#include "hole_handling.hpp"

namespace cv {
namespace stereoview {
namespace detail {
namespace {

/** The chain over a set of views, on either path: with `once` (forward and disparity-first
modes) the front end runs once per frame at s = 0 (D0, and D1 for the disparity-first renderer)
and every view is rendered from it; otherwise (inverse mode) it estimates Ds on each view's
lattice. `Path` gives frontEnd(s) (into its disparities) and render(i, s) (view i from them,
then hole handling); false from either stops the chain (the device path then falls back). */
template <class Path>
bool runChain(Path& path, const std::vector<double>& positions, bool once)
{
    if (once && !path.frontEnd(0.0)) // D0 (and D1) once, reused by every view
        return false;
    for (size_t i = 0; i < positions.size(); i++)
    {
        if (!once && !path.frontEnd(positions[i])) // Ds on the view's lattice
            return false;
        if (!path.render((int)i, positions[i]))
            return false;
    }
    return true;
}

inline double elapsedMs(int64 since)
{
    return (getTickCount() - since) * 1000.0 / getTickFrequency();
}

inline void addFrontEndTimes(const FrontEndTimes& ft, StageTimes& st)
{
    st.cost += ft.cost;
    st.aggregation += ft.aggregation;
    st.selection += ft.selection;
    st.refinement += ft.refinement;
}

class ViewSynthesizerImpl CV_FINAL : public FrontEndParams<ViewSynthesizer>
{
public:
    ViewSynthesizerImpl(const Ptr<CostAggregator>& aggregator, int mode, int numDisparities, int truncation,
                        bool median)
        : FrontEndParams(aggregator, numDisparities, truncation, median), forward_(ForwardWarper::create()),
          inverse_(InverseWarper::create()), holes_(HoleHandler::create()), twoSided_(DisparityFirstWarper::create())
    {
        setMode(mode);
        // the front end's D0, D1 have no unknown pixels (the check below fills its rejected
        // runs): no per-view pass for them
        twoSided_->setFillInvalid(false);
        // estimated maps are wrong in places: a pixel both cameras see whose samples differ by
        // more than l = 40 is a hole for the cameras' colour-matching fill, as in inverse mode
        // (measured: doc/evaluation.md, issue 13)
        twoSided_->setPhotometricHoles(true);
        twoSided_->setColorThreshold(40.0);
        // depth boundaries of every mode's view get the standard renderers' light blur
        // (measured: doc/evaluation.md, "Boundary smoothing")
        holes_->setBoundarySmoothing(true);
        // The estimated D0, D1 get the renderer's left-right check (rejected runs take the
        // background disparity; measured: doc/evaluation.md, issue 13) once per frame in
        // CpuPath::frontEnd(), not once per view inside the warper.
    }

    void synthesize(InputArray left, InputArray right, double s, OutputArray view, OutputArray disparity,
                    OutputArray holeMask) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const int64 t0 = getTickCount();
        checkViewPosition(s);
        times_ = StageTimes();
        prepare(left, right);
        const std::vector<double> positions(1, s);
        // UMat outputs: the whole chain on the device (every mode); anything else the CPU path.
        if (!onDevice(view.isUMat(), [&] {
                DevicePath path(*this, left, right, holeMask);
                if (!path.init() || !path.addView(view.getUMatRef()) || !runChain(path, positions, reusesDisparity()))
                    return false;
                if (disparity.needed())
                    path.disparity().copyTo(disparity);
                path.commitTimes(times_);
                return true;
            }))
        {
            CpuPath path(*this, left, right, positions, holeMask);
            runChain(path, positions, reusesDisparity());
            path.views[0].copyTo(view);
            if (disparity.needed())
                path.D.copyTo(disparity);
        }
        times_.total = elapsedMs(t0);
    }

    void synthesizeViews(InputArray left, InputArray right, const std::vector<double>& positions,
                         OutputArrayOfArrays views) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const int64 t0 = getTickCount();
        if (positions.empty())
            CV_Error(Error::StsBadArg, "stereoview: positions is empty; give at least one view position s in [0, 1]");
        for (size_t i = 0; i < positions.size(); i++)
            checkViewPosition(positions[i], format("positions[%d]", (int)i).c_str());
        times_ = StageTimes();
        prepare(left, right);
        // std::vector<UMat> views: the whole chain on the device (D0 once in forward mode);
        // other output kinds (std::vector<Mat>, also with UMat inputs) take the CPU path.
        if (!onDevice(views.kind() == _InputArray::STD_VECTOR_UMAT, [&] {
                DevicePath path(*this, left, right, noArray());
                if (!path.init())
                    return false;
                // Every output first, so that a view aliasing an input is found before anything
                // is written (the CPU path computes all views before it copies them out).
                const int n = (int)positions.size(), type = left.type();
                views.create(n, 1, type);
                for (int i = 0; i < n; i++)
                {
                    views.create(left.size(), type, i);
                    if (!path.addView(views.getUMatRef(i)))
                        return false;
                }
                if (!runChain(path, positions, reusesDisparity()))
                    return false;
                path.commitTimes(times_);
                return true;
            }))
        {
            // a std::vector<Mat> whose views alias no input is rendered into directly; anything
            // else gets the synthesizer's buffers copied in
            const int n = (int)positions.size();
            std::vector<Mat> out; // headers of the caller's views (their buffers)
            bool direct = views.kind() == _InputArray::STD_VECTOR_MAT;
            if (direct)
            {
                const Mat L = left.getMat(), R = right.getMat();
                views.create(n, 1, left.type());
                for (int i = 0; i < n; i++)
                {
                    views.create(L.size(), L.type(), i);
                    out.push_back(views.getMatRef(i));
                    direct = direct && out[i].data != L.data && out[i].data != R.data;
                }
            }
            CpuPath path(*this, left, right, positions, noArray(), direct ? &out : nullptr);
            runChain(path, positions, reusesDisparity());
            if (direct)
            {
                // the stages write in place; a view they had to reallocate is copied over
                for (int i = 0; i < n; i++)
                    if (out[i].data != views.getMatRef(i).data)
                        out[i].copyTo(views.getMatRef(i));
            }
            else
            {
                views.create(n, 1, left.type());
                views.assign(path.views); // copies into a std::vector<Mat> or std::vector<UMat>
            }
        }
        times_.total = elapsedMs(t0);
    }

    StageTimes getLastStageTimes() const CV_OVERRIDE { return times_; }

    int getMode() const CV_OVERRIDE { return mode_; }
    void setMode(int mode) CV_OVERRIDE
    {
        if (mode != FORWARD_WARPING && mode != INVERSE_WARPING && mode != DISPARITY_FIRST_WARPING)
            CV_Error_(Error::StsOutOfRange, ("stereoview: mode = %d; accepted: FORWARD_WARPING (0), INVERSE_WARPING (1), "
                                             "DISPARITY_FIRST_WARPING (2)", mode));
        mode_ = mode;
        // the front ends of the disparity-first chain (D0 at s = 0, D1 at s = 1, no interpolated
        // samples) gain from the derivative term, inverse mode's view-centred one does not
        // (measured: doc/evaluation.md, "The derivative term for the paper's aggregators")
        setDerivativeWeight(mode == DISPARITY_FIRST_WARPING ? 0.5 : 0.0);
        // the disparity-first renderer has taken every pixel a camera sees from that camera:
        // what is left no camera sees (measured: doc/evaluation.md, issue 13)
        holes_->setFillMethod(mode == DISPARITY_FIRST_WARPING ? HoleHandler::FILL_FROM_VIEW_BACKGROUND
                                                              : HoleHandler::FILL_FROM_CAMERAS);
    }
    double getColorThreshold() const CV_OVERRIDE { return inverse_->getColorThreshold(); }
    void setColorThreshold(double l) CV_OVERRIDE { inverse_->setColorThreshold(l); }
    int getBorderWidth() const CV_OVERRIDE { return holes_->getBorderWidth(); }
    void setBorderWidth(int bw) CV_OVERRIDE { holes_->setBorderWidth(bw); }
    double getGapThreshold() const CV_OVERRIDE { return holes_->getGapThreshold(); }
    void setGapThreshold(double g) CV_OVERRIDE { holes_->setGapThreshold(g); }
    bool getBoundarySmoothing() const CV_OVERRIDE { return holes_->getBoundarySmoothing(); }
    void setBoundarySmoothing(bool enabled) CV_OVERRIDE { holes_->setBoundarySmoothing(enabled); }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFrontEnd(fs);
        fs << "mode" << mode_ << "colorThreshold" << getColorThreshold() << "borderWidth" << getBorderWidth()
           << "gapThreshold" << getGapThreshold() << "boundarySmoothing" << getBoundarySmoothing();
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        readFrontEnd(fn);
        setMode((int)fn["mode"]);
        readDerivative(fn); // after setMode(), which sets the mode's default
        setColorThreshold((double)fn["colorThreshold"]);
        setBorderWidth((int)fn["borderWidth"]);
        setGapThreshold((double)fn["gapThreshold"]);
        readParam(fn, "boundarySmoothing", *this, &ViewSynthesizerImpl::setBoundarySmoothing);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.ViewSynthesizer"; }

private:
    /** The device chain `run` when `eligible` (UMat outputs) and OpenCL is in use; false, and
    the caller's CPU path runs, when it is not or a kernel cannot build or run. */
    template <typename Run>
    static bool onDevice(bool eligible, Run run)
    {
        if (!eligible || !ocl::useOpenCL())
            return false;
        try
        {
            return run();
        }
        catch (const cv::Exception&)
        {
            return false;
        }
    }

    void prepare(InputArray left, InputArray right)
    {
        checkImagePair(left, right);
        checkNumDisparities(numDisparities_, left.cols());
        checkWindowSize(aggregator_->getWindowSize(), "aggregator windowSize", left.size());
        const int64 t = getTickCount();
        S_ = numDisparities_ > 0 ? numDisparities_ : estimateDisparityRange(left, right);
        lastNumDisparities_ = S_;
        times_.rangeEstimation = elapsedMs(t);
    }

    bool forward() const { return mode_ == FORWARD_WARPING; }
    //! Forward and disparity-first modes estimate once per frame and render every view from it.
    bool reusesDisparity() const { return mode_ != INVERSE_WARPING; }

    /** The CPU path's maps and views, kept by the synthesizer between calls: fresh ones cost
    page faults every call (at Teddy size a forward view took 3.5 ms with fresh outputs against
    0.6 ms with reused ones). */
    struct CpuBuffers
    {
        Mat D, D1; // D1: the right view's disparity (disparity-first mode)
        Mat checkedD0, checkedD1; // disparity-first mode: D, D1 after the left-right check
        Mat hole, viewDisparity;
        std::vector<Mat> views;
        std::vector<Mat> holes, viewDisparities; // disparity-first mode: every view's, warped at once
    };
    /** The CPU path: the stages through their objects on Mat, the times summed into the
    synthesizer's. Views are kept (in CpuBuffers) until the caller copies them out. */
    struct CpuPath
    {
        ViewSynthesizerImpl& vs;
        InputArray left, right;
        OutputArray holesBefore; // of view 0, when needed
        Mat &D, &D1, &checkedD0, &checkedD1, &hole, &viewDisparity;
        std::vector<Mat>& views;
        int guide = -1; // the image whose guide data the aggregator holds (FrontEndGuide), -1 none

        const std::vector<double>& positions;

        /** `out`: the views' storage, the synthesizer's own buffers by default (copied out by the
        caller), or the caller's std::vector<Mat> when no view aliases an input. */
        CpuPath(ViewSynthesizerImpl& owner, InputArray l, InputArray r, const std::vector<double>& pos,
                OutputArray holes, std::vector<Mat>* out = nullptr)
            : vs(owner), left(l), right(r), holesBefore(holes), D(owner.cpu_.D), D1(owner.cpu_.D1),
              checkedD0(owner.cpu_.checkedD0), checkedD1(owner.cpu_.checkedD1), hole(owner.cpu_.hole),
              viewDisparity(owner.cpu_.viewDisparity), views(out ? *out : owner.cpu_.views), positions(pos)
        {
            views.resize(pos.size());
        }
        bool frontEnd(double s)
        {
            estimate(s, GUIDE_FROM_LEFT, D);
            if (vs.mode_ == DISPARITY_FIRST_WARPING)
            {
                estimate(1.0, GUIDE_FROM_RIGHT, D1); // the right view's lattice, guided by I1
                D.copyTo(checkedD0); // D stays the estimate (the caller's `disparity` output)
                D1.copyTo(checkedD1);
                crossCheckDisparities(checkedD0, checkedD1, (float)vs.twoSided_->getGapThreshold(), left.getMat(),
                                      right.getMat());
            }
            return true;
        }
        //! One front end; an image's guide data (AW weights, BO boundary map) once per frame, not per view.
        void estimate(double s, int from, Mat& d)
        {
            FrontEndTimes ft;
            estimateFrontEnd(left, right, s, vs.S_, vs.costSettings(), *vs.aggregator_, vs.median_, vs.subpixel_, d, &ft,
                             guide == from ? GUIDE_ALREADY_SET : from);
            guide = from;
            addFrontEndTimes(ft, vs.times_);
        }
        bool render(int i, double s)
        {
            int64 t = getTickCount();
            Mat* h = &hole;
            Mat* vd = &viewDisparity;
            if (vs.mode_ == FORWARD_WARPING)
                vs.forward_->warp(left, right, D, s, views[i], hole, viewDisparity);
            else if (vs.mode_ == DISPARITY_FIRST_WARPING)
            {
                // every view in one pass over the rows (the row data that does not depend on s
                // once per frame), then hole handling view by view
                std::vector<Mat>& holes = vs.cpu_.holes;
                std::vector<Mat>& disparities = vs.cpu_.viewDisparities;
                if (i == 0)
                    disparityFirstWarpViews(left, right, checkedD0, checkedD1, positions, *vs.twoSided_, views, holes,
                                            disparities);
                h = &holes[i];
                vd = &disparities[i];
            }
            else
                vs.inverse_->warp(left, right, D, s, views[i], hole, viewDisparity);
            vs.times_.warping += elapsedMs(t);
            t = getTickCount();
            if (i == 0 && holesBefore.needed())
                h->copyTo(holesBefore);
            vs.holes_->handle(left, right, s, views[i], *h, *vd); // fills the view's disparity too
            vs.times_.holeHandling += elapsedMs(t);
            return true;
        }
    };

    //! This path's device buffers, per thread (see deviceScratch()).
    struct ChainDeviceBuffers
    {
        UMat D, hole, viewDisparity;
        UMat D1, checkedD0, checkedD1; // disparity-first mode
        UMat mixedD0, mixedD1;         // disparity-first mode: the checked maps without their mixed pixels
    };

    /** The device path: the pair converted once, the stages' device functions on buffers kept
    per thread, stage boundaries synchronised so that the times are real. Its times reach the
    synthesizer only on success (commitTimes), so a CPU fallback starts clean. */
    struct DevicePath
    {
        const ViewSynthesizerImpl& vs;
        InputArray left, right;
        OutputArray holesBefore;
        DeviceImages im;
        ChainDeviceBuffers& buf;
        std::vector<UMat> views; // headers of the caller's outputs
        StageTimes st;
        Ptr<DeviceAggregationPass> framePass; // guide data of this frame, reused by every view
        Ptr<DeviceAggregationPass> framePassRight; // the same from I1 (disparity-first mode's D1)

        DevicePath(const ViewSynthesizerImpl& owner, InputArray l, InputArray r, OutputArray holes)
            : vs(owner), left(l), right(r), holesBefore(holes), buf(deviceScratch<ChainDeviceBuffers>())
        {
            st.rangeEstimation = vs.times_.rangeEstimation; // from prepare()
        }
        bool init() { return im.init(left, right); }
        //! The next output view (created here); false when it aliases an input (the CPU path copies).
        bool addView(UMat& view)
        {
            view.create(im.left.size(), im.left.type());
            if (view.u == im.left.u || view.u == im.right.u)
                return false;
            views.push_back(view);
            return true;
        }
        const UMat& disparity() const { return buf.D; }
        bool frontEnd(double s)
        {
            FrontEndTimes ft;
            buf.D.create(im.left.size(), CV_32FC1);
            if (!frontEndDevice(im, left, s, vs.S_, vs.costSettings(), *vs.aggregator_, vs.median_, vs.subpixel_, buf.D,
                                &ft, &framePass))
                return false;
            addFrontEndTimes(ft, st);
            if (vs.mode_ == DISPARITY_FIRST_WARPING)
            {
                // D1: the right view's lattice, guided by I1; then the left-right check, once
                buf.D1.create(im.left.size(), CV_32FC1);
                if (!frontEndDevice(im, right, 1.0, vs.S_, vs.costSettings(), *vs.aggregator_, vs.median_, vs.subpixel_,
                                    buf.D1, &ft, &framePassRight, GUIDE_FROM_RIGHT))
                    return false;
                addFrontEndTimes(ft, st);
                const int64 t = getTickCount();
                if (!crossCheckDisparitiesDevice(buf.D, buf.D1, (float)vs.twoSided_->getGapThreshold(), im.leftPix,
                                                 im.rightPix, buf.checkedD0, buf.checkedD1))
                    return false;
                // the maps without their mixed pixels once per frame, not once per view
                const float jump = (float)vs.twoSided_->getMixedPixelThreshold();
                if (jump > 0.f && (!dropMixedPixelsDevice(buf.checkedD0, jump, buf.mixedD0) ||
                                   !dropMixedPixelsDevice(buf.checkedD1, jump, buf.mixedD1)))
                    return false;
                ocl::finish();
                st.refinement += elapsedMs(t);
            }
            return true;
        }
        bool render(int i, double s)
        {
            int64 t = getTickCount();
            UMat& view = views[i];
            if (vs.forward())
            {
                if (!forwardWarpDevice(im.left, im.right, buf.D, s, ForwardWarper::FROM_LEFT, view, buf.hole,
                                       buf.viewDisparity))
                    return false;
            }
            else if (vs.mode_ == DISPARITY_FIRST_WARPING)
            {
                const DisparityFirstWarper& w = *vs.twoSided_;
                // between the cameras the frame's maps without their mixed pixels (the same maps the
                // warper would make); at s = 0, 1 the checked maps, which that view returns
                const bool premixed = w.getMixedPixelThreshold() > 0.0 && s > 0.0 && s < 1.0;
                if (!disparityFirstWarpDevice(im, premixed ? buf.mixedD0 : buf.checkedD0,
                                              premixed ? buf.mixedD1 : buf.checkedD1, s, w.getColorThreshold(),
                                              w.getGapThreshold(), premixed ? 0.0 : w.getMixedPixelThreshold(),
                                              w.getInterpolation(), w.getPhotometricHoles(), w.getFillInvalid(),
                                              w.getRightConsistencyThreshold(), view, buf.hole, buf.viewDisparity))
                    return false;
            }
            else
            {
                if (!inverseWarpDevice(im, buf.D, s, vs.getColorThreshold(), view, buf.hole))
                    return false;
                buf.D.copyTo(buf.viewDisparity);
            }
            ocl::finish();
            st.warping += elapsedMs(t);
            t = getTickCount();
            if (i == 0 && holesBefore.needed())
                buf.hole.copyTo(holesBefore);
            if (!handleHolesDevice(im.left, im.right, s, view, buf.hole, buf.viewDisparity, vs.getBorderWidth(),
                                   vs.getGapThreshold(), false, nullptr, vs.holes_->getFillMethod(),
                                   vs.getBoundarySmoothing()))
                return false;
            ocl::finish();
            st.holeHandling += elapsedMs(t);
            return true;
        }
        void commitTimes(StageTimes& times) const { times = st; }
    };

    int mode_ = INVERSE_WARPING, S_ = 0;
    Ptr<ForwardWarper> forward_;
    Ptr<InverseWarper> inverse_;
    Ptr<HoleHandler> holes_;
    Ptr<DisparityFirstWarper> twoSided_;
    StageTimes times_;
    CpuBuffers cpu_;
};

} // namespace
} // namespace detail

Ptr<ViewSynthesizer> ViewSynthesizer::create(const Ptr<CostAggregator>& aggregator, int mode, int numDisparities,
                                             int truncation, bool medianFilter)
{
    return makePtr<detail::ViewSynthesizerImpl>(aggregator, mode, numDisparities, truncation, medianFilter);
}

void synthesize(InputArray left, InputArray right, OutputArray view, double s, const String& aggregator, int mode,
                int numDisparities)
{
    ViewSynthesizer::create(createCostAggregator(aggregator), mode, numDisparities)->synthesize(left, right, s, view);
}

}} // namespace cv::stereoview
