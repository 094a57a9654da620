// This file is part of the stereoview module.
// Inverse warping, the CPU rows (eq. 20-21): a dispatched file (see cpu_path.simd.hpp), called
// through inverseWarpCpu() in inverse_warping.cpp. No include guard.
#include "warping.hpp"
#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#include "warping_rows.hpp" // loadPlanes, storePlanes, LaneRows (one variant per translation unit)
#endif

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** InverseWarper::warp() on the host: view (of I0's type) and hole mask (CV_8UC1, threshold l)
of the pair I0, I1 through Ds = D (CV_32FC1), all of one size and allocated by the caller. */
void inverseWarpCpu(const Mat& I0, const Mat& I1, const Mat& D, float s, float l, Mat& view, Mat& holeMask);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

struct RowArgs
{
    const float* L[3];
    const float* R[3];
    float* out[3];
    const float* g;
    int cn, W;
    float s, l;
};

/* One view row. For view pixel x with disparity d = Ds(x):
     x0 = x + s*d (left sample), x1 = x - (1-s)*d (right sample), linear interpolation with
     replicated border, Is = (1-s)*I0(x0) + s*I1(x1)   (eq. 20; exact at s = 0 and s = 1),
     hole where g . |I0(x0) - I1(x1)| > l or d is invalid (eq. 21).
   Invalid pixels are written as 0 (like the forward warper's holes). A sample outside the image
   (x0 > W-1 or x1 < 0) is also a hole: that camera does not see the point, and the replicated
   border colour would pass the photometric test by chance (the paper is silent here; measured
   on Teddy, inverse NRMSE all 2.57-2.70 without this rule, 1.33-1.58 with it). */
inline void pixelScalar(const RowArgs& a, const float* D, int x, uchar* hole)
{
    const float d = D[x];
    const bool valid = d >= 0.f;
    const float dd = valid ? d : 0.f;
    const float xf = (float)x;
    const float p0 = xf + a.s * dd, p1 = xf - (1.f - a.s) * dd;
    const float fl0 = std::floor(p0), fl1 = std::floor(p1);
    const float f0 = p0 - fl0, f1 = p1 - fl1;
    const int i0 = (int)fl0, i1 = (int)fl1, Wm1 = a.W - 1;
    const int a0 = std::min(std::max(i0, 0), Wm1), b0 = std::min(std::max(i0 + 1, 0), Wm1);
    const int a1 = std::min(std::max(i1, 0), Wm1), b1 = std::min(std::max(i1 + 1, 0), Wm1);
    float diff = 0.f;
    for (int c = 0; c < a.cn; c++)
    {
        const float* L = a.L[c];
        const float* R = a.R[c];
        const float v0 = L[a0] + f0 * (L[b0] - L[a0]);
        const float v1 = R[a1] + f1 * (R[b1] - R[a1]);
        a.out[c][x] = valid ? (1.f - a.s) * v0 + a.s * v1 : 0.f;
        diff += a.g[c] * std::abs(v0 - v1);
    }
    const bool outside = p0 > (float)Wm1 || p1 < 0.f;
    hole[x] = (!valid || outside || diff > a.l) ? 255 : 0;
}

void inverseRow(const RowArgs& a, const float* D, uchar* hole)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vs = vx_setall_f32(a.s), vs1 = vx_setall_f32(1.f - a.s), vl = vx_setall_f32(a.l);
    const v_float32 vzero = vx_setzero_f32();
    const v_int32 vWm1 = vx_setall_s32(a.W - 1), vizero = vx_setzero_s32(), vione = vx_setall_s32(1);
    const v_int32 vlaneI = laneIndices();
    const v_float32 vlane = laneIndicesF();
    v_float32 vg[3];
    for (int c = 0; c < a.cn; c++)
        vg[c] = vx_setall_f32(a.g[c]);
    int maskBuf[v_int32::nlanes];
    for (; x <= a.W - VL; x += VL)
    {
        const v_float32 d = vx_load(D + x);
        const v_float32 valid = d >= vzero;
        const v_float32 dd = v_max(d, vzero);
        const v_float32 xf = vx_setall_f32((float)x) + vlane;
        const v_float32 p0 = xf + vs * dd, p1 = xf - vs1 * dd;
        const v_int32 i0 = v_floor(p0), i1 = v_floor(p1);
        const v_float32 f0 = p0 - v_cvt_f32(i0), f1 = p1 - v_cvt_f32(i1);
        const v_int32 a0 = v_min(v_max(i0, vizero), vWm1), b0 = v_min(v_max(i0 + vione, vizero), vWm1);
        const v_int32 a1 = v_min(v_max(i1, vizero), vWm1), b1 = v_min(v_max(i1 + vione, vizero), vWm1);
        // contiguous loads where the lanes' samples lie on one or two runs of consecutive
        // pixels inside the row (taps i, i + 1), gathers of the clamped indices otherwise
        const LaneRows rows0(i0, vlaneI, 0, a.W - VL - 1), rows1(i1, vlaneI, 0, a.W - VL - 1);
        v_float32 diff = vzero;
        for (int c = 0; c < a.cn; c++)
        {
            const v_float32 l0 = rows0.at(a.L[c], a0, 0), h0 = rows0.at(a.L[c], b0, 1);
            const v_float32 l1 = rows1.at(a.R[c], a1, 0), h1 = rows1.at(a.R[c], b1, 1);
            const v_float32 v0 = l0 + f0 * (h0 - l0), v1 = l1 + f1 * (h1 - l1);
            v_store(a.out[c] + x, v_select(valid, vs1 * v0 + vs * v1, vzero));
            diff = v_fma(vg[c], v_absdiff(v0, v1), diff);
        }
        // hole = !valid || outside || diff > l  <=>  !(valid && inside && diff <= l)
        const v_float32 inside = (p0 <= vx_setall_f32((float)(a.W - 1))) & (p1 >= vzero);
        const v_float32 ok = valid & inside & (diff <= vl);
        v_store(maskBuf, v_reinterpret_as_s32(ok));
        for (int i = 0; i < VL; i++)
            hole[x + i] = (uchar)~maskBuf[i]; // ok lanes are all ones -> 0, the others -> 255
    }
#endif
    for (; x < a.W; x++)
        pixelScalar(a, D, x, hole);
}

} // namespace

