// This file is part of the stereoview module.
// Semi-global aggregation (SGM), the CPU paths and the 8-bit cost blocks: a dispatched file
// (see cpu_path.simd.hpp), called through sgmPathAggregation() and sgmCostBlock() in
// aggregation_semiglobal.cpp. No include guard (cpu_include_simd_declarations.hpp).
#include "aggregation_semiglobal.hpp"
#include "matching_cost.hpp" // tadCostRow

#include <cstring>

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** The two passes of the path aggregation and the WTA (semiGlobalAggregate()), `lut` the P2 of
each guide step g = 0..255; `volume` and `disparity` allocated by the caller. `cache` (optional,
H x W*Sp bytes, allocated by the caller): the first pass keeps every block's cost there and the
second reads it instead of asking the source again. */
void sgmPathAggregation(const SgmCostSource& source, const Mat& guide, const SgmParams& p, const int* lut,
                        Mat& volume, Mat& disparity, Mat* cache);

/** Part `part` (disparities 16 part .. 16 part + 15) of block `k` of the cost `in` (TAD, or
TAD blended with the derivative TAD, optionally box-filtered), rounded to 8 bits
(SgmCostSource::computeBlock() of blocks of B rows). */
void sgmCostBlock(const SgmCostInputs& in, int B, int k, int part, Mat& buffer);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

#if CV_SIMD_WIDTH == 64 && defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
// GCC 12.2 reports the undefined upper half inside avx512fintrin.h's _mm512_castsi512_si256
// (_mm256_undefined_pd) as uninitialised wherever v_reduce_min of a v_uint16x32 is inlined, a
// false positive (GCC PR 105593): silenced for the helpers below.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#define STEREOVIEW_SGM_DIAGNOSTIC_POP
#endif

#if CV_SIMD
/** The 16-bit lanes of one vector type: v_uint16 (every variant) and, in the 512-bit variant,
v_uint16x16: Sp is a multiple of 16, not always of 32, so there the last 16 lanes of a pixel
may take a 256-bit vector. */
template <typename V>
struct U16Lanes;
template <>
struct U16Lanes<v_uint16>
{
    static v_uint16 load(const ushort* p) { return vx_load(p); }
    static v_uint16 loadExpand(const uchar* p) { return vx_load_expand(p); }
    static v_uint16 all(ushort v) { return vx_setall_u16(v); }
};
#if CV_SIMD_WIDTH == 64 // the AVX-512 variant has the 256-bit types too
template <>
struct U16Lanes<v_uint16x16>
{
    static v_uint16x16 load(const ushort* p) { return v256_load(p); }
    static v_uint16x16 loadExpand(const uchar* p) { return v256_load_expand(p); }
    static v_uint16x16 all(ushort v) { return v256_setall_u16(v); }
};
#endif

//! Stores one vector of path costs: cur = l, and acc = l (ACC 1) or acc += l (ACC 2).
template <int ACC, typename V>
inline void storePathCosts(const V& l, ushort* cur, ushort* acc)
{
    v_store(cur, l);
    if (ACC == 1)
        v_store(acc, l);
    else if (ACC == 2)
        v_store(acc, U16Lanes<V>::load(acc) + l);
}

//! pathStep() on the lanes [d0, d1) (whole vectors of V); returns their minimum of cur.
template <int ACC, typename V>
inline int pathLanes(const uchar* C, const ushort* prev, int minPrev, int P1, int P2p, ushort* cur, ushort* acc,
                     int d0, int d1, const ushort* padMask)
{
    typedef U16Lanes<V> T;
    const int VL = V::nlanes;
    V vbest = T::all(kSgmInf);
    if (!prev)
    {
        for (int d = d0; d < d1; d += VL)
        {
            const V l = T::loadExpand(C + d) | T::load(padMask + d);
            vbest = v_min(vbest, l);
            storePathCosts<ACC>(l, cur + d, acc + d);
        }
        return (int)v_reduce_min(vbest);
    }
    const V vP1 = T::all((ushort)P1), vMin = T::all((ushort)minPrev);
    const V vMinP2 = T::all((ushort)(minPrev + P2p));
    for (int d = d0; d < d1; d += VL)
    {
        const V a = T::load(prev + d);
        const V b = T::load(prev + d - 1) + vP1; // saturating: kSgmInf + P1 stays kSgmInf
        const V e = T::load(prev + d + 1) + vP1;
        const V m = v_min(v_min(a, b), v_min(e, vMinP2)); // >= minPrev
        const V l = (T::loadExpand(C + d) + (m - vMin)) | T::load(padMask + d);
        vbest = v_min(vbest, l);
        storePathCosts<ACC>(l, cur + d, acc + d);
    }
    return (int)v_reduce_min(vbest);
}

