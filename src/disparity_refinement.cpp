// This file is part of the stereoview module.
// Disparity refinement: optional 3x3 median (paper 3.3, on by default).
#include "disparity_selection.hpp"

namespace cv {
namespace stereoview {
namespace detail {

// ---- OpenCL host code (kernel median3x3 in src/opencl/disparity_selection.cl) --------------

//! This stage's device buffer, per thread (see deviceScratch()).
struct RefinementDeviceBuffers
{
    UMat source; // copy of an in-place call's input (the median reads neighbours)
};

bool deviceMedian3x3(const UMat& src, UMat& dst)
{
    return devicePlanePass("median3x3", ocl::stereoview::disparity_selection_oclsrc, "-D NPACK=1", src, dst);
}

//! refineDisparityMedian() on UMat.
static bool ocl_refineDisparityMedian(InputArray _disparity, OutputArray _refined)
{
    UMat src = _disparity.getUMat();
    _refined.create(src.size(), CV_32FC1);
    UMat dst = _refined.getUMat();
    if (dst.u == src.u)
    {
        UMat& copy = deviceScratch<RefinementDeviceBuffers>().source;
        src.copyTo(copy);
        return deviceMedian3x3(copy, dst);
    }
    return deviceMedian3x3(src, dst);
}

} // namespace detail

void refineDisparityMedian(InputArray disparity, OutputArray refined)
{
    CV_INSTRUMENT_REGION();
    if (disparity.empty() || disparity.type() != CV_32FC1)
        CV_Error(Error::StsBadArg, "stereoview: disparity must be a non-empty CV_32FC1 map");
    if (!checkRange(disparity, true, nullptr, -FLT_MAX, FLT_MAX))
        CV_Error(Error::StsBadArg, "stereoview: disparity holds NaN or Inf; accepted: finite values (INVALID_DISPARITY = -1 for unknown)");
    CV_OCL_RUN(refined.isUMat(), detail::ocl_refineDisparityMedian(disparity, refined))
    // cv::medianBlur: 3x3 on CV_32F, border replicated, SIMD sorting network.
    medianBlur(disparity, refined, 3);
}

}} // namespace cv::stereoview
