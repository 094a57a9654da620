// This file is part of the stereoview module.
// The box-window (SQ) plane sweep fused with cost and WTA, written in AVX2 + FMA intrinsics.
// In OpenCV's build a dispatched file (ocv_add_dispatched_file(plane_sweep_fused AVX2) in
// CMakeLists.txt): compiled for the baseline, where it is the stub below, and once more with
// OpenCV's AVX2 flags; plane_sweep.cpp picks the variant at run time (CV_CPU_DISPATCH).
// Standalone: compiled once, inside plane_sweep.cpp, with the project's CPU flags
// (STEREOVIEW_CPU_BASELINE; AVX2 by default). No include guard: OpenCV's dispatch includes it
// again for the declarations only (CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY).
#include "precomp.hpp"
#include "aggregation.hpp"
#include "disparity_selection.hpp"
#include "matching_cost.hpp"
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** The fused SQ sweep (see below); false when it does not apply (width) or this variant was
compiled without AVX2 + FMA, and the band chain runs instead. */
bool fusedBoxSweep(int R, const ImagePlanes& left, const ImagePlanes& right, double s, int S,
                   int truncation, bool subpixel, Mat& disparity);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#if defined(__AVX2__) && defined(__FMA__)

namespace {

/** A lattice row for the fused sweep: the samples a plane of tadCostRow reads, for every
lattice index m in [-P, QW + P), QW = q*W: position p = floor(m / q), fraction f = (m mod q)/q,
value row[c(p)] + f*(row[c(p+1)] - row[c(p)]) (c = clamp to the image, one fma as in
tadCostRow). `reversed` stores index QW-1-m at slot m, so that x - d runs forward in d. */
void buildLatticeRow(const float* row, int W, int q, int P, bool reversed, float* out, float* tmp)
{
    const int QW = q * W;
    // forward lattice into tmp[0 .. QW + 2P), slot j + P holds index j
    float* f = reversed ? tmp : out;
    std::fill(f, f + P, row[0]);
    if (q == 1)
        std::copy(row, row + W, f + P);
    else
    {
        float* o = f + P;
        for (int p = 0; p < W - 1; p++)
        {
            o[2 * p] = row[p];
            o[2 * p + 1] = std::fma(0.5f, row[p + 1] - row[p], row[p]);
        }
        o[2 * W - 2] = row[W - 1];
        o[2 * W - 1] = std::fma(0.5f, row[W - 1] - row[W - 1], row[W - 1]); // = row[W-1]
    }
    std::fill(f + P + QW, f + QW + 2 * P, row[W - 1]);
    if (reversed) // slot j + P holds index QW-1-j, i.e. forward slot QW-1-j+P
        for (int j = -P; j < QW + P; j++)
            out[j + P] = f[QW - 1 - j + P];
}

/** In-register transpose of 8 rows of 8 floats (r[i] = row i) into 8 columns (r[j] = column j). */
inline void transpose8(__m256 r[8])
{
    const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
    const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
    const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
    const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
    const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    const __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    const __m256 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE);
    const __m256 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    r[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
    r[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
    r[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
    r[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
    r[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
    r[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
    r[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
    r[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

inline __m256 hmin8(__m256 v)
{
    v = _mm256_min_ps(v, _mm256_permute2f128_ps(v, v, 1));
    v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0x4E));
    return _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0xB1));
}

} // namespace

/** The box-window (SQ) plane sweep fused and vectorised over disparities (16 per pass): per
band and pass, cost rows C[x][k] (k = disparity lane) are computed from lattice rows, column
sums are slid down the rows and box sums slid along x (O(1) per pixel and disparity), and the
WTA keeps a per-pixel running minimum. Every value is computed with the operations, in the
order, of the plain chain tadCostRow -> boxAggregateBand -> wtaUpdateRow, on the same bands
(bandHeight), so the disparities are bit-identical to it. Memory: the lattice rows of one
band and 2R+2 cost rows of 16 lanes per worker, independent of S.
Cost rows: at s in {0, 0.5, 1}, where every sample lies on a half-pixel lattice, read from
lattice rows built once per band; at any other s, 16 rows of tadCostRow itself (vectorised
over x) transposed into the lane layout, so that the views at s = k/9 of a multi-view display
take the fused sweep too. */
bool fusedBoxSweep(int R, const ImagePlanes& left, const ImagePlanes& right, double s, int S,
                             int truncation, bool subpixel, Mat& disparity)
{
    int q = 0, la = 0, rb = 0; // left lattice index q*x + la*d, right lattice index q*x - rb*d
    if (s == 0.0) { q = 1; la = 0; rb = 1; }
    else if (s == 1.0) { q = 1; la = 1; rb = 0; }
    else if (s == 0.5) { q = 2; la = 1; rb = 1; }
    const bool lattice = q > 0; // else: transposed tadCostRow rows
    const int H = left.rows(), W = left.cols(), cn = left.channels();
    if (W < 2 * R + 2)
        return false;
    disparity.create(H, W, CV_32F);
    constexpr int K = 16;
    const int P = K + 1, QW = q * W, LW = lattice ? QW + 2 * P : 0, RING = 2 * R + 2;
    const int bh = bandHeight(H, R), nbands = (H + bh - 1) / bh;
    const float scale = 255.f / truncation, trunc = (float)truncation;
    const float luma[3] = { kLumaB, kLumaG, kLumaR }, gray[1] = { 1.f };
    const float* g = cn == 1 ? gray : luma;
    const int B = kBoxBlock, xb = std::min(W, R), xe = std::max(xb, W - R);

    parallel_for_(Range(0, nbands), [&](const Range& range) {
        // per worker thread, reused across calls: fresh buffers cost more in page faults
        // than the work at Teddy size
        thread_local std::vector<float> tmp, lat, ringBuf, V, invX, bestC, planes;
        thread_local std::vector<float> subBelow, subAbove, subPrev; // sub-pixel state (wtaUpdateRowSubpixel)
        tmp.resize((size_t)LW);
        if (!lattice)
            planes.resize((size_t)K * W);
        ringBuf.resize((size_t)RING * W * K + 16);
        V.resize((size_t)W * K + 16);
        invX.resize(W);
        for (int x = 0; x < W; x++)
            invX[x] = 1.f / (float)(std::min(W - 1, x + R) - std::max(0, x - R) + 1);
        for (int band = range.start; band < range.end; band++)
        {
            const int y0 = band * bh, y1 = std::min(H, y0 + bh);
            const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R), nr = c1 - c0;
            // lattice rows of the band: [row][image][channel][LW]
            lat.resize((size_t)nr * 2 * cn * LW);
            for (int r = 0; r < nr && lattice; r++)
                for (int c = 0; c < cn; c++)
                {
                    buildLatticeRow(left.planes[c].ptr<float>(c0 + r), W, q, P, false, &lat[((size_t)(r * 2 + 0) * cn + c) * LW], tmp.data());
                    buildLatticeRow(right.planes[c].ptr<float>(c0 + r), W, q, P, true, &lat[((size_t)(r * 2 + 1) * cn + c) * LW], tmp.data());
                }
            bestC.assign((size_t)(y1 - y0) * W, FLT_MAX);
            if (subpixel)
            {
                subBelow.assign((size_t)(y1 - y0) * W, INFINITY);
                subAbove.assign((size_t)(y1 - y0) * W, INFINITY);
                subPrev.assign((size_t)(y1 - y0) * W, INFINITY);
            }
            for (int y = y0; y < y1; y++)
                disparity.row(y).setTo(0);

            for (int d0 = 0; d0 < S; d0 += K)
            {
                const int nvalid = std::min(K, S - d0);
                const bool partial = nvalid < K;
                __m256 inval0, inval1; // +inf in lanes d >= S
                {
                    alignas(32) float m[K];
                    for (int k = 0; k < K; k++)
                        m[k] = k < nvalid ? 0.f : INFINITY;
                    inval0 = _mm256_load_ps(m);
                    inval1 = _mm256_load_ps(m + 8);
                }
                // Cost row r into its ring slot; with `V`, also the column update
                // V = (V + C_r) - C_sub (sub may be null) while C_r is in registers.
                // The transposed form: planes[k][x] = tadCostRow(d0 + k) (0 for d >= S, masked
                // by inval0/1 in select), then out[x][k], 8 x 8 blocks in registers.
                auto costRowTransposed = [&](int r, float* Vu, const float* sub) {
                    float* out = &ringBuf[(size_t)(r % RING) * W * K];
                    for (int k = 0; k < K; k++)
                        if (k < nvalid)
                            tadCostRow(left, right, r, d0 + k, s, truncation, &planes[(size_t)k * W]);
                        else
                            std::fill(&planes[(size_t)k * W], &planes[(size_t)k * W] + W, 0.f);
                    auto column = [&](int x, int k0, __m256 c) { // store lanes k0..k0+7 of x
                        _mm256_storeu_ps(out + x * K + k0, c);
                        if (Vu)
                        {
                            __m256 v = _mm256_add_ps(_mm256_loadu_ps(Vu + x * K + k0), c);
                            if (sub)
                                v = _mm256_sub_ps(v, _mm256_loadu_ps(sub + x * K + k0));
                            _mm256_storeu_ps(Vu + x * K + k0, v);
                        }
                    };
                    int x = 0;
                    for (; x + 8 <= W; x += 8)
                        for (int k0 = 0; k0 < K; k0 += 8)
                        {
                            __m256 b[8];
                            for (int i = 0; i < 8; i++)
                                b[i] = _mm256_loadu_ps(&planes[(size_t)(k0 + i) * W + x]);
                            transpose8(b);
                            for (int i = 0; i < 8; i++)
                                column(x + i, k0, b[i]);
                        }
                    for (; x < W; x++)
                        for (int k0 = 0; k0 < K; k0 += 8)
                        {
                            alignas(32) float c[8];
                            for (int i = 0; i < 8; i++)
                                c[i] = planes[(size_t)(k0 + i) * W + x];
                            column(x, k0, _mm256_load_ps(c));
                        }
                };
                auto costRow = [&](int r, float* Vu, const float* sub) {
                    if (!lattice)
                        return costRowTransposed(r, Vu, sub);
                    float* out = &ringBuf[(size_t)(r % RING) * W * K];
                    const float* Lr[3];
                    const float* Rr[3];
                    for (int c = 0; c < cn; c++)
                    {
                        Lr[c] = &lat[((size_t)((r - c0) * 2 + 0) * cn + c) * LW + P];
                        Rr[c] = &lat[((size_t)((r - c0) * 2 + 1) * cn + c) * LW + P];
                    }
                    const __m256 vscale = _mm256_set1_ps(scale), vtrunc = _mm256_set1_ps(trunc);
                    const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
                    for (int x = 0; x < W; x++)
                    {
                        // lattice start indices of lanes k = 0..15, clamped into the padding
                        int mL = q * x + la * d0, mR = QW - 1 - q * x + rb * d0;
                        mL = std::min(std::max(mL, -P), QW);
                        mR = std::min(std::max(mR, -P), QW);
                        __m256 s0 = _mm256_setzero_ps(), s1 = _mm256_setzero_ps();
                        for (int c = 0; c < cn; c++)
                        {
                            __m256 a0, a1, b0, b1;
                            if (la) { a0 = _mm256_loadu_ps(Lr[c] + mL); a1 = _mm256_loadu_ps(Lr[c] + mL + 8); }
                            else a0 = a1 = _mm256_broadcast_ss(Lr[c] + mL);
                            if (rb) { b0 = _mm256_loadu_ps(Rr[c] + mR); b1 = _mm256_loadu_ps(Rr[c] + mR + 8); }
                            else b0 = b1 = _mm256_broadcast_ss(Rr[c] + mR);
                            const __m256 gc = _mm256_set1_ps(g[c]);
                            s0 = _mm256_fmadd_ps(gc, _mm256_and_ps(_mm256_sub_ps(a0, b0), absMask), s0);
                            s1 = _mm256_fmadd_ps(gc, _mm256_and_ps(_mm256_sub_ps(a1, b1), absMask), s1);
                        }
                        const __m256 c0v = _mm256_mul_ps(vscale, _mm256_min_ps(s0, vtrunc));
                        const __m256 c1v = _mm256_mul_ps(vscale, _mm256_min_ps(s1, vtrunc));
                        _mm256_storeu_ps(out + x * K, c0v);
                        _mm256_storeu_ps(out + x * K + 8, c1v);
                        if (Vu)
                        {
                            __m256 v0 = _mm256_add_ps(_mm256_loadu_ps(Vu + x * K), c0v);
                            __m256 v1 = _mm256_add_ps(_mm256_loadu_ps(Vu + x * K + 8), c1v);
                            if (sub)
                            {
                                v0 = _mm256_sub_ps(v0, _mm256_loadu_ps(sub + x * K));
                                v1 = _mm256_sub_ps(v1, _mm256_loadu_ps(sub + x * K + 8));
                            }
                            _mm256_storeu_ps(Vu + x * K, v0);
                            _mm256_storeu_ps(Vu + x * K + 8, v1);
                        }
                    }
                };
                auto slot = [&](int r) { return &ringBuf[(size_t)(r % RING) * W * K]; };
                int next = c0, top = -1, bottom = -1;
                float* Vp = V.data();
                for (int y = y0; y < y1; y++)
                {
                    const int a = std::max(c0, y - R), b = std::min(c1 - 1, y + R);
                    const int n = W * K;
                    const bool restart = top < 0 || (y - y0) % 64 == 0;
                    if (!restart && b > bottom && next == b)
                    {
                        // the usual step: one new row, fused with the column update
                        costRow(next++, Vp, a > top ? slot(top) : nullptr);
                    }
                    else if (restart)
                    {
                        for (; next <= b; next++)
                            costRow(next, nullptr, nullptr);
                        const float* r0 = slot(a);
                        std::copy(r0, r0 + n, Vp);
                        for (int yy = a + 1; yy <= b; yy++)
                        {
                            const float* rr = slot(yy);
                            for (int i = 0; i < n; i += 8)
                                _mm256_storeu_ps(Vp + i, _mm256_add_ps(_mm256_loadu_ps(Vp + i), _mm256_loadu_ps(rr + i)));
                        }
                    }
                    else
                    {
                        for (; next <= b; next++)
                            costRow(next, nullptr, nullptr);
                        const float* ad = b > bottom ? slot(b) : nullptr;
                        const float* sb = a > top ? slot(top) : nullptr;
                        if (ad && sb)
                            for (int i = 0; i < n; i += 8)
                                _mm256_storeu_ps(Vp + i, _mm256_sub_ps(_mm256_add_ps(_mm256_loadu_ps(Vp + i), _mm256_loadu_ps(ad + i)), _mm256_loadu_ps(sb + i)));
                        else if (ad)
                            for (int i = 0; i < n; i += 8)
                                _mm256_storeu_ps(Vp + i, _mm256_add_ps(_mm256_loadu_ps(Vp + i), _mm256_loadu_ps(ad + i)));
                        else if (sb)
                            for (int i = 0; i < n; i += 8)
                                _mm256_storeu_ps(Vp + i, _mm256_sub_ps(_mm256_loadu_ps(Vp + i), _mm256_loadu_ps(sb + i)));
                    }
                    top = a;
                    bottom = b;

                    const __m256 vcy = _mm256_set1_ps(1.f / (float)(b - a + 1));
                    float* bc = &bestC[(size_t)(y - y0) * W];
                    float* bd = disparity.ptr<float>(y);
                    auto select = [&](int x, __m256 h0, __m256 h1) {
                        const __m256 ix = _mm256_broadcast_ss(&invX[x]);
                        __m256 o0 = _mm256_mul_ps(_mm256_mul_ps(h0, ix), vcy);
                        __m256 o1 = _mm256_mul_ps(_mm256_mul_ps(h1, ix), vcy);
                        if (partial)
                        {
                            o0 = _mm256_add_ps(o0, inval0);
                            o1 = _mm256_add_ps(o1, inval1);
                        }
                        const __m256 m = hmin8(_mm256_min_ps(o0, o1));
                        const float mv = _mm256_cvtss_f32(m);
                        // branch-free: which lane wins is unpredictable
                        const unsigned mask = (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(o0, m, _CMP_EQ_OQ)) |
                                              ((unsigned)_mm256_movemask_ps(_mm256_cmp_ps(o1, m, _CMP_EQ_OQ)) << 8);
                        const int k = __builtin_ctz(mask | 0x10000u);
                        const float dv = (float)(d0 + k);
                        const bool better = mv < bc[x];
                        if (subpixel)
                        {
                            // as wtaUpdateRowSubpixel() plane by plane: the costs beside the winner
                            alignas(32) float lane[K];
                            _mm256_store_ps(lane, o0);
                            _mm256_store_ps(lane + 8, o1);
                            const size_t i = (size_t)(y - y0) * W + x;
                            if (bd[x] == (float)(d0 - 1))
                                subAbove[i] = lane[0];
                            if (better)
                            {
                                subBelow[i] = k > 0 ? lane[k - 1] : subPrev[i];
                                subAbove[i] = k + 1 < K ? lane[k + 1] : INFINITY;
                            }
                            subPrev[i] = lane[K - 1];
                        }
                        bc[x] = better ? mv : bc[x];
                        bd[x] = better ? dv : bd[x];
                    };
                    auto clipped = [&](int x) {
                        const int ka = std::max(0, x - R), kb = std::min(W - 1, x + R);
                        __m256 h0 = _mm256_setzero_ps(), h1 = _mm256_setzero_ps();
                        for (int k = ka; k <= kb; k++)
                        {
                            h0 = _mm256_add_ps(h0, _mm256_loadu_ps(Vp + k * K));
                            h1 = _mm256_add_ps(h1, _mm256_loadu_ps(Vp + k * K + 8));
                        }
                        select(x, h0, h1);
                    };
                    for (int x = 0; x < xb; x++)
                        clipped(x);
                    for (int x = xb; x < xe;)
                    {
                        const int stop = std::min(xe, x + B);
                        __m256 h0 = _mm256_setzero_ps(), h1 = _mm256_setzero_ps();
                        for (int k = -R; k <= R; k++)
                        {
                            h0 = _mm256_add_ps(h0, _mm256_loadu_ps(Vp + (x + k) * K));
                            h1 = _mm256_add_ps(h1, _mm256_loadu_ps(Vp + (x + k) * K + 8));
                        }
                        select(x, h0, h1);
                        for (x++; x < stop; x++)
                        {
                            const float* pa = Vp + (x + R) * K;
                            const float* ps = Vp + (x - R - 1) * K;
                            h0 = _mm256_add_ps(h0, _mm256_sub_ps(_mm256_loadu_ps(pa), _mm256_loadu_ps(ps)));
                            h1 = _mm256_add_ps(h1, _mm256_sub_ps(_mm256_loadu_ps(pa + 8), _mm256_loadu_ps(ps + 8)));
                            select(x, h0, h1);
                        }
                    }
                    for (int x = xe; x < W; x++)
                        clipped(x);
                }
            }
            if (subpixel)
                for (int y = y0; y < y1; y++)
                {
                    const size_t i = (size_t)(y - y0) * W;
                    subpixelFitRow(disparity.ptr<float>(y), &bestC[i], &subBelow[i], &subAbove[i], W);
                }
        }
    });
    return true;
}
#else
bool fusedBoxSweep(int, const ImagePlanes&, const ImagePlanes&, double, int, int, bool, Mat&)
{
    return false;
}
#endif
#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