//! The minimum of acc over [d0, d1) (whole vectors of V), and m if smaller.
template <typename V>
inline int rangeMin(const ushort* acc, int d0, int d1, int m)
{
    typedef U16Lanes<V> T;
    if (d0 >= d1)
        return m;
    V v = T::load(acc + d0);
    for (int d = d0 + V::nlanes; d < d1; d += V::nlanes)
        v = v_min(v, T::load(acc + d));
    return std::min(m, (int)v_reduce_min(v));
}

//! The first d in [d0, d1) (whole vectors of V) with acc[d] == m, or -1.
template <typename V>
inline int firstEqual(const ushort* acc, int d0, int d1, int m)
{
    typedef U16Lanes<V> T;
    const V vm = T::all((ushort)m);
    for (int d = d0; d < d1; d += V::nlanes)
    {
        const int mask = v_signmask(T::load(acc + d) == vm);
        if (mask)
            return d + trailingZeros32((unsigned)mask);
    }
    return -1;
}
#endif

/** One path step at pixel p, vectorised over d:
cur[d] = C[d] + min(prev[d], prev[d-1] + P1, prev[d+1] + P1, minPrev + P2p) - minPrev.
`prev`, `cur` point at lane 0 of a slot whose lanes -1 and Sp are kSgmInf; lanes S..Sp-1 are
forced to kSgmInf by `padMask`, so they never win a minimum. ACC 1: acc = cur, 2: acc += cur.
Returns min over d of cur. With prev == nullptr the path starts here: cur = C. */
template <int ACC>
inline int pathStep(const uchar* C, const ushort* prev, int minPrev, int P1, int P2p, ushort* cur, ushort* acc,
                    int Sp, const ushort* padMask)
{
#if CV_SIMD
    // Whole vectors of 8, 16 or 32 lanes, then (512-bit variant) 16 lanes of a 256-bit one.
    const int Sv = Sp - Sp % v_uint16::nlanes;
    int best = pathLanes<ACC, v_uint16>(C, prev, minPrev, P1, P2p, cur, acc, 0, Sv, padMask);
#if CV_SIMD_WIDTH == 64
    if (Sv < Sp)
        best = std::min(best, pathLanes<ACC, v_uint16x16>(C, prev, minPrev, P1, P2p, cur, acc, Sv, Sp, padMask));
#endif
    return best;
#else
    int best = kSgmInf;
    for (int d = 0; d < Sp; d++)
    {
        int l;
        if (!prev)
            l = C[d];
        else
        {
            int m = std::min((int)prev[d], minPrev + P2p);
            m = std::min(m, std::min((int)prev[d - 1], (int)prev[d + 1]) + P1);
            l = C[d] + m - minPrev;
        }
        if (padMask[d])
            l = kSgmInf;
        cur[d] = (ushort)l;
        best = std::min(best, l);
        if (ACC == 1)
            acc[d] = (ushort)l;
        else if (ACC == 2)
            acc[d] = (ushort)std::min(65535, acc[d] + l);
    }
    return best;
#endif
}

//! argmin over d of acc[0..Sp) (lanes >= S hold kSgmInf), ties to the smaller d.
inline int winner(const ushort* acc, int Sp)
{
#if CV_SIMD
    // The minimum m, then the first d that holds it: whole vectors, then (512-bit variant) 16
    // lanes of a 256-bit one.
    const int Sv = Sp - Sp % v_uint16::nlanes;
    int m = rangeMin<v_uint16>(acc, 0, Sv, kSgmInf);
#if CV_SIMD_WIDTH == 64
    m = rangeMin<v_uint16x16>(acc, Sv, Sp, m);
#endif
    int best = firstEqual<v_uint16>(acc, 0, Sv, m);
#if CV_SIMD_WIDTH == 64
    if (best < 0)
        best = firstEqual<v_uint16x16>(acc, Sv, Sp, m);
#endif
    return best;
#else
    int best = 0;
    for (int d = 1; d < Sp; d++)
        if (acc[d] < acc[best])
            best = d;
    return best;
#endif
}

