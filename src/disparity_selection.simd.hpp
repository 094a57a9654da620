// This file is part of the stereoview module.
// Disparity selection, the CPU rows (winner-takes-all over a running minimum, paper 3.3): a
// dispatched file (see cpu_path.simd.hpp), called through wtaUpdateRow() and
// wtaUpdateRowSubpixel() in disparity_selection.cpp. No include guard.
#include "disparity_selection.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W);
void wtaUpdateRowSubpixel(const float* cost, float d, float* bestCost, float* bestDisp, float* costBelow,
                          float* costAbove, float* prevCost, int W);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vd = vx_setall_f32(d);
    for (; x <= W - VL; x += VL)
    {
        const v_float32 c = vx_load(cost + x), b = vx_load(bestCost + x);
        const v_float32 better = c < b; // strict: ties keep the smaller (earlier) d
        v_store(bestCost + x, v_select(better, c, b));
        v_store(bestDisp + x, v_select(better, vd, vx_load(bestDisp + x)));
    }
#endif
    for (; x < W; x++)
        if (cost[x] < bestCost[x])
        {
            bestCost[x] = cost[x];
            bestDisp[x] = d;
        }
}

void wtaUpdateRowSubpixel(const float* cost, float d, float* bestCost, float* bestDisp, float* costBelow,
                          float* costAbove, float* prevCost, int W)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vd = vx_setall_f32(d), vdPrev = vx_setall_f32(d - 1.f), vinf = vx_setall_f32(INFINITY);
    for (; x <= W - VL; x += VL)
    {
        const v_float32 c = vx_load(cost + x), b = vx_load(bestCost + x), bd = vx_load(bestDisp + x);
        // this plane follows the current winner: its cost is the winner's right neighbour
        v_float32 above = v_select(bd == vdPrev, c, vx_load(costAbove + x));
        const v_float32 better = c < b; // strict: ties keep the smaller (earlier) d
        above = v_select(better, vinf, above);
        v_store(costBelow + x, v_select(better, vx_load(prevCost + x), vx_load(costBelow + x)));
        v_store(costAbove + x, above);
        v_store(bestCost + x, v_select(better, c, b));
        v_store(bestDisp + x, v_select(better, vd, bd));
        v_store(prevCost + x, c);
    }
#endif
    for (; x < W; x++)
    {
        const float c = cost[x];
        if (bestDisp[x] == d - 1.f)
            costAbove[x] = c;
        if (c < bestCost[x])
        {
            bestCost[x] = c;
            bestDisp[x] = d;
            costBelow[x] = prevCost[x];
            costAbove[x] = INFINITY;
        }
        prevCost[x] = c;
    }
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
