// This file is part of the stereoview module.
// The box-window (SQ) plane sweep fused with cost and WTA, in universal intrinsics: a
// dispatched file (see cpu_path.simd.hpp), compiled for the baseline (SSE4.2 / NEON: 4 lanes a
// vector), AVX2 (8) and AVX-512 (16); plane_sweep.cpp picks the variant at run time
// (CV_CPU_DISPATCH). No include guard: the dispatch includes it again for the declarations
// only (CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY).
#include "precomp.hpp"
#include "aggregation.hpp"
#include "disparity_selection.hpp"
#include "matching_cost.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** The fused SQ sweep (see below); false when it does not apply (width) or this variant has
no universal intrinsics, and the band chain runs instead. */
bool fusedBoxSweep(int R, const Mat& leftImage, const Mat& rightImage, int pad, double s, int S,
                   const CostSettings& cost, bool subpixel, Mat& disparity);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#if CV_SIMD && (CV_SIMD_WIDTH == 16 || CV_SIMD_WIDTH == 32 || CV_SIMD_WIDTH == 64)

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
            o[2 * p + 1] = fmaAsSimd(0.5f, row[p + 1] - row[p], row[p]);
        }
        o[2 * W - 2] = row[W - 1];
        o[2 * W - 1] = fmaAsSimd(0.5f, row[W - 1] - row[W - 1], row[W - 1]); // = row[W-1]
    }
    std::fill(f + P + QW, f + QW + 2 * P, row[W - 1]);
    if (reversed) // slot j + P holds index QW-1-j, i.e. forward slot QW-1-j+P
        for (int j = -P; j < QW + P; j++)
            out[j + P] = f[QW - 1 - j + P];
}

//! Lanes of a vector, and vectors of the K = 16 disparity lanes of a pass.
constexpr int NL = CV_SIMD_WIDTH / 4, NV = 16 / NL;

/** In-register transpose of NL rows of NL floats (r[i] = row i) into NL columns (r[j] =
column j): log2(NL) rounds of v_zip, r'[2i], r'[2i+1] = zip(r[i], r[i + NL/2]). */
//! The K = 16 lanes of one pixel: NV vectors.
struct Lanes
{
    v_float32 v[NV];
    static Lanes load(const float* p) { Lanes r; for (int i = 0; i < NV; i++) r.v[i] = vx_load(p + i * NL); return r; }
    static Lanes all(float a) { Lanes r; for (int i = 0; i < NV; i++) r.v[i] = vx_setall_f32(a); return r; }
    static Lanes zero() { return all(0.f); }
    void store(float* p) const { for (int i = 0; i < NV; i++) v_store(p + i * NL, v[i]); }
    Lanes operator+(const Lanes& b) const { Lanes r; for (int i = 0; i < NV; i++) r.v[i] = v[i] + b.v[i]; return r; }
    Lanes operator-(const Lanes& b) const { Lanes r; for (int i = 0; i < NV; i++) r.v[i] = v[i] - b.v[i]; return r; }
};

