// This file is part of the stereoview module: real-time stereo-based view synthesis.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#ifndef OPENCV_STEREOVIEW_HPP
#define OPENCV_STEREOVIEW_HPP

/**
@defgroup stereoview Real-time stereo-based view synthesis

From a rectified stereo pair, estimate disparity and render any intermediate viewpoint
\f$s \in [0,1]\f$ (0 = left camera, 1 = right camera), following the unified framework of
Rogmans et al. @cite Rogmans2009 :

    matching cost -> cost aggregation -> winner-takes-all -> median refinement
        -> forward warping (D0 reused for every view)            -> hole handling
        -> inverse warping (Ds per view) -> hole detection        -> hole handling

Conventions shared by every stage:
- Images: `CV_8UC1`, `CV_8UC3` (BGR, OpenCV's order) or `CV_32FC1`/`CV_32FC3` with values in
  0..255 (finite). Colour costs use the luma weights g = (0.299, 0.587, 0.114) on R, G, B.
- Disparity `d >= 0`: left pixel `x` matches right pixel `x - d`. A scene point at left `x0`
  appears at `xs = x0 - s*d` in the view at `s`.
- Disparity maps produced here are `CV_32FC1` in pixels; #INVALID_DISPARITY (-1) marks pixels
  without a value. Stages that consume disparities also accept `CV_16SC1` maps in
  fixed point x16 as produced by cv::StereoBM / cv::StereoSGBM (negative = invalid).
- Out-of-image samples replicate the border pixel; windows crossing the border are
  renormalised over the part inside the image.

Call-site style follows OpenCV: `cv::Ptr` algorithm objects from `create()` factories (reuse
per-image work across calls) and one-line convenience functions for one-shot callers.
`cv::UMat` arguments run the OpenCL kernels when cv::ocl::useOpenCL() is true, the CPU path
otherwise, with the same results (see each function for the tolerance).
*/

#include "opencv2/stereoview/matching_cost.hpp"
#include "opencv2/stereoview/cost_aggregation.hpp"
#include "opencv2/stereoview/disparity.hpp"
#include "opencv2/stereoview/warping.hpp"
#include "opencv2/stereoview/hole_handling.hpp"
#include "opencv2/stereoview/synthesis.hpp"
#include "opencv2/stereoview/metrics.hpp"

#endif
