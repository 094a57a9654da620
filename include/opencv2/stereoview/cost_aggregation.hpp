// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_COST_AGGREGATION_HPP
#define OPENCV_STEREOVIEW_COST_AGGREGATION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

/** @brief Aggregates one matching-cost plane over a support region (paper section 3.3).

Aggregators are applied plane by plane by DisparityEstimator, which never holds the whole
cost volume. Aggregators whose support depends on the image (boundary-guided, adaptive
weights) compute their per-image data once in setGuideImage(); the estimator calls it
with the left view I0 for every `s` (the paper uses the left edge map for inverse warping
too). Windows that cross the image border are renormalised over the part inside.
*/
class CV_EXPORTS_W CostAggregator : public Algorithm
{
public:
    /** @brief Per-image preparation (edge map, weights) from the guide image.
    Cheap no-op for aggregators that do not use the image. Accepts the image types of the
    module conventions. */
    CV_WRAP virtual void setGuideImage(InputArray image) = 0;

    /** @brief Aggregates one cost plane.
    @param cost `CV_32FC1` plane, values in [0, 255]; for guided aggregators its size must be
    the size of the guide image.
    @param aggregated `CV_32FC1` output of the same size. */
    CV_WRAP virtual void aggregate(InputArray cost, OutputArray aggregated) const = 0;

    //! Side of the (largest) square support window, odd, >= 1.
    CV_WRAP virtual int getWindowSize() const = 0;
    CV_WRAP virtual void setWindowSize(int windowSize) = 0;

    //! True when aggregate() needs setGuideImage() first.
    CV_WRAP virtual bool usesGuideImage() const = 0;

    //! Short name: "sq", "sh", "bo", "tr" or "aw".
    CV_WRAP virtual String getShortName() const = 0;
};

/** @brief Square window (SQ): normalised box filter of `windowSize` x `windowSize`. */
class CV_EXPORTS_W SquareWindowAggregator : public CostAggregator
{
public:
    CV_WRAP static Ptr<SquareWindowAggregator> create(int windowSize = 11);
};

/** @brief Shiftable window (SH): SQ followed by a separable min filter of radius `shiftRadius`,
i.e. the best of all `windowSize` windows whose centre lies within the shift range. */
class CV_EXPORTS_W ShiftableWindowAggregator : public CostAggregator
{
public:
    CV_WRAP virtual int getShiftRadius() const = 0;
    CV_WRAP virtual void setShiftRadius(int shiftRadius) = 0;
    CV_WRAP static Ptr<ShiftableWindowAggregator> create(int windowSize = 11, int shiftRadius = 5);
};

/** @brief Boundary-guided aggregation (BO), the real-time variant of Gong and Yang.

Once per image: 3x3 Gaussian, symmetric neighbourhood filter iterated `smoothingIterations`
times, horizontal and vertical gradients, non-maximum suppression and a threshold give a
boundary map. Aggregation iterates k = (windowSize-1)/4 times a 5-tap separable kernel
chosen per pixel: wl = (0,0,1,2,2)/5 when an edge lies left of the centre (within the two
taps), wr = (2,2,1,0,0)/5 when one lies right, wf = (1,1,1,1,1)/5 when none or both; the
vertical pass likewise with up/down. The paper gives no edge threshold: `edgeThreshold` is
the minimum gradient magnitude (grey levels per pixel, central differences on the smoothed
luma) of a boundary pixel after non-maximum suppression. */
class CV_EXPORTS_W BoundaryGuidedAggregator : public CostAggregator
{
public:
    CV_WRAP virtual double getEdgeThreshold() const = 0;
    CV_WRAP virtual void setEdgeThreshold(double edgeThreshold) = 0;
    CV_WRAP virtual int getSmoothingIterations() const = 0;
    CV_WRAP virtual void setSmoothingIterations(int iterations) = 0;
    //! Boundary map of the last guide image, `CV_8UC1`, 255 on boundaries.
    CV_WRAP virtual void getBoundaryMap(OutputArray boundaryMap) const = 0;
    //! @param windowSize 4k+1 (21 -> k = 5 iterations).
    CV_WRAP static Ptr<BoundaryGuidedAggregator> create(int windowSize = 21, double edgeThreshold = 8.0,
                                                        int smoothingIterations = 4);
};

/** @brief Truncated windows (TR) of Lu et al.

The window is split into four quadrants UL, UR, BL, BR, each a separable Laplacian-weighted
sum with weights \f$\exp(-|u|/(g r))\exp(-|v|/(g r))\f$ normalised by their sum (r the
window radius: the paper does not give the unit of u; with `distanceInPixels = true` the
weights are \f$\exp(-|u|/g)\f$ instead). From them: rectangles L, U, R, B (mean of two
quadrants), full F, and
\f$A = \min(\min(UL,UR,BL,BR) + 255a,\ \min(L,U,R,B) + 255b,\ F)\f$.
One-sided exponential sums run as first-order recursive filters: O(1) per pixel. */
class CV_EXPORTS_W TruncatedWindowsAggregator : public CostAggregator
{
public:
    CV_WRAP virtual double getFalloff() const = 0;
    CV_WRAP virtual void setFalloff(double falloff) = 0;
    CV_WRAP virtual double getQuadrantPenalty() const = 0;
    CV_WRAP virtual void setQuadrantPenalty(double a) = 0;
    CV_WRAP virtual double getRectanglePenalty() const = 0;
    CV_WRAP virtual void setRectanglePenalty(double b) = 0;
    CV_WRAP virtual bool getDistanceInPixels() const = 0;
    CV_WRAP virtual void setDistanceInPixels(bool inPixels) = 0;
    CV_WRAP static Ptr<TruncatedWindowsAggregator> create(int windowSize = 33, double falloff = 0.5,
                                                          double quadrantPenalty = 0.04,
                                                          double rectanglePenalty = 0.02,
                                                          bool distanceInPixels = false);
};

/** @brief Adaptive support weights (AW) of Yoon and Kweon, separable as in Gong et al.

Horizontal weights \f$w_H(x,y,u) = \exp(-\Delta c/\gamma_s)\exp(-|u|/\gamma_p)\f$ with
\f$\Delta c\f$ the Euclidean colour distance between I0(x,y) and I0(x+u,y) (the paper prints
a sum of the two terms; we read it as Yoon and Kweon's product); vertical weights likewise,
applied to the horizontally aggregated cost. Each pass is normalised by its weight sum.
The weights depend only on the guide image and are computed once in setGuideImage(). */
class CV_EXPORTS_W AdaptiveWeightsAggregator : public CostAggregator
{
public:
    CV_WRAP virtual double getGammaColor() const = 0;
    CV_WRAP virtual void setGammaColor(double gammaColor) = 0;
    CV_WRAP virtual double getGammaProximity() const = 0;
    CV_WRAP virtual void setGammaProximity(double gammaProximity) = 0;
    CV_WRAP static Ptr<AdaptiveWeightsAggregator> create(int windowSize = 33, double gammaColor = 17.6,
                                                         double gammaProximity = 40.0);
};

/** @brief Creates an aggregator at the paper's defaults from its short name.
@param name "sq", "sh", "bo", "tr" or "aw" (also "square", "shiftable", "boundary",
"truncated", "adaptive"). */
CV_EXPORTS_W Ptr<CostAggregator> createCostAggregator(const String& name);

//! @}

}} // namespace cv::stereoview
#endif
