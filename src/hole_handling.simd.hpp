// This file is part of the stereoview module.
// Hole handling, the CPU scan of the rows (pass 1: validation, runs, largest disparity): a
// dispatched file (see cpu_path.simd.hpp), called through scanHoleRows() in hole_handling.cpp.
// No include guard.
#include "hole_handling.hpp"

#include <cstdint>
#include <cstring>
#include <type_traits>


namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** Pass 1 of HoleHandlerImpl::run() on the rows [y0, y1): info[y] = the runs of row y with
their side statistics, its largest confident disparity and its first invalid disparity. H:
hole mask (CV_8UC1), D: view disparity (CV_32FC1), V: view (CV_8U or CV_32F, 1 or 3 channels). */
void scanHoleRows(const Mat& H, const Mat& D, const Mat& V, int y0, int y1, HoleRowInfo* info);

/** HoleHandler::setBoundarySmoothing on the rows [y0, y1) of V, in place. A depth step is a
pair of horizontally or vertically adjacent pixels of D (the filled view disparity) that differ
by more than `gap`; the step between (v, u) and (v, u+1) or (v+1, u) is recorded at (v, u). A
pixel (y, x) with a step recorded in rows y-2..y+1, columns x-2..x+1 (clipped to the image:
within two pixels of a step) gets the 3x3 binomial average ([1 2 1] x [1 2 1] / 16, replicated
border) of the view before smoothing; every other pixel is left as it is. `above` and `below`:
copies of the rows y0-1 and y1 of the view before smoothing (ignored where outside the image),
which other callers on neighbouring rows may be changing; the rows in [y0, y1) are read from V
before they are written. */
void smoothBoundaryRows(const Mat& D, Mat& V, float gap, int y0, int y1, const uchar* above, const uchar* below);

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
    const v_float32 vzero = vx_setzero_f32(), vW = vx_setall_f32(Wf), vminus1 = vx_setall_f32(-1.f);
    const v_uint32 uzero = vx_setzero_u32();
    v_float32 vmax = vminus1;
    float lane[v_float32::nlanes];
    for (int i = 0; i < VL; i++)
        lane[i] = (float)i;
    const v_float32 vlane = vx_load(lane);
