// This file is part of the stereoview module.
// Internal base of the cost aggregators (paper section 3.3): parameters, persistence and
// the band interface the plane sweep drives. One aggregator per aggregation_*.cpp.
#ifndef OPENCV_STEREOVIEW_AGGREGATION_HPP
#define OPENCV_STEREOVIEW_AGGREGATION_HPP

#include "precomp.hpp"
#include "ocl_chain.hpp"

namespace cv {
namespace stereoview {
namespace detail {

/** Common part of every aggregator: the window size, aggregate() over a whole plane,
`write/read` of the window size. `Interface` is the public class. */
template <class Interface>
class AggregatorBase : public Interface, public BandAggregation
{
public:
    explicit AggregatorBase(int windowSize) { setWindowSizeChecked(windowSize); }

    void aggregate(InputArray cost, OutputArray aggregated) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        CV_OCL_RUN(aggregated.isUMat(), ocl_aggregate(*this, cost, aggregated))
        aggregatePlane(*this, cost, aggregated);
    }
    int getWindowSize() const CV_OVERRIDE { return windowSize_; }
    void setWindowSize(int windowSize) CV_OVERRIDE { setWindowSizeChecked(windowSize); }
    bool usesGuideImage() const CV_OVERRIDE { return false; }
    void setGuideImage(InputArray image) CV_OVERRIDE { checkImage(image, "guide image"); }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        checkWindowSize(windowSize_, "windowSize", costSize);
    }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        this->writeFormat(fs);
        fs << "name" << this->getDefaultName() << "windowSize" << windowSize_;
        writeParams(fs);
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        const String name = (String)fn["name"];
        if (name != this->getDefaultName())
            CV_Error_(Error::StsBadArg, ("stereoview: FileNode holds '%s', expected '%s'", name.c_str(),
                                         this->getDefaultName().c_str()));
        setWindowSize((int)fn["windowSize"]);
        readParams(fn);
    }

protected:
    virtual void writeParams(FileStorage&) const {}
    virtual void readParams(const FileNode&) {}
    virtual void validateWindowSize(int windowSize) const { checkWindowSize(windowSize, "windowSize"); }
    int radius() const { return windowSize_ / 2; }

    int windowSize_ = 1;

private:
    void setWindowSizeChecked(int windowSize)
    {
        validateWindowSize(windowSize);
        windowSize_ = windowSize;
    }
};

/** Clipped (border-renormalised) horizontal box sum of one row: out[x] = sum of in[x-R..x+R]
inside [0, W). O(1) per pixel for large R, direct SIMD taps for small R. */
void boxSumRow(const float* in, float* out, int W, int R);
//! Horizontal min over in[x-R..x+R] clipped to [0, W).
void minRow(const float* in, float* out, int W, int R);

} // namespace detail
}} // namespace cv::stereoview
#endif
