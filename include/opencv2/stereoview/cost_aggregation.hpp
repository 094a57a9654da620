// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_COST_AGGREGATION_HPP
#define OPENCV_STEREOVIEW_COST_AGGREGATION_HPP

#include <opencv2/core.hpp>
#include <vector>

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
    module conventions. The boundary-guided and adaptive-weights aggregators keep a copy of the
    last `Mat` guide and keep their data when the next call brings the same pixels (the same
    size, type and bytes: another view or another call on one frame); a buffer overwritten in
    place with a new frame is a new guide. */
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

    //! Short name: "sq", "sh", "bo", "tr", "aw" or "sgm".
    CV_WRAP virtual String getShortName() const = 0;
};

/** @brief Square window (SQ): normalised box filter of `windowSize` x `windowSize`. */
class CV_EXPORTS_W SquareWindowAggregator : public CostAggregator
{
public:
    CV_WRAP static Ptr<SquareWindowAggregator> create(int windowSize = 11);
};

/** @brief Shiftable window (SH): SQ followed by a separable min filter of radius `shiftRadius`,
i.e. the best of all `windowSize` windows whose centre lies within the shift range (eqs. 9-10).
Near the border both the box (renormalised) and the min run over the part inside the image.
`shiftRadius` >= 0; 0 gives SQ. */
class CV_EXPORTS_W ShiftableWindowAggregator : public CostAggregator
{
public:
    CV_WRAP virtual int getShiftRadius() const = 0;
    CV_WRAP virtual void setShiftRadius(int shiftRadius) = 0;
    CV_WRAP static Ptr<ShiftableWindowAggregator> create(int windowSize = 11, int shiftRadius = 5);
};

/** @brief Boundary-guided aggregation (BO), the real-time variant of Gong and Yang.

Once per image (setGuideImage()): luma, 3x3 Gaussian, a 3x3 symmetric nearest-neighbour
filter iterated `smoothingIterations` times, horizontal and vertical gradients (central
differences), non-maximum suppression along the gradient direction and a threshold give a
boundary map (getBoundaryMap()). Aggregation iterates k = (windowSize-1)/4 times a 5-tap
separable kernel chosen per pixel, horizontal pass then vertical pass: wl = (0,0,1,2,2)/5
(taps at offsets -2..+2) when an edge lies left of the centre, wr = (2,2,1,0,0)/5 when one
lies right, wf = (1,1,1,1,1)/5 when none or both; the vertical pass likewise with up/down.
"An edge lies left" means a boundary pixel at x-1 or x-2 (the taps wl drops); the centre's
own flag is not used, so a one-pixel boundary line is excluded by the kernels on both sides
of it and only the line itself mixes them. Taps outside the image are dropped and the kernel
renormalised. The kernel choice is computed once per guide image.

The paper gives no edge threshold: `edgeThreshold` is the minimum gradient magnitude
(grey levels per pixel, central differences on the smoothed luma) of a boundary pixel after
non-maximum suppression. The default 16 corresponds to an intensity step of about 32 grey
levels (the default TAD truncation): on Teddy it keeps the object outlines and drops most
of the surface texture, and gave the lowest Teddy bad-pixel rate of the thresholds 0..30
tried (the more textured Cones prefers higher ones). */
class CV_EXPORTS_W BoundaryGuidedAggregator : public CostAggregator
{
public:
    CV_WRAP virtual double getEdgeThreshold() const = 0;
    //! @param edgeThreshold finite, >= 0; recomputes the boundary map of the current guide.
    CV_WRAP virtual void setEdgeThreshold(double edgeThreshold) = 0;
    CV_WRAP virtual int getSmoothingIterations() const = 0;
    //! @param iterations >= 0; recomputes the boundary map of the current guide.
    CV_WRAP virtual void setSmoothingIterations(int iterations) = 0;
    //! Boundary map of the last guide image, `CV_8UC1`, 255 on boundaries (empty before one is set).
    CV_WRAP virtual void getBoundaryMap(OutputArray boundaryMap) const = 0;
    //! @param windowSize 4k+1 (21 -> k = 5 iterations); other sizes raise an error.
    CV_WRAP static Ptr<BoundaryGuidedAggregator> create(int windowSize = 21, double edgeThreshold = 16.0,
                                                        int smoothingIterations = 4);
};

