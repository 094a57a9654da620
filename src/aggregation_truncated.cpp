// This file is part of the stereoview module.
// Truncated windows (TR, paper 3.3.4, after Lu et al. [10]): four quadrant windows with
// separable Laplacian weights, combined into nine windows of three sizes.
//
// Conventions (see TruncatedWindowsAggregator in cost_aggregation.hpp):
//  * quadrant UL covers offsets u in [-r, 0], v in [-r, 0]; UR u in [0, r], v in [-r, 0];
//    BL u in [-r, 0], v in [0, r]; BR u in [0, r], v in [0, r]. Every quadrant includes the
//    centre row and column (r + 1 taps per direction), so the rectangles L = (UL+BL)/2 etc.
//    and F = (U+B)/2 count the centre row/column twice, as eqs. 13-16 of the paper do.
//  * weight of a tap: q^|u| * q^|v| with q = exp(-1/(g r)) (u normalised by r, default) or
//    q = exp(-1/g) (distanceInPixels).
//  * a quadrant is normalised by its weight sum over the part inside the image; the clipped
//    part is a rectangle, so the normaliser is Wx(x) * Wy(y), each a geometric sum
//    (1 - q^(n)) / (1 - q) of the n in-image taps (computed analytically).
//
// One-sided sums are first-order recursive filters with the leaving term subtracted:
//   S(x) = c(x) + q S(x-1) - q^(r+1) c(x-r-1)
// which is exact algebraically; a rounding error made at step k is multiplied by q at every
// later step (q < 1), so the accumulated error stays below eps |S| / (1 - q) however long
// the row: no drift (tested on 4096-px rows and columns against a double reference: max
// error 3e-5 on 0..255 at the defaults). Horizontal chains are scalar and keep a double
// state; vertical chains are float SIMD across x and, for slow fall-offs where 1/(1-q)
// exceeds 64, restart from a direct sum every 64 rows.
#include "aggregation.hpp"

#include <climits>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! Recursion constants of one set of parameters.
struct TrCoeffs
{
    int r;
    double qd, qr1d; // per-tap decay q and q^(r+1) (the leaving tap's weight), for the double chains
    float q, qr1;    // the same for the float chains; qr1 = q^(r+1) of the rounded q
    std::vector<float> qpow;    // qpow[v] = q^v, v = 0..r (direct sums at restarts)
    std::vector<double> invGeo; // invGeo[n-1] = 1 / sum_{k<n} q^k, n = 1..r+1 in-image taps
    int restart;                // vertical chains are recomputed directly every `restart` rows
};

TrCoeffs makeCoeffs(int r, double falloff, bool inPixels)
{
    TrCoeffs c;
    c.r = r;
    const double q = r == 0 ? 0.0 : std::exp(inPixels ? -1.0 / falloff : -1.0 / (falloff * r));
    c.qd = q;
    c.qr1d = std::pow(q, r + 1);
    c.q = (float)q;
    double qr1 = std::pow((double)c.q, r + 1);
    if (qr1 < 1e-30)
        qr1 = 0.0; // avoid float denormals; the term is below float resolution anyway
    c.qr1 = (float)qr1;
    c.qpow.resize(r + 1);
    c.invGeo.resize(r + 1);
    double s = 0.0, p = 1.0;
    for (int n = 1; n <= r + 1; n++)
    {
        c.qpow[n - 1] = (float)p;
        s += p;
        p *= q;
        c.invGeo[n - 1] = 1.0 / s;
    }
    // Float chains: a rounding error (of the state or of the leaving term) decays as q^k,
    // so the error stays below ~eps |S| / (1 - q). For slow fall-offs (1/(1-q) > 64) the
    // chains are restarted from a direct sum every 64 rows, which caps that factor at 64.
    c.restart = (1.0 - q) * 64.0 < 1.0 ? 64 : INT_MAX;
    return c;
}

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

class TruncatedWindowsAggregatorImpl CV_FINAL : public AggregatorBase<TruncatedWindowsAggregator>
{
public:
    TruncatedWindowsAggregatorImpl(int windowSize, double falloff, double a, double b, bool inPixels)
        : AggregatorBase(windowSize)
    {
        setFalloff(falloff);
        setQuadrantPenalty(a);
        setRectanglePenalty(b);
        setDistanceInPixels(inPixels);
    }

