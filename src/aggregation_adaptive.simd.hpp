// This file is part of the stereoview module.
// Adaptive support weights (AW), the CPU weights and the two passes of a band: a dispatched file
// (see cpu_path.simd.hpp), called through adaptiveSupportWeights() and adaptiveWeightsPasses()
// in aggregation_adaptive.cpp. No include guard (cpu_include_simd_declarations.hpp).
#include "aggregation.hpp"
#include "matching_cost.hpp" // fmaAsSimd()

#include <functional>

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** The CPU weights for radius r (AwWeights, created here) of an image of H rows whose rows
guideRow0 .. guideRow0 + guide.rows() - 1 are `guide`. `invGs` = 1 / gammaColor, `proximity[k]`
the proximity term |u|/gp of tap k (u = k - r). Made: the horizontal taps and factors of the
rows [a, b), the vertical taps of [a, min(b, vEnd)), the vertical factors of [c, d) (c >= a,
d <= vEnd, and the rows c - r .. d - 1 within [a, b) or outside the image); wt.row0 = a. The
guide must hold the rows [a, min(H, vEnd + r)). A whole image: 0, H, H, 0, H. Rows in parallel
when `parallel`; each weight is the same whatever the range. */
void adaptiveSupportWeights(const ImagePlanes& guide, int guideRow0, int H, int r, float invGs, const float* proximity,
                            int a, int b, int vEnd, int c, int d, bool parallel, AwWeights& wt);

/** The horizontal then the vertical pass of `count` cost planes with the same band geometry
(BandAggregation::aggregateBand()) with the weights `wt`; the planes run in groups of 8, 4, 2
and 1, so that the weights are read once per group. */
void adaptiveWeightsPasses(const AwWeights& wt, const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                           BandScratch& scratch);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

//! Pixels per block of the padded width: a multiple of every SIMD width (4, 8, 16 floats).
const int kBlock = 16;

inline int paddedWidth(int W) { return (W + kBlock - 1) / kBlock * kBlock; }

/* exp(x) for x <= 0, as Cephes' expf: x = n ln2 + g, |g| <= ln2/2, exp(g) by a degree-7
polynomial, times 2^n (relative error below 2e-7, against which a 16-bit weight is off by at
most 0.013 of its last unit); x is clamped at -87 (exp(-87) = 1.6e-38, a weight of 0). The vector
and the scalar form run the same operations (fmaAsSimd: this variant's v_fma rounding). */
const float kExpC1 = 0.693359375f, kExpC2 = -2.12194440e-4f, kLog2e = 1.44269504088896341f;
const float kExpP[6] = { 1.9875691500e-4f, 1.3981999507e-3f, 8.3334519073e-3f,
                         4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f };

inline float expNonPositive(float x)
{
    x = std::max(x, -87.f);
    const int n = cvRound(x * kLog2e);
    const float fn = (float)n;
    float g = fmaAsSimd(fn, -kExpC1, x);
    g = fmaAsSimd(fn, -kExpC2, g);
    float p = kExpP[0];
    for (int i = 1; i < 6; i++)
        p = fmaAsSimd(p, g, kExpP[i]);
    p = fmaAsSimd(p, g * g, g + 1.f);
    Cv32suf scale;
    scale.i = (n + 127) << 23;
    return p * scale.f;
}

#if CV_SIMD
inline v_float32 expNonPositive(const v_float32& x0)
{
    const v_float32 x = v_max(x0, vx_setall_f32(-87.f));
    const v_int32 n = v_round(x * vx_setall_f32(kLog2e));
    const v_float32 fn = v_cvt_f32(n);
    v_float32 g = v_fma(fn, vx_setall_f32(-kExpC1), x);
    g = v_fma(fn, vx_setall_f32(-kExpC2), g);
    v_float32 p = vx_setall_f32(kExpP[0]);
    for (int i = 1; i < 6; i++)
        p = v_fma(p, g, vx_setall_f32(kExpP[i]));
    p = v_fma(p, g * g, g + vx_setall_f32(1.f));
    return p * v_reinterpret_as_f32(v_shl<23>(n + vx_setall_s32(127)));
}
#endif

#if CV_SIMD
//! Eight (or VL) 16-bit weights as floats.
inline v_float32 loadWeights(const ushort* w) { return v_cvt_f32(v_reinterpret_as_s32(vx_load_expand(w))); }
#endif

