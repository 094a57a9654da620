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
are holes. Pixels with an invalid disparity do not splat. */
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
resampling, and a pixel is a hole where `g . |I0(x + s d) - I1(x - (1-s) d)| > colorThreshold`
(l = 20) or where Ds is invalid. */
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
