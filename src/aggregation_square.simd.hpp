// This file is part of the stereoview module.
// Square window aggregation (SQ), the CPU band: a dispatched file (see cpu_path.simd.hpp),
// called through boxAggregateBand() in aggregation_square.cpp. No include guard.
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

void boxAggregateBand(const Mat& cost, int costRow0, int y0, int y1, int R, Mat& out,
                      BandScratch& scratch, int scratchBase);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
void boxAggregateBand(const Mat& cost, int costRow0, int y0, int y1, int R, Mat& out,
                      BandScratch& scratch, int scratchBase)
{
    const int W = cost.cols, nrows = cost.rows;
    const int last = costRow0 + nrows - 1; // last image row available (= clipped to the image)
    float* colsum = scratch.get(scratchBase, 1, W).ptr<float>();
    float* rowsum = scratch.get(scratchBase + 1, 1, W).ptr<float>();
    float* invCountX = scratch.get(scratchBase + 2, 1, W).ptr<float>();
    clippedWindowCounts(W, R, invCountX);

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

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
