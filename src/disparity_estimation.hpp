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

    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, NumDisparities, numDisparities_, checkNumDisparitiesSign(value))
    int getLastNumDisparities() const CV_OVERRIDE { return lastNumDisparities_; }
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, Truncation, truncation_, checkTruncation(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, DerivativeWeight, derivativeWeight_, checkDerivativeWeight(value, ""))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, DerivativeTruncation, derivativeTruncation_,
                                     checkDerivativeTruncation(value, ""))
    STEREOVIEW_IMPL_PROPERTY(bool, MedianFilter, median_)
    STEREOVIEW_IMPL_PROPERTY(bool, SubpixelRefinement, subpixel_)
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
           << "medianFilter" << (int)median_ << "subpixelRefinement" << (int)subpixel_ << "derivativeWeight"
           << derivativeWeight_ << "derivativeTruncation" << derivativeTruncation_;
        writeAggregator(fs, "aggregator", *aggregator_);
    }
    //! Checks "name" and reads what writeFrontEnd() wrote (a missing aggregator keeps the current one).
    void readFrontEnd(const FileNode& fn)
    {
        checkStoredName(fn, *this);
        setNumDisparities((int)fn["numDisparities"]);
        setTruncation((int)fn["truncation"]);
        median_ = (int)fn["medianFilter"] != 0;
        // absent in files of earlier versions: keep the default
        readParam(fn, "subpixelRefinement", *this, &FrontEndParams::setSubpixelRefinement);
        readDerivative(fn);
        if (!fn["aggregator"].empty())
            aggregator_ = readAggregator(fn["aggregator"]);
    }
    //! The derivative term; a file written before it existed had the TAD alone (weight 0).
    void readDerivative(const FileNode& fn)
    {
        setDerivativeWeight(fn["derivativeWeight"].empty() ? 0.0 : (double)fn["derivativeWeight"]);
        readParam(fn, "derivativeTruncation", *this, &FrontEndParams::setDerivativeTruncation);
    }
    //! The cost settings of a call.
    CostSettings costSettings() const
    {
        return CostSettings(truncation_, (float)derivativeWeight_, derivativeTruncation_);
    }

    static void checkNumDisparitiesSign(int n) // the image width is checked per call
    {
        if (n < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: numDisparities = %d must be 0 (estimate) or positive", n));
    }

    Ptr<CostAggregator> aggregator_;
    int numDisparities_ = 0, truncation_ = 32, lastNumDisparities_ = 0, derivativeTruncation_ = 2;
    double derivativeWeight_ = 0.0;
    bool median_ = true;
    bool subpixel_ = false;
};

} // namespace detail
}} // namespace cv::stereoview
#endif