/** @brief Truncated windows (TR) of Lu et al.

The window is split into four quadrants UL, UR, BL, BR, each a separable Laplacian-weighted
sum with weights \f$\exp(-|u|/(g r))\exp(-|v|/(g r))\f$ normalised by their sum (r the
window radius: the paper does not give the unit of u; with `distanceInPixels = true` the
weights are \f$\exp(-|u|/g)\f$ instead). From them: rectangles L, U, R, B (mean of two
quadrants), full F, and
\f$A = \min(\min(UL,UR,BL,BR) + 255a,\ \min(L,U,R,B) + 255b,\ F)\f$.
One-sided exponential sums run as first-order recursive filters: O(1) per pixel.

Each quadrant includes the centre row and column: UL covers offsets u, v in [-r, 0], BR
u, v in [0, r] (r + 1 taps per direction), so L = (UL+BL)/2 etc. count the centre row twice,
as the paper's eqs. 13-16 do. Near the border a quadrant is renormalised by its weight sum
over the part inside the image. `falloff` g: finite, > 0; penalties a, b: finite, >= 0, in
units of the cost normalised to [0, 1]. On the synthetic test scene and on Teddy the
default |u|/r reading gives fewer bad pixels than `distanceInPixels` (Teddy, 60
disparities, all pixels, > 1 px: 19.3 % vs 49.7 %). */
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
applied to the horizontally aggregated cost. Each pass is normalised by its weight sum
over the taps inside the image. A grey guide uses \f$\Delta c = |I_0(x,y) - I_0(x+u,y)|\f$.
The weights depend only on the guide image and are computed once in setGuideImage()
(independent of the disparity range; changing a parameter recomputes them for the current
guide). The CPU path keeps them in 16-bit fixed point, round(65535 w), and keeps one of the two
equal weights of a pixel pair, with one float normalisation factor per pixel and direction:
2 (windowSize - 1) + 8 bytes per pixel, 143 MiB at 1920x1080 with the default window
(522 MiB as floats of every tap); weights larger than setWeightMemoryLimit() (64 MiB by
default) are made per band of rows instead, in every call. The device path rounds its float weights the same way. aggregate() throws when no guide image was set or
when its size differs from the cost's. `gammaColor`, `gammaProximity`: finite, > 0.

OpenCL: aggregate() with a `UMat` output and a `CV_32FC1` cost runs on the device when
cv::ocl::useOpenCL() is true, with weights kept on the device by this aggregator instance
(made at the first such call after setGuideImage() or a parameter change). A `UMat` guide
stays on the device (its CPU weights are made only at the first CPU aggregation); a `Mat`
guide gets its CPU weights in setGuideImage() and is uploaded once for the device weights. */
class CV_EXPORTS_W AdaptiveWeightsAggregator : public CostAggregator
{
public:
    CV_WRAP virtual double getGammaColor() const = 0;
    CV_WRAP virtual void setGammaColor(double gammaColor) = 0;
    CV_WRAP virtual double getGammaProximity() const = 0;
    CV_WRAP virtual void setGammaProximity(double gammaProximity) = 0;
    /** Memory for the CPU weights of a whole guide image, in MiB (finite, >= 0; default 64).
    Weights that fit are made once in setGuideImage() and kept for every plane, view and call on
    that frame. Larger ones (a 1920x1080 guide with the default window: 143 MiB) take the band
    form: the plane sweep's bands (and aggregate()'s) make the weights of their own rows, once
    per band and call, on the thread that runs the band (about 21 MiB per worker thread at
    1920x1080), for the price of making them again in every call (measured in
    doc/performance.md). 0: always the band form. The results are the same to the bit either
    way. The device weights (OpenCL) are not affected. */
    CV_WRAP virtual double getWeightMemoryLimit() const = 0;
    CV_WRAP virtual void setWeightMemoryLimit(double mebibytes) = 0;
    CV_WRAP static Ptr<AdaptiveWeightsAggregator> create(int windowSize = 33, double gammaColor = 17.6,
                                                         double gammaProximity = 40.0);
};

