// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_DISPARITY_SELECTION_HPP
#define OPENCV_STEREOVIEW_DISPARITY_SELECTION_HPP
#include "precomp.hpp"
namespace cv { namespace stereoview { namespace detail {
//! Running-minimum update of one row: strictly smaller cost wins (ties to the smaller d).
void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W);
}}}
#endif
