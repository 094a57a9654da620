// This file is part of the stereoview module.
// Disparity-first forward warping from both cameras (depth-image-based rendering): project
// D0 (and D1) to the view, close cracks, fetch the texture backwards through the projected
// disparity from both cameras, leave the rest to HoleHandler. Not in the paper (its forward
// path is the single-pixel splat of ForwardWarper); it is the standard DIBR back end that the
// peers of doc/evaluation.md use, in the module's conventions.
#include "precomp.hpp"
#include "warping.hpp" // the device forms, crossCheckDisparities
#include "ocl_runtime.hpp"
#include "disparity_first_warping.simd.hpp"
#include "disparity_first_warping.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void crossCheckDisparities(Mat& D0, Mat& D1, float gap, const Mat& I0, const Mat& I1)
{
    CV_CPU_DISPATCH(crossCheckDisparities, (D0, D1, gap, I0, I1), CV_CPU_DISPATCH_MODES_ALL);
}

void fillInvalidDisparities(Mat& D, const Mat& I, bool rightCamera, float edgeJump)
{
    CV_CPU_DISPATCH(fillInvalidDisparities, (D, I, rightCamera, edgeJump), CV_CPU_DISPATCH_MODES_ALL);
}

//! DisparityFirstWarper::warp() on the host, the widest compiled variant this CPU runs (see
//! disparity_first_warping.simd.hpp).
static void disparityFirstWarpCpu(const Mat& I0, const Mat& I1, const Mat& D0, const Mat& D1,
                                  const std::vector<double>& s, float colorThreshold, float gapThreshold,
                                  float mixedPixelThreshold, bool cubic, bool photometricHoles, bool fillRightOnly,
                                  float rightConsistency, std::vector<Mat>& view, std::vector<Mat>& H,
                                  std::vector<Mat>& Ds)
{
    CV_CPU_DISPATCH(disparityFirstWarpCpu,
                    (I0, I1, D0, D1, s, colorThreshold, gapThreshold, mixedPixelThreshold, cubic, photometricHoles,
                     fillRightOnly, rightConsistency, view, H, Ds),
                    CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/disparity_first_warping.cl) -------------------------

namespace {
//! The device buffers of the renderer, per thread.
struct DisparityFirstDeviceBuffers
{
    UMat c0, c1, d1, f0, f1, p1; // p1: D0 projected to the right view, unknown pixels filled
    UMat m0, m1;                 // the two maps without their mixed pixels
};

String disparityFirstOpts(int cn, int depth, int interpolation)
{
    return format("-D CN=%d -D DST_T=%s%s", cn, depth == CV_8U ? "uchar -D DST_UCHAR" : "float",
                  interpolation == INTER_CUBIC ? " -D CUBIC" : "");
}
} // namespace

namespace {
//! The build options of a kernel that reads a camera's pixels `pix` (DeviceImages, to_pixels():
//! float, or float4 B, G, R, 0) of a map's size.
String pixelOpts(const UMat& pix, Size mapSize)
{
    CV_Assert(pix.size() == mapSize && (pix.type() == CV_32FC1 || pix.type() == CV_32FC4));
    return disparityFirstOpts(pix.channels() == 4 ? 3 : 1, CV_32F, INTER_LINEAR);
}
} // namespace

bool fillInvalidDisparitiesDevice(const UMat& D, const UMat& pix, bool rightCamera, float edgeJump, UMat& f)
{
    const String opts = pixelOpts(pix, D.size());
    f.create(D.size(), CV_32FC1);
    Launch l("dfw_fill_invalid", ocl::stereoview::disparity_first_warping_oclsrc, opts);
    return l.args(KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(f), KA::ReadOnlyNoSize(pix), D.rows, D.cols,
                  (int)rightCamera, edgeJump)
        .run(D.rows, 0); // a row per work-item
}

bool crossCheckDisparitiesDevice(const UMat& D0, const UMat& D1, float gap, const UMat& pix0, const UMat& pix1,
                                 UMat& c0, UMat& c1)
{
    CV_Assert(pix1.type() == pix0.type() && pix1.size() == pix0.size());
    const String opts = pixelOpts(pix0, D0.size());
    c0.create(D0.size(), CV_32FC1);
    c1.create(D1.size(), CV_32FC1);
    Launch l("dfw_cross_check", ocl::stereoview::disparity_first_warping_oclsrc, opts);
    return l.args(KA::ReadOnlyNoSize(D0), KA::ReadOnlyNoSize(D1), KA::WriteOnlyNoSize(c0), KA::WriteOnlyNoSize(c1),
                  KA::ReadOnlyNoSize(pix0), KA::ReadOnlyNoSize(pix1), D0.rows, D0.cols, gap)
        .run(D0.rows, 0); // a row per work-item
}

bool dropMixedPixelsDevice(const UMat& D, float jump, UMat& m)
{
    m.create(D.size(), CV_32FC1);
    Launch l("dfw_mixed_pixels", ocl::stereoview::disparity_first_warping_oclsrc, disparityFirstOpts(1, CV_32F, INTER_LINEAR));
    return l.args(KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(m), D.rows, D.cols, jump).run(D.cols, D.rows);
}

bool disparityFirstWarpDevice(const DeviceImages& im, const UMat& D0, const UMat& D1, double s, double l, double gap,
                              double mixedPixelThreshold, int interpolation, bool photometricHoles, bool fillInvalid,
                              double rightConsistency, UMat& view, UMat& hole, UMat& viewDisparity)
{
    const Size size = im.left.size();
    const int W = size.width, H = size.height;
    const String opts = disparityFirstOpts(im.left.channels(), im.left.depth(), interpolation);
    const ocl::internal::ProgramEntry& src = ocl::stereoview::disparity_first_warping_oclsrc;
    const float fgap = (float)gap, fs = (float)s;
    view.create(size, im.left.type());
    hole.create(size, CV_8UC1);
    viewDisparity.create(size, CV_32FC1);
    if (s == 0.0)
    {
        // the view is the left camera: its image, its disparity (exact; D1 is not read)
        im.left.copyTo(view);
        hole.setTo(Scalar::all(0));
        D0.copyTo(viewDisparity);
        return true;
    }
    const UMat* right = &D1;
    bool projectRight = !D1.empty();
    if (D1.empty())
    {
        // the right camera's disparity: D0 projected to s = 1, cracks closed (as the CPU path)
        UMat& d1 = deviceScratch<DisparityFirstDeviceBuffers>().d1;
        d1.create(size, CV_32FC1);
        Launch p("dfw_project", src, opts);
        if (!p.args(KA::ReadOnlyNoSize(D0), KA::ReadOnlyNoSize(D0), KA::WriteOnlyNoSize(d1), H, W, -1.f, 0.f, 0, fgap)
                 .run(H, 0))
            return false;
        right = &d1;
        if (fillInvalid)
        {
            // the right camera's own pixels (D0 does not describe them, or its colour says they
            // are another surface's): the background neighbour, projected like a given D1 (the
            // CPU path's fillRightOnly)
            if (rightConsistency > 0.0)
            {
                Launch c("dfw_right_consistency", src, opts);
                if (!c.args(KA::ReadWriteNoSize(d1), KA::ReadOnlyNoSize(im.leftPix), KA::ReadOnlyNoSize(im.rightPix), H,
                            W, (float)rightConsistency)
                         .run(W, H))
                    return false;
            }
            UMat& p1 = deviceScratch<DisparityFirstDeviceBuffers>().p1;
            if (!fillInvalidDisparitiesDevice(d1, im.rightPix, true, fgap, p1))
                return false;
            right = &p1;
            projectRight = true;
        }
    }
    if (s == 1.0)
    {
        // the view is the right camera: its image, its disparity (D1, or D0 projected to it)
        im.right.copyTo(view);
        hole.setTo(Scalar::all(0));
        right->copyTo(viewDisparity);
        return true;
    }
    const UMat* left = &D0;
    if (mixedPixelThreshold > 0.0)
    {
        // both cameras' maps without their mixed pixels, for the projection and the texture
        DisparityFirstDeviceBuffers& b = deviceScratch<DisparityFirstDeviceBuffers>();
        if (!dropMixedPixelsDevice(D0, (float)mixedPixelThreshold, b.m0) ||
            !dropMixedPixelsDevice(*right, (float)mixedPixelThreshold, b.m1))
            return false;
        left = &b.m0;
        right = &b.m1;
    }
    Launch p("dfw_project", src, opts);
    if (!p.args(KA::ReadOnlyNoSize(*left), KA::ReadOnlyNoSize(*right), KA::WriteOnlyNoSize(viewDisparity), H, W, -fs,
                1.f - fs, projectRight ? 1 : 0, fgap)
             .run(H, 0))
        return false;
    Launch t("dfw_texture", src, opts);
    return t.args(KA::ReadOnlyNoSize(im.leftPix), KA::ReadOnlyNoSize(im.rightPix), KA::ReadOnlyNoSize(*left),
                  KA::ReadOnlyNoSize(*right), KA::ReadWriteNoSize(viewDisparity), KA::WriteOnlyNoSize(view),
                  KA::WriteOnlyNoSize(hole), H, W, fs, (float)l, fgap, photometricHoles ? 1 : 0)
        .run(W, H);
}

//! The public warp() on the device: validated float maps, outputs that alias no input.
static bool ocl_disparityFirstWarp(InputArray left, InputArray right, InputArray leftDisparity,
                                   InputArray rightDisparity, double s, double l, double gap,
                                   double mixedPixelThreshold, int interpolation, bool fillInvalid,
                                   double rightConsistency, bool crossCheck, bool photometricHoles,
                                   OutputArray _view, OutputArray _holeMask,
                                   OutputArray _viewDisparity)
{
    const UMat D0 = leftDisparity.getUMat(), D1 = rightDisparity.empty() ? UMat() : rightDisparity.getUMat();
    if (!deviceDisparityLooksValid(D0, left.cols()) || (!D1.empty() && !deviceDisparityLooksValid(D1, left.cols())))
        return false; // CV_16S, or an error the CPU path reports
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    DisparityFirstDeviceBuffers& b = deviceScratch<DisparityFirstDeviceBuffers>();
    const UMat *a0 = &D0, *a1 = &D1;
    if (fillInvalid)
    {
        if (!fillInvalidDisparitiesDevice(D0, im.leftPix, false, (float)gap, b.f0) ||
            (!D1.empty() && !fillInvalidDisparitiesDevice(D1, im.rightPix, true, (float)gap, b.f1)))
            return false;
        a0 = &b.f0;
        a1 = D1.empty() ? &D1 : &b.f1;
    }
    if (!D1.empty() && crossCheck)
    {
        if (!crossCheckDisparitiesDevice(*a0, *a1, (float)gap, im.leftPix, im.rightPix, b.c0, b.c1))
            return false;
        a0 = &b.c0;
        a1 = &b.c1;
    }
    _view.create(left.size(), left.type());
    _holeMask.create(left.size(), CV_8UC1);
    UMat view = _view.getUMat(), hole = _holeMask.getUMat(), Ds;
    if (view.u == im.left.u || view.u == im.right.u)
        return false;
    if (_viewDisparity.needed())
    {
        _viewDisparity.create(left.size(), CV_32FC1);
        Ds = _viewDisparity.getUMat();
    }
    return disparityFirstWarpDevice(im, *a0, *a1, s, l, gap, mixedPixelThreshold, interpolation, photometricHoles,
                                    fillInvalid, rightConsistency, view, hole, Ds);
}

} // namespace detail