/** @brief Semi-global aggregation (SGM) after Hirschmueller 2008, on the module's TAD cost blended
with a TAD of the luma derivative.

Not one of the paper's five aggregators, and not a per-plane filter: it aggregates the whole
cost volume along `numPaths` scan-line paths r (4: left-right, right-left, top-down,
bottom-up; 8: plus the four diagonals),
\f$L_r(p,d) = C(p,d) + \min(L_r(p-r,d),\ L_r(p-r,d\pm 1) + P_1,\ \min_k L_r(p-r,k) + P_2(p)) - \min_k L_r(p-r,k)\f$,
sums them and takes the same winner-takes-all (ties to the smaller d) and 3x3 median as the
other aggregators. Paths start at the image border with \f$L_r = C\f$. The cost C is
\f$(1 - w)\,\mathrm{TAD} + w\,\mathrm{TAD}'\f$, w = `derivativeWeight`: TAD is the cost of
eq. 5-6 (colour, truncated at the front end's truncation), TAD' the same cost on the horizontal
luma derivative \f$(Y(x+1) - Y(x-1))/2\f$ of each image (Y = 0.299 R + 0.587 G + 0.114 B, columns
clamped at the borders), sampled at the same positions \f$x + s d\f$, \f$x - (1-s) d\f$ and
truncated at `derivativeTruncation` grey levels, both on the 0..255 scale (w = 0: the TAD
alone, as the paper's aggregators). It is then optionally box-filtered over `windowSize` x
`windowSize` (renormalised at the border as SQ) and rounded to 8 bits (0..255); path costs and their sum are 16-bit integers, exact: each
\f$L_r \le 255 + P_2\f$, so `P2` <= 7936 keeps the sum of 8 paths within 65535.

P2 adapts to the guide image (the left view I0, luma rounded to 8 bits) along the path:
\f$P_2(p) = \max(P_1, \lfloor P_2 / (1 + |I(p) - I(p-r)| / \gamma) \rfloor)\f$ with
\f$\gamma\f$ = `gradientScale` grey levels (Hirschmueller's \f$P_2'/|\Delta I|\f$ is about
\f$\gamma = 1\f$; larger \f$\gamma\f$ adapt less); `gradientScale` = 0 keeps P2 constant.
P1, P2 are in units of the 0..255 cost.

Memory: one 16-bit W x H x S' volume (S rounded up to a multiple of 16; 506 MiB at 1920x1080,
S = 128) plus per-row and per-block buffers (the images are read as float planes of each cost
block's rows); the whole 1920x1080 chain peaks at about 560 MiB (doc/performance.md). The
module's other aggregators stream plane by plane. The
volume is kept by the aggregator between calls (no page faults per frame) and released with
it. StageTimes report the whole front end (cost included) as aggregation time. aggregate()
of a single plane is not defined for SGM (it has no neighbouring planes) and raises an
error: use it through DisparityEstimator, ViewSynthesizer or the one-shot functions.

OpenCL: with `UMat` images (and cv::ocl::useOpenCL()) the front end runs on the device
(src/opencl/aggregation_semiglobal.cl): the same 8-bit cost volume from the module's TAD planes,
one launch per path direction, then the WTA; the integer path arithmetic is the CPU's, so the
disparities are the CPU path's wherever the two round the same float costs to the same byte
(all pixels in the module's tests). The device holds an 8-bit and a 16-bit W x H x S' volume
(759 MiB at 1920x1080, S = 128). The guide is computed on the host, as for the CPU path. */
class CV_EXPORTS_W SemiGlobalAggregator : public CostAggregator
{
public:
    //! Penalty of a one-level disparity change along a path, 0..P2.
    CV_WRAP virtual int getP1() const = 0;
    CV_WRAP virtual void setP1(int P1) = 0;
    //! Penalty of a larger change before adaptation, P1..7936.
    CV_WRAP virtual int getP2() const = 0;
    CV_WRAP virtual void setP2(int P2) = 0;
    //! 4 or 8.
    CV_WRAP virtual int getNumPaths() const = 0;
    CV_WRAP virtual void setNumPaths(int numPaths) = 0;
    //! Gamma of the P2 adaptation in grey levels, finite, >= 0 (0: constant P2).
    CV_WRAP virtual double getGradientScale() const = 0;
    CV_WRAP virtual void setGradientScale(double gradientScale) = 0;
    //! Weight w of the derivative cost TAD' in [0, 1] (0: the TAD alone).
    CV_WRAP virtual double getDerivativeWeight() const = 0;
    CV_WRAP virtual void setDerivativeWeight(double derivativeWeight) = 0;
    //! Truncation of TAD' in grey levels of the luma derivative, 1..255.
    CV_WRAP virtual int getDerivativeTruncation() const = 0;
    CV_WRAP virtual void setDerivativeTruncation(int derivativeTruncation) = 0;
    /** Memory for the 8-bit cost volume, in MiB (finite, >= 0; default 64). The two passes of
    the paths need the cost of every block twice. When W x H x S' bytes fit (Teddy, S = 60:
    10.3 MiB), the first pass keeps it and the second reads it back. Larger volumes (1920x1080,
    S = 128: 253 MiB) are computed again in the second pass; that costs time, not memory.
    0: always computed twice. The disparities are the same either way. Not used by the OpenCL
    path. */
    CV_WRAP virtual double getCostMemoryLimit() const = 0;
    CV_WRAP virtual void setCostMemoryLimit(double mebibytes) = 0;
    /** @param windowSize odd, >= 1: box pre-filter of the cost (1 = the pixel cost).
    Defaults chosen by the mean over the six Middlebury 2005 scenes (half size, 128 disparities)
    and the paper's four, in both warping modes (doc/evaluation.md): the derivative term halves
    the D0 bad-pixel rate (22.4 % -> 11.7 % on the six; OpenCV StereoSGBM 14.5 %, and more than
    sgm on every shared scene) and lowers the centre view's mean NRMSE all on the six from 2.85 to 2.48 (inverse)
    and from 2.61 to 2.19 (disparity-first forward). A file written before the derivative term
    existed reads back with derivativeWeight = 0, the cost it was written with. */
    CV_WRAP static Ptr<SemiGlobalAggregator> create(int numPaths = 8, int P1 = 64, int P2 = 2048,
                                                    double gradientScale = 64.0, int windowSize = 3,
                                                    double derivativeWeight = 0.5, int derivativeTruncation = 3);
};

/** @brief Creates an aggregator at the paper's defaults from its short name.
@param name "sq", "sh", "bo", "tr", "aw" or "sgm" (also "square", "shiftable", "boundary",
"truncated", "adaptive", "semiglobal"). */
CV_EXPORTS_W Ptr<CostAggregator> createCostAggregator(const String& name);

/** @brief The short names createCostAggregator() accepts, in the paper's order ("sq", "sh",
"bo", "tr", "aw"): what a program offers its users, or loops over to compare them. */
CV_EXPORTS_W std::vector<String> getCostAggregatorNames();

//! @}

}} // namespace cv::stereoview
#endif
