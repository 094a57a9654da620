// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_SYNTHESIS_HPP
#define OPENCV_STEREOVIEW_SYNTHESIS_HPP

#include "opencv2/stereoview/cost_aggregation.hpp"
#include "opencv2/stereoview/disparity.hpp"
#include <vector>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

//! Which back-end path of the paper's Fig. 2 a ViewSynthesizer takes.
enum WarpingMode
{
    FORWARD_WARPING = 0, //!< the paper's path 1: D0 once (s = 0), splat I0 (ForwardWarper), hole handling
    INVERSE_WARPING = 1, //!< Ds per view, blend I0 and I1, hole detection, hole handling
    /** Forward path from both cameras: D0 (front end at s = 0) and D1 (front end at s = 1, the
    right view's disparity, guide image I1) once per frame and checked left-right, then per view
    only DisparityFirstWarper (projection, texture from both cameras; photometric holes on,
    colorThreshold 40) and HoleHandler with HoleHandler::FILL_FROM_VIEW_BACKGROUND (holes no
    camera sees take the view's background; the photometric ones the cameras' colour match).
    Not in the paper; on the CPU and, with UMat outputs, on the device. The `disparity` output of
    synthesize() is D0. Measured: doc/evaluation.md, issue 13. */
    DISPARITY_FIRST_WARPING = 2
};

//! Wall-clock time of each stage of the last synthesis, in milliseconds.
struct CV_EXPORTS_W_SIMPLE StageTimes
{
    // Zeroed here, not by default member initializers: OpenCV's Python generator would read
    // "= 0" as part of a CV_PROP_RW name.
    CV_WRAP StageTimes()
        : rangeEstimation(0), cost(0), aggregation(0), selection(0), refinement(0), warping(0), holeHandling(0), total(0)
    {
    }
    CV_PROP_RW double rangeEstimation; //!< disparity range estimate (numDisparities = 0 only)
    CV_PROP_RW double cost;        //!< matching cost (summed over threads, scaled to wall time)
    CV_PROP_RW double aggregation; //!< cost aggregation, incl. per-image guide preparation
    CV_PROP_RW double selection;   //!< winner-takes-all
    CV_PROP_RW double refinement;  //!< median
    CV_PROP_RW double warping;     //!< forward or inverse warping, incl. hole detection
    CV_PROP_RW double holeHandling;
    CV_PROP_RW double total;       //!< end to end
};

/** @brief The whole functional chain: front end + warping + hole handling, one object.

Holds the aggregator, the mode and every parameter; reuse one instance across frames (its
buffers and per-image data are kept). In every mode the hole handling ends with boundary
smoothing (HoleHandler::setBoundarySmoothing: the view is blurred within two pixels of a depth
step; setBoundarySmoothing(false) gives the paper's back end).

Threads and determinism:
- An instance must not be used from two threads at once (synthesize() writes its timings,
  the range it used and its aggregator's per-image data). Separate instances, each with its
  own aggregator, may run concurrently and give the same results as run one after the other.
- An aggregator that uses a guide image (BoundaryGuidedAggregator, AdaptiveWeightsAggregator)
  must not be shared between instances used concurrently, nor with a DisparityEstimator:
  every call stores the left view's edge map / weights in it. The unguided ones (SQ, SH, TR)
  are only read during synthesis, but changing their parameters while another thread
  synthesizes with them is a data race; give each thread its own aggregator when in doubt.
- Results are bit-identical across repeated calls and for any cv::setNumThreads() value (the
  row bands of the plane sweep do not depend on the thread count). Different CPUs (SIMD
  widths) or the OpenCL path may differ in the last bits of the float arithmetic.
*/
class CV_EXPORTS_W ViewSynthesizer : public StereoFrontEnd
{
public:
    /** @brief Synthesizes the view at `s`.
    @param view output, same size and type as the inputs.
    @param disparity optional: the disparity used (D0 for the forward modes, Ds for inverse), `CV_32FC1`.
    @param holeMask optional: the holes before hole handling, `CV_8UC1` 255 = hole. */
    CV_WRAP virtual void synthesize(InputArray left, InputArray right, double s, OutputArray view,
                                    OutputArray disparity = noArray(),
                                    OutputArray holeMask = noArray()) = 0;

