// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_WARPING_HPP
#define OPENCV_STEREOVIEW_WARPING_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp> // cv::INTER_LINEAR, cv::INTER_CUBIC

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

/** @brief Disparity-first forward warping from both cameras (depth-image-based rendering).

The forward path that reuses one pair of disparity maps for any number of views at the
quality of a single view. Per view (after removing the mixed pixels of D0 and D1 at depth
edges, see setMixedPixelThreshold()):
1. Projection: every left pixel x0 with a valid D0(x0) = d lands at the sub-pixel position
   xs = x0 - s*d, every right pixel x1 with a valid D1(x1) = d at xs = x1 + (1-s)*d. Two
   neighbours of one surface (disparities within `gapThreshold`, order kept) span a segment,
   and the lattice pixels on it take the linearly interpolated disparity; a side without such a
   neighbour (depth edge, invalid neighbour) extends the pixel by half a pixel, so an isolated
   pixel lands on the nearest lattice pixel floor(xs + 0.5). A z-buffer on the disparity keeps
   the nearest point (the larger disparity). This gives the view's disparity Ds.
2. Crack closing: a run of one or two view pixels that are empty, or whose disparity is more
   than `gapThreshold` behind both neighbours, between two neighbours within `gapThreshold`
   of each other (one surface, e.g. across invalid source pixels or between the D0 and D1
   projections) takes the neighbours' disparity, interpolated linearly. A wider run or one
   between neighbours further apart (a real depth gap, a disocclusion) stays a hole.
3. Texture, fetched backwards through Ds: I0 at x + s*Ds(x), I1 at x - (1-s)*Ds(x), cubic (or
   linear) interpolation. A camera sees the view pixel when its sample lies inside its image and
   its own disparity there (D0 at x + s*d, D1 at x - (1-s)*d, nearest of the two lattice
   neighbours) is within `gapThreshold` of Ds(x); when one camera sees it clearly and the other
   only next to an occluding edge (its disparity within 2 px of the sample holds a nearer
   surface: the sample may be a mixed foreground/background pixel), the clear one alone is used
   (measured: mean NRMSE nonocc 0.65 -> 0.555 with true D0, D1). Seen by both and photometrically consistent
   (luma-weighted |I0 - I1| <= `colorThreshold`, the InverseWarper's test): the blend
   (1-s)*I0 + s*I1; seen by both but inconsistent, or by one only: that camera (the nearer one,
   s <= 0.5 = left, when both see it); seen by neither: a hole.
Without D1, the right camera's disparity is D0 projected to s = 1 (steps 1 and 2 with D0
alone). Its unknown pixels are the parts of the right view that the left camera does not see:
with setFillInvalid() (default) they take the background neighbour on their row, as unknown
pixels of a given map do, and this map is projected to the view like a given D1; without it
the right camera sees only what D0 describes. Where the right camera sees a surface the left
one does not (beyond the left image's border, or hidden from the left camera), the projection
puts the wrong surface; its pixels whose colour disagrees with the left pixel they are sent to
count as unknown first (setRightConsistencyThreshold()).
What is left (disocclusions, borders) is a hole for HoleHandler: holeMask 255, view pixel 0,
viewDisparity #INVALID_DISPARITY. s = 0 gives I0 and s = 1 gives I1 back exactly, without
holes (viewDisparity = D0 at s = 0, D1 at s = 1, D0 projected to s = 1 without D1).

Disparities: `CV_32FC1` (pixels, #INVALID_DISPARITY for unknown) or `CV_16SC1` x16 of
cv::StereoBM / cv::StereoSGBM (negative = unknown); finite, >= 0 or invalid, below the image
width; D0 and D1 of the image size and of the same type.

OpenCL: with `UMat` images, disparities (`CV_32FC1`) and view, and cv::ocl::useOpenCL(),
warp() runs on the device (src/opencl/disparity_first_warping.cl: the check and the projection a
row per work-item, the CPU's row code; the texture a pixel per work-item); `CV_16SC1` maps take
the CPU path. ViewSynthesizer's #DISPARITY_FIRST_WARPING on `UMat` estimates D0 and D1, checks
them and renders every view on the device; on the CPU its synthesizeViews() renders all the views
in one pass over the rows, so that what does not depend on s (the maps without their mixed
pixels, the images as float rows) is made once per frame; it then holds every view's hole mask
and disparity until that view's hole handling (5 bytes per pixel and view: 10 MiB a view at
1920x1080). */
class CV_EXPORTS_W DisparityFirstWarper : public Warper
{
public:
    /** @brief Renders the view at s from the left disparity D0 and, when not empty, the right
    disparity D1 (right-view lattice: right pixel x1 matches left pixel x1 + D1(x1)). */
    CV_WRAP virtual void warp(InputArray left, InputArray right, InputArray leftDisparity,
                              InputArray rightDisparity, double s, OutputArray view,
                              OutputArray holeMask, OutputArray viewDisparity = noArray()) const = 0;
    //! warp() with D0 alone.
    CV_WRAP virtual void warp(InputArray left, InputArray right, InputArray disparity, double s,
                              OutputArray view, OutputArray holeMask,
                              OutputArray viewDisparity = noArray()) const CV_OVERRIDE = 0;

