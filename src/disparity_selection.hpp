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

/** The WTA update that also keeps what a sub-pixel fit needs: `costBelow` / `costAbove`, the
costs of the planes d-1 and d+1 around each pixel's running minimum, and `prevCost`, the pixel's
cost at the previous plane. Planes come in increasing d from d = 0 (the plane sweep's order);
initial state: bestCost FLT_MAX, bestDisp 0, the other three INFINITY (unknown). The running
minimum and its disparity are those of wtaUpdateRow(). */
void wtaUpdateRowSubpixel(const float* cost, float d, float* bestCost, float* bestDisp, float* costBelow,
                          float* costAbove, float* prevCost, int W);

/** Sub-pixel refinement of one row of WTA disparities: d plus the vertex of the parabola through
(d-1, costBelow), (d, bestCost), (d+1, costAbove), in (-0.5, 0.5]. A winner at either end of the
range (a neighbour unknown) keeps its integer disparity. */
void subpixelFitRow(float* disparity, const float* bestCost, const float* costBelow, const float* costAbove, int W);

/** Device WTA update (wta_update) of a packed cost plane into `target` (disparities
d0 .. d0+nvalid-1; `first` initialises the running minimum; sub-pixel state when given). */
bool deviceWtaUpdate(const UMat& cost, int npack, const WtaTarget& target);

//! Device sub-pixel refinement (subpixel_fit) of `disp` from the planes a sub-pixel WTA kept.
bool deviceSubpixelFit(const UMat& best, const UMat& below, const UMat& above, UMat& disp);

//! Device 3x3 median (median3x3), border replicated; `dst` must not be `src`.
bool deviceMedian3x3(const UMat& src, UMat& dst);

} // namespace detail
}} // namespace cv::stereoview
#endif
