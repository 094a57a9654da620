// This file is part of the stereoview module.
// Disparity refinement: optional 3x3 median (paper 3.3, on by default).
#include "precomp.hpp"
#include "ocl_chain.hpp"

namespace cv {
namespace stereoview {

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