#ifdef STEREOVIEW_SGM_DIAGNOSTIC_POP
#pragma GCC diagnostic pop
#undef STEREOVIEW_SGM_DIAGNOSTIC_POP
#endif

/** The two passes. Row buffers: per vertical/diagonal direction the previous and the current
row's L (W slots of Sp + 2 lanes, guards at both ends) and minima; the horizontal path a
running pair of slots. */
class PathAggregator
{
public:
    PathAggregator(const SgmCostSource& source, const Mat& guide, const SgmParams& p, const int* lut, Mat& volume,
                   Mat& disparity, Mat* cache)
        : src_(source), guide_(guide), p_(p), volume_(volume), disp_(disparity), cache_(cache)
    {
        H_ = guide.rows;
        W_ = guide.cols;
        Sp_ = sgmPaddedRange(p.S);
        Ls_ = Sp_ + 2;
        nv_ = p.numPaths == 8 ? 3 : 1;
        padMask_.assign(Sp_, 0);
        for (int d = p.S; d < Sp_; d++)
            padMask_[d] = kSgmInf;
        std::copy(lut, lut + 256, lut_);
        for (int v = 0; v < 3; v++)
            for (int b = 0; b < 2; b++)
            {
                rowL_[v][b].assign((size_t)W_ * Ls_, kSgmInf);
                rowMin_[v][b].assign(W_, 0);
            }
        for (int b = 0; b < 2; b++)
            h_[b].assign(Ls_, kSgmInf);
        B_ = std::max(1, source.blockRows());
        nb_ = (H_ + B_ - 1) / B_;
        if (!cache_)
            for (int b = 0; b < 2; b++)
                block_[b] = Mat::zeros(B_, W_ * Sp_, CV_8U);
    }

    void run()
    {
        pass(true);
        pass(false);
    }

private:
    //! Block k's rows of the cost cache.
    Mat cacheBlock(int k) const { return cache_->rowRange(k * B_, std::min(H_, (k + 1) * B_)); }

    void pass(bool forward)
    {
        if (cache_ && !forward)
        {
            // The first pass kept every block's cost: the paths alone. On more than one thread
            // they are split in two groups of directions (splitBackwardPass()).
            if (getNumThreads() > 1)
                splitBackwardPass();
            else
                for (int k = nb_ - 1; k >= 0; k--)
                    rows(k, cacheBlock(k), false);
            return;
        }
        auto blockAt = [&](int i) { return forward ? i : nb_ - 1 - i; };
        // the i-th block's cost: in the cache, or in one of the two block buffers
        auto bufferOf = [&](int i) { return cache_ ? cacheBlock(blockAt(i)) : block_[i & 1]; };
        const int parts = std::max(1, src_.blockParts());
        Mat first = bufferOf(0);
        parallel_for_(Range(0, parts), [&](const Range& r) {
            for (int t = r.start; t < r.end; t++)
                src_.computeBlock(blockAt(0), t, first);
        });
        for (int i = 0; i < nb_; i++)
        {
            const int k = blockAt(i);
            const Mat cur = bufferOf(i);
            if (i + 1 < nb_)
            {
                // Task 0: the paths of this block; tasks 1..parts: the next block's cost, taken
                // by the other workers (and by the first one when its paths are done).
                Mat next = bufferOf(i + 1);
                const int kn = blockAt(i + 1);
                parallel_for_(Range(0, parts + 1), [&](const Range& r) {
                    for (int t = r.start; t < r.end; t++)
                        if (t == 0)
                            rows(k, cur, forward);
                        else
                            src_.computeBlock(kn, t - 1, next);
                }, parts + 1);
            }
            else
                rows(k, cur, forward);
        }
    }