    double getFalloff() const CV_OVERRIDE { return falloff_; }
    void setFalloff(double falloff) CV_OVERRIDE
    {
        if (!(falloff > 0.0) || !std::isfinite(falloff))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: TruncatedWindowsAggregator falloff = %g must be finite and > 0", falloff));
        falloff_ = falloff;
    }
    double getQuadrantPenalty() const CV_OVERRIDE { return a_; }
    void setQuadrantPenalty(double a) CV_OVERRIDE
    {
        checkPenalty(a, "quadrantPenalty");
        a_ = a;
    }
    double getRectanglePenalty() const CV_OVERRIDE { return b_; }
    void setRectanglePenalty(double b) CV_OVERRIDE
    {
        checkPenalty(b, "rectanglePenalty");
        b_ = b;
    }
    bool getDistanceInPixels() const CV_OVERRIDE { return inPixels_; }
    void setDistanceInPixels(bool inPixels) CV_OVERRIDE { inPixels_ = inPixels; }

    int supportRadius() const CV_OVERRIDE { return radius(); }
    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE;

    String getShortName() const CV_OVERRIDE { return "tr"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.TruncatedWindowsAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "falloff" << falloff_ << "quadrantPenalty" << a_ << "rectanglePenalty" << b_
           << "distanceInPixels" << (int)inPixels_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        // Missing entries keep their current value; present ones go through the setters.
        if (!fn["falloff"].empty()) setFalloff((double)fn["falloff"]);
        if (!fn["quadrantPenalty"].empty()) setQuadrantPenalty((double)fn["quadrantPenalty"]);
        if (!fn["rectanglePenalty"].empty()) setRectanglePenalty((double)fn["rectanglePenalty"]);
        if (!fn["distanceInPixels"].empty()) setDistanceInPixels((int)fn["distanceInPixels"] != 0);
    }

private:
    static void checkPenalty(double v, const char* name)
    {
        if (!(v >= 0.0) || !std::isfinite(v))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: TruncatedWindowsAggregator %s = %g must be finite and >= 0 "
                       "(units of the cost normalised to [0, 1])", name, v));
    }

    double falloff_ = 0.5, a_ = 0.04, b_ = 0.02;
    bool inPixels_ = false;
};

void TruncatedWindowsAggregatorImpl::aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                                                   BandScratch& scratch) const
{
    const int W = cost.cols, n = cost.rows, m = y1 - y0;
    const TrCoeffs k = makeCoeffs(radius(), falloff_, inPixels_);
    const int r = k.r;
    const float q = k.q, nq = -k.qr1;
    const int i0 = y0 - costRow0, i1 = y1 - costRow0; // output rows, as rows of `cost`

    // Buffers (copied headers: later get() calls may move the vector's Mats).
    const bool freshKey = (int)scratch.buffers.size() <= 7 || scratch.buffers[7].empty();
    Mat keyBuf = scratch.get(7, 1, 4, CV_64F);
    if (freshKey)
        keyBuf.setTo(0); // key[3] = 0: normalisers not computed yet
    Mat norm = scratch.get(6, 2, W);   // rows: 1/WL(x), 1/WR(x)
    Mat state = scratch.get(5, 4, W);  // up L, up R, down L, down R
    Mat UR = scratch.get(4, m, W), UL = scratch.get(3, m, W);
    Mat HR = scratch.get(2, n, W), HL = scratch.get(1, n, W);

    // Horizontal normalisers depend only on x, W and the coefficients: computed once and kept
    // in the scratch across planes (and bands of the same width).
    double* key = keyBuf.ptr<double>();
    float* invL = norm.ptr<float>(0);
    float* invR = norm.ptr<float>(1);
    if (key[0] != W || key[1] != r || key[2] != (double)q || key[3] != 1.0)
    {
        for (int x = 0; x < W; x++)
        {
            invL[x] = (float)k.invGeo[std::min(r, x)];
            invR[x] = (float)k.invGeo[std::min(r, W - 1 - x)];
        }
        key[0] = W;
        key[1] = r;
        key[2] = (double)q;
        key[3] = 1.0;
    }

    // 1. Horizontal one-sided sums of every cost row, normalised in x; two rows interleaved.
    {
        int i = 0;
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
    const float pa = (float)(255.0 * a_), pb = (float)(255.0 * b_);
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

} // namespace
} // namespace detail

Ptr<TruncatedWindowsAggregator> TruncatedWindowsAggregator::create(int windowSize, double falloff,
                                                                   double quadrantPenalty,
                                                                   double rectanglePenalty, bool distanceInPixels)
{
    return makePtr<detail::TruncatedWindowsAggregatorImpl>(windowSize, falloff, quadrantPenalty, rectanglePenalty,
                                                           distanceInPixels);
}

}} // namespace cv::stereoview
