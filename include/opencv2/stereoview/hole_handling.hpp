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

Choices where the paper is silent:
- confident pixel: hole mask 0 and a valid disparity; pixels with an invalid disparity are
  filled as holes too. A run is a maximal horizontal stretch of non-confident pixels.
- dL, dR: the confident pixels among the three nearest on each side of the run (a-1, a-2, a-3
  and b, b+1, b+2), weights 3, 2, 1 nearest first, renormalised.
- no depth gap: per hole pixel, the candidates (dL, left), (dL, right), (dR, left), (dR, right)
  are sampled; the one nearest (luma-weighted L1) to the reference colour wins, the first on
  ties. The reference is the 3,2,1-weighted colour of the same confident pixels on each side,
  interpolated by the position of the pixel in the run.
- a centre run that touches the image border has one side: its disparity, colour from the
  image on the side of that border (left border: left image). No confident pixel on the row:
  disparity 0.
- bands: left band x < ceil((1-s)*Bw), right band x >= W - ceil(s*Bw); band holes take the
  disparity of the nearest confident pixel on the centre side of the run.
- colour lookups: left at x + s*d, right at x - (1-s)*d, linear interpolation, replicated border.
  At s = 0 (s = 1) the view is the left (right) camera: every lookup goes to that image.

Bw: the paper sets it per scene by hand (20 or 50). By default (`borderWidth < 0`) it is
derived from the disparity range the scene uses: the largest disparity of the confident
pixels of the projected disparity map, rounded up: the left-border pixels that the right
camera cannot see span at most (1-s)*dmax, the right-border pixels that the left camera
cannot see at most s*dmax.
Only hole pixels are written: after one read-only scan of the mask and disparity rows (runs,
validation, Bw) the cost grows with the number of holes, and a view without holes is left
bit-exactly unchanged (unless boundary smoothing is on, see below).

Fill methods (setFillMethod()):
- #FILL_FROM_CAMERAS (default, the paper's): the above; every hole takes its colour from a
  camera, at the inferred disparity. Right where a camera sees the hole's background (the
  holes of the paper's splat and inverse warping).
- #FILL_FROM_VIEW_BACKGROUND: for the holes that neither camera sees, as
  DisparityFirstWarper leaves them (it has already taken every pixel a camera sees from that
  camera; sampling a camera at the background disparity there returns the occluder's colour).
  It applies to the hole pixels whose viewDisparity is #INVALID_DISPARITY (nothing was projected
  there); a hole pixel with a disparity (one a photometric test rejected: InverseWarper, or
  DisparityFirstWarper::setPhotometricHoles) keeps the cameras' fill. Each such pixel looks along the 8 directions (rows, columns, diagonals) for the nearest
  confident view pixel, at most R = max(16, ceil(dmax)) pixels away (dmax: the largest
  confident disparity, as for Bw); of the pixels found, those within gapThreshold of the
  smallest disparity among them (the background) give the colour and the disparity, averaged
  with weights 1 / distance. A pixel with nothing found within R, and every hole at s = 0
  or 1 (the view is a camera, which sees all of it), is filled as #FILL_FROM_CAMERAS does.
  Measured with the true D0, D1 (doc/evaluation.md, issue 13): mean NRMSE all of the six 2005
  scenes 1.38 with the cameras' fill, 1.11 with this one (nonocc unchanged: holes lie outside it).

Boundary smoothing (setBoundarySmoothing(), off by default; ViewSynthesizer turns it on): after
the fill, a depth step is a pair of horizontally or vertically adjacent pixels whose filled
viewDisparity values differ by more than gapThreshold. Every view pixel within two pixels of a
step (a 4x4 neighbourhood of the step's upper / left pixel) is replaced by the 3x3 binomial
average ([1 2 1] x [1 2 1] / 16, replicated border) of the filled view, as standard
depth-image-based renderers blur the depth edges that estimated disparities cannot place to
the pixel. Other pixels, and every pixel at s = 0 or 1 (the view is a camera), are left
unchanged. Measured (doc/evaluation.md, "Boundary smoothing"): on estimated disparities the
mean NRMSE all of the ten shared scenes is lower for every aggregator and mode; with exact
disparities it costs on `nonocc` (mean of the six 2005 scenes, true D0, D1: 0.555 -> 0.622), so
it stays off here, and is for maps that are estimated. */
class CV_EXPORTS_W HoleHandler : public Algorithm
{
public:
    /** @brief Fills the holes of a warped view in place.
    @param left I0, @param right I1 (module conventions).
    @param s view position in [0, 1].
    @param view the warped view, same size and type as the inputs; holes are overwritten.
    @param holeMask `CV_8UC1`, non-zero at holes.
    @param viewDisparity `CV_32FC1` projected disparity (finite, >= 0 and below the width, or
    #INVALID_DISPARITY), holes get the inferred disparity. */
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

    enum FillMethod
    {
        FILL_FROM_CAMERAS = 0,        //!< the paper's: colour from a camera at the inferred disparity
        FILL_FROM_VIEW_BACKGROUND = 1 //!< colour of the nearest background pixels of the view
    };
    //! #FILL_FROM_CAMERAS (default) or #FILL_FROM_VIEW_BACKGROUND (see the class description).
    CV_WRAP virtual int getFillMethod() const = 0;
    CV_WRAP virtual void setFillMethod(int fillMethod) = 0;
    //! Smooth the view at depth boundaries after the fill (default false; see the class description).
    CV_WRAP virtual bool getBoundarySmoothing() const = 0;
    CV_WRAP virtual void setBoundarySmoothing(bool enabled) = 0;

    CV_WRAP static Ptr<HoleHandler> create(int borderWidth = -1, double gapThreshold = 2.0);
};

//! @}

}} // namespace cv::stereoview
#endif
