// This file is part of the stereoview module.
// Square window aggregation (SQ, paper 3.3.1): a box filter renormalised at the borders.
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void boxSumRow(const float* in, float* out, int W, int R)
{
    // Border parts (and narrow rows): clipped sums, scalar.
    auto clippedSum = [&](int x) {
        const int a = std::max(0, x - R), b = std::min(W - 1, x + R);
        float s = 0.f;
        for (int k = a; k <= b; k++)
            s += in[k];
        return s;
    };
    const int xb = std::min(W, R), xe = std::max(xb, W - R);
    for (int x = 0; x < xb; x++)
        out[x] = clippedSum(x);
    int x = xb;
    if (R <= 8)
    {
#if CV_SIMD
        const int VL = v_float32::nlanes;
        for (; x <= xe - VL; x += VL)
        {
            const float* p = in + x - R;
            v_float32 s = vx_load(p);
            for (int k = 1; k <= 2 * R; k++)
                s += vx_load(p + k);
            v_store(out + x, s);
        }
#endif
        for (; x < xe; x++)
        {
            float s = 0.f;
            for (int k = -R; k <= R; k++)
                s += in[x + k];
            out[x] = s;
        }
    }
    else if (x < xe)
    {
        // Running sum; restarted every 256 pixels so float rounding cannot drift along long rows.
        while (x < xe)
        {
            const int stop = std::min(xe, x + 256);
            float s = 0.f;
            for (int k = -R; k <= R; k++)
                s += in[x + k];
            out[x] = s;
            for (x++; x < stop; x++)
            {
                s += in[x + R] - in[x - R - 1];
                out[x] = s;
            }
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
                add(Mat(1, W, CV_32F, colsum), cost.row(yy - costRow0), Mat(1, W, CV_32F, colsum));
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
            for (; x < W; x++)
                colsum[x] += (add_ ? add_[x] : 0.f) - (sub_ ? sub_[x] : 0.f);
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

namespace {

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
