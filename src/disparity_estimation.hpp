// This file is part of the stereoview module.
// The front-end driver shared by DisparityEstimator and ViewSynthesizer.
#ifndef OPENCV_STEREOVIEW_DISPARITY_ESTIMATION_HPP
#define OPENCV_STEREOVIEW_DISPARITY_ESTIMATION_HPP
#include "precomp.hpp"

namespace cv {
namespace stereoview {
namespace detail {

//! Milliseconds spent per front-end stage by the last plane sweep (wall time, split by share).
struct FrontEndTimes
{
    double cost = 0, aggregation = 0, selection = 0, refinement = 0;
};

/** The plane sweep: for d in 0..S-1, per band of rows: TAD cost rows, aggregation, WTA
update. Memory: a few band buffers per worker, independent of S. `aggregator` must have its
guide set (when it uses one). Writes the raw WTA disparity (CV_32F). */
void sweepDisparities(const ImagePlanes& left, const ImagePlanes& right, double s, int numDisparities,
                      int truncation, const CostAggregator& aggregator, Mat& disparity, FrontEndTimes* times);

/** Full front end on already validated input: guide, sweep, optional median. */
void estimateFrontEnd(InputArray left, InputArray right, double s, int numDisparities, int truncation,
                      CostAggregator& aggregator, bool median, Mat& disparity, FrontEndTimes* times);

} // namespace detail
}} // namespace cv::stereoview
#endif