    void rows(int k, const Mat& block, bool forward)
    {
        const int y0 = k * B_, y1 = std::min(H_, y0 + B_);
        if (forward) // the sums are not complete yet: no winners
            for (int y = y0; y < y1; y++)
                row(y, block.ptr<uchar>(y - y0), true, true, 0, nv_, volume_.ptr<ushort>(y), false);
        else
            for (int y = y1 - 1; y >= y0; y--)
                row(y, block.ptr<uchar>(y - y0), false, true, 0, nv_, volume_.ptr<ushort>(y), true);
    }

    /* The second pass over the cached cost on two workers, chunks of kChunk rows from the
       bottom: group A (the horizontal path and the directions [0, nA)) adds into the volume,
       group B (the directions [nA, nv_)) sums into a chunk buffer; then each row adds group B's
       sums and takes its winner, as a task beside the next chunk's groups. Every sum is the
       same integer as in one sweep: the 16-bit sums never saturate (kMaxP2), so the order of
       the additions does not matter, and nothing depends on the thread count. */
    void splitBackwardPass()
    {
        const int kChunk = 16, nA = nv_ / 2, nchunks = (H_ + kChunk - 1) / kChunk;
        const size_t rowLen = (size_t)W_ * Sp_;
        // Group B's sums of two chunks in flight (Teddy: 1.8 MiB), kept by the calling thread
        // between calls (fresh pages cost more than the pass saves). The tasks read them through
        // `sums`: a thread_local named in the lambdas would be the worker's own.
        thread_local Mat chunkSums[2];
        for (int b = 0; b < 2; b++)
            if (chunkSums[b].rows < kChunk || chunkSums[b].cols != (int)rowLen)
                chunkSums[b].create(kChunk, (int)rowLen, CV_16U);
        Mat* const sums = chunkSums;
        auto chunkRows = [&](int c, int& ya, int& yb) { // chunk c from the bottom: rows [ya, yb)
            yb = H_ - c * kChunk;
            ya = std::max(0, yb - kChunk);
        };
        auto costRow = [&](int y) { return cache_->ptr<uchar>(y); };
        auto finish = [&](int c, int part, int parts) { // add group B's sums, the winners
            int ya, yb;
            chunkRows(c, ya, yb);
            const Mat& chunk = sums[c & 1];
            const int n = yb - ya, r0 = ya + n * part / parts, r1 = ya + n * (part + 1) / parts;
            for (int y = r0; y < r1; y++)
            {
                ushort* acc = volume_.ptr<ushort>(y);
                const ushort* add = chunk.ptr<ushort>(y - ya);
                addSums(acc, add, rowLen);
                float* disp = disp_.ptr<float>(y);
                for (int x = 0; x < W_; x++)
                    disp[x] = (float)winner(acc + (size_t)x * Sp_, Sp_);
            }
        };
        for (int c = 0; c <= nchunks; c++)
        {
            // tasks 0, 1: the groups of chunk c; 2, 3: the two halves of chunk c - 1's finish
            parallel_for_(Range(0, 4), [&](const Range& r) {
                for (int t = r.start; t < r.end; t++)
                {
                    if (t < 2 && c < nchunks)
                    {
                        int ya, yb;
                        chunkRows(c, ya, yb);
                        for (int y = yb - 1; y >= ya; y--)
                            if (t == 0)
                                row(y, costRow(y), false, true, 0, nA, volume_.ptr<ushort>(y), false);
                            else
                                row(y, costRow(y), false, false, nA, nv_, sums[c & 1].ptr<ushort>(y - ya), false);
                    }
                    else if (t >= 2 && c > 0)
                        finish(c - 1, t - 2, 2);
                }
            }, 4);
        }
    }

    //! acc += add (n lanes; the sums never saturate).
    static void addSums(ushort* acc, const ushort* add, size_t n)
    {
        size_t i = 0;
#if CV_SIMD
        for (; i + v_uint16::nlanes <= n; i += v_uint16::nlanes)
            v_store(acc + i, vx_load(acc + i) + vx_load(add + i));
#endif
        for (; i < n; i++)
            acc[i] = (ushort)(acc[i] + add[i]);
    }

