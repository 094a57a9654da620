// This file is part of the stereoview module.
// The functional chain of the paper's Fig. 2 in one object, and the one-call synthesize().
#include "disparity_estimation.hpp"
#include "ocl_chain.hpp"

namespace cv {
namespace stereoview {
namespace detail {
namespace {

class ViewSynthesizerImpl CV_FINAL : public FrontEndParams<ViewSynthesizer>
{
public:
    ViewSynthesizerImpl(const Ptr<CostAggregator>& aggregator, int mode, int numDisparities, int truncation,
                        bool median)
        : FrontEndParams(aggregator, numDisparities, truncation, median), forward_(ForwardWarper::create()),
          inverse_(InverseWarper::create()), holes_(HoleHandler::create()), twoSided_(DisparityFirstWarper::create())
    {
        setMode(mode);
        // estimated D0, D1: left-right check, rejected runs take the background disparity
        // (measured: doc/evaluation.md, issue 13)
        twoSided_->setCrossCheck(true);
    }

    void synthesize(InputArray left, InputArray right, double s, OutputArray view, OutputArray disparity,
                    OutputArray holeMask) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const int64 t0 = getTickCount();
        checkViewPosition(s);
        times_ = StageTimes();
        prepare(left, right);
        if (!onDevice(view.isUMat() && mode_ != DISPARITY_FIRST_WARPING,
                      [&] { return ocl_synthesize(*this, left, right, s, view, disparity, holeMask, times_); }))
        {
            // Forward: D0 (s = 0) splatted to s; inverse: Ds estimated on the view's lattice;
            // disparity-first: D0 and D1 (s = 1) projected to s.
            Mat d, d1, v, h;
            frontEnd(left, right, mode_ == INVERSE_WARPING ? s : 0.0, d);
            if (mode_ == DISPARITY_FIRST_WARPING)
                frontEnd(left, right, 1.0, d1, true);
            renderView(left, right, s, d, d1, v, h);
            v.copyTo(view);
            if (disparity.needed())
                d.copyTo(disparity);
            if (holeMask.needed())
                h.copyTo(holeMask);
        }
        times_.total = (getTickCount() - t0) * 1000.0 / getTickFrequency();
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
        if (!onDevice(views.kind() == _InputArray::STD_VECTOR_UMAT && mode_ != DISPARITY_FIRST_WARPING,
                      [&] { return ocl_synthesizeViews(*this, left, right, positions, views, times_); }))
        {
            std::vector<Mat> out(positions.size());
            Mat d0, d1;
            if (mode_ != INVERSE_WARPING)
                frontEnd(left, right, 0.0, d0); // D0 once, reused by every view
            if (mode_ == DISPARITY_FIRST_WARPING)
                frontEnd(left, right, 1.0, d1, true); // and D1
            for (size_t i = 0; i < positions.size(); i++)
            {
                Mat d, h;
                if (mode_ != INVERSE_WARPING)
                    d = d0;
                else
                    frontEnd(left, right, positions[i], d);
                renderView(left, right, positions[i], d, d1, out[i], h);
            }
            views.create((int)out.size(), 1, left.type());
            views.assign(out); // copies into a std::vector<Mat> or std::vector<UMat>
        }
        times_.total = (getTickCount() - t0) * 1000.0 / getTickFrequency();
    }

    StageTimes getLastStageTimes() const CV_OVERRIDE { return times_; }

    int getMode() const CV_OVERRIDE { return mode_; }
    void setMode(int mode) CV_OVERRIDE
    {
        if (mode != FORWARD_WARPING && mode != INVERSE_WARPING && mode != DISPARITY_FIRST_WARPING)
            CV_Error_(Error::StsOutOfRange, ("stereoview: mode = %d; accepted: FORWARD_WARPING (0), INVERSE_WARPING (1), "
                                             "DISPARITY_FIRST_WARPING (2)", mode));
        mode_ = mode;
    }
    double getColorThreshold() const CV_OVERRIDE { return inverse_->getColorThreshold(); }
    void setColorThreshold(double l) CV_OVERRIDE { inverse_->setColorThreshold(l); }
    int getBorderWidth() const CV_OVERRIDE { return holes_->getBorderWidth(); }
    void setBorderWidth(int bw) CV_OVERRIDE { holes_->setBorderWidth(bw); }
    double getGapThreshold() const CV_OVERRIDE { return holes_->getGapThreshold(); }
    void setGapThreshold(double g) CV_OVERRIDE { holes_->setGapThreshold(g); }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "mode" << mode_ << "numDisparities" << numDisparities_
           << "truncation" << truncation_ << "medianFilter" << (int)median_
           << "colorThreshold" << getColorThreshold() << "borderWidth" << getBorderWidth()
           << "gapThreshold" << getGapThreshold() << "aggregator" << aggregator_->getShortName()
           << "aggregatorParams" << "{";
        aggregator_->write(fs);
        fs << "}";
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        if ((String)fn["name"] != getDefaultName())
            CV_Error(Error::StsBadArg, "stereoview: FileNode does not hold a StereoView.ViewSynthesizer");
        setMode((int)fn["mode"]);
        setNumDisparities((int)fn["numDisparities"]);
        setTruncation((int)fn["truncation"]);
        median_ = (int)fn["medianFilter"] != 0;
        setColorThreshold((double)fn["colorThreshold"]);
        setBorderWidth((int)fn["borderWidth"]);
        setGapThreshold((double)fn["gapThreshold"]);
        Ptr<CostAggregator> a = createCostAggregator((String)fn["aggregator"]);
        if (!fn["aggregatorParams"].empty())
            a->read(fn["aggregatorParams"]);
        aggregator_ = a;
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
        times_.rangeEstimation = (getTickCount() - t) * 1000.0 / getTickFrequency();
    }

    void frontEnd(InputArray left, InputArray right, double s, Mat& d, bool guideFromRight = false)
    {
        FrontEndTimes ft;
        estimateFrontEnd(left, right, s, S_, truncation_, *aggregator_, median_, d, &ft, guideFromRight);
        times_.cost += ft.cost;
        times_.aggregation += ft.aggregation;
        times_.selection += ft.selection;
        times_.refinement += ft.refinement;
    }

    //! d1: the right view's disparity (DISPARITY_FIRST_WARPING only).
    void renderView(InputArray left, InputArray right, double s, const Mat& d, const Mat& d1, Mat& view,
                    Mat& holeMask)
    {
        const double tick = 1000.0 / getTickFrequency();
        int64 t = getTickCount();
        Mat viewDisparity;
        if (mode_ == FORWARD_WARPING)
            forward_->warp(left, right, d, s, view, holeMask, viewDisparity);
        else if (mode_ == DISPARITY_FIRST_WARPING)
            twoSided_->warp(left, right, d, d1, s, view, holeMask, viewDisparity);
        else
            inverse_->warp(left, right, d, s, view, holeMask, viewDisparity);
        int64 t1 = getTickCount();
        times_.warping += (t1 - t) * tick;
        Mat filledDisparity = viewDisparity; // hole handling writes inferred disparities here
        holes_->handle(left, right, s, view, holeMask, filledDisparity);
        times_.holeHandling += (getTickCount() - t1) * tick;
    }

    int mode_ = INVERSE_WARPING, S_ = 0;
    Ptr<ForwardWarper> forward_;
    Ptr<InverseWarper> inverse_;
    Ptr<HoleHandler> holes_;
    Ptr<DisparityFirstWarper> twoSided_;
    StageTimes times_;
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
