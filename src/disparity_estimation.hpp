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

/** Full front end on already validated input: guide, sweep, optional median. The guide of
guided aggregators is I0, or I1 with `guideFromRight` (the right view's D1, s = 1). */
void estimateFrontEnd(InputArray left, InputArray right, double s, int numDisparities, int truncation,
                      CostAggregator& aggregator, bool median, Mat& disparity, FrontEndTimes* times,
                      bool guideFromRight = false);

/** The front-end parameters DisparityEstimator and ViewSynthesizer share: aggregator, range,
truncation, median, with their validating accessors (once for both). `Interface` is the
public class. */
template <class Interface>
class FrontEndParams : public Interface
{
public:
    FrontEndParams(const Ptr<CostAggregator>& aggregator, int numDisparities, int truncation, bool median)
        : aggregator_(aggregator ? aggregator : createCostAggregator("tr")), median_(median)
    {
        setNumDisparities(numDisparities);
        setTruncation(truncation);
    }

    int getNumDisparities() const CV_OVERRIDE { return numDisparities_; }
    void setNumDisparities(int n) CV_OVERRIDE
    {
        if (n < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: numDisparities = %d must be 0 (estimate) or positive", n));
        numDisparities_ = n;
    }
    int getLastNumDisparities() const CV_OVERRIDE { return lastNumDisparities_; }
    int getTruncation() const CV_OVERRIDE { return truncation_; }
    void setTruncation(int t) CV_OVERRIDE
    {
        checkTruncation(t);
        truncation_ = t;
    }
    bool getMedianFilter() const CV_OVERRIDE { return median_; }
    void setMedianFilter(bool on) CV_OVERRIDE { median_ = on; }
    Ptr<CostAggregator> getAggregator() const CV_OVERRIDE { return aggregator_; }
    void setAggregator(const Ptr<CostAggregator>& a) CV_OVERRIDE
    {
        if (!a)
            CV_Error(Error::StsNullPtr, "stereoview: aggregator must not be empty");
        aggregator_ = a;
    }

protected:
    Ptr<CostAggregator> aggregator_;
    int numDisparities_ = 0, truncation_ = 32, lastNumDisparities_ = 0;
    bool median_ = true;
};

} // namespace detail
}} // namespace cv::stereoview
#endif