inline void transposeBlock(v_float32 r[NL])
{
    for (int round = 1; round < NL; round *= 2)
    {
        v_float32 t[NL];
        for (int i = 0; i < NL / 2; i++)
            v_zip(r[i], r[i + NL / 2], t[2 * i], t[2 * i + 1]);
        for (int i = 0; i < NL; i++)
            r[i] = t[i];
    }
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
bool fusedBoxSweep(int R, const Mat& leftImage, const Mat& rightImage, int pad, double s, int S,
                   const CostSettings& costSettings, bool subpixel, Mat& disparity)
{
    const int truncation = costSettings.truncation;
    // The derivative term (CostSettings): the TAD of the band's luma derivative rows, blended in
    // as derivativeCostRow() does, cost += w (TAD' - cost), on the lattice or per transposed row.
    const bool derivative = costSettings.derivativeWeight > 0.f;
    const float dw = costSettings.derivativeWeight;
    const int dt = costSettings.derivativeTruncation;
    int q = 0, la = 0, rb = 0; // left lattice index q*x + la*d, right lattice index q*x - rb*d
    if (s == 0.0) { q = 1; la = 0; rb = 1; }
    else if (s == 1.0) { q = 1; la = 1; rb = 0; }
    else if (s == 0.5) { q = 2; la = 1; rb = 1; }
    const bool lattice = q > 0; // else: transposed tadCostRow rows
    const int H = leftImage.rows, W = leftImage.cols, cn = leftImage.channels();
    if (W < 2 * R + 2)
        return false;
    disparity.create(H, W, CV_32F);
    constexpr int K = 16;
    const int P = K + 1, QW = q * W, LW = lattice ? QW + 2 * P : 0, RING = 2 * R + 2;
    const int bh = bandHeight(H, R), nbands = (H + bh - 1) / bh;
    const float scale = 255.f / truncation, trunc = (float)truncation;
    const float scaleD = 255.f / dt, truncD = (float)dt;
    const float luma[3] = { kLumaB, kLumaG, kLumaR }, gray[1] = { 1.f };
    const float* g = cn == 1 ? gray : luma;
    const int B = kBoxBlock, xb = std::min(W, R), xe = std::max(xb, W - R);

    parallel_for_(Range(0, nbands), [&](const Range& range) {
        // per worker thread, reused across calls: fresh buffers cost more in page faults
        // than the work at Teddy size
        thread_local std::vector<float> tmp, lat, ringBuf, V, invX, bestC, planes;
        thread_local std::vector<float> subBelow, subAbove, subPrev; // sub-pixel state (wtaUpdateRowSubpixel)
        thread_local std::vector<float> latD;  // the derivative's lattice rows: [row][image][LW]
        thread_local ImagePlanes dl, dr;       // the band's derivative rows (lumaDerivativeRows)
        thread_local ImagePlanes left, right;  // the band's rows of the images (row c0 at 0)
        tmp.resize((size_t)LW);
        if (!lattice)
            planes.resize((size_t)K * W);
        ringBuf.resize((size_t)RING * W * K + 16);
        V.resize((size_t)W * K + 16);
        invX.resize(W);
        clippedWindowCounts(W, R, invX.data());
        for (int band = range.start; band < range.end; band++)
        {
            const int y0 = band * bh, y1 = std::min(H, y0 + bh);
            const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R), nr = c1 - c0;
            pairRowPlanes(leftImage, rightImage, c0, c1, pad, derivative, left, right, dl, dr);
            // lattice rows of the band: [row][image][channel][LW]
            lat.resize((size_t)nr * 2 * cn * LW);
            for (int r = 0; r < nr && lattice; r++)
                for (int c = 0; c < cn; c++)
                {
                    buildLatticeRow(left.planes[c].ptr<float>(r), W, q, P, false, &lat[((size_t)(r * 2 + 0) * cn + c) * LW], tmp.data());
                    buildLatticeRow(right.planes[c].ptr<float>(r), W, q, P, true, &lat[((size_t)(r * 2 + 1) * cn + c) * LW], tmp.data());
                }
            if (derivative)
            {
                latD.resize((size_t)nr * 2 * LW);
                for (int r = 0; r < nr && lattice; r++)
                {
                    buildLatticeRow(dl.planes[0].ptr<float>(r), W, q, P, false, &latD[(size_t)(r * 2 + 0) * LW], tmp.data());
                    buildLatticeRow(dr.planes[0].ptr<float>(r), W, q, P, true, &latD[(size_t)(r * 2 + 1) * LW], tmp.data());
                }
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
                Lanes inval; // +inf in lanes d >= S
                {
                    float m[K];
                    for (int k = 0; k < K; k++)
                        m[k] = k < nvalid ? 0.f : INFINITY;
                    inval = Lanes::load(m);
                }
                // Cost row r into its ring slot; with `V`, also the column update
                // V = (V + C_r) - C_sub (sub may be null) while C_r is in registers.
                // The transposed form: planes[k][x] = tadCostRow(d0 + k) (0 for d >= S, masked
                // by `inval` in select), then out[x][k], NL x NL blocks in registers.
                auto costRowTransposed = [&](int r, float* Vu, const float* sub) {
                    float* out = &ringBuf[(size_t)(r % RING) * W * K];
                    for (int k = 0; k < K; k++)
                        if (k < nvalid)
                        {
                            tadCostRow(left, right, r - c0, d0 + k, s, truncation, &planes[(size_t)k * W]);
                            if (derivative)
                                derivativeCostRow(dl, dr, r - c0, d0 + k, s, dw, dt, &planes[(size_t)k * W]);
                        }
                        else
                            std::fill(&planes[(size_t)k * W], &planes[(size_t)k * W] + W, 0.f);
                    auto column = [&](int x, int k0, const v_float32& c) { // lanes k0..k0+NL-1 of x
                        v_store(out + x * K + k0, c);
                        if (Vu)
                        {
                            v_float32 v = vx_load(Vu + x * K + k0) + c;
                            if (sub)
                                v = v - vx_load(sub + x * K + k0);
                            v_store(Vu + x * K + k0, v);
                        }
                    };
                    int x = 0;
                    for (; x + NL <= W; x += NL)
                        for (int k0 = 0; k0 < K; k0 += NL)
                        {
                            v_float32 b[NL];
                            for (int i = 0; i < NL; i++)
                                b[i] = vx_load(&planes[(size_t)(k0 + i) * W + x]);
                            transposeBlock(b);
                            for (int i = 0; i < NL; i++)
                                column(x + i, k0, b[i]);
                        }
                    for (; x < W; x++)
                        for (int k0 = 0; k0 < K; k0 += NL)
                        {
                            float c[NL];
                            for (int i = 0; i < NL; i++)
                                c[i] = planes[(size_t)(k0 + i) * W + x];
                            column(x, k0, vx_load(c));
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
                    const v_float32 vscale = vx_setall_f32(scale), vtrunc = vx_setall_f32(trunc);
                    const v_float32 vscaleD = vx_setall_f32(scaleD), vtruncD = vx_setall_f32(truncD), vw = vx_setall_f32(dw);
                    const float* LrD = derivative ? &latD[(size_t)((r - c0) * 2 + 0) * LW + P] : nullptr;
                    const float* RrD = derivative ? &latD[(size_t)((r - c0) * 2 + 1) * LW + P] : nullptr;
                    for (int x = 0; x < W; x++)
                    {
                        // lattice start indices of lanes k = 0..15, clamped into the padding
                        int mL = q * x + la * d0, mR = QW - 1 - q * x + rb * d0;
                        mL = std::min(std::max(mL, -P), QW);
                        mR = std::min(std::max(mR, -P), QW);
                        Lanes sum = Lanes::zero();
                        for (int c = 0; c < cn; c++)
                        {
                            const Lanes a = la ? Lanes::load(Lr[c] + mL) : Lanes::all(Lr[c][mL]);
                            const Lanes b = rb ? Lanes::load(Rr[c] + mR) : Lanes::all(Rr[c][mR]);
                            const v_float32 gc = vx_setall_f32(g[c]);
                            for (int i = 0; i < NV; i++) // as tadCostRow: fma(g, |a - b|, sum)
                                sum.v[i] = v_fma(gc, v_absdiff(a.v[i], b.v[i]), sum.v[i]);
                        }
                        Lanes cost;
                        for (int i = 0; i < NV; i++)
                            cost.v[i] = vscale * v_min(sum.v[i], vtrunc);
                        if (derivative)
                        {
                            // as derivativeCostRow(): tadCostRow() of the grey derivative planes
                            // (weight 1: fma(1, |a - b|, 0) = |a - b|), then one fma
                            const Lanes a = la ? Lanes::load(LrD + mL) : Lanes::all(LrD[mL]);
                            const Lanes b = rb ? Lanes::load(RrD + mR) : Lanes::all(RrD[mR]);
                            for (int i = 0; i < NV; i++)
                            {
                                const v_float32 cd = vscaleD * v_min(v_absdiff(a.v[i], b.v[i]), vtruncD);
                                cost.v[i] = v_fma(vw, cd - cost.v[i], cost.v[i]);
                            }
                        }
                        cost.store(out + x * K);
                        if (Vu)
                        {
                            Lanes v = Lanes::load(Vu + x * K) + cost;
                            if (sub)
                                v = v - Lanes::load(sub + x * K);
                            v.store(Vu + x * K);
                        }
                    }
                };
                auto slot = [&](int r) { return &ringBuf[(size_t)(r % RING) * W * K]; };
                int next = c0, top = -1, bottom = -1;
                float* Vp = V.data();
                for (int y = y0; y < y1; y++)
                {
                    const int a = std::max(c0, y - R), b = std::min(c1 - 1, y + R);
                    const int n = W * K; // a multiple of K, so of NL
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
                            for (int i = 0; i < n; i += NL)
                                v_store(Vp + i, vx_load(Vp + i) + vx_load(rr + i));
                        }
                    }
                    else
                    {
                        for (; next <= b; next++)
                            costRow(next, nullptr, nullptr);
                        const float* ad = b > bottom ? slot(b) : nullptr;
                        const float* sb = a > top ? slot(top) : nullptr;
                        if (ad && sb)
                            for (int i = 0; i < n; i += NL)
                                v_store(Vp + i, (vx_load(Vp + i) + vx_load(ad + i)) - vx_load(sb + i));
                        else if (ad)
                            for (int i = 0; i < n; i += NL)
                                v_store(Vp + i, vx_load(Vp + i) + vx_load(ad + i));
                        else if (sb)
                            for (int i = 0; i < n; i += NL)
                                v_store(Vp + i, vx_load(Vp + i) - vx_load(sb + i));
                    }
                    top = a;
                    bottom = b;

                    const v_float32 vcy = vx_setall_f32(1.f / (float)(b - a + 1));
                    float* bc = &bestC[(size_t)(y - y0) * W];
                    float* bd = disparity.ptr<float>(y);
                    auto select = [&](int x, const Lanes& h) {
                        const v_float32 ix = vx_setall_f32(invX[x]);
                        Lanes o;
                        for (int i = 0; i < NV; i++)
                            o.v[i] = (h.v[i] * ix) * vcy;
                        if (partial)
                            o = o + inval;
                        v_float32 mn = o.v[0];
                        for (int i = 1; i < NV; i++)
                            mn = v_min(mn, o.v[i]);
                        const float mv = v_reduce_min(mn);
                        // branch-free: which lane wins is unpredictable
                        const v_float32 vm = vx_setall_f32(mv);
                        unsigned mask = 0;
                        for (int i = 0; i < NV; i++)
                            mask |= (unsigned)v_signmask(o.v[i] == vm) << (i * NL);
                        const int k = __builtin_ctz(mask | 0x10000u);
                        const float dv = (float)(d0 + k);
                        const bool better = mv < bc[x];
                        if (subpixel)
                        {
                            // as wtaUpdateRowSubpixel() plane by plane: the costs beside the winner
                            float lane[K];
                            o.store(lane);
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
                        Lanes h = Lanes::zero();
                        for (int k = ka; k <= kb; k++)
                            h = h + Lanes::load(Vp + k * K);
                        select(x, h);
                    };
                    for (int x = 0; x < xb; x++)
                        clipped(x);
                    for (int x = xb; x < xe;)
                    {
                        const int stop = std::min(xe, x + B);
                        Lanes h = Lanes::zero();
                        for (int k = -R; k <= R; k++)
                            h = h + Lanes::load(Vp + (x + k) * K);
                        select(x, h);
                        for (x++; x < stop; x++)
                        {
                            h = h + (Lanes::load(Vp + (x + R) * K) - Lanes::load(Vp + (x - R - 1) * K));
                            select(x, h);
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
bool fusedBoxSweep(int, const Mat&, const Mat&, int, double, int, const CostSettings&, bool, Mat&)
{
    return false;
}
#endif
#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