    /** @brief Many views at once. Forward mode estimates D0 once and warps every view from it,
    #DISPARITY_FIRST_WARPING estimates D0 and D1 once; inverse mode estimates Ds per view. With `views` a `std::vector<UMat>` and
    cv::ocl::useOpenCL(), the whole chain runs on the device (each view written into its
    `UMat`); other containers (`std::vector<Mat>`, also with `UMat` inputs), a view that
    aliases an input, or a kernel that does not build or run take the CPU path. */
    CV_WRAP virtual void synthesizeViews(InputArray left, InputArray right,
                                         const std::vector<double>& positions,
                                         OutputArrayOfArrays views) = 0;

    //! Per-stage times of the last synthesize() / synthesizeViews() call (summed over views).
    CV_WRAP virtual StageTimes getLastStageTimes() const = 0;

    CV_WRAP virtual int getMode() const = 0;
    CV_WRAP virtual void setMode(int mode) = 0;
    // The front end (aggregator, range, truncation, median, sub-pixel): see StereoFrontEnd.
    CV_WRAP virtual double getColorThreshold() const = 0;
    CV_WRAP virtual void setColorThreshold(double colorThreshold) = 0;
    CV_WRAP virtual int getBorderWidth() const = 0;
    CV_WRAP virtual void setBorderWidth(int borderWidth) = 0;
    CV_WRAP virtual double getGapThreshold() const = 0;
    CV_WRAP virtual void setGapThreshold(double gapThreshold) = 0;
    /** HoleHandler::setBoundarySmoothing of the chain's hole handling: the view's depth boundaries
    get a 3x3 binomial blur after the fill. Default true in every mode (measured:
    doc/evaluation.md, "Boundary smoothing"); false gives the paper's back end. */
    CV_WRAP virtual bool getBoundarySmoothing() const = 0;
    CV_WRAP virtual void setBoundarySmoothing(bool enabled) = 0;

    /** @param aggregator empty = truncated windows at the paper's defaults.
    @param mode #WarpingMode. @param numDisparities 0 = estimate per image pair. */
    CV_WRAP static Ptr<ViewSynthesizer> create(const Ptr<CostAggregator>& aggregator = Ptr<CostAggregator>(),
                                               int mode = INVERSE_WARPING, int numDisparities = 0,
                                               int truncation = 32, bool medianFilter = true);
};

/** @brief One-shot synthesis of the view at `s` (default the centre view).
@param aggregator short name (getCostAggregatorNames(): "sq", "sh", "bo", "tr", "aw", "sgm").
@param mode #WarpingMode.
The defaults are the best pictures of the module's evaluation (doc/evaluation.md, "Quality
against time"): the semi-global front end with inverse warping, integer disparities, boundary
smoothing. Mean NRMSE all over the six Middlebury 2005 scenes 2.40 against 3.80 for the paper's
best (tr, inverse) and 3.32 for OpenCV's StereoSGBM with a standard renderer; over the paper's
four scenes 1.26 against 1.43 (doc/evaluation.md, "Boundary smoothing"). It costs about 1.4x tr's time on Teddy (60 disparities) and 4.6x
on the 2005 scenes (128), and one 16-bit W x H x S volume (sgm's docs). For speed pass "sq"
(the fastest) or "tr"; DISPARITY_FIRST_WARPING renders many views of one pair for the price
of two front ends. ViewSynthesizer::create() keeps the paper's tr when given no aggregator. */
CV_EXPORTS_W void synthesize(InputArray left, InputArray right, OutputArray view, double s = 0.5,
                             const String& aggregator = "sgm", int mode = INVERSE_WARPING,
                             int numDisparities = 0);

//! @}

}} // namespace cv::stereoview
#endif
