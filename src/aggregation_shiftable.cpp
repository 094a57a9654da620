// This file is part of the stereoview module.
// Shiftable windows (SH, paper 3.3.2, eqs. 9-10): the square-window average (SQ) followed by a
// separable min filter of radius t, i.e. the best of all windows whose centre lies within t.
#include "aggregation.hpp"
#include "aggregation_shiftable.simd.hpp"
#include "aggregation_shiftable.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

// ---- the CPU min filters: src/aggregation_shiftable.simd.hpp ------------------------------

//! The widest compiled variant of minRow this CPU runs.
void minRow(const float* in, float* out, int W, int R)
{
    CV_CPU_DISPATCH(minRow, (in, out, W, R), CV_CPU_DISPATCH_MODES_ALL);
}

namespace {

//! The widest compiled variant of shiftableMinBand this CPU runs.
void shiftableMinBand(Mat& box, int b0, int b1, int y0, int y1, int W, int t, Mat& out, BandScratch& scratch)
{
    CV_CPU_DISPATCH(shiftableMinBand, (box, b0, b1, y0, y1, W, t, out, scratch), CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/aggregation_shiftable.cl) ------------------------

//! SQ's box passes, then the separable min (min_horizontal, min_vertical; the last fused with the WTA).
class ShiftableWindowDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    ShiftableWindowDevicePass(int R, int shift, int npack)
        : R_(R), shift_(shift), npack_(npack), optsMin_(typeOpt(npack) + format(" -D RT=%d", shift))
    {
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        if (shift_ == 0)
            return deviceBoxPass(cost, R_, npack_, out, wta);
        DeviceAggregationBuffers& buf = deviceScratch<DeviceAggregationBuffers>();
        return deviceBoxPass(cost, R_, npack_, buf.tmp2, nullptr) &&
               devicePlanePass("min_horizontal", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, buf.tmp2,
                               buf.tmp1) &&
               devicePlanePass("min_vertical", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, buf.tmp1, out,
                               wta);
    }

private:
    int R_, shift_, npack_;
    String optsMin_;
};

// ---- the aggregator ---------------------------------------------------------------------

void checkShiftRadius(int shiftRadius)
{
    if (shiftRadius < 0)
        CV_Error_(Error::StsOutOfRange, ("stereoview: shiftRadius = %d must be >= 0", shiftRadius));
}

class ShiftableWindowAggregatorImpl CV_FINAL : public AggregatorBase<ShiftableWindowAggregator>
{
public:
    ShiftableWindowAggregatorImpl(int windowSize, int shiftRadius) : AggregatorBase(windowSize)
    {
        setShiftRadius(shiftRadius);
    }

    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, ShiftRadius, shiftRadius_, checkShiftRadius(value))

    int supportRadius() const CV_OVERRIDE { return radius() + shiftRadius_; }
    //! Without shift, SH is SQ: the same box floats (aggregateBand() copies the box rows).
    int boxRadius() const CV_OVERRIDE { return shiftRadius_ == 0 ? radius() : -1; }

    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE
    {
        const int W = cost.cols, t = shiftRadius_;
        // Box rows needed: [y0 - t, y1 + t) clipped to the image. The cost rows cover the image
        // rows [costRow0, costRow0 + cost.rows), which is that range widened by R and clipped
        // to the image, so clipping to the cost rows is clipping to the image.
        const int b0 = std::max(costRow0, y0 - t), b1 = std::min(costRow0 + cost.rows, y1 + t);
        // Scratch 0..2 belong to boxAggregateBand; headers are copied because a later get()
        // may grow the buffer vector.
        Mat box = scratch.get(3, b1 - b0, W);
        boxAggregateBand(cost, costRow0, b0, b1, radius(), box, scratch, 0);
        if (t == 0)
        {
            for (int y = y0; y < y1; y++)
            {
                const float* b = box.ptr<float>(y - b0);
                std::copy(b, b + W, out.ptr<float>(y - y0));
            }
            return;
        }
        // Eqs. 9-10: the horizontal, then the vertical min of radius t.
        shiftableMinBand(box, b0, b1, y0, y1, W, t, out, scratch);
    }

    Ptr<DeviceAggregationPass> makeDevicePass(Size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        return makePtr<ShiftableWindowDevicePass>(radius(), shiftRadius_, npack);
    }
    String getShortName() const CV_OVERRIDE { return "sh"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.ShiftableWindowAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE { fs << "shiftRadius" << shiftRadius_; }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        readParam(fn, "shiftRadius", *this, &ShiftableWindowAggregatorImpl::setShiftRadius);
    }

private:
    int shiftRadius_ = 5;
};

} // namespace
} // namespace detail

Ptr<ShiftableWindowAggregator> ShiftableWindowAggregator::create(int windowSize, int shiftRadius)
{
    return makePtr<detail::ShiftableWindowAggregatorImpl>(windowSize, shiftRadius);
}

}} // namespace cv::stereoview