/** Horizontal pass of one row of P planes, the weights converted once for all of them:
o[p][j] = norm[j] * (kAwOne c_p(j) + sum_{u=1..r} q_u(j) c_p(j+u) + q_u(j-u) c_p(j-u)), j < len
(a multiple of kBlock), with c_p(j) = c[p][r + j] (r zeros or out-of-image samples on each side)
and q_u(j) = q[(u-1) segH + j]. The tap addresses are arithmetic in u, so that the loop reads
nothing but weights and costs: verticalRow()'s tap lists (whose clipped, ring-wrapped taps have
no such form) cost one plane 0.60 -> 0.67 ms at Teddy here, which is why the two stay apart.
Each plane gets the same sequence of operations whatever P is. */
template <int P>
inline void horizontalRow(float* const* o, const float* norm, const float* const* c, const ushort* q, size_t segH,
                          int r, int len)
{
    const float* cc[P];
    for (int p = 0; p < P; p++)
        cc[p] = c[p] + r;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 one = vx_setall_f32((float)kAwOne);
    for (int j = 0; j < len; j += VL)
    {
        v_float32 acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = vx_load(cc[p] + j) * one;
        const ushort* qu = q + j;
        for (int u = 1; u <= r; u++, qu += segH)
        {
            const v_float32 wa = loadWeights(qu), wb = loadWeights(qu - u);
            for (int p = 0; p < P; p++)
            {
                acc[p] = v_fma(wa, vx_load(cc[p] + j + u), acc[p]);
                acc[p] = v_fma(wb, vx_load(cc[p] + j - u), acc[p]);
            }
        }
        const v_float32 nj = vx_load(norm + j);
        for (int p = 0; p < P; p++)
            v_store(o[p] + j, acc[p] * nj);
    }
#else
    for (int j = 0; j < len; j++)
    {
        float acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = cc[p][j] * (float)kAwOne;
        const ushort* qu = q + j;
        for (int u = 1; u <= r; u++, qu += segH)
        {
            const float wa = (float)qu[0], wb = (float)qu[-u];
            for (int p = 0; p < P; p++)
            {
                acc[p] += wa * cc[p][j + u];
                acc[p] += wb * cc[p][j - u];
            }
        }
        for (int p = 0; p < P; p++)
            o[p][j] = acc[p] * norm[j];
    }
#endif
}

/** Vertical pass of one row of P planes: o[p][j] = norm[j] * (kAwOne ring_p(centre)[j] +
sum_{t<nt} w[t][j] ring_p(off[t])[j]), where ring_p(off) = ring[p] + off: every plane's ring has
the same layout, so one offset per tap serves all planes. */
template <int P>
inline void verticalRow(float* const* o, const float* norm, const float* const* ring, size_t centre, int nt,
                        const ushort* const* w, const size_t* off, int len)
{
    const float* rp[P];
    for (int p = 0; p < P; p++)
        rp[p] = ring[p];
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 one = vx_setall_f32((float)kAwOne);
    for (int j = 0; j < len; j += VL)
    {
        v_float32 acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = vx_load(rp[p] + centre + j) * one;
        for (int t = 0; t < nt; t++)
        {
            const v_float32 wt = loadWeights(w[t] + j);
            const size_t ot = off[t] + j;
            for (int p = 0; p < P; p++)
                acc[p] = v_fma(wt, vx_load(rp[p] + ot), acc[p]);
        }
        const v_float32 nj = vx_load(norm + j);
        for (int p = 0; p < P; p++)
            v_store(o[p] + j, acc[p] * nj);
    }
#else
    for (int j = 0; j < len; j++)
    {
        float acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = rp[p][centre + j] * (float)kAwOne;
        for (int t = 0; t < nt; t++)
        {
            const float wt = (float)w[t][j];
            for (int p = 0; p < P; p++)
                acc[p] += wt * rp[p][off[t] + j];
        }
        for (int p = 0; p < P; p++)
            o[p][j] = acc[p] * norm[j];
    }
#endif
}

/** Asks for `bytes` bytes from `p` on in the cache ahead of use: the weights of a row are 2r
segments of one strip each, more streams than the hardware prefetchers follow. */
inline void prefetchBytes(const void* p, size_t bytes)
{
#if defined(__GNUC__)
    const char* c = (const char*)p;
    for (size_t i = 0; i < bytes; i += 64)
        __builtin_prefetch(c + i);
#else
    (void)p;
    (void)bytes;
#endif
}