namespace {

using detail::checkFiniteParameter;
using detail::checkStoredName;

void checkColorThreshold(double v)
{
    checkFiniteParameter(v, "colorThreshold", false, "grey levels, default 80");
}

void checkInterpolation(int interpolation)
{
    if (interpolation != INTER_LINEAR && interpolation != INTER_CUBIC)
        CV_Error_(Error::StsOutOfRange, ("stereoview: interpolation = %d; accepted: cv::INTER_LINEAR (1) or cv::INTER_CUBIC (2)",
                                         interpolation));
}

void checkGapThreshold(double v)
{
    checkFiniteParameter(v, "gapThreshold", true, "pixels, default 2");
}

//! DisparityFirstWarper::setMixedPixelThreshold (header): measured in doc/evaluation.md.
const double kDefaultMixedPixelThreshold = 6.0;

void checkMixedPixelThreshold(double v)
{
    checkFiniteParameter(v, "mixedPixelThreshold", false, "pixels, default 6, 0 = off");
}

const double kDefaultRightConsistencyThreshold = 15.0;

void checkRightConsistencyThreshold(double v)
{
    checkFiniteParameter(v, "rightConsistencyThreshold", false, "luma levels, default 15, 0 = off");
}

class DisparityFirstWarperImpl CV_FINAL : public DisparityFirstWarper
{
public:
    DisparityFirstWarperImpl(double colorThreshold, double gapThreshold, int interpolation)
        : colorThreshold_(colorThreshold), gapThreshold_(gapThreshold), interpolation_(interpolation)
    {
        checkColorThreshold(colorThreshold);
        checkGapThreshold(gapThreshold);
        checkInterpolation(interpolation);
    }

