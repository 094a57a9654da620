// This file is part of the stereoview module.
// Unified hole handling (paper 3.4.3), internal: the device form (src/opencl/hole_handling.cl)
// that the public HoleHandler and the chain driver call.
#ifndef OPENCV_STEREOVIEW_SRC_HOLE_HANDLING_HPP
#define OPENCV_STEREOVIEW_SRC_HOLE_HANDLING_HPP
#include "precomp.hpp"
#include "ocl_runtime.hpp"

namespace cv {
namespace stereoview {
namespace detail {

/** Hole handling in place on the device: `view` and `viewDisparity` are filled where `hole`
is set. `validate`: check the disparities first (false, and the CPU path raises the error, on
a bad one); `lastBorderWidth` (optional) receives the Bw used. */
bool handleHolesDevice(const UMat& left, const UMat& right, double s, UMat& view, const UMat& hole,
                       UMat& viewDisparity, int borderWidth, double gapThreshold, bool validate, int* lastBorderWidth);

/** HoleHandler::handle() in place on UMat view / viewDisparity; `lastBorderWidth` (optional)
receives the Bw used. False: the CPU path runs. */
CV_EXPORTS bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray view, InputArray holeMask,
                     InputOutputArray viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth);

} // namespace detail
}} // namespace cv::stereoview
#endif
