// This file is part of the stereoview module.
// Truncated windows (TR), the CPU band: a dispatched file (see cpu_path.simd.hpp), called
// through truncatedWindowsBand() in aggregation_truncated.cpp. No include guard.
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** TruncatedWindowsAggregatorImpl::aggregateBand(): output rows [y0, y1) of the nine-window
minimum (eq. 13) into `out`, from the cost rows [costRow0, costRow0 + cost.rows); `k` the
coefficients of makeCoeffs(); the penalties in units of the cost normalised to [0, 1]. */
void truncatedWindowsBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out, BandScratch& scratch,
                          const TrCoeffs& k, double quadrantPenalty, double rectanglePenalty);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

/** Horizontal one-sided sums of N rows at once (2N independent recursive chains):
L[x] = sum_{u=0..r} q^u c[x-u] / WL(x), R[x] = sum_{u=0..r} q^u c[x+u] / WR(x). */
template <int N>
void horizontalRows(const float* const* c, float* const* L, float* const* R, int W, const TrCoeffs& k,
                    const float* invL, const float* invR)
{
    // Scalar chains: their state is kept in double at no extra cost, which bounds the
    // rounding error far below float resolution even for slow fall-offs (q close to 1).
    const double q = k.qd, nq = -k.qr1d;
    const int r = k.r;
    double sl[N], sr[N];
    for (int j = 0; j < N; j++)
        sl[j] = sr[j] = 0.0;
    // The causal chain at x and the anticausal chain at W-1-x drop their leaving tap for the
    // same x (x > r), so both run in one loop.
    const int xs = std::min(W, r + 1);
    int x = 0;
    for (; x < xs; x++)
    {
        const int xr = W - 1 - x;
        for (int j = 0; j < N; j++)
        {
            sl[j] = q * sl[j] + c[j][x];
            sr[j] = q * sr[j] + c[j][xr];
            L[j][x] = (float)sl[j] * invL[x];
            R[j][xr] = (float)sr[j] * invR[xr];
        }
    }
    for (; x < W; x++)
    {
        const int xr = W - 1 - x;
        for (int j = 0; j < N; j++)
        {
            sl[j] = q * sl[j] + (c[j][x] + nq * c[j][x - r - 1]);
            sr[j] = q * sr[j] + (c[j][xr] + nq * c[j][xr + r + 1]);
            L[j][x] = (float)sl[j] * invL[x];
            R[j][xr] = (float)sr[j] * invR[xr];
        }
    }
}