/** Both passes of P planes (see adaptiveWeightsPasses()), in column strips: each strip's
horizontally aggregated rows go into a ring of K = 2r+1 rows per plane, made just before the
vertical pass needs them, so that the rows the vertical taps read stay in the L2 cache. */
template <int P>
void aggregateImpl(const AwWeights& wt, const Mat* cost, int costRow0, int y0, int y1, Mat* out,
                   BandScratch& scratch)
{
    const int W = cost[0].cols, n = cost[0].rows, r = wt.r, K = 2 * r + 1;
    const int H = wt.size.height, Wp = wt.Wp;
    CV_Assert(W == wt.size.width && costRow0 >= 0 && costRow0 <= std::max(0, y0 - r) &&
              costRow0 + n >= std::min(H, y1 + r) && costRow0 + n <= H);
    // Strip width: the P rings within ~256 KiB (at least 64 px, at most the padded width).
    const int T = std::min(Wp, std::max(64, (int)((256 << 10) / ((size_t)K * P * sizeof(float))) / kBlock * kBlock));
    // Buffer 0: the P rings, plane p's K rows from row p K (one row step for all); buffer 1: one
    // padded cost row per plane (T + 2r, zeros outside the image); buffer 2: the last strip's
    // outputs (P x T). Headers are taken after all get() calls.
    scratch.get(0, P * K, T);
    scratch.get(1, P, T + 2 * r);
    scratch.get(2, P, T);
    Mat& ringBuf = scratch.buffers[0];
    Mat& cpBuf = scratch.buffers[1];
    Mat& tailBuf = scratch.buffers[2];
    const size_t rstep = ringBuf.step1();
    float* ring[P];
    float* cp[P];
    for (int p = 0; p < P; p++)
    {
        ring[p] = ringBuf.ptr<float>(p * K);
        cp[p] = cpBuf.ptr<float>(p);
    }
    std::vector<const ushort*> w(std::max(1, 2 * r));
    std::vector<size_t> off(std::max(1, 2 * r));
    const size_t segH = (size_t)Wp + r;
    float* dst[P];

    for (int x0 = 0; x0 < Wp; x0 += T)
    {
        const int len = std::min(T, Wp - x0);
        // Horizontal pass of image row yy into its ring row. Outputs whose taps all lie inside
        // the image, [jA, jB) in blocks, read the cost rows in place; the others read a copy of
        // their part of the row padded with zeros (out-of-image taps have weight 0), so every
        // tap runs the same vector loop. Each output's operations are the same either way.
        const int jA = std::min(len, (std::max(0, r - x0) + kBlock - 1) / kBlock * kBlock);
        const int jB = std::max(jA, std::min(len, (W - r - x0) / kBlock * kBlock));
        auto horizontal = [&](int yy) {
            const float* nH = wt.nHRow(yy) + x0;
            const ushort* qH = wt.qHRow(yy) + r + x0;
            float* ringRow[P];
            const float* row[P];
            for (int p = 0; p < P; p++)
            {
                ringRow[p] = ring[p] + (size_t)(yy % K) * rstep;
                row[p] = cost[p].ptr<float>(yy - costRow0);
            }
            // outputs [j0, j1) from c[p], plane p's image columns from x0 + j0 - r on: the cost
            // row itself inside [jA, jB), else a zero-padded copy of that part of the row
            auto outputs = [&](int j0, int j1) {
                const float* c[P];
                const int lo = x0 + j0 - r, hi = x0 + j1 + r;
                const int a = std::max(0, lo), b = std::min(W, hi);
                for (int p = 0; p < P; p++)
                {
                    if (j0 >= jA && j1 <= jB)
                        c[p] = row[p] + lo;
                    else
                    {
                        float* buf = cp[p];
                        std::fill(buf, buf + (a - lo), 0.f);
                        std::copy(row[p] + a, row[p] + b, buf + (a - lo));
                        std::fill(buf + (b - lo), buf + (hi - lo), 0.f);
                        c[p] = buf;
                    }
                    dst[p] = ringRow[p] + j0;
                }
                horizontalRow<P>(dst, nH + j0, c, qH + j0, segH, r, j1 - j0);
            };
            if (jA > 0)
                outputs(0, jA);
            if (jB > jA)
                outputs(jA, jB);
            if (len > jB)
                outputs(jB, len);
        };
        int next = std::max(costRow0, y0 - r); // the next image row to aggregate horizontally
        const bool full = x0 + len <= W;
        for (int y = y0; y < y1; y++)
        {
            for (const int last = std::min(H - 1, y + r); next <= last; next++)
                horizontal(next);
            // Vertical taps clipped to the image; the ring holds rows y - r .. y + r.
            const int vmax = std::min(r, H - 1 - y), vmin = std::min(r, y);
            if (y + 1 < y1)
            {
                // The next row's weights: its own vertical taps and the next horizontal row.
                for (int v = 1; v <= std::min(r, H - 2 - y); v++)
                    prefetchBytes(wt.qVRow(y + 1) + (size_t)(v - 1) * Wp + x0, (size_t)len * 2);
                if (next < H)
                    for (int u = 1; u <= r; u++)
                        prefetchBytes(wt.qHRow(next) + (size_t)(u - 1) * segH + x0, (size_t)(len + r) * 2);
            }
            for (int p = 0; p < P; p++)
                dst[p] = full ? out[p].ptr<float>(y - y0) + x0 : tailBuf.ptr<float>(p);
            int t = 0;
            for (int v = 1; v <= r; v++)
            {
                if (v <= vmax)
                {
                    w[t] = wt.qVRow(y) + (size_t)(v - 1) * Wp + x0; // (y, y + v)
                    off[t++] = (size_t)((y + v) % K) * rstep;
                }
                if (v <= vmin)
                {
                    w[t] = wt.qVRow(y - v) + (size_t)(v - 1) * Wp + x0; // (y - v, y)
                    off[t++] = (size_t)((y - v) % K) * rstep;
                }
            }
            verticalRow<P>(dst, wt.nVRow(y) + x0, ring, (size_t)(y % K) * rstep, t, w.data(), off.data(),
                           len);
            if (!full)
                for (int p = 0; p < P; p++)
                    std::copy(dst[p], dst[p] + (W - x0), out[p].ptr<float>(y - y0) + x0);
        }
    }
}

} // namespace

