// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_WARPING_HPP
#define OPENCV_STEREOVIEW_WARPING_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

/** @brief View warping (paper section 3.4): renders the view at `s` from the stereo pair and
a disparity map, and reports the pixels it could not render reliably (holes).

Both implementations take the same inputs (the pair and one disparity map) and give the
same outputs, so that HoleHandler serves either path:
- `view`: same type as the inputs;
- `holeMask`: `CV_8UC1`, 255 where the pixel is a hole, 0 elsewhere;
- `viewDisparity`: `CV_32FC1` projected disparity Ds on the lattice of the view,
  #INVALID_DISPARITY where unknown.
The disparity input may be `CV_32FC1` (pixels, #INVALID_DISPARITY for unknown) or `CV_16SC1`
(x16 fixed point from cv::StereoBM / cv::StereoSGBM, negative for unknown).
*/
class CV_EXPORTS_W Warper : public Algorithm
{
public:
    CV_WRAP virtual void warp(InputArray left, InputArray right, InputArray disparity, double s,
                              OutputArray view, OutputArray holeMask,
                              OutputArray viewDisparity = noArray()) const = 0;
};

/** @brief Forward warping (3.4.1): single-pixel splat in occlusion-compatible order.

From the left view with D0: view pixel x takes I0(x + dm) where round(s*D0(x + dm)) == dm;
when several land on x the larger disparity wins. From the right view with D1 (the mirror
case): x takes I1(x - dm) where round((1-s)*D1(x - dm)) == dm. Pixels that nothing lands on
are holes (view pixel 0, viewDisparity #INVALID_DISPARITY). Pixels with an invalid disparity
do not splat. round(v) = floor(v + 0.5).

Implemented as a scatter with a z-buffer on the disparity (O(W) per row) instead of the
paper's per-pixel search over dm < s*S (O(W*s*S)); the result is the same, and the splat has
no search limit. The pixels are copied, not resampled: s = 0 (FROM_LEFT) gives I0 back and
s = 1 (FROM_RIGHT) gives I1 back, bit-exactly. The disparity must have the image size, be
finite, >= 0 or invalid, and below the image width. */
class CV_EXPORTS_W ForwardWarper : public Warper
{
public:
    enum Source { FROM_LEFT = 0, FROM_RIGHT = 1 };
    CV_WRAP virtual int getSource() const = 0;
    CV_WRAP virtual void setSource(int source) = 0;
    CV_WRAP static Ptr<ForwardWarper> create(int source = ForwardWarper::FROM_LEFT);
};

/** @brief Inverse warping (3.4.2) with photometric hole detection (eq. 20-21).

Takes the view-dependent disparity Ds; `Is = (1-s) I0(x + s d) + s I1(x - (1-s) d)` with linear
resampling (replicated border), and a pixel is a hole where
`g . |I0(x + s d) - I1(x - (1-s) d)| > colorThreshold` (l = 20; per-channel absolute
differences, luma weights on R, G, B; plain absolute difference for grey images) or where Ds
is invalid (view pixel 0 there), or where a sample falls outside its image (x + s d > W-1 or
x - (1-s) d < 0: that camera does not see the point; the paper does not say, and without this
rule the replicated border colour passes the photometric test by chance). s = 0 gives I0 and
s = 1 gives I1 back exactly (after hole handling too).
`viewDisparity` is a copy of Ds (in pixels). */
class CV_EXPORTS_W InverseWarper : public Warper
{
public:
    //! Hole-detection threshold l on the luma-weighted colour difference, in grey levels (>= 0).
    CV_WRAP virtual double getColorThreshold() const = 0;
    CV_WRAP virtual void setColorThreshold(double colorThreshold) = 0;
    CV_WRAP static Ptr<InverseWarper> create(double colorThreshold = 20.0);
};

//! @}

}} // namespace cv::stereoview
#endif
