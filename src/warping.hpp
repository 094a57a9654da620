// This file is part of the stereoview module.
// View warping (paper 3.4.1-3.4.2), internal: the device forms of the forward and inverse
// warpers (src/forward_warping.cpp, src/inverse_warping.cpp; kernels in src/opencl/) that the
// public warpers and the chain driver call.
#ifndef OPENCV_STEREOVIEW_SRC_WARPING_HPP
#define OPENCV_STEREOVIEW_SRC_WARPING_HPP
#include "precomp.hpp"
#include "matching_cost.hpp" // DeviceImages

namespace cv {
namespace stereoview {
namespace detail {

/** Row sample at position p (linear interpolation between the two lattice neighbours,
replicated border) of an interleaved row of `cn` channels, into out[0..cn). */
template <typename T>
inline void sampleLinear(const T* row, int W, int cn, float p, float* out)
{
    const float fl = std::floor(p), f = p - fl;
    const int i = (int)fl;
    const int a = std::min(std::max(i, 0), W - 1), b = std::min(std::max(i + 1, 0), W - 1);
    for (int c = 0; c < cn; c++)
    {
        const float va = (float)row[a * cn + c], vb = (float)row[b * cn + c];
        out[c] = va + f * (vb - va);
    }
}

/** The left-right check of DisparityFirstWarper (setCrossCheck(true)) in place on CV_32FC1 D0
and D1: disagreeing pixels take the background neighbour's disparity, except that a rejected run
beside a depth step, on the side where its camera has no half-occlusions, is the nearer
surface's silhouette first (fillInvalidDisparities(), with the images I0, I1; both empty: the
background throughout). For callers that render several views from one pair of maps and check
them once. */
CV_EXPORTS void crossCheckDisparities(Mat& D0, Mat& D1, float gap, const Mat& I0, const Mat& I1);

/** DisparityFirstWarper::setFillInvalid(true) in place on a CV_32FC1 map of the left camera
(rightCamera false) or the right one, I that camera's image (CV_8U or CV_32F, 1 or 3 channels,
the map's size): each run of invalid pixels on a row takes the smaller (background) of the valid
disparities at its two ends. A run whose end on the side where its camera has no half-occlusions
(the left end for the left camera, the right end for the right one) is nearer than the other end
by more than edgeJump lies on a depth edge, and is the nearer surface's silhouette first: from
that end inwards its pixels take the nearer disparity while their colour (sum of the channels'
absolute differences) is at least as close to the nearer end's pixel as to the farther end's;
the rest of the run takes the farther one. I empty or edgeJump <= 0: every run the background. */
CV_EXPORTS void fillInvalidDisparities(Mat& D, const Mat& I, bool rightCamera, float edgeJump);

/** fillInvalidDisparities() on the device: f = D with its invalid runs filled (CV_32FC1,
validated); pix the camera's pixels as DeviceImages holds them (CV_32FC1, or CV_32FC4 B, G, R, 0). */
CV_EXPORTS bool fillInvalidDisparitiesDevice(const UMat& D, const UMat& pix, bool rightCamera, float edgeJump, UMat& f);

//! crossCheckDisparities() on the device: c0, c1 = the checked D0, D1 (CV_32FC1, validated).
CV_EXPORTS bool crossCheckDisparitiesDevice(const UMat& D0, const UMat& D1, float gap, const UMat& pix0,
                                            const UMat& pix1, UMat& c0, UMat& c1);

//! m = the CV_32FC1 map D without its mixed pixels (DisparityFirstWarper::setMixedPixelThreshold), on the device.
bool dropMixedPixelsDevice(const UMat& D, float jump, UMat& m);

/** DisparityFirstWarper::warp() of the pair `im` on the device, without the left-right check
(the caller runs crossCheckDisparitiesDevice() once per pair of maps): D0, D1 validated
CV_32FC1 (D1 empty: D0 projected to the right view, its pixels inconsistent by more than
rightConsistency dropped first when > 0, as the CPU path); view, hole mask and the view's
disparity Ds (all of the image size, allocated here). */
bool disparityFirstWarpDevice(const DeviceImages& im, const UMat& D0, const UMat& D1, double s, double colorThreshold,
                              double gapThreshold, double mixedPixelThreshold, int interpolation,
                              bool photometricHoles, bool fillInvalid, double rightConsistency, UMat& view, UMat& hole,
                              UMat& viewDisparity);

/** The views at the positions s of DisparityFirstWarper `w` on the host, from the checked maps of
ViewSynthesizer's CPU path (CV_32FC1 D0 and D1 of the image size; images and positions validated
by the synthesizer; `w` without fill or check of its own): one pass over the rows for all the
views, so that what does not depend on s is made once (see disparityFirstWarpCpu()). views,
holes and viewDisparities are resized and allocated here. */
void disparityFirstWarpViews(InputArray left, InputArray right, const Mat& D0, const Mat& D1,
                             const std::vector<double>& s, const DisparityFirstWarper& w, std::vector<Mat>& views,
                             std::vector<Mat>& holes, std::vector<Mat>& viewDisparities);

/** Forward splat of D (validated CV_32FC1) from `left` (source FROM_LEFT) or `right` to s:
view, hole mask and projected disparity (all of the image size, allocated here). */
bool forwardWarpDevice(const UMat& left, const UMat& right, const UMat& D, double s, int source, UMat& view,
                       UMat& hole, UMat& viewDisparity);

//! ForwardWarper::warp() on UMat (`source`: ForwardWarper::Source); false: the CPU path runs.
CV_EXPORTS bool ocl_forwardWarp(InputArray left, InputArray right, InputArray disparity, double s, int source,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);

//! Inverse warping of the pair `im` through Ds = D with photometric hole detection (threshold l).
bool inverseWarpDevice(const DeviceImages& im, const UMat& D, double s, double colorThreshold, UMat& view,
                       UMat& hole);

//! InverseWarper::warp() on UMat with hole detection; false: the CPU path runs.
CV_EXPORTS bool ocl_inverseWarp(InputArray left, InputArray right, InputArray disparity, double s, double colorThreshold,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);

} // namespace detail
}} // namespace cv::stereoview
#endif