    void warp(InputArray left, InputArray right, InputArray disparity, double s, OutputArray view,
              OutputArray holeMask, OutputArray viewDisparity) const CV_OVERRIDE
    {
        warp(left, right, disparity, noArray(), s, view, holeMask, viewDisparity);
    }

    void warp(InputArray left, InputArray right, InputArray leftDisparity, InputArray rightDisparity, double s,
              OutputArray _view, OutputArray _holeMask, OutputArray _viewDisparity) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        detail::checkImagePair(left, right);
        detail::checkViewPosition(s);
        const Size size = left.size();
        const int W = size.width, type = left.type();
        const bool haveD1 = !rightDisparity.empty();
        if (haveD1 && !leftDisparity.empty() && rightDisparity.type() != leftDisparity.type())
            CV_Error_(Error::StsUnmatchedFormats,
                      ("stereoview: rightDisparity (D1) has type %s but leftDisparity (D0) %s; give both as CV_32FC1 "
                       "or both as CV_16SC1", typeToString(rightDisparity.type()).c_str(),
                       typeToString(leftDisparity.type()).c_str()));
        CV_OCL_RUN(_view.isUMat() && leftDisparity.isUMat() && (!haveD1 || rightDisparity.isUMat()) &&
                       leftDisparity.size() == size && (!haveD1 || rightDisparity.size() == size),
                   detail::ocl_disparityFirstWarp(left, right, leftDisparity, rightDisparity, s, colorThreshold_,
                                                  gapThreshold_, mixedPixelThreshold_, interpolation_, fillInvalid_,
                                                  rightConsistencyThreshold_, crossCheck_, photometricHoles_, _view,
                                                  _holeMask, _viewDisparity))
        // float copies kept per thread between calls: a fresh 0.7 MiB map per call and view cost
        // ~1.5 ms of page faults at Teddy size on the 2-core VM
        // (disparityFirstWarpCpu reads them on other threads: it gets the headers D0, D1, not these)
        // Maps that neither the fill nor the check changes are read where they are (one pass
        // fewer per view when a renderer passes checked maps, as ViewSynthesizer does).
        thread_local Mat bufD0, bufD1;
        const bool changed = fillInvalid_ || (haveD1 && crossCheck_);
        Mat D0 = detail::readDisparity32F(leftDisparity, bufD0, "leftDisparity (D0)", size, (float)W, changed);
        Mat D1 = haveD1 ? detail::readDisparity32F(rightDisparity, bufD1, "rightDisparity (D1)", size, (float)W, changed)
                        : Mat();
        Mat I0 = left.getMat(), I1 = right.getMat();
        if (fillInvalid_)
        {
            detail::fillInvalidDisparities(D0, I0, false, (float)gapThreshold_);
            if (haveD1)
                detail::fillInvalidDisparities(D1, I1, true, (float)gapThreshold_);
        }
        if (haveD1 && crossCheck_)
            detail::crossCheckDisparities(D0, D1, (float)gapThreshold_, I0, I1);

