// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_METRICS_HPP
#define OPENCV_STEREOVIEW_METRICS_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

/** @brief NRMSE of Baker et al. (the paper's quality measure).

On grey images I = g . RGB (0..255):
\f[\mathrm{NRMSE} = \sqrt{\frac{1}{|M|}\sum_{M}\frac{(I_s - I^*)^2}{|\nabla I^*|^2 + 1}}\f]
with central differences for the gradient of the true view (one-sided at the border).
@param synthesized, truth: same size and type (module image conventions).
@param mask optional `CV_8UC1`, non-zero = evaluated; empty = every pixel.
@return NaN when the mask selects no pixel. */
CV_EXPORTS_W double computeNRMSE(InputArray synthesized, InputArray truth, InputArray mask = noArray());

//! PSNR in dB of the grey images over the mask (255 peak); +inf when identical, NaN when the mask selects nothing.
CV_EXPORTS_W double computePSNR(InputArray synthesized, InputArray truth, InputArray mask = noArray());

/** @brief The `nonocc` mask of the view at `s`: pixels visible in both inputs.
Warps the true left disparity D0 to the view (occlusion-compatible) and keeps the view
pixels reached from the left whose disparity agrees (within 1 px) with the right disparity D1
warped to the view from the right. Unknown true disparities (value <= 0 after scaling, as in
Middlebury ground truth) are excluded. Both splats use xs = x0 - round(s*D0) and
xs = x1 + round((1-s)*D1), larger disparity wins; the one-pixel cracks that rounding opens
inside a surface (neighbours within 1 px of disparity) are closed with the interpolated
disparity, so that slanted surfaces seen by both cameras are not counted as occluded.
@param leftDisparity, rightDisparity `CV_32FC1` (pixels) or `CV_16SC1` x16.
@param mask `CV_8UC1` output, 255 = non-occluded. */
CV_EXPORTS_W void computeNonOccludedMask(InputArray leftDisparity, InputArray rightDisparity, double s,
                                         OutputArray mask);

/** @brief Fraction (0..1) of pixels whose |disparity - truth| > threshold, over pixels where
the truth is known (> 0) and the mask (if given) is non-zero. Invalid estimates count as bad.
Both maps `CV_32FC1` (pixels) or `CV_16SC1` (x16), same size; NaN when no pixel is evaluated. */
CV_EXPORTS_W double computeBadPixelRate(InputArray disparity, InputArray truth, double threshold = 1.0,
                                        InputArray mask = noArray());

//! @}

}} // namespace cv::stereoview
#endif
