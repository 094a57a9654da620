// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_HOLE_HANDLING_HPP
#define OPENCV_STEREOVIEW_HOLE_HANDLING_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

/** @brief Unified hole handling (paper section 3.4.3) for both warping paths.

The view is split into a left border band of width (1-s)*Bw, a right band of width s*Bw and
the centre. Centre holes, per run of hole pixels on a row: the weighted averages dL, dR of
three confident disparities on each side; if |dL - dR| > gapThreshold (d = 2) the run is an
occlusion, filled with the background (smaller) disparity, colour from the left image when
the left side is background, from the right image otherwise; else the disparity and source
whose colour best matches the weighted colour average around the run are used. Border
bands pad the nearest confident disparity from the centre outwards and sample the left
(left band) or right (right band) image.

Bw: the paper sets it per scene by hand (20 or 50). By default (`borderWidth < 0`) it is
derived from the disparity range the scene uses: the largest valid disparity of the
projected disparity map, rounded up. Only hole pixels are visited: the cost grows with the
number of holes, not the image size. */
class CV_EXPORTS_W HoleHandler : public Algorithm
{
public:
    /** @brief Fills the holes of a warped view in place.
    @param left I0, @param right I1 (module conventions).
    @param s view position in [0, 1].
    @param view the warped view, same size and type as the inputs; holes are overwritten.
    @param holeMask `CV_8UC1`, non-zero at holes.
    @param viewDisparity `CV_32FC1` projected disparity, holes get the inferred disparity. */
    CV_WRAP virtual void handle(InputArray left, InputArray right, double s, InputOutputArray view,
                                InputArray holeMask, InputOutputArray viewDisparity) const = 0;

    //! Border width Bw in pixels; negative (default -1) derives it from the disparity map.
    CV_WRAP virtual int getBorderWidth() const = 0;
    CV_WRAP virtual void setBorderWidth(int borderWidth) = 0;
    //! Depth-gap threshold d of the occlusion test, in pixels (> 0, default 2).
    CV_WRAP virtual double getGapThreshold() const = 0;
    CV_WRAP virtual void setGapThreshold(double gapThreshold) = 0;
    //! Bw used by the last handle() call.
    CV_WRAP virtual int getLastBorderWidth() const = 0;

    CV_WRAP static Ptr<HoleHandler> create(int borderWidth = -1, double gapThreshold = 2.0);
};

//! @}

}} // namespace cv::stereoview
#endif