        _view.create(size, type);
        _holeMask.create(size, CV_8UC1);
        Mat view = _view.getMat(), H = _holeMask.getMat();
        if (view.data == I0.data) I0 = I0.clone(); // the output aliases an input
        if (view.data == I1.data) I1 = I1.clone();
        Mat Ds;
        if (_viewDisparity.needed())
        {
            _viewDisparity.create(size, CV_32FC1);
            Ds = _viewDisparity.getMat();
            // an output that is a map read in place: each row reads its own row of the maps
            // before writing, but nothing should depend on that
            if (Ds.data == D0.data) D0 = D0.clone();
            if (!D1.empty() && Ds.data == D1.data) D1 = D1.clone();
        }

        std::vector<Mat> views(1, view), holes(1, H), disparities(1, Ds);
        detail::disparityFirstWarpCpu(I0, I1, D0, D1, std::vector<double>(1, s), (float)colorThreshold_,
                                      (float)gapThreshold_, (float)mixedPixelThreshold_, interpolation_ == INTER_CUBIC,
                                      photometricHoles_, fillInvalid_, (float)rightConsistencyThreshold_, views,
                                      holes, disparities);
    }

    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, ColorThreshold, colorThreshold_, checkColorThreshold(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, GapThreshold, gapThreshold_, checkGapThreshold(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, MixedPixelThreshold, mixedPixelThreshold_,
                                     checkMixedPixelThreshold(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, RightConsistencyThreshold, rightConsistencyThreshold_,
                                     checkRightConsistencyThreshold(value))
    STEREOVIEW_IMPL_PROPERTY(bool, CrossCheck, crossCheck_)
    STEREOVIEW_IMPL_PROPERTY(bool, FillInvalid, fillInvalid_)
    STEREOVIEW_IMPL_PROPERTY(bool, PhotometricHoles, photometricHoles_)
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, Interpolation, interpolation_, checkInterpolation(value))

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "colorThreshold" << colorThreshold_ << "gapThreshold" << gapThreshold_
           << "interpolation" << interpolation_ << "crossCheck" << (int)crossCheck_ << "fillInvalid" << (int)fillInvalid_
           << "photometricHoles" << (int)photometricHoles_ << "mixedPixelThreshold" << mixedPixelThreshold_
           << "rightConsistencyThreshold" << rightConsistencyThreshold_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        checkStoredName(fn, *this);
        detail::readParam(fn, "colorThreshold", *this, &DisparityFirstWarperImpl::setColorThreshold);
        detail::readParam(fn, "gapThreshold", *this, &DisparityFirstWarperImpl::setGapThreshold);
        detail::readParam(fn, "interpolation", *this, &DisparityFirstWarperImpl::setInterpolation);
        detail::readParam(fn, "crossCheck", *this, &DisparityFirstWarperImpl::setCrossCheck);
        detail::readParam(fn, "fillInvalid", *this, &DisparityFirstWarperImpl::setFillInvalid);
        detail::readParam(fn, "photometricHoles", *this, &DisparityFirstWarperImpl::setPhotometricHoles);
        detail::readParam(fn, "mixedPixelThreshold", *this, &DisparityFirstWarperImpl::setMixedPixelThreshold);
        detail::readParam(fn, "rightConsistencyThreshold", *this,
                          &DisparityFirstWarperImpl::setRightConsistencyThreshold);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.DisparityFirstWarper"; }

private:
    double colorThreshold_, gapThreshold_, mixedPixelThreshold_ = kDefaultMixedPixelThreshold,
           rightConsistencyThreshold_ = kDefaultRightConsistencyThreshold;
    int interpolation_;
    bool crossCheck_ = false, fillInvalid_ = true, photometricHoles_ = false;
};

} // namespace

