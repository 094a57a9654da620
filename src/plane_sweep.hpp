// This file is part of the stereoview module.
// The plane sweep of the front end, internal: the CPU sweep over bands of rows and the device
// sweep over packed planes, with the median, for DisparityEstimator, ViewSynthesizer and the
// range estimate.
#ifndef OPENCV_STEREOVIEW_PLANE_SWEEP_HPP
#define OPENCV_STEREOVIEW_PLANE_SWEEP_HPP
#include "precomp.hpp"
#include "matching_cost.hpp"
#include "aggregation.hpp" // DeviceAggregationPass

namespace cv {
namespace stereoview {
namespace detail {

//! Milliseconds spent per front-end stage by the last plane sweep (wall time, split by share).
struct FrontEndTimes
{
    double cost = 0, aggregation = 0, selection = 0, refinement = 0;
};

/** The plane sweep: for d in 0..S-1, per band of rows: cost rows (the TAD, blended with the
derivative TAD by `cost`; sgm has its own cost settings and takes only the truncation),
aggregation, WTA update. Memory: a few band buffers per worker, independent of S. `aggregator` must have its
guide set (when it uses one). Writes the raw WTA disparity (CV_32F), refined to sub-pixel
values (subpixelFitRow()) when `subpixel` is set. The images are read as float planes: per
band of rows in the band sweep, whole (into `left`, `right`, which keep their storage) in the
other paths (sgm, the fused square-window sweep, foreign aggregators). */
void sweepDisparities(const Mat& leftImage, const Mat& rightImage, ImagePlanes& left, ImagePlanes& right, double s,
                      int numDisparities, const CostSettings& cost, const CostAggregator& aggregator, bool subpixel,
                      Mat& disparity, FrontEndTimes* times);

//! Where a guided aggregator's guide image comes from (estimateFrontEnd()).
enum FrontEndGuide
{
    GUIDE_FROM_LEFT = 0,   //!< I0: every lattice but the right view's
    GUIDE_FROM_RIGHT = 1,  //!< I1: the right view's disparity D1 (s = 1, on I1's lattice)
    GUIDE_ALREADY_SET = 2  //!< the aggregator holds this frame's guide data already (a later view)
};

/** Full front end on already validated input: guide (`guide`: FrontEndGuide), sweep (sub-pixel
or not), optional median. */
void estimateFrontEnd(InputArray left, InputArray right, double s, int numDisparities, const CostSettings& cost,
                      CostAggregator& aggregator, bool median, bool subpixel, Mat& disparity, FrontEndTimes* times,
                      int guide = GUIDE_FROM_LEFT);

/** The front end on the device from the pair `im` (`guideArg`: the guide image as the caller
gave it, for a guide prepared on the host: the left image, or the right one with
`guide` = GUIDE_FROM_RIGHT for the right view's disparity): guide preparation, the packed plane
sweep (eight disparities per float8: cost -> aggregation -> WTA), median. False: the CPU path
must run. `framePass` (optional): the aggregator's device pass of this frame for this guide
(guide data, AW weights), made by the first call and reused by later views of the same frame. */
bool frontEndDevice(const DeviceImages& im, InputArray guideArg, double s, int numDisparities, const CostSettings& cost,
                    CostAggregator& aggregator, bool median, bool subpixel, UMat& disparity, FrontEndTimes* times,
                    Ptr<DeviceAggregationPass>* framePass = nullptr, int guide = GUIDE_FROM_LEFT);

//! DisparityEstimator::compute() on the device (validated input, UMat output).
bool ocl_estimateFrontEnd(InputArray left, InputArray right, double s, int numDisparities, const CostSettings& cost,
                          CostAggregator& aggregator, bool median, bool subpixel, OutputArray disparity,
                          FrontEndTimes* times = nullptr);

} // namespace detail
}} // namespace cv::stereoview
#endif