void adaptiveSupportWeights(const ImagePlanes& guide, int guideRow0, int H, int r, float invGs, const float* proximity,
                            int a, int b, int vEnd, int c, int d, bool parallel, AwWeights& wt)
{
    const int W = guide.cols(), cn = guide.channels();
    const int Wp = paddedWidth(W);
    const size_t segH = (size_t)Wp + r;
    const int n = std::max(1, b - a);
    CV_Assert(0 <= a && a <= c && c <= d && d <= vEnd && b <= H && guideRow0 <= a && (a == 0 || c - r >= a) &&
              guideRow0 + guide.rows() >= std::min(H, std::max(b, std::min(b, vEnd) + r)));
    wt.r = r;
    wt.size = Size(W, H);
    wt.Wp = Wp;
    wt.row0 = a;
    wt.qH.create(n, std::max(1, (int)(r * segH)), CV_16U);
    wt.qV.create(n, std::max(1, r * Wp), CV_16U);
    wt.nH.create(n, Wp, CV_32F);
    wt.nV.create(n, Wp, CV_32F);
    auto rowsOf = [&](int y0, int y1, const std::function<void(const Range&)>& body) {
        if (parallel)
            parallel_for_(Range(y0, y1), body);
        else if (y1 > y0)
            body(Range(y0, y1));
    };

    // 1. The taps towards +x and +y of each row, and the horizontal factors (they need only
    // the row's own taps). Rows are independent: once per frame, in parallel.
    rowsOf(a, b, [&](const Range& range) {
        std::vector<int> sum(W);
        // q = round(65535 exp(-sqrt(d2)/gs - t/gp)) on [0, xb) into dst, d2 the squared colour
        // distance of guide(x, y) and guide(x + dx, yb): one pass per tap.
        auto quantisedWeights = [&](ushort* dst, int y, int yb, int dx, int t, int xb) {
            const float prox = proximity[t + r];
            const float* p[3];
            const float* pb[3];
            for (int c = 0; c < cn; c++)
            {
                p[c] = guide.planes[c].ptr<float>(y - guideRow0);
                pb[c] = guide.planes[c].ptr<float>(yb - guideRow0) + dx;
            }
            int x = 0;
#if CV_SIMD
            const int VL = v_float32::nlanes;
            const v_float32 vg = vx_setall_f32(invGs), vp = vx_setall_f32(-prox), vq = vx_setall_f32((float)kAwOne);
            for (; x <= xb - VL; x += VL)
            {
                v_float32 d2 = vx_setzero_f32();
                for (int c = 0; c < cn; c++)
                {
                    const v_float32 e = vx_load(pb[c] + x) - vx_load(p[c] + x);
                    d2 = v_fma(e, e, d2);
                }
                // -(sqrt * invGs) - prox, then the weight rounded to 16 bits
                const v_float32 arg = v_fma(vx_setzero_f32() - v_sqrt(d2), vg, vp);
                v_pack_u_store(dst + x, v_round(expNonPositive(arg) * vq));
            }
#endif
            for (; x < xb; x++) // the same operations, one pixel
            {
                float d2 = 0.f;
                for (int c = 0; c < cn; c++)
                {
                    const float e = pb[c][x] - p[c][x];
                    d2 = fmaAsSimd(e, e, d2);
                }
                const float arg = fmaAsSimd(-std::sqrt(d2), invGs, -prox);
                dst[x] = saturate_cast<ushort>(cvRound(expNonPositive(arg) * (float)kAwOne));
            }
        };
        for (int y = range.start; y < range.end; y++)
        {
            ushort* qh = wt.qH.ptr<ushort>(y - a);
            for (int u = 1; u <= r; u++)
            {
                // Segment u - 1: element r + x is the pair (x, x + u), valid for 0 <= x < W - u.
                ushort* seg = qh + (size_t)(u - 1) * segH;
                std::fill(seg, seg + segH, (ushort)0);
                if (W - u > 0)
                    quantisedWeights(seg + r, y, y, u, u, W - u);
            }
            // The horizontal factor: the centre, the taps (x, x + u) and (x - u, x), exactly in integers.
            std::fill(sum.begin(), sum.end(), kAwOne);
            for (int u = 1; u <= r; u++)
            {
                const ushort* seg = qh + (size_t)(u - 1) * segH + r;
                for (int x = 0; x < W; x++)
                    sum[x] += seg[x] + seg[x - u];
            }
            float* nh = wt.nH.ptr<float>(y - a);
            for (int x = 0; x < W; x++)
                nh[x] = 1.f / (float)sum[x];
            std::fill(nh + W, nh + Wp, 0.f); // padding pixels: no output
            if (y >= vEnd)
                continue; // no band pass reads these vertical taps
            ushort* qv = wt.qV.ptr<ushort>(y - a);
            for (int v = 1; v <= r; v++)
            {
                ushort* seg = qv + (size_t)(v - 1) * Wp;
                std::fill(seg, seg + Wp, (ushort)0);
                if (y + v < H)
                    quantisedWeights(seg, y, y + v, 0, v, W);
            }
        }
    });

    // 2. The vertical factors: row y's taps (y, y + v) and row y - v's (y - v, y).
    rowsOf(c, d, [&](const Range& range) {
        std::vector<int> sum(W);
        for (int y = range.start; y < range.end; y++)
        {
            std::fill(sum.begin(), sum.end(), kAwOne);
            for (int v = 1; v <= r; v++)
            {
                if (y + v < H)
                {
                    const ushort* seg = wt.qVRow(y) + (size_t)(v - 1) * Wp;
                    for (int x = 0; x < W; x++)
                        sum[x] += seg[x];
                }
                if (y - v >= 0)
                {
                    const ushort* seg = wt.qVRow(y - v) + (size_t)(v - 1) * Wp;
                    for (int x = 0; x < W; x++)
                        sum[x] += seg[x];
                }
            }
            float* nv = wt.nV.ptr<float>(y - a);
            for (int x = 0; x < W; x++)
                nv[x] = 1.f / (float)sum[x];
            std::fill(nv + W, nv + Wp, 0.f);
        }
    });
}

void adaptiveWeightsPasses(const AwWeights& wt, const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                           BandScratch& scratch)
{
    int p = 0;
    for (; p + 8 <= count; p += 8)
        aggregateImpl<8>(wt, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 4 <= count; p += 4)
        aggregateImpl<4>(wt, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 2 <= count; p += 2)
        aggregateImpl<2>(wt, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p < count; p++)
        aggregateImpl<1>(wt, cost + p, costRow0, y0, y1, out + p, scratch);
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
