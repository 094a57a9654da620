// This file is part of the stereoview module.
// The row helpers of the two texture-fetching warpers (inverse and disparity-first warping):
// an image row to float planes and back, and the lookups of their SIMD loops (VL samples at
// integer positions, one per lane, read with contiguous loads where the lanes allow instead of
// a gather). Included by src/inverse_warping.simd.hpp and src/disparity_first_warping.simd.hpp
// in their definitions part: one variant per translation unit (see
// cpu_include_simd_declarations.hpp), so a plain include guard.
#ifndef STEREOVIEW_WARPING_ROWS_HPP
#define STEREOVIEW_WARPING_ROWS_HPP

#include "precomp.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! One row as float planes (B, G, R for colour).
template <typename T>
inline void loadPlanes(const T* src, int cn, int W, float* const* planes)
{
    for (int x = 0; x < W; x++)
        for (int c = 0; c < cn; c++)
            planes[c][x] = (float)src[x * cn + c];
}

inline void loadPlanes(const uchar* src, int cn, int W, float* const* planes)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_uint8::nlanes, VF = v_float32::nlanes;
    if (cn == 3 || cn == 1)
        for (; x <= W - VL; x += VL)
        {
            v_uint8 ch[3];
            if (cn == 3)
                v_load_deinterleave(src + 3 * x, ch[0], ch[1], ch[2]);
            else
                ch[0] = vx_load(src + x);
            for (int c = 0; c < cn; c++)
            {
                v_uint16 lo, hi;
                v_expand(ch[c], lo, hi);
                v_uint32 a0, a1, a2, a3;
                v_expand(lo, a0, a1);
                v_expand(hi, a2, a3);
                float* dst = planes[c] + x;
                v_store(dst, v_cvt_f32(v_reinterpret_as_s32(a0)));
                v_store(dst + VF, v_cvt_f32(v_reinterpret_as_s32(a1)));
                v_store(dst + 2 * VF, v_cvt_f32(v_reinterpret_as_s32(a2)));
                v_store(dst + 3 * VF, v_cvt_f32(v_reinterpret_as_s32(a3)));
            }
        }
#endif
    for (; x < W; x++)
        for (int c = 0; c < cn; c++)
            planes[c][x] = (float)src[x * cn + c];
}

//! The first n pixels of float planes (B, G, R for colour) into a row of the image's type (interleaved).
inline void storePlanes(const float* const* planes, int cn, int n, float* dst)
{
    for (int x = 0; x < n; x++)
        for (int c = 0; c < cn; c++)
            dst[x * cn + c] = planes[c][x];
}

//! The same into an 8-bit row: saturate_cast<uchar>.
inline void storePlanes(const float* const* planes, int cn, int n, uchar* dst)
{
    int x = 0;
#if CV_SIMD
    const int VB = v_uint8::nlanes, VF = v_float32::nlanes;
    if (cn == 3 || cn == 1)
        for (; x <= n - VB; x += VB)
        {
            v_uint8 ch[3];
            for (int c = 0; c < cn; c++)
            {
                // v_round: to nearest, ties to even (cvRound); the packs saturate: saturate_cast<uchar>
                const float* src = planes[c] + x;
                const v_int16 lo = v_pack(v_round(vx_load(src)), v_round(vx_load(src + VF)));
                const v_int16 hi = v_pack(v_round(vx_load(src + 2 * VF)), v_round(vx_load(src + 3 * VF)));
                ch[c] = v_pack_u(lo, hi);
            }
            if (cn == 3)
                v_store_interleave(dst + 3 * x, ch[0], ch[1], ch[2]);
            else
                v_store(dst + x, ch[0]);
        }
#endif
    for (; x < n; x++)
        for (int c = 0; c < cn; c++)
            dst[x * cn + c] = saturate_cast<uchar>(planes[c][x]);
}

#if CV_SIMD
//! 0, 1, ..., VL - 1: each lane's offset from the vector's first pixel (integer and float).
inline v_int32 laneIndices()
{
    int idx[v_int32::nlanes];
    for (int i = 0; i < v_int32::nlanes; i++)
        idx[i] = i;
    return vx_load(idx);
}
inline v_float32 laneIndicesF()
{
    float idx[v_float32::nlanes];
    for (int i = 0; i < v_float32::nlanes; i++)
        idx[i] = (float)i;
    return vx_load(idx);
}

/** How the lanes of i (lane l reads table[i_l + off]) are read. Lane l's base is b_l = i_l - l.
All lanes on one base (samples of one surface on consecutive pixels, the usual case): one load
at base + off. On two neighbouring bases (a slanted surface, where the base steps by one inside
the vector): a load at each and a select. Otherwise, or when a tap would leave
[lo - tapsBefore, hi + VL - 1 + tapsAfter] (lo, hi: the bases allowed), a gather of the
clamped indices the caller gives. Every way reads the same elements. */
struct LaneRows
{
    int kind = 0; // 0: gather, 1: one base, 2: two bases
    int b1 = 0, b2 = 0;
    v_float32 second; // kind 2: the lanes on base b2 = b1 + 1

    LaneRows(const v_int32& i, const v_int32& lane, int lo, int hi)
    {
        const v_int32 b = i - lane;
        const int mn = v_reduce_min(b), mx = v_reduce_max(b);
        if (mn < lo || mx > hi || mx - mn > 1)
            return;
        b1 = mn;
        b2 = mx;
        kind = mn == mx ? 1 : 2;
        if (kind == 2)
            second = v_reinterpret_as_f32(b == vx_setall_s32(mx));
    }
    //! table[i_l + off] per lane; `clamped` = i + off clamped to the row (the gather's indices).
    v_float32 at(const float* table, const v_int32& clamped, int off) const
    {
        if (kind == 1)
            return vx_load(table + b1 + off);
        if (kind == 2)
            return v_select(second, vx_load(table + b2 + off), vx_load(table + b1 + off));
        return v_lut(table, clamped);
    }
};
#endif

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview

#endif // STEREOVIEW_WARPING_ROWS_HPP