    /* One row of the paths: the horizontal path when `horizontal`, the vertical and diagonal
       directions [v0, v1), summed into accRow (W slots of Sp lanes). In the first pass the
       row's first path stores (the volume holds nothing yet), and a path sum that starts a
       chunk buffer (no horizontal path) stores too; otherwise they add. `winners`: accRow is
       the row's complete sum (the second pass in one sweep): take the disparities. */
    void row(int y, const uchar* Crow, bool forward, bool horizontal, int v0, int v1, ushort* accRow, bool winners)
    {
        const int W = W_, Sp = Sp_, Ls = Ls_, P1 = p_.P1;
        const int step = forward ? 1 : -1;
        const bool firstRow = forward ? y == 0 : y == H_ - 1;
        const uchar* g = guide_.ptr<uchar>(y);
        const uchar* gp = firstRow ? nullptr : guide_.ptr<uchar>(y - step);
        float* disp = disp_.ptr<float>(y);
        const ushort* mask = padMask_.data();
        // prev x of the vertical (0) and the two diagonal directions
        static const int offsets[3] = { 0, -1, 1 };
        const bool storeFirst = forward || !horizontal; // the first path of a pixel stores
        int hmin = 0, hb = 0;
        for (int i = 0; i < W; i++)
        {
            const int x = forward ? i : W - 1 - i;
            const uchar* C = Crow + (size_t)x * Sp;
            ushort* acc = accRow + (size_t)x * Sp;
            // horizontal: -> in the first pass, <- in the second
            if (horizontal)
            {
                const ushort* prev = i == 0 ? nullptr : h_[hb].data() + 1;
                ushort* cur = h_[hb ^ 1].data() + 1;
                const int P2p = i == 0 ? 0 : lut_[std::abs(g[x] - g[x - step])];
                hmin = storeFirst ? pathStep<1>(C, prev, hmin, P1, P2p, cur, acc, Sp, mask)
                                  : pathStep<2>(C, prev, hmin, P1, P2p, cur, acc, Sp, mask);
                hb ^= 1;
            }
            for (int v = v0; v < v1; v++)
            {
                const int px = x + offsets[v];
                const int cb = cur_[v], pb = cur_[v] ^ 1;
                ushort* cur = rowL_[v][cb].data() + (size_t)x * Ls + 1;
                const bool store = storeFirst && !horizontal && v == v0;
                const ushort* prev = firstRow || px < 0 || px >= W ? nullptr : rowL_[v][pb].data() + (size_t)px * Ls + 1;
                const int minPrev = prev ? rowMin_[v][pb][px] : 0, P2p = prev ? lut_[std::abs(g[x] - gp[px])] : 0;
                rowMin_[v][cb][x] = store ? pathStep<1>(C, prev, minPrev, P1, P2p, cur, acc, Sp, mask)
                                          : pathStep<2>(C, prev, minPrev, P1, P2p, cur, acc, Sp, mask);
            }
            if (winners)
                disp[x] = (float)winner(acc, Sp);
        }
        for (int v = v0; v < v1; v++)
            cur_[v] ^= 1;
    }

    const SgmCostSource& src_;
    const Mat& guide_;
    const SgmParams p_;
    Mat& volume_;
    Mat& disp_;
    Mat* cache_;
    int H_ = 0, W_ = 0, Sp_ = 0, Ls_ = 0, nv_ = 1, B_ = 1, nb_ = 0;
    int cur_[3] = { 0, 0, 0 }; // per direction: the slot of the current row in rowL_, rowMin_
    int lut_[256];
    std::vector<ushort> padMask_;
    std::vector<ushort> rowL_[3][2], h_[2];
    std::vector<int> rowMin_[3][2];
    Mat block_[2];
};

/* The cost window of rows [y0, y1) (out row y at y - y0) from the cost rows of `cost` (image
   row r at r - costRow0, clipped to the image): direct sums, the vertical taps first (rows a..b
   in increasing order), then the horizontal taps of those sums (x - R..x + R, clipped at the
   borders), renormalised by the window's count. The order of the device's box_vertical and
   box_horizontal (src/opencl/aggregation_square.cl): the same floats. SGM's windows are small
   (3x3 by default), where the 2R + 1 taps cost less than boxAggregateBand()'s running sums; the
   running sums take R > kDirectWindowRadius. colsum: W floats of scratch; invX: the reciprocal
   horizontal counts (clippedWindowCounts()). */