#if CV_SIMD && CV_SIMD_64F
/** Transposes a VL x VL block: d[j][i] = s[i][j] (s[i], d[j]: VL floats each). */
inline void transposeSquare(const float* const* s, float* const* d)
{
#if CV_SIMD_WIDTH == 32
    v_float32 a0 = vx_load(s[0]), a1 = vx_load(s[1]), a2 = vx_load(s[2]), a3 = vx_load(s[3]);
    v_float32 a4 = vx_load(s[4]), a5 = vx_load(s[5]), a6 = vx_load(s[6]), a7 = vx_load(s[7]);
    v_float32 t0, t1, t2, t3, u0, u1, u2, u3;
    v_transpose4x4(a0, a1, a2, a3, t0, t1, t2, t3); // per 128-bit half
    v_transpose4x4(a4, a5, a6, a7, u0, u1, u2, u3);
    v_store(d[0], v_combine_low(t0, u0));
    v_store(d[1], v_combine_low(t1, u1));
    v_store(d[2], v_combine_low(t2, u2));
    v_store(d[3], v_combine_low(t3, u3));
    v_store(d[4], v_combine_high(t0, u0));
    v_store(d[5], v_combine_high(t1, u1));
    v_store(d[6], v_combine_high(t2, u2));
    v_store(d[7], v_combine_high(t3, u3));
#elif CV_SIMD_WIDTH == 16
    v_float32 a0 = vx_load(s[0]), a1 = vx_load(s[1]), a2 = vx_load(s[2]), a3 = vx_load(s[3]), b0, b1, b2, b3;
    v_transpose4x4(a0, a1, a2, a3, b0, b1, b2, b3);
    v_store(d[0], b0);
    v_store(d[1], b1);
    v_store(d[2], b2);
    v_store(d[3], b3);
#else
    // 16 lanes (AVX-512), or any power of two: log2(VL) rounds of v_zip, r'[2i], r'[2i+1] =
    // zip(r[i], r[i + VL/2]), take rows to columns.
    const int VL = v_float32::nlanes;
    v_float32 r[v_float32::nlanes], t[v_float32::nlanes];
    for (int i = 0; i < VL; i++)
        r[i] = vx_load(s[i]);
    for (int round = 1; round < VL; round *= 2)
    {
        for (int i = 0; i < VL / 2; i++)
            v_zip(r[i], r[i + VL / 2], t[2 * i], t[2 * i + 1]);
        for (int i = 0; i < VL; i++)
            r[i] = t[i];
    }
    for (int j = 0; j < VL; j++)
        v_store(d[j], r[j]);
#endif
}
/** horizontalRows<VL> with the rows in SIMD lanes: the VL rows are transposed into
column-major buffers (tc[x*VL + j] = c[j][x]), the 2 VL chains run as double vectors (the
same arithmetic as the scalar chains: s = q*s + (c + nq*c_leaving)), and the results are
transposed back. `buf` holds 3 W VL floats. */
void horizontalRowsSimd(const float* const* c, float* const* L, float* const* R, int W, const TrCoeffs& k,
                        const float* invL, const float* invR, float* buf)
{
    const int VL = v_float32::nlanes;
    float* tc = buf;
    float* tl = buf + (size_t)W * VL;
    float* tr = buf + (size_t)2 * W * VL;
    const float* sp[v_float32::nlanes];
    float* dp[v_float32::nlanes];
    int x = 0;
    for (; x <= W - VL; x += VL)
    {
        for (int j = 0; j < VL; j++)
        {
            sp[j] = c[j] + x;
            dp[j] = tc + (size_t)(x + j) * VL;
        }
        transposeSquare(sp, dp);
    }
    for (; x < W; x++)
        for (int j = 0; j < VL; j++)
            tc[(size_t)x * VL + j] = c[j][x];

    const int r = k.r;
    const v_float64 vq = vx_setall_f64(k.qd), vnq = vx_setall_f64(-k.qr1d);
    v_float64 sl0 = vx_setzero_f64(), sl1 = vx_setzero_f64(), sr0 = vx_setzero_f64(), sr1 = vx_setzero_f64();
    const int xs = std::min(W, r + 1);
    for (x = 0; x < xs; x++)
    {
        const int xr = W - 1 - x;
        const v_float32 a = vx_load(tc + (size_t)x * VL), b = vx_load(tc + (size_t)xr * VL);
        sl0 = v_fma(vq, sl0, v_cvt_f64(a));
        sl1 = v_fma(vq, sl1, v_cvt_f64_high(a));
        sr0 = v_fma(vq, sr0, v_cvt_f64(b));
        sr1 = v_fma(vq, sr1, v_cvt_f64_high(b));
        v_store(tl + (size_t)x * VL, v_cvt_f32(sl0, sl1) * vx_setall_f32(invL[x]));
        v_store(tr + (size_t)xr * VL, v_cvt_f32(sr0, sr1) * vx_setall_f32(invR[xr]));
    }
    for (; x < W; x++)
    {
        const int xr = W - 1 - x;
        const v_float32 a = vx_load(tc + (size_t)x * VL), b = vx_load(tc + (size_t)xr * VL);
        const v_float32 ap = vx_load(tc + (size_t)(x - r - 1) * VL), bp = vx_load(tc + (size_t)(xr + r + 1) * VL);
        sl0 = v_fma(vq, sl0, v_fma(vnq, v_cvt_f64(ap), v_cvt_f64(a)));
        sl1 = v_fma(vq, sl1, v_fma(vnq, v_cvt_f64_high(ap), v_cvt_f64_high(a)));
        sr0 = v_fma(vq, sr0, v_fma(vnq, v_cvt_f64(bp), v_cvt_f64(b)));
        sr1 = v_fma(vq, sr1, v_fma(vnq, v_cvt_f64_high(bp), v_cvt_f64_high(b)));
        v_store(tl + (size_t)x * VL, v_cvt_f32(sl0, sl1) * vx_setall_f32(invL[x]));
        v_store(tr + (size_t)xr * VL, v_cvt_f32(sr0, sr1) * vx_setall_f32(invR[xr]));
    }

    for (x = 0; x <= W - VL; x += VL)
    {
        for (int j = 0; j < VL; j++)
        {
            sp[j] = tl + (size_t)(x + j) * VL;
            dp[j] = L[j] + x;
        }
        transposeSquare(sp, dp);
        for (int j = 0; j < VL; j++)
        {
            sp[j] = tr + (size_t)(x + j) * VL;
            dp[j] = R[j] + x;
        }
        transposeSquare(sp, dp);
    }
    for (; x < W; x++)
        for (int j = 0; j < VL; j++)
        {
            L[j][x] = tl[(size_t)x * VL + j];
            R[j][x] = tr[(size_t)x * VL + j];
        }
}
#endif

