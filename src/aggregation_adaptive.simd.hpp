// This file is part of the stereoview module.
// Adaptive support weights (AW), the CPU weights and the two passes of a band: a dispatched file
// (see cpu_path.simd.hpp), called through adaptiveSupportWeights() and adaptiveWeightsPasses()
// in aggregation_adaptive.cpp. No include guard (cpu_include_simd_declarations.hpp).
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** The normalised CPU weights of `guide` for radius r, blocked as
AdaptiveWeightsAggregatorImpl::wH_ describes: `wH`, `wV` are created here (H x Wp*K floats, Wp =
W rounded up to kBlock, K = 2r+1). `invGs` = 1 / gammaColor, `proximity[k]` the proximity term
|u|/gp of tap k (u = k - r). Rows in parallel. */
void adaptiveSupportWeights(const ImagePlanes& guide, int r, float invGs, const float* proximity, Mat& wH, Mat& wV);

/** The horizontal then the vertical pass of `count` cost planes with the same band geometry
(BandAggregation::aggregateBand()), with the weights `wH`, `wV` of radius r of a guide of
`guideSize`; the planes run in groups of 8, 4, 2 and 1, so that the weights are read once per
group. */
void adaptiveWeightsPasses(const Mat& wH, const Mat& wV, Size guideSize, int r, const Mat* cost, int count,
                           int costRow0, int y0, int y1, Mat* out, BandScratch& scratch);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

//! Pixels per weight block: a multiple of every SIMD width (4, 8, 16 floats).
const int kBlock = 16;

inline int paddedWidth(int W) { return (W + kBlock - 1) / kBlock * kBlock; }

/** One block of kBlock outputs of P planes at once (the weights are loaded once for all):
o[p][j] = sum_{k<nk} w[k*kBlock + j] * src_p[k][j] with src_p[k] = base[p] + k*stride[p].
`w` is the block's first used tap, sequential in memory. Each plane gets the same sequence
of operations whatever P is. */
template <int P>
inline void weightedBlocks(float* const* o, const float* w, const float* const* base, const size_t* stride, int nk)
{
#if CV_SIMD
    // One vector of the block at a time, so that P accumulators (P <= 8) and the weight stay
    // in registers; the block's weights (2 KB at r = 16) are re-read from L1 for each vector.
    const int VL = v_float32::nlanes, NV = kBlock / v_float32::nlanes;
    for (int j = 0; j < NV; j++)
    {
        v_float32 acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = vx_setzero_f32();
        const float* wj = w + j * VL;
        for (int k = 0; k < nk; k++, wj += kBlock)
        {
            const v_float32 wk = vx_load(wj);
            for (int p = 0; p < P; p++)
                acc[p] = v_fma(wk, vx_load(base[p] + k * stride[p] + j * VL), acc[p]);
        }
        for (int p = 0; p < P; p++)
            v_store(o[p] + j * VL, acc[p]);
    }
#else
    for (int p = 0; p < P; p++)
    {
        float acc[kBlock] = {};
        const float* wp = w;
        for (int k = 0; k < nk; k++, wp += kBlock)
            for (int j = 0; j < kBlock; j++)
                acc[j] += wp[j] * base[p][k * stride[p] + j];
        for (int j = 0; j < kBlock; j++)
            o[p][j] = acc[j];
    }
#endif
}