const int kDirectWindowRadius = 3;
void directWindowBand(const Mat& cost, int costRow0, int y0, int y1, int R, Mat& out, float* colsum,
                      const float* invX)
{
    const int W = cost.cols, last = costRow0 + cost.rows - 1;
    for (int y = y0; y < y1; y++)
    {
        const int a = std::max(costRow0, y - R), b = std::min(last, y + R);
        const float* r0 = cost.ptr<float>(a - costRow0);
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        for (; x <= W - VL; x += VL)
        {
            v_float32 v = vx_load(r0 + x);
            for (int yy = a + 1; yy <= b; yy++)
                v = v + vx_load(cost.ptr<float>(yy - costRow0) + x);
            v_store(colsum + x, v);
        }
#endif
        for (; x < W; x++)
        {
            float v = r0[x];
            for (int yy = a + 1; yy <= b; yy++)
                v += cost.ptr<float>(yy - costRow0)[x];
            colsum[x] = v;
        }
        const float invY = 1.f / (float)(b - a + 1);
        float* o = out.ptr<float>(y - y0);
        auto clipped = [&](int xx) {
            const int xa = std::max(0, xx - R), xb = std::min(W - 1, xx + R);
            float v = colsum[xa];
            for (int k = xa + 1; k <= xb; k++)
                v += colsum[k];
            o[xx] = v * invX[xx] * invY;
        };
        const int xe = std::max(std::min(W, R), W - R); // [R, xe): every tap inside the row
        for (x = 0; x < std::min(W, R); x++)
            clipped(x);
#if CV_SIMD
        const v_float32 vy = vx_setall_f32(invY);
        for (; x + VL <= xe; x += VL)
        {
            v_float32 v = vx_load(colsum + x - R);
            for (int k = -R + 1; k <= R; k++)
                v = v + vx_load(colsum + x + k);
            v_store(o + x, v * vx_load(invX + x) * vy);
        }
#endif
        for (; x < W; x++)
            clipped(x);
    }
}

} // namespace

void sgmPathAggregation(const SgmCostSource& source, const Mat& guide, const SgmParams& p, const int* lut,
                        Mat& volume, Mat& disparity, Mat* cache)
{
    PathAggregator agg(source, guide, p, lut, volume, disparity, cache);
    agg.run();
}

