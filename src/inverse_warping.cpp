// This file is part of the stereoview module.
// Inverse warping (paper section 3.4.2, eq. 20) with photometric hole detection (eq. 21).
#include "warping.hpp"
#include "inverse_warping.simd.hpp"
#include "inverse_warping.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

//! InverseWarper::warp() on the host, the widest compiled variant this CPU runs (see inverse_warping.simd.hpp).
static void inverseWarpCpu(const Mat& I0, const Mat& I1, const Mat& D, float s, float l, Mat& view, Mat& holeMask)
{
    CV_CPU_DISPATCH(inverseWarpCpu, (I0, I1, D, s, l, view, holeMask), CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/inverse_warping.cl) ------------------------------

bool inverseWarpDevice(const DeviceImages& im, const UMat& D, double s, double l, UMat& view, UMat& hole)
{
    const Size size = im.left.size();
    const int cn = im.left.channels(), depth = im.left.depth();
    view.create(size, im.left.type());
    hole.create(size, CV_8UC1);
    String opts = format("-D CN=%d -D DST_T=%s", cn, depth == CV_8U ? "uchar -D DST_UCHAR" : "float");
    Launch k("inverse_warp", ocl::stereoview::inverse_warping_oclsrc, opts);
    return k.args(KA::ReadOnlyNoSize(im.leftPix), KA::ReadOnlyNoSize(im.rightPix), KA::ReadOnlyNoSize(D),
                  KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole), size.height, size.width, (float)s, (float)l)
        .run(size.width, size.height);
}

//! InverseWarper::warp() on the device, with hole detection (threshold l).
bool ocl_inverseWarp(InputArray left, InputArray right, InputArray disparity, double s, double l,
                     OutputArray _view, OutputArray _holeMask, OutputArray _viewDisparity)
{
    UMat D = disparity.getUMat();
    if (!deviceDisparityLooksValid(D, left.cols()))
        return false;
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _view.create(left.size(), left.type());
    _holeMask.create(left.size(), CV_8UC1);
    UMat view = _view.getUMat(), hole = _holeMask.getUMat();
    if (view.u == im.left.u || view.u == im.right.u || view.u == D.u)
        return false;
    if (!inverseWarpDevice(im, D, s, l, view, hole))
        return false;
    if (_viewDisparity.needed())
        D.copyTo(_viewDisparity);
    return true;
}

} // namespace detail

namespace {

void checkColorThreshold(double v)
{
    detail::checkFiniteParameter(v, "colorThreshold", false, "grey levels, paper: 20");
}

class InverseWarperImpl CV_FINAL : public InverseWarper
{
public:
    explicit InverseWarperImpl(double colorThreshold) : colorThreshold_(colorThreshold)
    {
        checkColorThreshold(colorThreshold);
    }

    void warp(InputArray left, InputArray right, InputArray disparity, double s, OutputArray _view,
              OutputArray _holeMask, OutputArray _viewDisparity) const CV_OVERRIDE
    {
        detail::checkImagePair(left, right);
        detail::checkViewPosition(s);
        const Size size = left.size();
        const int type = left.type();
        // checked on the device for the device path (see ForwardWarper::warp)
        CV_OCL_RUN(_view.isUMat() && disparity.size() == size,
                   detail::ocl_inverseWarp(left, right, disparity, s, colorThreshold_, _view, _holeMask, _viewDisparity))
        // read in place (CV_32F; a CV_16S map is converted into bufD, kept per thread between
        // calls: page faults, see ForwardWarper); the rows run on other threads
        // (inverseWarpCpu) and get the header D, not bufD
        thread_local Mat bufD;
        Mat D = detail::readDisparity32F(disparity, bufD, "disparity (Ds, on the view lattice)", size, (float)size.width);
        Mat I0 = left.getMat(), I1 = right.getMat();

        _view.create(size, type);
        _holeMask.create(size, CV_8UC1);
        Mat view = _view.getMat(), holeMask = _holeMask.getMat();
        if (view.data == I0.data) I0 = I0.clone(); // the output aliases an input
        if (view.data == I1.data) I1 = I1.clone();
        if (_viewDisparity.needed())
            D.copyTo(_viewDisparity); // Ds is the disparity of the view (holes keep their value)

        detail::inverseWarpCpu(I0, I1, D, (float)s, (float)colorThreshold_, view, holeMask);
    }

    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, ColorThreshold, colorThreshold_, checkColorThreshold(value))

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "colorThreshold" << colorThreshold_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        detail::checkStoredName(fn, *this);
        detail::readParam(fn, "colorThreshold", *this, &InverseWarperImpl::setColorThreshold);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.InverseWarper"; }

private:
    double colorThreshold_;
};

} // namespace

Ptr<InverseWarper> InverseWarper::create(double colorThreshold)
{
    return makePtr<InverseWarperImpl>(colorThreshold);
}

}} // namespace cv::stereoview