//! Both passes of P planes (see adaptiveWeightsPasses()).
template <int P>
void aggregateImpl(const Mat& wH, const Mat& wV, Size guideSize, int r, const Mat* cost, int costRow0, int y0,
                   int y1, Mat* out, BandScratch& scratch)
{
    const int W = cost[0].cols, n = cost[0].rows, K = 2 * r + 1;
    const int H = guideSize.height, Wp = paddedWidth(W), nb = Wp / kBlock;
    CV_Assert(W == guideSize.width && costRow0 >= 0 && costRow0 + n <= H);
    // Per plane p: horizontally aggregated rows (padded width) in buffer 2p, one cost row
    // with r zeros on each side in buffer 2p+1. Headers are copied after all get() calls.
    for (int p = 0; p < P; p++)
    {
        scratch.get(2 * p, n, Wp);
        scratch.get(2 * p + 1, 1, Wp + 2 * r);
    }
    Mat hagg[P];
    float* cpad[P];
    const float* base[P];
    float* o[P];
    for (int p = 0; p < P; p++)
    {
        hagg[p] = scratch.buffers[2 * p];
        cpad[p] = scratch.buffers[2 * p + 1].ptr<float>();
    }
    size_t hstep[P], one[P];
    for (int p = 0; p < P; p++)
    {
        hstep[p] = hagg[p].step1();
        one[p] = 1;
    }

    // 1. Horizontal pass over every cost row of the band. The zero padding stands for the
    // out-of-image taps (their weights are 0), so every block runs the same SIMD loop.
    for (int p = 0; p < P; p++)
        std::fill(cpad[p], cpad[p] + Wp + 2 * r, 0.f);
    for (int i = 0; i < n; i++)
    {
        const int y = costRow0 + i;
        for (int p = 0; p < P; p++)
            std::copy(cost[p].ptr<float>(i), cost[p].ptr<float>(i) + W, cpad[p] + r);
        const float* w = wH.ptr<float>(y);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            for (int p = 0; p < P; p++)
            {
                base[p] = cpad[p] + x; // tap k reads cost(x + k - r)
                o[p] = hagg[p].template ptr<float>(i) + x;
            }
            weightedBlocks<P>(o, w + (size_t)xb * K * kBlock, base, one, K);
        }
    }

    // 2. Vertical pass on the horizontally aggregated rows, taps clipped to the image (the
    // band holds every in-image row of the window).
    float tail[P][kBlock];
    for (int y = y0; y < y1; y++)
    {
        const int ka = std::max(0, r - y), kb = std::min(K, H - y + r);
        const float* w = wV.ptr<float>(y);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            const bool full = x + kBlock <= W;
            for (int p = 0; p < P; p++)
            {
                base[p] = hagg[p].template ptr<float>(y + ka - r - costRow0) + x;
                o[p] = full ? out[p].ptr<float>(y - y0) + x : tail[p];
            }
            weightedBlocks<P>(o, w + ((size_t)xb * K + ka) * kBlock, base, hstep, kb - ka);
            if (!full)
                for (int p = 0; p < P; p++)
                    std::copy(tail[p], tail[p] + (W - x), out[p].ptr<float>(y - y0) + x);
        }
    }
}

} // namespace

