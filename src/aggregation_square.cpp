// This file is part of the stereoview module.
// Square window aggregation (SQ, paper 3.3.1): a box filter renormalised at the borders.
#include "aggregation.hpp"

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
    const int W = cost.cols, nrows = cost.rows;
    const int last = costRow0 + nrows - 1; // last image row available (= clipped to the image)
    float* colsum = scratch.get(scratchBase, 1, W).ptr<float>();
    float* rowsum = scratch.get(scratchBase + 1, 1, W).ptr<float>();
    float* invCountX = scratch.get(scratchBase + 2, 1, W).ptr<float>();
    for (int x = 0; x < W; x++)
        invCountX[x] = 1.f / (float)(std::min(W - 1, x + R) - std::max(0, x - R) + 1);

    int top = -1, bottom = -1; // rows of cost summed in colsum, inclusive image rows
    for (int y = y0; y < y1; y++)
    {
        const int a = std::max(costRow0, y - R), b = std::min(last, y + R);
        // Restart the column sums at the band start and every 64 rows (bounds float drift).
        if (top < 0 || (y - y0) % 64 == 0)
        {
            const float* r0 = cost.ptr<float>(a - costRow0);
            std::copy(r0, r0 + W, colsum);
            for (int yy = a + 1; yy <= b; yy++)
            {
                const float* r = cost.ptr<float>(yy - costRow0);
                for (int x = 0; x < W; x++)
                    colsum[x] = colsum[x] + r[x];
            }
        }
        else
        {
            int x = 0;
            const float* add_ = b > bottom ? cost.ptr<float>(b - costRow0) : nullptr;
            const float* sub_ = a > top ? cost.ptr<float>(top - costRow0) : nullptr;
#if CV_SIMD
            const int VL = v_float32::nlanes;
            if (add_ && sub_)
                for (; x <= W - VL; x += VL)
                    v_store(colsum + x, vx_load(colsum + x) + vx_load(add_ + x) - vx_load(sub_ + x));
            else if (add_)
                for (; x <= W - VL; x += VL)
                    v_store(colsum + x, vx_load(colsum + x) + vx_load(add_ + x));
            else if (sub_)
                for (; x <= W - VL; x += VL)
                    v_store(colsum + x, vx_load(colsum + x) - vx_load(sub_ + x));
#endif
            // Same order as the SIMD lines: (colsum + add) - sub.
            if (add_ && sub_)
                for (; x < W; x++)
                    colsum[x] = (colsum[x] + add_[x]) - sub_[x];
            else if (add_)
                for (; x < W; x++)
                    colsum[x] = colsum[x] + add_[x];
            else if (sub_)
                for (; x < W; x++)
                    colsum[x] = colsum[x] - sub_[x];
        }
        top = a;
        bottom = b;
        boxSumRow(colsum, rowsum, W, R);
        const float invCountY = 1.f / (float)(b - a + 1);
        float* o = out.ptr<float>(y - y0);
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 vcy = vx_setall_f32(invCountY);
        for (; x <= W - VL; x += VL)
            v_store(o + x, vx_load(rowsum + x) * vx_load(invCountX + x) * vcy);
#endif
        for (; x < W; x++)
            o[x] = rowsum[x] * invCountX[x] * invCountY;
    }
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