#endif
    while (x < W)
    {
#if CV_SIMD
        // fast skip over confident pixels (valid disparity, no hole), VL at a time; at the
        // first vector with another pixel, straight to that pixel
        for (; x <= W - VL; x += VL)
        {
            const v_float32 d = vx_load(D + x);
            const v_float32 ok = (d >= vzero) & (d < vW) & v_reinterpret_as_f32(vx_load_expand_q(H + x) == uzero);
            const int other = ~v_signmask(ok) & ((1 << VL) - 1);
            if (other == 0)
            {
                vmax = v_max(vmax, d);
                continue;
            }
            const int k = (int)trailingZeros32((unsigned)other);
            vmax = v_max(vmax, v_select(vlane < vx_setall_f32((float)k), d, vminus1));
            x += k;
            break;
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

/** The disparity steps of row v: J[x] = max(|D(v, x+1) - D(v, x)|, |D(v+1, x) - D(v, x)|), a
term outside the image 0. */
inline void stepRow(const Mat& D, int v, float* J)
{
    const int rows = D.rows, W = D.cols;
    const float* d = D.ptr<float>(v);
    const float* dn = v + 1 < rows ? D.ptr<float>(v + 1) : d; // last row: no vertical term (0)
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= W - VL - 1; x += VL)
    {
        const v_float32 c = vx_load(d + x);
        v_store(J + x, v_max(v_absdiff(vx_load(d + x + 1), c), v_absdiff(vx_load(dn + x), c)));
    }
#endif
    for (; x < W; x++)
        J[x] = std::max(x + 1 < W ? std::abs(d[x + 1] - d[x]) : 0.f, std::abs(dn[x] - d[x]));
}

//! Vertical [1 2 1] sums of one row of interleaved samples (n of them): 16-bit for 8-bit (<= 1020).
inline void verticalSums(const uchar* a, const uchar* b, const uchar* c, int n, ushort* out)
{
    int i = 0;
#if CV_SIMD
    const int VL = v_uint16::nlanes;
    for (; i <= n - VL; i += VL)
        v_store(out + i, vx_load_expand(a + i) + (vx_load_expand(b + i) << 1) + vx_load_expand(c + i));
#endif
    for (; i < n; i++)
        out[i] = (ushort)(a[i] + 2 * b[i] + c[i]);
}
inline void verticalSums(const float* a, const float* b, const float* c, int n, float* out)
{
    int i = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 two = vx_setall_f32(2.f);
    for (; i <= n - VL; i += VL)
        v_store(out + i, (vx_load(a + i) + two * vx_load(b + i)) + vx_load(c + i));
#endif
    for (; i < n; i++)
        out[i] = (a[i] + 2.f * b[i]) + c[i];
}
inline uchar binomialOut(int l, int c, int r) { return (uchar)((l + 2 * c + r + 8) >> 4); }
inline float binomialOut(float l, float c, float r) { return ((l + 2.f * c) + r) * 0.0625f; }

/* out[i] = the horizontal [1 2 1] of the vertical sums vs (neighbours at +-cn, vs padded by cn
   on each side) where mask[i] is non-zero, out[i] unchanged elsewhere; n elements. */
inline void selectBinomial(const ushort* vs, const uchar* mask, int cn, int n, uchar* out)
{
    int i = 0;
#if CV_SIMD
    const int VL = v_uint8::nlanes, VH = v_uint16::nlanes;
    const v_uint16 eight = vx_setall_u16(8);
    const v_uint8 zero = vx_setzero_u8();
    for (; i <= n - VL; i += VL)
    {
        const v_uint8 m = vx_load(mask + i);
        if (!v_check_any(v_reinterpret_as_s8(m)))
            continue;
        v_uint16 h[2];
        for (int k = 0; k < 2; k++)
        {
            const ushort* q = vs + i + k * VH;
            h[k] = (vx_load(q - cn) + (vx_load(q) << 1) + vx_load(q + cn) + eight) >> 4;
        }
        v_store(out + i, v_select(m != zero, v_pack(h[0], h[1]), vx_load(out + i)));
    }
#endif
    for (; i < n; i++)
        if (mask[i])
            out[i] = binomialOut((int)vs[i - cn], (int)vs[i], (int)vs[i + cn]);
}
inline void selectBinomial(const float* vs, const uchar* mask, int cn, int n, float* out)
{
    int i = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 two = vx_setall_f32(2.f), sixteenth = vx_setall_f32(0.0625f);
    const v_uint32 zero = vx_setzero_u32();
    for (; i <= n - VL; i += VL)
    {
        const v_uint32 m = vx_load_expand_q(mask + i) != zero;
        if (!v_check_any(v_reinterpret_as_s32(m)))
            continue;
        const v_float32 h = ((vx_load(vs + i - cn) + two * vx_load(vs + i)) + vx_load(vs + i + cn)) * sixteenth;
        v_store(out + i, v_select(v_reinterpret_as_f32(m), h, vx_load(out + i)));
    }
#endif
    for (; i < n; i++)
        if (mask[i])
            out[i] = binomialOut(vs[i - cn], vs[i], vs[i + cn]);
}

template <typename T>
void smoothBoundaryRowsT(const Mat& D, Mat& V, float gap, int y0, int y1, const T* above, const T* below)
{
    typedef typename std::conditional<std::is_same<T, uchar>::value, ushort, float>::type Sum;
    const int rows = D.rows, W = D.cols, cn = V.channels(), n = W * cn;
    // ring of the step rows y-2..y+1 (row v in slot v & 3), the column maxima cj padded by
    // 2 zeros on the left and 1 on the right, the marks of the pixels (0 / 255) and of their
    // samples (cn > 1), the vertical sums of a row padded by one replicated pixel on each side
    AutoBuffer<float> jbuf(4 * W + W + 3);
    float* ring = jbuf.data();
    float* cj = ring + 4 * W + 2;
    cj[-2] = cj[-1] = cj[W] = 0.f;
    AutoBuffer<uchar> mbuf(W + (cn > 1 ? n : 0));
    uchar* mark = mbuf.data();
    uchar* markc = cn > 1 ? mark + W : mark;
    AutoBuffer<Sum> vbuf(n + 2 * cn);
    Sum* vs = vbuf.data() + cn;
    // the row above the current one as it was before smoothing: V's row where it was not
    // changed, else a copy of it taken before the change
    AutoBuffer<T> rowCopy(n);
    const T* prev = above; // read from row y0 + 1 on, or at y0 > 0
    int next = std::max(y0 - 2, 0); // the next step row to compute
    for (int y = y0; y < y1; y++)
    {
        const int va = std::max(y - 2, 0), vb = std::min(y + 1, rows - 1);
        for (; next <= vb; next++)
            stepRow(D, next, ring + (next & 3) * W);
        int x = 0;
        const int nr = vb - va + 1; // 2..4 rows (fewer only for images under 4 rows)
        const float* J[4];
        for (int k = 0; k < 4; k++)
            J[k] = ring + ((va + std::min(k, nr - 1)) & 3) * W;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        for (; x <= W - VL; x += VL)
            v_store(cj + x, v_max(v_max(vx_load(J[0] + x), vx_load(J[1] + x)), v_max(vx_load(J[2] + x), vx_load(J[3] + x))));
#endif
        for (; x < W; x++)
            cj[x] = std::max(std::max(J[0][x], J[1][x]), std::max(J[2][x], J[3][x]));
        // the marked pixels: a step in columns x-2..x+1
        bool any = false;
        x = 0;
#if CV_SIMD
        const int VB = v_uint8::nlanes;
        const v_float32 vgap = vx_setall_f32(gap);
        v_uint8 acc = vx_setzero_u8();
        for (; x <= W - VB; x += VB)
        {
            v_uint32 m[4];
            for (int k = 0; k < 4; k++)
            {
                const float* c = cj + x + k * VL;
                m[k] = v_reinterpret_as_u32(v_max(v_max(vx_load(c - 2), vx_load(c - 1)), v_max(vx_load(c), vx_load(c + 1))) > vgap);
            }
            const v_uint8 mb = v_pack(v_pack(m[0], m[1]), v_pack(m[2], m[3]));
            v_store(mark + x, mb);
            acc = acc | mb;
        }
        any = v_check_any(v_reinterpret_as_s8(acc));
#endif
        for (; x < W; x++)
        {
            const bool m = std::max(std::max(cj[x - 2], cj[x - 1]), std::max(cj[x], cj[x + 1])) > gap;
            mark[x] = m ? 255 : 0;
            any = any || m;
        }
        T* out = V.ptr<T>(y);
        if (!any)
        {
            prev = out;
            continue;
        }
        if (cn == 3)
        {
            // the pixel marks for each of its samples
            x = 0;
#if CV_SIMD
            for (; x <= W - VB; x += VB)
            {
                const v_uint8 mb = vx_load(mark + x);
                v_store_interleave(markc + 3 * x, mb, mb, mb);
            }
#endif
            for (; x < W; x++)
                markc[3 * x] = markc[3 * x + 1] = markc[3 * x + 2] = mark[x];
        }
        else if (cn != 1)
            for (x = 0; x < W; x++)
                for (int c = 0; c < cn; c++)
                    markc[x * cn + c] = mark[x];
        // the binomial average at the marked pixels, from the vertical sums of the row
        const T* rowBelow = y + 1 >= rows ? out : (y + 1 < y1 ? V.ptr<T>(y + 1) : below);
        verticalSums(y > 0 ? prev : out, out, rowBelow, n, vs);
        for (int c = 0; c < cn; c++)
        {
            vs[c - cn] = vs[c];
            vs[n + c] = vs[n - cn + c];
        }
        if (y + 1 < y1)
        {
            std::memcpy(rowCopy.data(), out, (size_t)n * sizeof(T)); // the next row's row above
            prev = rowCopy.data();
        }
        selectBinomial(vs, markc, cn, n, out);
    }
}

} // namespace

void smoothBoundaryRows(const Mat& D, Mat& V, float gap, int y0, int y1, const uchar* above, const uchar* below)
{
    if (V.depth() == CV_8U)
        smoothBoundaryRowsT<uchar>(D, V, gap, y0, y1, above, below);
    else
        smoothBoundaryRowsT<float>(D, V, gap, y0, y1, (const float*)above, (const float*)below);
}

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
