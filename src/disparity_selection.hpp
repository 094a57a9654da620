// This file is part of the stereoview module.
// Disparity selection (winner-takes-all) and refinement (3x3 median), internal: the CPU row
// update the plane sweep runs and the device kernels of src/opencl/disparity_selection.cl.
#ifndef OPENCV_STEREOVIEW_DISPARITY_SELECTION_HPP
#define OPENCV_STEREOVIEW_DISPARITY_SELECTION_HPP
#include "precomp.hpp"
#include "ocl_runtime.hpp"

namespace cv {
namespace stereoview {
namespace detail {

//! Running-minimum update of one row: strictly smaller cost wins (ties to the smaller d).
void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W);

/** Device WTA update (wta_update) of a packed cost plane, disparities d0 .. d0+nvalid-1;
`first` initialises the running minimum. */
bool deviceWtaUpdate(const UMat& cost, int npack, int d0, int nvalid, bool first, UMat& best, UMat& disp);

//! Device 3x3 median (median3x3), border replicated; `dst` must not be `src`.
bool deviceMedian3x3(const UMat& src, UMat& dst);

} // namespace detail
}} // namespace cv::stereoview
#endif
