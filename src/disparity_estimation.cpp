// This file is part of the stereoview module.
// DisparityEstimator: the stereo front end (paper Fig. 2, left half) as one object, over
// the plane sweep of plane_sweep.cpp (CPU and device).
#include "disparity_estimation.hpp"

namespace cv {
namespace stereoview {
namespace detail {

namespace {

class DisparityEstimatorImpl CV_FINAL : public FrontEndParams<DisparityEstimator>
{
public:
    DisparityEstimatorImpl(const Ptr<CostAggregator>& aggregator, int numDisparities, int truncation, bool median)
        : FrontEndParams(aggregator, numDisparities, truncation, median)
    {
    }

    void compute(InputArray left, InputArray right, OutputArray _disparity, double s) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImagePair(left, right);
        checkViewPosition(s);
        checkNumDisparities(numDisparities_, left.cols());
        const int S = numDisparities_ > 0 ? numDisparities_ : estimateDisparityRange(left, right);
        checkWindowSize(aggregator_->getWindowSize(), "aggregator windowSize", left.size());
        lastNumDisparities_ = S;
        CV_OCL_RUN(_disparity.isUMat(),
                   ocl_estimateFrontEnd(left, right, s, S, costSettings(), *aggregator_, median_, subpixel_, _disparity))
        Mat disparity;
        estimateFrontEnd(left, right, s, S, costSettings(), *aggregator_, median_, subpixel_, disparity, nullptr);
        disparity.copyTo(_disparity);
    }

    void write(FileStorage& fs) const CV_OVERRIDE { writeFrontEnd(fs); }
    void read(const FileNode& fn) CV_OVERRIDE { readFrontEnd(fn); }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.DisparityEstimator"; }

};

} // namespace
} // namespace detail

Ptr<DisparityEstimator> DisparityEstimator::create(const Ptr<CostAggregator>& aggregator, int numDisparities,
                                                   int truncation, bool medianFilter)
{
    return makePtr<detail::DisparityEstimatorImpl>(aggregator, numDisparities, truncation, medianFilter);
}

void estimateDisparity(InputArray left, InputArray right, OutputArray disparity, const String& aggregator,
                       int numDisparities, double s)
{
    DisparityEstimator::create(createCostAggregator(aggregator), numDisparities)->compute(left, right, disparity, s);
}

void convertDisparity(InputArray disparity, OutputArray disparity32F)
{
    Mat out;
    detail::toDisparity32F(disparity, out, "disparity", Size());
    out.copyTo(disparity32F);
}

}} // namespace cv::stereoview
