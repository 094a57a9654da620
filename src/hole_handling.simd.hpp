// This file is part of the stereoview module.
// Hole handling, the CPU scan of the rows (pass 1: validation, runs, largest disparity): a
// dispatched file (see cpu_path.simd.hpp), called through scanHoleRows() in hole_handling.cpp.
// No include guard.
#include "hole_handling.hpp"

#include <cstdint>
#include <cstring>


namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** Pass 1 of HoleHandlerImpl::run() on the rows [y0, y1): info[y] = the runs of row y with
their side statistics, its largest confident disparity and its first invalid disparity. H:
hole mask (CV_8UC1), D: view disparity (CV_32FC1), V: view (CV_8U or CV_32F, 1 or 3 channels). */
void scanHoleRows(const Mat& H, const Mat& D, const Mat& V, int y0, int y1, HoleRowInfo* info);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

inline bool confident(const uchar* H, const float* D, int x) { return H[x] == 0 && D[x] >= 0.f; }

template <typename T>
void sideStats(const uchar* H, const float* D, const T* V, int cn, int W, int first, int step, float& d,
               float* colour)
{
    static const float w[3] = { 3.f, 2.f, 1.f };
    float sw = 0.f, sd = 0.f, sc[3] = { 0.f, 0.f, 0.f };
    for (int k = 0; k < 3; k++)
    {
        const int x = first + k * step;
        if (x < 0 || x >= W || !confident(H, D, x))
            continue;
        sw += w[k];
        sd += w[k] * D[x];
        for (int c = 0; c < cn; c++)
            sc[c] += w[k] * (float)V[x * cn + c];
    }
    // first is confident by construction, so sw >= 3
    d = sd / sw;
    for (int c = 0; c < cn; c++)
        colour[c] = sc[c] / sw;
}

//! True when one of the n (4, 8 or 16) mask bytes at p is non-zero (unaligned-safe).
inline bool anyNonZero(const uchar* p, int n)
{
    uint64_t a = 0, b = 0;
    if (n <= 8)
        std::memcpy(&a, p, n);
    else
    {
        std::memcpy(&a, p, 8);
        std::memcpy(&b, p + 8, n - 8);
    }
    return (a | b) != 0;
}

template <typename T>
void scanRow(const uchar* H, const float* D, const T* V, int cn, int W, HoleRowInfo& info)
{
    info.runs.clear();
    info.maxConfident = -1.f;
    info.badX = -1;
    const float Wf = (float)W;
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vzero = vx_setzero_f32(), vW = vx_setall_f32(Wf);
    v_float32 vmax = vx_setall_f32(-1.f);
#endif
    while (x < W)
    {
#if CV_SIMD
        // fast skip over confident pixels (valid disparity, no hole), VL at a time
        for (; x <= W - VL; x += VL)
        {
            const v_float32 d = vx_load(D + x);
            if (anyNonZero(H + x, VL) || !v_check_all((d >= vzero) & (d < vW)))
                break;
            vmax = v_max(vmax, d);
        }
#endif
        // confident stretch
        for (; x < W; x++)
        {
            const float d = D[x];
            if (!(d < Wf) || (!(d >= 0.f) && d != INVALID_DISPARITY))
            {
                info.badX = x;
                return;
            }
            if (H[x] != 0 || d < 0.f)
                break;
            info.maxConfident = std::max(info.maxConfident, d);
        }
        if (x >= W)
            break;
        HoleRun r;
        r.a = x;
        for (; x < W; x++)
        {
            const float d = D[x];
            if (!(d < Wf) || (!(d >= 0.f) && d != INVALID_DISPARITY))
            {
                info.badX = x;
                return;
            }
            if (H[x] == 0 && d >= 0.f)
                break;
        }
        r.b = x;
        r.hasL = r.a > 0;
        r.hasR = r.b < W;
        r.dL = r.dR = r.nL = r.nR = 0.f;
        for (int c = 0; c < 3; c++)
            r.cL[c] = r.cR[c] = 0.f;
        if (r.hasL)
        {
            r.nL = D[r.a - 1];
            sideStats(H, D, V, cn, W, r.a - 1, -1, r.dL, r.cL);
        }
        if (r.hasR)
        {
            r.nR = D[r.b];
            sideStats(H, D, V, cn, W, r.b, +1, r.dR, r.cR);
        }
        info.addRun(r);
    }
#if CV_SIMD
    info.maxConfident = std::max(info.maxConfident, v_reduce_max(vmax));
#endif
}

} // namespace

void scanHoleRows(const Mat& H, const Mat& D, const Mat& V, int y0, int y1, HoleRowInfo* info)
{
    const int W = V.cols, cn = V.channels();
    for (int y = y0; y < y1; y++)
        if (V.depth() == CV_8U)
            scanRow(H.ptr<uchar>(y), D.ptr<float>(y), V.ptr<uchar>(y), cn, W, info[y]);
        else
            scanRow(H.ptr<uchar>(y), D.ptr<float>(y), V.ptr<float>(y), cn, W, info[y]);
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