void sgmCostBlock(const SgmCostInputs& in, int B, int k, int part, Mat& buffer)
{
    const double s = in.s;
    const int S = in.S, truncation = in.cost.truncation, R = in.R;
    const int H = in.left->rows, W = in.left->cols;
    const int Sp = sgmPaddedRange(S), G = 16;
    const int y0 = k * B, y1 = std::min(H, y0 + B);
    const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
    const int d0 = part * G, nd = std::min(S - d0, G);
    // per worker thread, reused: the B float rows of 16 planes (the box output, or the TAD
    // rows themselves without a window; the TAD rows of one plane with its margins before
    // the box), then one 16-byte store per pixel
    thread_local Mat fcost, fagg;
    thread_local BandScratch scratch;
    const int nrows = B + 2 * R;
    if (fcost.rows < (R > 0 ? nrows : G * B) || fcost.cols != W)
        fcost.create(R > 0 ? nrows : G * B, W, CV_32F);
    if (R > 0 && (fagg.rows < G * B || fagg.cols != W))
        fagg.create(G * B, W, CV_32F);
    const float* rowsOf[16][64];
    CV_Assert(B <= 64);
    // The block's rows [c0, c1) of both images as float planes and their luma derivatives (row
    // y at y - c0), made by the first part of the block this worker runs in this call: the
    // whole pair's planes are never held (1920x1080 colour, S = 128: 54 MiB).
    const bool derivative = in.cost.derivativeWeight > 0.f;
    struct BlockRows
    {
        uint64 call = 0;
        int k = -1;
        ImagePlanes left, right, dLeft, dRight;
    };
    thread_local BlockRows block;
    if (block.call != in.call || block.k != k)
    {
        pairRowPlanes(*in.left, *in.right, c0, c1, in.pad, derivative, block.left, block.right, block.dLeft,
                      block.dRight);
        block.call = in.call;
        block.k = k;
    }
    const ImagePlanes &left = block.left, &right = block.right, &dLeft = block.dLeft, &dRight = block.dRight;
    const bool direct = R > 0 && R <= kDirectWindowRadius;
    float* colsum = direct ? scratch.get(0, 1, W).ptr<float>() : nullptr;
    float* invX = direct ? scratch.get(1, 1, W).ptr<float>() : nullptr;
    if (direct)
        clippedWindowCounts(W, R, invX); // once for the block's planes
    for (int j = 0; j < nd; j++)
    {
        Mat fc = R > 0 ? fcost.rowRange(0, c1 - c0) : fcost.rowRange(j * B, j * B + (c1 - c0));
        for (int y = c0; y < c1; y++)
        {
            float* c = fc.ptr<float>(y - c0);
            tadCostRow(left, right, y - c0, d0 + j, s, truncation, c);
            if (derivative)
                derivativeCostRow(dLeft, dRight, y - c0, d0 + j, s, in.cost.derivativeWeight,
                                  in.cost.derivativeTruncation, c);
        }
        if (R > 0)
        {
            Mat out = fagg.rowRange(j * B, j * B + (y1 - y0));
            if (direct)
                directWindowBand(fc, c0, y0, y1, R, out, colsum, invX);
            else
                boxAggregateBand(fc, c0, y0, y1, R, out, scratch);
            for (int y = y0; y < y1; y++)
                rowsOf[j][y - y0] = out.ptr<float>(y - y0);
        }
        else // c0 == y0 without a window
            for (int y = y0; y < y1; y++)
                rowsOf[j][y - y0] = fc.ptr<float>(y - c0);
    }
    thread_local std::vector<float> zeros;
    zeros.assign(W + 16, 0.f);
    for (int y = y0; y < y1; y++)
    {
        uchar* o = buffer.ptr<uchar>(y - y0) + d0;
        const float* rp[16];
        for (int j = 0; j < G; j++) // lanes >= S read zeros (ignored by the paths)
            rp[j] = j < nd ? rowsOf[j][y - y0] : zeros.data();
        int x = 0;
#if CV_SIMD
        // 16 x 16 tiles: 16 planes x 16 pixels rounded to bytes (floor(c + 0.5), saturated
        // to 255 by the packs), then transposed by four rounds of byte interleaving, so that
        // each pixel gets one 16-byte store of its 16 disparity lanes.
        const int NL = v_float32::nlanes, NB = v_uint8::nlanes; // NB = 4 NL: 16, 32 or 64 bytes
        const v_float32 half = vx_setall_f32(0.5f);
        uchar tile[16 * 16]; // row j: plane j
        for (; x <= W - 16; x += 16)
        {
            // The tile's 256 bytes NB at a time (1, 2 or 4 planes): four float vectors, each
            // inside one plane's 16 pixels, make the lanes of one v_uint8.
            for (int f = 0; f < 16 * 16; f += NB)
            {
                v_int32 q[4];
                for (int i = 0; i < 4; i++)
                {
                    const int e = f + i * NL; // plane e / 16, pixel x + e % 16
                    q[i] = v_trunc(vx_load(rp[e / 16] + x + e % 16) + half);
                }
                v_store(tile + f, v_pack_u(v_pack(q[0], q[1]), v_pack(q[2], q[3])));
            }
            v_uint8x16 t[16], u[16];
            for (int j = 0; j < 16; j++)
                t[j] = v_load(tile + 16 * j);
            for (int round = 0; round < 4; round++)
            {
                for (int i = 0; i < 8; i++)
                    v_zip(t[i], t[i + 8], u[2 * i], u[2 * i + 1]);
                for (int i = 0; i < 16; i++)
                    t[i] = u[i];
            }
            for (int i = 0; i < 16; i++)
                v_store(o + (size_t)(x + i) * Sp, t[i]);
        }
#endif
        for (; x < W; x++)
        {
            uchar tmp[16];
            for (int j = 0; j < G; j++)
                tmp[j] = (uchar)std::min(255, (int)(rp[j][x] + 0.5f));
            std::memcpy(o + (size_t)x * Sp, tmp, G);
        }
    }
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