namespace detail {
void disparityFirstWarpViews(InputArray left, InputArray right, const Mat& D0, const Mat& D1,
                             const std::vector<double>& s, const DisparityFirstWarper& w, std::vector<Mat>& views,
                             std::vector<Mat>& holes, std::vector<Mat>& viewDisparities)
{
    // the synthesizer's checked pair and its renderer (no fill, no check of its own); the images
    // and positions are validated by the synthesizer
    CV_Assert(!w.getFillInvalid() && !w.getCrossCheck());
    const Mat I0 = left.getMat(), I1 = right.getMat();
    CV_Assert(D0.type() == CV_32FC1 && D1.type() == CV_32FC1 && D0.size() == I0.size() && D1.size() == I0.size());
    const size_t n = s.size();
    views.resize(n);
    holes.resize(n);
    viewDisparities.resize(n);
    for (size_t i = 0; i < n; i++)
    {
        views[i].create(I0.size(), I0.type());
        holes[i].create(I0.size(), CV_8UC1);
        viewDisparities[i].create(I0.size(), CV_32FC1);
    }
    disparityFirstWarpCpu(I0, I1, D0, D1, s, (float)w.getColorThreshold(), (float)w.getGapThreshold(),
                          (float)w.getMixedPixelThreshold(), w.getInterpolation() == INTER_CUBIC,
                          w.getPhotometricHoles(), false, (float)w.getRightConsistencyThreshold(), views, holes,
                          viewDisparities);
}
} // namespace detail

Ptr<DisparityFirstWarper> DisparityFirstWarper::create(double colorThreshold, double gapThreshold, int interpolation)
{
    return makePtr<DisparityFirstWarperImpl>(colorThreshold, gapThreshold, interpolation);
}

}} // namespace cv::stereoview