void adaptiveSupportWeights(const ImagePlanes& guide, int r, float invGs, const float* proximity, Mat& wH, Mat& wV)
{
    const int H = guide.rows(), W = guide.cols(), cn = guide.channels(), K = 2 * r + 1;
    const int Wp = paddedWidth(W), nb = Wp / kBlock;
    wH.create(H, Wp * K, CV_32F);
    wV.create(H, Wp * K, CV_32F);

    // Rows are independent: once per frame, in parallel (never inside aggregateBand()).
    parallel_for_(Range(0, H), [&](const Range& range) {
        // Per-thread buffers: the K tap rows of one image row, unblocked.
        // Tap rows padded to Wp columns; the padding is zero from here on (weightRow writes [0, W)).
        const int Wpad = paddedWidth(W);
        Mat taps(K, Wpad, CV_32F, Scalar(0));
        std::vector<float> d2(W), sum(Wpad), arg(W);
        // Colour distance of guide(x, y) to guide(x + dx, yb) for x in [xa, xb), into d2.
        auto distance = [&](int y, int yb, int dx, int xa, int xb) {
            std::fill(d2.begin() + xa, d2.begin() + xb, 0.f);
            for (int c = 0; c < cn; c++)
            {
                const float* p = guide.planes[c].ptr<float>(y);
                const float* pb = guide.planes[c].ptr<float>(yb);
                for (int x = xa; x < xb; x++)
                {
                    const float e = pb[x + dx] - p[x];
                    d2[x] += e * e;
                }
            }
        };
        // Unnormalised weight row: exp(-sqrt(d2)/gs - |t|/gp) on [xa, xb), 0 elsewhere.
        auto weightRow = [&](float* w, int t, int xa, int xb) {
            const float prox = proximity[t + r];
            std::fill(w, w + W, 0.f);
            if (xa >= xb)
                return;
            int x = xa;
#if CV_SIMD
            {
                const int VL = v_float32::nlanes;
                const v_float32 vg = vx_setall_f32(invGs), vp = vx_setall_f32(-prox);
                // -(sqrt * invGs) - prox: v_fma rounds once where the variant has fused
                // multiply-add (AVX2, AVX-512), as the compiler's contraction of the scalar line.
                for (; x <= xb - VL; x += VL)
                    v_store(arg.data() + x, v_fma(vx_setzero_f32() - v_sqrt(vx_load(d2.data() + x)), vg, vp));
            }
#endif
            for (; x < xb; x++)
                arg[x] = -std::sqrt(d2[x]) * invGs - prox;
            Mat in(1, xb - xa, CV_32F, arg.data() + xa), o(1, xb - xa, CV_32F, w + xa);
            exp(in, o);
        };
        // Divides the tap rows by their sum and stores them blocked into row y of `dst`.
        auto normaliseAndStore = [&](Mat& dst, int y) {
            std::fill(sum.begin(), sum.end(), 0.f);
            for (int k = 0; k < K; k++)
            {
                const float* p = taps.ptr<float>(k);
                for (int x = 0; x < W; x++)
                    sum[x] += p[x];
            }
            // The centre tap has weight exp(0) = 1, so the sum is >= 1, never zero.
            for (int x = 0; x < W; x++)
                sum[x] = 1.f / sum[x];
            // Padding pixels x >= W: factor 0 (the tap rows are zero there too).
            std::fill(sum.begin() + W, sum.end(), 0.f);
            float* o = dst.ptr<float>(y);
            for (int xb = 0; xb < nb; xb++)
                for (int k = 0; k < K; k++)
                {
                    const float* p = taps.ptr<float>(k) + xb * kBlock;
                    const float* f = sum.data() + xb * kBlock;
                    float* q = o + ((size_t)xb * K + k) * kBlock;
                    int j = 0;
#if CV_SIMD
                    for (; j < kBlock; j += v_float32::nlanes)
                        v_store(q + j, vx_load(p + j) * vx_load(f + j));
#endif
                    for (; j < kBlock; j++)
                        q[j] = p[j] * f[j];
                }
        };
        for (int y = range.start; y < range.end; y++)
        {
            for (int k = 0; k < K; k++)
            {
                // Horizontal tap u = t: valid where 0 <= x + t < W.
                const int t = k - r, xa = std::max(0, -t), xb = std::min(W, W - t);
                if (xa < xb)
                    distance(y, y, t, xa, xb);
                weightRow(taps.ptr<float>(k), t, xa, xb);
            }
            normaliseAndStore(wH, y);
            for (int k = 0; k < K; k++)
            {
                // Vertical tap v = t: the whole row is valid when 0 <= y + t < H.
                const int t = k - r;
                const bool inside = y + t >= 0 && y + t < H;
                if (inside)
                    distance(y, y + t, 0, 0, W);
                weightRow(taps.ptr<float>(k), t, 0, inside ? W : 0);
            }
            normaliseAndStore(wV, y);
        }
    });
}

void adaptiveWeightsPasses(const Mat& wH, const Mat& wV, Size guideSize, int r, const Mat* cost, int count,
                           int costRow0, int y0, int y1, Mat* out, BandScratch& scratch)
{
    int p = 0;
    for (; p + 8 <= count; p += 8)
        aggregateImpl<8>(wH, wV, guideSize, r, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 4 <= count; p += 4)
        aggregateImpl<4>(wH, wV, guideSize, r, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 2 <= count; p += 2)
        aggregateImpl<2>(wH, wV, guideSize, r, cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p < count; p++)
        aggregateImpl<1>(wH, wV, guideSize, r, cost + p, costRow0, y0, y1, out + p, scratch);
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
