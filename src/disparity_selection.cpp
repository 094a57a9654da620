// This file is part of the stereoview module.
// Disparity selection: winner-takes-all over a running minimum (paper 3.3, the depth-test trick).
#include "disparity_selection.hpp"
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace cv {
namespace stereoview {
namespace detail {

void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W)
{
    int x = 0;
#if defined(__AVX2__)
    {
        const __m256 vd = _mm256_set1_ps(d);
        for (; x <= W - 8; x += 8)
        {
            const __m256 c = _mm256_loadu_ps(cost + x), b = _mm256_loadu_ps(bestCost + x);
            const __m256 better = _mm256_cmp_ps(c, b, _CMP_LT_OQ); // strict: ties keep the smaller d
            _mm256_storeu_ps(bestCost + x, _mm256_blendv_ps(b, c, better));
            _mm256_storeu_ps(bestDisp + x, _mm256_blendv_ps(_mm256_loadu_ps(bestDisp + x), vd, better));
        }
    }
#endif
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

void subpixelFitRow(float* disparity, const float* bestCost, const float* costBelow, const float* costAbove, int W)
{
    for (int x = 0; x < W; x++)
        disparity[x] += subpixelOffset(costBelow[x], bestCost[x], costAbove[x]);
}

// ---- OpenCL host code (kernels: src/opencl/disparity_selection.cl) -------------------------

bool deviceWtaUpdate(const UMat& cost, int npack, const WtaTarget& t)
{
    const String opts = format("-D NPACK=%d", npack) + (t.below ? " -D SUBPIXEL" : "");
    Launch l("wta_update", ocl::stereoview::disparity_selection_oclsrc, opts);
    l.args(KA::ReadOnlyNoSize(cost), KA::ReadWriteNoSize(*t.best), KA::ReadWrite(*t.disp), t.d0, t.nvalid,
           t.first ? 1 : 0);
    if (t.below)
        l.args(KA::PtrReadWrite(*t.below), KA::PtrReadWrite(*t.above), KA::PtrReadWrite(*t.prev));
    return l.run(cost.cols, cost.rows);
}

bool deviceSubpixelFit(const UMat& best, const UMat& below, const UMat& above, UMat& disp)
{
    Launch l("subpixel_fit", ocl::stereoview::disparity_selection_oclsrc, "-D NPACK=1");
    return l.args(KA::ReadOnlyNoSize(best), KA::ReadWrite(disp), KA::PtrReadOnly(below), KA::PtrReadOnly(above))
        .run(disp.cols, disp.rows);
}

//! selectWinnerTakesAll() on UMat: the running-minimum update in place.
static bool ocl_selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _best, InputOutputArray _disp)
{
    if (!_best.isUMat() || !_disp.isUMat())
        return false;
    UMat cost = _cost.getUMat(), best = _best.getUMat(), disp = _disp.getUMat();
    const WtaTarget target = { &best, &disp, disparity, 1, false, nullptr, nullptr, nullptr };
    return deviceWtaUpdate(cost, 1, target);
}

} // namespace detail

void selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _bestCost, InputOutputArray _bestDisparity)
{
    CV_INSTRUMENT_REGION();
    if (_cost.empty() || _cost.type() != CV_32FC1)
        CV_Error(Error::StsBadArg, "stereoview: cost must be a non-empty CV_32FC1 plane");
    // a NaN cost would never win and leave the pixel silently at an earlier disparity
    if (!checkRange(_cost, true, nullptr, -FLT_MAX, FLT_MAX))
        CV_Error(Error::StsBadArg, "stereoview: cost holds NaN or Inf; accepted: finite values");
    if (disparity < 0)
        CV_Error_(Error::StsOutOfRange, ("stereoview: disparity = %d must be >= 0", disparity));
    const Size sz = _cost.size();
    if (_bestCost.type() != CV_32FC1 || _bestCost.size() != sz)
        CV_Error(Error::StsUnmatchedSizes, "stereoview: bestCost must be CV_32FC1 of the cost's size");
    if (_bestDisparity.type() != CV_32FC1 || _bestDisparity.size() != sz)
        CV_Error(Error::StsUnmatchedSizes, "stereoview: bestDisparity must be CV_32FC1 of the cost's size");
    CV_OCL_RUN(_bestCost.isUMat() && _bestDisparity.isUMat(),
               detail::ocl_selectWinnerTakesAll(_cost, disparity, _bestCost, _bestDisparity))
    Mat cost = _cost.getMat(), best = _bestCost.getMat(), disp = _bestDisparity.getMat();
    for (int y = 0; y < sz.height; y++)
        detail::wtaUpdateRow(cost.ptr<float>(y), (float)disparity, best.ptr<float>(y), disp.ptr<float>(y), sz.width);
}

}} // namespace cv::stereoview
