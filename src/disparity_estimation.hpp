// This file is part of the stereoview module.
// The front-end parameters shared by DisparityEstimator and ViewSynthesizer.
#ifndef OPENCV_STEREOVIEW_DISPARITY_ESTIMATION_HPP
#define OPENCV_STEREOVIEW_DISPARITY_ESTIMATION_HPP
#include "precomp.hpp"
#include "plane_sweep.hpp"
#include "aggregation.hpp" // writeAggregator / readAggregator

namespace cv {
namespace stereoview {
namespace detail {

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
    bool getSubpixelRefinement() const CV_OVERRIDE { return subpixel_; }
    void setSubpixelRefinement(bool on) CV_OVERRIDE { subpixel_ = on; }
    Ptr<CostAggregator> getAggregator() const CV_OVERRIDE { return aggregator_; }
    void setAggregator(const Ptr<CostAggregator>& a) CV_OVERRIDE
    {
        if (!a)
            CV_Error(Error::StsNullPtr, "stereoview: aggregator must not be empty");
        aggregator_ = a;
    }

protected:
    //! "name" and the front-end parameters with the aggregator: one format for both holders.
    void writeFrontEnd(FileStorage& fs) const
    {
        this->writeFormat(fs);
        fs << "name" << this->getDefaultName() << "numDisparities" << numDisparities_ << "truncation" << truncation_
           << "medianFilter" << (int)median_ << "subpixelRefinement" << (int)subpixel_;
        writeAggregator(fs, "aggregator", *aggregator_);
    }
    //! Checks "name" and reads what writeFrontEnd() wrote (a missing aggregator keeps the current one).
    void readFrontEnd(const FileNode& fn)
    {
        checkStoredName(fn, *this);
        setNumDisparities((int)fn["numDisparities"]);
        setTruncation((int)fn["truncation"]);
        median_ = (int)fn["medianFilter"] != 0;
        if (!fn["subpixelRefinement"].empty()) // absent in files of earlier versions: keep the default
            subpixel_ = (int)fn["subpixelRefinement"] != 0;
        if (!fn["aggregator"].empty())
            aggregator_ = readAggregator(fn["aggregator"]);
    }

    Ptr<CostAggregator> aggregator_;
    int numDisparities_ = 0, truncation_ = 32, lastNumDisparities_ = 0;
    bool median_ = true;
    bool subpixel_ = false;
};

} // namespace detail
}} // namespace cv::stereoview
#endif