    /** Photometric consistency threshold l on the luma-weighted colour difference (>= 0,
    default 80). Measured with the true D0, D1 of the six 2005 scenes (mean NRMSE nonocc, cubic):
    l = 20 (the InverseWarper's) 0.615, 40 0.563, 80 0.555, no test 0.555. */
    CV_WRAP virtual double getColorThreshold() const = 0;
    CV_WRAP virtual void setColorThreshold(double colorThreshold) = 0;
    /** Disparity tolerance in pixels (> 0, default 2): neighbours closer than it are one surface
    (crack closing), a camera whose disparity is within it of Ds sees the view pixel. */
    CV_WRAP virtual double getGapThreshold() const = 0;
    CV_WRAP virtual void setGapThreshold(double gapThreshold) = 0;
    /** Mixed pixels at depth edges, in pixels of disparity (>= 0, default 6; 0 = off): a valid
    pixel of D0 or D1 with a pixel nearer by more than this within 2 px on its row lies on the
    background side of a depth edge, and its colour may be partly the foreground's. It is
    neither projected nor taken as seen by its camera: the other camera, or the hole handling
    from the background, renders its place instead of a ghost contour of foreground colour beside
    the foreground. Measured with the true D0, D1 of the six 2005 scenes and
    HoleHandler::FILL_FROM_VIEW_BACKGROUND (mean NRMSE all / nonocc): off 1.113 / 0.555, 6 0.912 / 0.535
    (other thresholds and a 1 px reach: doc/evaluation.md); with estimated maps it changes the
    synthesizer's forward views by -0.7 % to +0.3 % (all) and -0.4 % to +1.0 % (nonocc). */
    CV_WRAP virtual double getMixedPixelThreshold() const = 0;
    CV_WRAP virtual void setMixedPixelThreshold(double mixedPixelThreshold) = 0;
    /** Left-right consistency check of D0 and D1 before projecting (default off; used only
    when D1 is given): a pixel whose match in the other view has a disparity further than
    `gapThreshold` from its own is rejected, and a rejected run on a row takes the smaller
    (background) disparity of its two ends. For estimated maps, which are wrong at
    half-occlusions; true maps hold the half-occluded pixels that disocclusions need.
    ViewSynthesizer's #DISPARITY_FIRST_WARPING turns it on. */
    CV_WRAP virtual bool getCrossCheck() const = 0;
    CV_WRAP virtual void setCrossCheck(bool crossCheck) = 0;
    /** Unknown disparities (default on): before projecting (and before the left-right check),
    each run of invalid pixels on a row of D0 and of D1 takes the smaller (background) of the
    valid disparities at its two ends (the one there is at the image border), as DIBR renderers
    fill the invalid pixels of StereoSGBM; the cameras then render those pixels, which a hole
    filler can only guess. Without D1 the same goes for the right view's pixels that D0 does not
    describe (see the class description). Off: invalid pixels project nothing. Measured with
    the true D0, D1 of the six 2005 scenes, whose unknown truth is invalid, and
    HoleHandler::FILL_FROM_VIEW_BACKGROUND: mean NRMSE all 1.16 off, 1.11 on (Teddy 1.13 and
    0.75); with the true D0 alone 1.82 off (cameras' fill), 1.60 on (view fill).
    The background is right only for a half-occlusion, and a camera's half-occlusions lie on one
    side of a depth edge: left of the nearer surface in the left camera, right of it in the right
    one. A run on the other side (for D0: its left end nearer than its right end by more than
    `gapThreshold`; mirrored for D1 and for the right view's pixels without D1) is where the
    nearer surface turns away from the camera (its silhouette, unknown in ground truth) and then
    the background: from the nearer end inwards its pixels take the nearer disparity while their
    colour (sum of the channels' absolute differences) is at least as close to the nearer end's
    pixel as to the farther end's, the rest of the run the background. Measured (2026-12-20,
    fourth session, same protocol, with the mixed-pixel rule): true D0, D1 0.912 -> 0.847
    (Laundry 1.237 -> 0.988: its red bottle's rim, which had drawn red streaks on the wood
    behind); true D0 alone 1.526 -> 1.430. */
    CV_WRAP virtual bool getFillInvalid() const = 0;
    CV_WRAP virtual void setFillInvalid(bool fillInvalid) = 0;
    /** Without D1, with setFillInvalid(): the colour test of the right camera's map made from D0
    (default 15, luma levels; 0 = off). D0 projected to s = 1 says what the right camera sees
    wherever the left camera sees it too, but the right camera may see something else there: a
    surface beyond the left image's border, or one that a nearer surface hides from the left
    camera, neither of which D0 describes. A right pixel whose colour differs from the left pixel
    the map sends it to (luma-weighted sum of |I1(x) - I0(x + d)|, I0 sampled linearly, as the
    texture step's test) by more than this threshold counts as not described by D0, and takes
    the fill of such pixels (the silhouette rule, then the background). With cv::StereoSGBM's
    left map alone (`CV_16S`, photometric holes at l = 40) the six 2005 scenes score 3.311 off and
    2.760 at 15, better than SGBM's left and right maps given together (3.191; both
    `stereoview_evaluate`'s sgbm_maps.csv). Measured with the true D0
    alone of the six 2005 scenes and HoleHandler::FILL_FROM_VIEW_BACKGROUND (mean NRMSE all):
    off 1.430, 10 1.268, 15 1.260, 20 1.269, 30 1.313, 80 1.392 (Moebius 1.451 -> 0.919 at 15, Art
    2.099 -> 1.837, Dolls 1.556 -> 1.446; doc/evaluation.md). Unused when D1 is given. */
    CV_WRAP virtual double getRightConsistencyThreshold() const = 0;
    CV_WRAP virtual void setRightConsistencyThreshold(double rightConsistencyThreshold) = 0;
    /** Photometric holes (default off): a rendered view pixel whose two samples (I0 at
    x + s*d, I1 at x - (1-s)*d, both inside their images) differ by more than `colorThreshold`
    is a hole, InverseWarper's hole detection, whichever camera the maps say sees it (estimated
    maps get visibility wrong as often as disparity). Its viewDisparity keeps the projected
    value, so that HoleHandler (either fill method) fills it from the cameras with its colour
    match. For estimated maps; true maps are right where the cameras' exposures disagree.
    ViewSynthesizer's #DISPARITY_FIRST_WARPING turns it on with colorThreshold 40. Measured
    (`stereoview_evaluate`, forward, mean NRMSE all / nonocc of the six 2005 scenes, see
    doc/evaluation.md; sgm before the derivative term in its cost): tr 3.62 / 2.54 off, 3.48 / 2.37
    on; sgm 2.71 / 1.82 off, 2.61 / 1.52 on;
    l = 25 / 40 / 60 on: tr 3.51 / 3.48 / 3.49, sgm 2.64 / 2.61 / 2.61. */
    CV_WRAP virtual bool getPhotometricHoles() const = 0;
    CV_WRAP virtual void setPhotometricHoles(bool photometricHoles) = 0;
    /** Texture interpolation: cv::INTER_CUBIC (default; Keys a = -0.75, mean NRMSE nonocc 0.555
    vs 0.596 linear on the six 2005 scenes with true D0, D1) or cv::INTER_LINEAR. */
    CV_WRAP virtual int getInterpolation() const = 0;
    CV_WRAP virtual void setInterpolation(int interpolation) = 0;
    CV_WRAP static Ptr<DisparityFirstWarper> create(double colorThreshold = 80.0, double gapThreshold = 2.0,
                                                    int interpolation = INTER_CUBIC);
};

//! @}

}} // namespace cv::stereoview
#endif
