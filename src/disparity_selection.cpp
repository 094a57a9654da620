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

// ---- OpenCL host code (kernels: src/opencl/disparity_selection.cl) -------------------------

bool deviceWtaUpdate(const UMat& cost, int npack, int d0, int nvalid, bool first, UMat& best, UMat& disp)
{
    Launch l("wta_update", ocl::stereoview::disparity_selection_oclsrc, format("-D NPACK=%d", npack));
    return l.args(KA::ReadOnlyNoSize(cost), KA::ReadWriteNoSize(best), KA::ReadWrite(disp), d0, nvalid, first ? 1 : 0)
        .run(cost.cols, cost.rows);
}

//! selectWinnerTakesAll() on UMat: the running-minimum update in place.
static bool ocl_selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _best, InputOutputArray _disp)
{
    if (!_best.isUMat() || !_disp.isUMat())
        return false;
    UMat cost = _cost.getUMat(), best = _best.getUMat(), disp = _disp.getUMat();
    return deviceWtaUpdate(cost, 1, disparity, 1, false, best, disp);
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