void inverseWarpCpu(const Mat& I0, const Mat& I1, const Mat& D, float s, float l, Mat& view, Mat& holeMask)
{
    static const float gray[1] = { 1.f };
    static const float luma[3] = { kLumaB, kLumaG, kLumaR };
    const int W = I0.cols, cn = I0.channels(), depth = I0.depth();
    parallel_for_(Range(0, I0.rows), [&](const Range& r) {
        // per-row float planes of the inputs and of the view (cache resident)
        std::vector<float> buf((size_t)W * cn * 3);
        RowArgs a;
        a.cn = cn;
        a.W = W;
        a.s = s;
        a.l = l;
        a.g = cn == 1 ? gray : luma;
        float* Lrow[3];
        float* Rrow[3];
        for (int c = 0; c < cn; c++)
        {
            a.out[c] = buf.data() + (size_t)c * W;
            a.L[c] = Lrow[c] = buf.data() + (size_t)(cn + c) * W;
            a.R[c] = Rrow[c] = buf.data() + (size_t)(2 * cn + c) * W;
        }
        for (int y = r.start; y < r.end; y++)
        {
            if (depth == CV_8U)
            {
                loadPlanes(I0.ptr<uchar>(y), cn, W, Lrow);
                loadPlanes(I1.ptr<uchar>(y), cn, W, Rrow);
            }
            else
            {
                loadPlanes(I0.ptr<float>(y), cn, W, Lrow);
                loadPlanes(I1.ptr<float>(y), cn, W, Rrow);
            }
            inverseRow(a, D.ptr<float>(y), holeMask.ptr<uchar>(y));
            if (depth == CV_8U)
                storePlanes(a.out, cn, W, view.ptr<uchar>(y));
            else
                storePlanes(a.out, cn, W, view.ptr<float>(y));
        }
    });
}
#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