//! st = q*st + h - qr1*hsub (hsub may be null), for a pair of chains (left/right quadrants).
inline void verticalStep(float* stA, float* stB, const float* hA, const float* hB, const float* subA,
                         const float* subB, int W, float q, float nq)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vq = vx_setall_f32(q), vnq = vx_setall_f32(nq);
    if (subA)
        for (; x <= W - VL; x += VL)
        {
            v_store(stA + x, v_fma(vq, vx_load(stA + x), v_fma(vnq, vx_load(subA + x), vx_load(hA + x))));
            v_store(stB + x, v_fma(vq, vx_load(stB + x), v_fma(vnq, vx_load(subB + x), vx_load(hB + x))));
        }
    else
        for (; x <= W - VL; x += VL)
        {
            v_store(stA + x, v_fma(vq, vx_load(stA + x), vx_load(hA + x)));
            v_store(stB + x, v_fma(vq, vx_load(stB + x), vx_load(hB + x)));
        }
#endif
    if (subA)
        for (; x < W; x++)
        {
            stA[x] = q * stA[x] + (hA[x] + nq * subA[x]);
            stB[x] = q * stB[x] + (hB[x] + nq * subB[x]);
        }
    else
        for (; x < W; x++)
        {
            stA[x] = q * stA[x] + hA[x];
            stB[x] = q * stB[x] + hB[x];
        }
}

/** Direct one-sided sums st = sum_{v=0..nv-1} q^v h(v) of a pair of chains, where
hA[v], hB[v] are the rows v taps away (restart of the vertical recursion). */
inline void verticalDirect(float* stA, float* stB, const float* const* hA, const float* const* hB, int nv,
                           const float* qpow, int W)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= W - VL; x += VL)
    {
        v_float32 a = vx_load(hA[0] + x), b = vx_load(hB[0] + x);
        for (int v = 1; v < nv; v++)
        {
            const v_float32 w = vx_setall_f32(qpow[v]);
            a = v_fma(w, vx_load(hA[v] + x), a);
            b = v_fma(w, vx_load(hB[v] + x), b);
        }
        v_store(stA + x, a);
        v_store(stB + x, b);
    }
#endif
    for (; x < W; x++)
    {
        float a = hA[0][x], b = hB[0][x];
        for (int v = 1; v < nv; v++)
        {
            a += qpow[v] * hA[v][x];
            b += qpow[v] * hB[v][x];
        }
        stA[x] = a;
        stB[x] = b;
    }
}

} // namespace

void truncatedWindowsBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out, BandScratch& scratch,
                          const TrCoeffs& k, double quadrantPenalty, double rectanglePenalty)
{
    const int W = cost.cols, n = cost.rows, m = y1 - y0;
    const int r = k.r;
    const float q = k.q, nq = -k.qr1;
    const int i0 = y0 - costRow0, i1 = y1 - costRow0; // output rows, as rows of `cost`

    // Buffers (copied headers: later get() calls may move the vector's Mats). The scratch is
    // shared by every aggregator run on this thread, so nothing is cached in it across calls.
    Mat norm = scratch.get(6, 2, W);   // rows: 1/WL(x), 1/WR(x)
    Mat state = scratch.get(5, 4, W);  // up L, up R, down L, down R
    Mat UR = scratch.get(4, m, W), UL = scratch.get(3, m, W);
    Mat HR = scratch.get(2, n, W), HL = scratch.get(1, n, W);

    // Horizontal normalisers (W values per call, negligible against the W n work per plane).
    float* invL = norm.ptr<float>(0);
    float* invR = norm.ptr<float>(1);
    for (int x = 0; x < W; x++)
    {
        invL[x] = (float)k.invGeo[std::min(r, x)];
        invR[x] = (float)k.invGeo[std::min(r, W - 1 - x)];
    }

    // 1. Horizontal one-sided sums of every cost row, normalised in x; two rows interleaved.
    {
        int i = 0;
#if CV_SIMD && CV_SIMD_64F
        {
            const int VL = v_float32::nlanes;
            float* buf = scratch.get(8, 1, 3 * W * VL).ptr<float>();
            const float* c[v_float32::nlanes];
            float* l[v_float32::nlanes];
            float* rr[v_float32::nlanes];
            for (; i + VL <= n; i += VL)
            {
                for (int j = 0; j < VL; j++)
                {
                    c[j] = cost.ptr<float>(i + j);
                    l[j] = HL.ptr<float>(i + j);
                    rr[j] = HR.ptr<float>(i + j);
                }
                horizontalRowsSimd(c, l, rr, W, k, invL, invR, buf);
            }
        }
#endif
        for (; i + 1 < n; i += 2)
        {
            const float* c[2] = { cost.ptr<float>(i), cost.ptr<float>(i + 1) };
            float* l[2] = { HL.ptr<float>(i), HL.ptr<float>(i + 1) };
            float* rr[2] = { HR.ptr<float>(i), HR.ptr<float>(i + 1) };
            horizontalRows<2>(c, l, rr, W, k, invL, invR);
        }
        for (; i < n; i++)
        {
            const float* c[1] = { cost.ptr<float>(i) };
            float* l[1] = { HL.ptr<float>(i) };
            float* rr[1] = { HR.ptr<float>(i) };
            horizontalRows<1>(c, l, rr, W, k, invL, invR);
        }
    }

    // 2. Upward sums (v in [-r, 0]) from the first available row: UL, UR of the output rows,
    // normalised in y. The band's rows are clipped to the image, so the in-image tap count of
    // row i is min(r, i) + 1.
    float* stL = state.ptr<float>(0);
    float* stR = state.ptr<float>(1);
    std::fill(stL, stL + W, 0.f);
    std::fill(stR, stR + W, 0.f);
    AutoBuffer<const float*, 64> rowsA(r + 1), rowsB(r + 1); // on the stack for r < 64
    for (int i = 0; i < i1; i++)
    {
        const bool sub = i - r - 1 >= 0;
        if (sub && i % k.restart == 0)
        {
            for (int v = 0; v <= r; v++)
            {
                rowsA[v] = HL.ptr<float>(i - v);
                rowsB[v] = HR.ptr<float>(i - v);
            }
            verticalDirect(stL, stR, rowsA.data(), rowsB.data(), r + 1, k.qpow.data(), W);
        }
        else
            verticalStep(stL, stR, HL.ptr<float>(i), HR.ptr<float>(i), sub ? HL.ptr<float>(i - r - 1) : nullptr,
                         sub ? HR.ptr<float>(i - r - 1) : nullptr, W, q, nq);
        if (i >= i0)
        {
            const float s = (float)k.invGeo[std::min(r, i)];
            float* ul = UL.ptr<float>(i - i0);
            float* ur = UR.ptr<float>(i - i0);
            int x = 0;
#if CV_SIMD
            const int VL = v_float32::nlanes;
            const v_float32 vs = vx_setall_f32(s);
            for (; x <= W - VL; x += VL)
            {
                v_store(ul + x, vx_load(stL + x) * vs);
                v_store(ur + x, vx_load(stR + x) * vs);
            }
#endif
            for (; x < W; x++)
            {
                ul[x] = stL[x] * s;
                ur[x] = stR[x] * s;
            }
        }
    }

    // 3. Downward sums (v in [0, r]) from the last available row, and the nine-window
    // combination for the output rows.
    float* sdL = state.ptr<float>(2);
    float* sdR = state.ptr<float>(3);
    std::fill(sdL, sdL + W, 0.f);
    std::fill(sdR, sdR + W, 0.f);
    const float pa = (float)(255.0 * quadrantPenalty), pb = (float)(255.0 * rectanglePenalty);
    for (int i = n - 1; i >= i0; i--)
    {
        const bool sub = i + r + 1 <= n - 1;
        if (sub && (n - 1 - i) % k.restart == 0)
        {
            for (int v = 0; v <= r; v++)
            {
                rowsA[v] = HL.ptr<float>(i + v);
                rowsB[v] = HR.ptr<float>(i + v);
            }
            verticalDirect(sdL, sdR, rowsA.data(), rowsB.data(), r + 1, k.qpow.data(), W);
        }
        else
            verticalStep(sdL, sdR, HL.ptr<float>(i), HR.ptr<float>(i), sub ? HL.ptr<float>(i + r + 1) : nullptr,
                         sub ? HR.ptr<float>(i + r + 1) : nullptr, W, q, nq);
        if (i >= i1)
            continue;
        const float s = (float)k.invGeo[std::min(r, n - 1 - i)];
        const float* ul = UL.ptr<float>(i - i0);
        const float* ur = UR.ptr<float>(i - i0);
        float* o = out.ptr<float>(i - i0);
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 vs = vx_setall_f32(s), half = vx_setall_f32(0.5f);
        const v_float32 va = vx_setall_f32(pa), vb = vx_setall_f32(pb);
        for (; x <= W - VL; x += VL)
        {
            const v_float32 vul = vx_load(ul + x), vur = vx_load(ur + x);
            const v_float32 vbl = vx_load(sdL + x) * vs, vbr = vx_load(sdR + x) * vs;
            const v_float32 me = v_min(v_min(vul, vur), v_min(vbl, vbr));
            const v_float32 L = (vul + vbl) * half, R = (vur + vbr) * half;
            const v_float32 U = (vul + vur) * half, B = (vbl + vbr) * half;
            const v_float32 mr = v_min(v_min(L, R), v_min(U, B));
            const v_float32 F = (U + B) * half;
            v_store(o + x, v_min(v_min(me + va, mr + vb), F));
        }
#endif
        for (; x < W; x++)
        {
            const float vul = ul[x], vur = ur[x], vbl = sdL[x] * s, vbr = sdR[x] * s;
            const float me = std::min(std::min(vul, vur), std::min(vbl, vbr));
            const float L = (vul + vbl) * 0.5f, R = (vur + vbr) * 0.5f;
            const float U = (vul + vur) * 0.5f, B = (vbl + vbr) * 0.5f;
            const float mr = std::min(std::min(L, R), std::min(U, B));
            const float F = (U + B) * 0.5f;
            o[x] = std::min(std::min(me + pa, mr + pb), F);
        }
    }
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
