// This file is part of the stereoview module.
// Shiftable windows (SH), the CPU min filters: a dispatched file (see cpu_path.simd.hpp), called
// through minRow() and shiftableMinBand() in aggregation_shiftable.cpp. No include guard.
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! Horizontal min over in[x-R..x+R] clipped to [0, W) (aggregation.hpp).
void minRow(const float* in, float* out, int W, int R);
/** Eqs. 9-10 of ShiftableWindowAggregatorImpl::aggregateBand(), t > 0: the min over
[x - t, x + t] x [y - t, y + t] clipped to the image of the box rows [b0, b1) (`box` row i =
image row b0 + i, W values; overwritten by its horizontal mins), for the output rows [y0, y1)
into `out`. Scratch 4 and up. */
void shiftableMinBand(Mat& box, int b0, int b1, int y0, int y1, int W, int t, Mat& out, BandScratch& scratch);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

//! o[x] = min(a[x], b[x]) for x in [0, n).
inline void minOf(float* o, const float* a, const float* b, int n)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= n - VL; x += VL)
        v_store(o + x, v_min(vx_load(a + x), vx_load(b + x)));
#endif
    for (; x < n; x++)
        o[x] = std::min(a[x], b[x]);
}

//! floor(log2(n)), n >= 1.
inline int floorLog2(int n)
{
    int j = 0;
    while ((2 << j) <= n)
        j++;
    return j;
}

/** Running min over [x - t, x + t] clipped to [0, n) by doubling (a sparse table): level j
holds the min of 2^j consecutive values, and a window of length len is the min of two
(overlapping) level-floor(log2 len) runs. The same set of values as the direct scan, so the
same result, with floor(log2(2t+1)) + 1 min operations per value instead of 2t. `lv[j]`
(j = 1..J) are rows of n floats; lv[0] is the input. */
void minRowDoubling(const float* in, float* out, int n, int t, float* const* lv)
{
    const int J = floorLog2(2 * t + 1);
    const float* prev = in;
    for (int j = 1; j <= J; j++)
    {
        const int h = 1 << (j - 1);
        if (n - h > 0)
            minOf(lv[j], prev, prev + h, n - h * 2 + 1 > 0 ? n - h * 2 + 1 : 0);
        prev = lv[j];
    }
    auto clipped = [&](int x) {
        const int a = std::max(0, x - t), b = std::min(n - 1, x + t), j = floorLog2(b - a + 1);
        const float* l = j == 0 ? in : lv[j];
        return std::min(l[a], l[b - (1 << j) + 1]);
    };
    const int P = 1 << J, xb = std::min(n, t), xe = std::max(xb, n - t);
    for (int x = 0; x < xb; x++)
        out[x] = clipped(x);
    // Interior: windows [x - t, x + t] = runs at x - t and x + t - P + 1 of level J.
    if (xe > xb)
        minOf(out + xb, lv[J] + xb - t, lv[J] + xb + t - P + 1, xe - xb);
    for (int x = xe; x < n; x++)
        out[x] = clipped(x);
}

} // namespace

void minRow(const float* in, float* out, int W, int R)
{
    // Border parts (and narrow rows): min over the in-image part of the window, scalar.
    auto clippedMin = [&](int x) {
        const int a = std::max(0, x - R), b = std::min(W - 1, x + R);
        float m = in[a];
        for (int k = a + 1; k <= b; k++)
            m = std::min(m, in[k]);
        return m;
    };
    const int xb = std::min(W, R), xe = std::max(xb, W - R);
    for (int x = 0; x < xb; x++)
        out[x] = clippedMin(x);
    int x = xb;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= xe - VL; x += VL)
    {
        const float* p = in + x - R;
        v_float32 m = vx_load(p);
        for (int k = 1; k <= 2 * R; k++)
            m = v_min(m, vx_load(p + k));
        v_store(out + x, m);
    }
#endif
    for (; x < xe; x++)
    {
        float m = in[x - R];
        for (int k = -R + 1; k <= R; k++)
            m = std::min(m, in[x + k]);
        out[x] = m;
    }
    for (x = std::max(x, xe); x < W; x++)
        out[x] = clippedMin(x);
}

void shiftableMinBand(Mat& box, int b0, int b1, int y0, int y1, int W, int t, Mat& out, BandScratch& scratch)
{
    float* tmp = scratch.get(4, 1, W).ptr<float>();
    // Eq. 9: horizontal min, row by row (by doubling, levels in scratch rows; the output
    // goes back into the box row, whose values are only read by level 1).
    const int J = floorLog2(2 * t + 1), nr = b1 - b0;
    Mat lvH = scratch.get(5, J + 1, W);
    for (int j = 1; j <= J; j++)
        scratch.get(5 + j, nr, W);
    Mat lvV[32];
    for (int j = 1; j <= J; j++)
        lvV[j] = scratch.buffers[5 + j];
    float* lh[32];
    for (int j = 1; j <= J; j++)
        lh[j] = lvH.ptr<float>(j);
    for (int y = b0; y < b1; y++)
    {
        float* b = box.ptr<float>(y - b0);
        minRowDoubling(b, tmp, W, t, lh);
        std::copy(tmp, tmp + W, b);
    }
    // Eq. 10: vertical min over the in-image rows of [y - t, y + t], by doubling across
    // rows: level j row i = min of box rows i .. i + 2^j - 1.
    for (int j = 1; j <= J; j++)
    {
        const int h = 1 << (j - 1);
        for (int i = 0; i + 2 * h - 1 < nr; i++)
        {
            const float* pa = j == 1 ? box.ptr<float>(i) : lvV[j - 1].ptr<float>(i);
            const float* pb = j == 1 ? box.ptr<float>(i + h) : lvV[j - 1].ptr<float>(i + h);
            minOf(lvV[j].ptr<float>(i), pa, pb, W);
        }
    }
    for (int y = y0; y < y1; y++)
    {
        const int a = std::max(b0, y - t), b = std::min(b1 - 1, y + t), j = floorLog2(b - a + 1);
        const Mat& l = j == 0 ? box : lvV[j];
        minOf(out.ptr<float>(y - y0), l.ptr<float>(a - b0), l.ptr<float>(b - (1 << j) + 1 - b0), W);
    }
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
