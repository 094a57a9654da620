// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_DISPARITY_HPP
#define OPENCV_STEREOVIEW_DISPARITY_HPP

#include "opencv2/stereoview/cost_aggregation.hpp"

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

/** @brief The parameters of the stereo front end (paper Fig. 2, left half: matching cost,
aggregation, winner-takes-all, refinement), shared by DisparityEstimator and ViewSynthesizer. */
class CV_EXPORTS_W StereoFrontEnd : public Algorithm
{
public:
    //! Disparity range S: disparities 0..S-1; 1 <= S < width, or 0 to estimate it per image pair.
    CV_WRAP virtual int getNumDisparities() const = 0;
    CV_WRAP virtual void setNumDisparities(int numDisparities) = 0;
    //! The range used by the last call (the estimate when numDisparities = 0).
    CV_WRAP virtual int getLastNumDisparities() const = 0;
    //! Truncation t of the TAD cost, 1..255.
    CV_WRAP virtual int getTruncation() const = 0;
    CV_WRAP virtual void setTruncation(int truncation) = 0;
    /** Weight w of a derivative term in the matching cost of the paper's five aggregators, in
    [0, 1]: the cost becomes (1 - w) TAD + w TAD', TAD' the TAD of the horizontal luma derivatives
    (Y(x+1) - Y(x-1)) / 2 of the two samples, truncated at derivativeTruncation grey levels (both on
    the 0..255 scale; the same cost as SemiGlobalAggregator's, which has its own settings and
    ignores these). 0, the default of DisparityEstimator and of ViewSynthesizer's paper modes: the
    paper's TAD. ViewSynthesizer::setMode(#DISPARITY_FIRST_WARPING) sets 0.5 (measured,
    doc/evaluation.md: its front ends at s = 0 and 1 gain, the view-centred one of inverse
    warping does not); set it after setMode() to choose another. The square window's fused
    sweep takes the term too (about 10 % more time at Teddy, perf/profile_notes.md). */
    CV_WRAP virtual double getDerivativeWeight() const = 0;
    CV_WRAP virtual void setDerivativeWeight(double derivativeWeight) = 0;
    //! Truncation t' of TAD' in grey levels of the luma derivative, 1..255 (default 2).
    CV_WRAP virtual int getDerivativeTruncation() const = 0;
    CV_WRAP virtual void setDerivativeTruncation(int derivativeTruncation) = 0;
    //! 3x3 median refinement (default on).
    CV_WRAP virtual bool getMedianFilter() const = 0;
    CV_WRAP virtual void setMedianFilter(bool enabled) = 0;
    /** Sub-pixel disparities: d plus the vertex of the parabola through the aggregated costs
    at d-1, d, d+1 of each pixel's WTA winner (an offset in (-0.5, 0.5]; a winner at either end of
    the range stays integer), before the median. Off by default. */
    CV_WRAP virtual bool getSubpixelRefinement() const = 0;
    CV_WRAP virtual void setSubpixelRefinement(bool enabled) = 0;
    CV_WRAP virtual Ptr<CostAggregator> getAggregator() const = 0;
    //! The cost aggregator (not empty); see createCostAggregator().
    CV_WRAP virtual void setAggregator(const Ptr<CostAggregator>& aggregator) = 0;
};

/** @brief The stereo front end: matching cost -> aggregation -> winner-takes-all -> median.

For every disparity plane d in 0..numDisparities-1 the TAD cost at view position `s` is
computed, aggregated and compared with a running minimum (ties go to the smaller d); the
W x H x S cost volume is never held and working memory does not grow with S. Rows are
processed in bands in parallel (cv::parallel_for_).

- `s = 0` gives the left-view disparity D0 used by forward warping;
- other `s` give the view-dependent disparity Ds on the lattice of the virtual view, as
  inverse warping needs (a pixel x of the view matches left x + s*d and right x - (1-s)*d).

Output: `CV_32FC1`, disparities in pixels, integers or, with setSubpixelRefinement(true),
sub-pixel values (this stage never produces
#INVALID_DISPARITY). With `numDisparities = 0` the range is estimated from the images
(see estimateDisparityRange()); getLastNumDisparities() tells what was used.
*/
class CV_EXPORTS_W DisparityEstimator : public StereoFrontEnd
{
public:
    /** @brief Estimates a disparity map.
    @param left I0, @param right I1: same size and type (module conventions).
    @param disparity `CV_32FC1` output, size of the inputs.
    @param s view position in [0, 1]. */
    CV_WRAP virtual void compute(InputArray left, InputArray right, OutputArray disparity,
                                 double s = 0.0) = 0;


    CV_WRAP static Ptr<DisparityEstimator> create(const Ptr<CostAggregator>& aggregator = Ptr<CostAggregator>(),
                                                  int numDisparities = 0, int truncation = 32,
                                                  bool medianFilter = true);
};

/** @brief Winner-takes-all over a running minimum: updates `bestCost`/`bestDisparity` where
`cost` is strictly smaller (so ties keep the smaller, earlier disparity).
@param cost aggregated plane, `CV_32FC1`.
@param disparity the plane's disparity.
@param bestCost `CV_32FC1` running minimum (initialise with FLT_MAX).
@param bestDisparity `CV_32FC1` running argmin. */
CV_EXPORTS_W void selectWinnerTakesAll(InputArray cost, int disparity, InputOutputArray bestCost,
                                       InputOutputArray bestDisparity);

/** @brief Disparity refinement: 3x3 median, border replicated. `CV_32FC1` in and out. */
CV_EXPORTS_W void refineDisparityMedian(InputArray disparity, OutputArray refined);

/** @brief Estimates the disparity range a scene uses ("model only what the scene requires").

A coarse pass: both images are reduced by one area average (a power of two) to at most 256
columns whatever their size, a 1x9-window TAD matcher searches disparities 0..coarse width/2
for the left and the right image, and only left-right-consistent matches whose best cost is
at most 85 % of the best cost more than one disparity away vote. The range is the largest
voted disparity whose neighbourhood (d-1..d+1) holds 0.4 % of the votes (at least the 99th
percentile), plus a margin of 2.5 coarse pixels, scaled back; at least 16 and less than the
width. On the eleven shared Middlebury scenes it never falls below the true largest disparity
+ 1 and exceeds it by 0..24 % (doc/evaluation.md); a few milliseconds at 450x375, nothing of
full size is allocated (7200x6000: about 0.1 s, mostly the reduction).
@return S, the number of disparities to search (0..S-1). */
CV_EXPORTS_W int estimateDisparityRange(InputArray left, InputArray right);

/** @brief One-call front end: D0 (s = 0) or Ds of the given aggregator at the paper's defaults.
@param aggregator short name, see createCostAggregator(). */
CV_EXPORTS_W void estimateDisparity(InputArray left, InputArray right, OutputArray disparity,
                                    const String& aggregator = "tr", int numDisparities = 0,
                                    double s = 0.0);

/** @brief Converts a disparity map to this module's `CV_32FC1` convention.
`CV_32FC1` is copied (negative or non-finite values must not occur: they raise an error unless
they equal #INVALID_DISPARITY); `CV_16SC1` from cv::StereoBM / cv::StereoSGBM is divided by 16,
negative values become #INVALID_DISPARITY. */
CV_EXPORTS_W void convertDisparity(InputArray disparity, OutputArray disparity32F);

//! @}

}} // namespace cv::stereoview
#endif
