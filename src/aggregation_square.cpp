// This file is part of the stereoview module.
// Square window aggregation (SQ, paper 3.3.1): a box filter renormalised at the borders.
#include "aggregation.hpp"
#include "aggregation_square.simd.hpp"
#include "aggregation_square.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void boxSumRow(const float* in, float* out, int W, int R)
{
    // One formula for every radius, shared with the estimator's fused square-window sweep
    // (fusedBoxSweep in plane_sweep.cpp), which reproduces it bit for bit:
    //  - border parts (and narrow rows): clipped sums in increasing x, starting from 0;
    //  - inside [xb, xe): blocks of kBoxBlock pixels; each block starts with a direct sum of
    //    the 2R+1 taps (from 0, increasing k), then runs s = s + (in[x+R] - in[x-R-1]).
    //    Short blocks bound the float drift and make the blocks independent chains (ILP here,
    //    and an O(1) running sum per disparity lane in the fused sweep).
    auto clippedSum = [&](int x) {
        const int a = std::max(0, x - R), b = std::min(W - 1, x + R);
        float s = 0.f;
        for (int k = a; k <= b; k++)
            s += in[k];
        return s;
    };
    auto directSum = [&](int x) {
        float s = 0.f;
        for (int k = -R; k <= R; k++)
            s += in[x + k];
        return s;
    };
    const int B = kBoxBlock;
    const int xb = std::min(W, R), xe = std::max(xb, W - R);
    for (int x = 0; x < xb; x++)
        out[x] = clippedSum(x);
    int x = xb;
    // Four whole blocks at a time: four independent dependency chains.
    for (; x + 4 * B <= xe; x += 4 * B)
    {
        float s0 = directSum(x), s1 = directSum(x + B), s2 = directSum(x + 2 * B), s3 = directSum(x + 3 * B);
        out[x] = s0; out[x + B] = s1; out[x + 2 * B] = s2; out[x + 3 * B] = s3;
        for (int i = 1; i < B; i++)
        {
            const int x0 = x + i, x1 = x0 + B, x2 = x1 + B, x3 = x2 + B;
            s0 += in[x0 + R] - in[x0 - R - 1];
            s1 += in[x1 + R] - in[x1 - R - 1];
            s2 += in[x2 + R] - in[x2 - R - 1];
            s3 += in[x3 + R] - in[x3 - R - 1];
            out[x0] = s0; out[x1] = s1; out[x2] = s2; out[x3] = s3;
        }
    }
    while (x < xe)
    {
        const int stop = std::min(xe, x + B);
        float s = directSum(x);
        out[x] = s;
        for (x++; x < stop; x++)
        {
            s += in[x + R] - in[x - R - 1];
            out[x] = s;
        }
    }
    for (x = std::max(x, xe); x < W; x++)
        out[x] = clippedSum(x);
}

void boxAggregateBand(const Mat& cost, int costRow0, int y0, int y1, int R, Mat& out,
                      BandScratch& scratch, int scratchBase)
{
    CV_CPU_DISPATCH(boxAggregateBand, (cost, costRow0, y0, y1, R, out, scratch, scratchBase), CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/aggregation_square.cl) ---------------------------

bool deviceBoxPass(const UMat& cost, int R, int npack, UMat& out, const WtaTarget* wta)
{
    const String opts = typeOpt(npack) + format(" -D R=%d", R);
    UMat& tmp = deviceScratch<DeviceAggregationBuffers>().tmp1;
    return devicePlanePass("box_vertical", ocl::stereoview::aggregation_square_oclsrc, opts, cost, tmp) &&
           devicePlanePass("box_horizontal", ocl::stereoview::aggregation_square_oclsrc, opts, tmp, out, wta);
}

namespace {

class SquareWindowDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    SquareWindowDevicePass(int R, int npack) : R_(R), npack_(npack) {}
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        return deviceBoxPass(cost, R_, npack_, out, wta);
    }

private:
    int R_, npack_;
};

// ---- the aggregator ---------------------------------------------------------------------

class SquareWindowAggregatorImpl CV_FINAL : public AggregatorBase<SquareWindowAggregator>
{
public:
    explicit SquareWindowAggregatorImpl(int windowSize) : AggregatorBase(windowSize) {}

    int supportRadius() const CV_OVERRIDE { return radius(); }
    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE
    {
        boxAggregateBand(cost, costRow0, y0, y1, radius(), out, scratch);
    }
    int boxRadius() const CV_OVERRIDE { return radius(); }
    Ptr<DeviceAggregationPass> makeDevicePass(Size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        return makePtr<SquareWindowDevicePass>(radius(), npack);
    }
    String getShortName() const CV_OVERRIDE { return "sq"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.SquareWindowAggregator"; }
};

} // namespace

} // namespace detail

Ptr<SquareWindowAggregator> SquareWindowAggregator::create(int windowSize)
{
    return makePtr<detail::SquareWindowAggregatorImpl>(windowSize);
}

}} // namespace cv::stereoview
