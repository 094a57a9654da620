// This file is part of the stereoview module.
// Matching cost, the CPU row (paper eq. 5-6): a dispatched file (see cpu_path.simd.hpp), called
// through tadCostRow() in matching_cost.cpp. No include guard (cpu_include_simd_declarations.hpp).
#include "matching_cost.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

void tadCostRow(const ImagePlanes& left, const ImagePlanes& right, int y, int d, double s,
                int truncation, float* cost);

void lumaDerivativeRow(const ImagePlanes& im, int y, float* out);

void derivativeCostRow(const ImagePlanes& dLeft, const ImagePlanes& dRight, int yd, int d, double s, float weight,
                       int truncation, float* cost);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

//! A sample position x + offset split into integer and fractional parts.
struct Shift
{
    int i;   // floor(offset)
    float f; // offset - i, in [0, 1)
    explicit Shift(double offset) { splitOffset(offset, i, f); }
};

inline float sampleClamped(const float* row, int W, int x, const Shift& sh)
{
    const int x0 = std::min(std::max(x + sh.i, 0), W - 1);
    if (sh.f == 0.f)
        return row[x0];
    const int x1 = std::min(std::max(x + sh.i + 1, 0), W - 1);
    return fmaAsSimd(sh.f, row[x1] - row[x0], row[x0]); // as the SIMD body: one rounding
}

} // namespace

void tadCostRow(const ImagePlanes& left, const ImagePlanes& right, int y, int d, double s,
                int truncation, float* cost)
{
    const int W = left.cols(), cn = left.channels();
    // Left sample at x + s*d, right sample at x - (1-s)*d (eq. 5).
    const Shift shL(s * d), shR(-(1.0 - s) * d);
    const float scale = 255.f / truncation, trunc = (float)truncation;
    const float gray[1] = { 1.f };
    const float luma[3] = { kLumaB, kLumaG, kLumaR };
    const float* g = cn == 1 ? gray : luma;
    const float* L[3];
    const float* R[3];
    for (int c = 0; c < cn; c++)
    {
        L[c] = left.planes[c].ptr<float>(y);
        R[c] = right.planes[c].ptr<float>(y);
    }
    // [xb, xe): both samples (and their interpolation partners) inside the image, or inside
    // the replicated padding of the planes (ImagePlanes::pad), which holds what the clamped
    // reads of scalarAt() read: then the vector body covers the whole row.
    const int pad = std::min(left.pad, right.pad);
    const bool inPad = std::min(shL.i, shR.i) >= -pad && std::max(shL.i, shR.i) + 1 <= pad;
    const int xb = inPad ? 0 : std::min(W, std::max(0, std::max(-shL.i, -shR.i)));
    const int xe = inPad ? W : std::max(xb, std::min(W, std::min(W - shL.i - (shL.f > 0), W - shR.i - (shR.f > 0))));

    // Scalar border part: the same operations as the SIMD body (explicit fma chain), so every
    // pixel of a plane follows one formula whatever the vector width.
    auto scalarAt = [&](int x) {
        float sum = 0.f;
        for (int c = 0; c < cn; c++)
            sum = fmaAsSimd(g[c], std::abs(sampleClamped(L[c], W, x, shL) - sampleClamped(R[c], W, x, shR)), sum);
        return scale * std::min(sum, trunc);
    };
    for (int x = 0; x < xb; x++)
        cost[x] = scalarAt(x);
    int x = xb;
    const bool interpL = shL.f > 0, interpR = shR.f > 0;
#if CV_SIMD // 4, 8 or 16 lanes (the variant: SSE4.2 / NEON, AVX2, AVX-512)
    const int VL = v_float32::nlanes;
    const v_float32 vscale = vx_setall_f32(scale), vtrunc = vx_setall_f32(trunc);
    const v_float32 vfL = vx_setall_f32(shL.f), vfR = vx_setall_f32(shR.f);
    for (; x <= xe - VL; x += VL)
    {
        v_float32 sum = vx_setzero_f32();
        for (int c = 0; c < cn; c++)
        {
            const float* pl = L[c] + x + shL.i;
            const float* pr = R[c] + x + shR.i;
            v_float32 a = vx_load(pl), b = vx_load(pr);
            if (interpL)
                a = v_fma(vfL, vx_load(pl + 1) - a, a);
            if (interpR)
                b = v_fma(vfR, vx_load(pr + 1) - b, b);
            sum = v_fma(vx_setall_f32(g[c]), v_absdiff(a, b), sum);
        }
        v_store(cost + x, vscale * v_min(sum, vtrunc));
    }
#endif
    (void)interpL; (void)interpR;
    for (; x < W; x++)
        cost[x] = scalarAt(x);
}


void derivativeCostRow(const ImagePlanes& dLeft, const ImagePlanes& dRight, int yd, int d, double s, float weight,
                       int truncation, float* cost)
{
    const int W = dLeft.cols();
    thread_local std::vector<float> dc;
    dc.resize(W);
    float* b = dc.data();
    CV_CPU_OPTIMIZATION_NAMESPACE::tadCostRow(dLeft, dRight, yd, d, s, truncation, b); // this variant's
    // cost += w (TAD' - cost), one rounding (blend_cost on the device)
    int x = 0;
#if CV_SIMD
    const v_float32 vw = vx_setall_f32(weight);
    for (; x <= W - v_float32::nlanes; x += v_float32::nlanes)
    {
        const v_float32 va = vx_load(cost + x);
        v_store(cost + x, v_fma(vw, vx_load(b + x) - va, va));
    }
#endif
    for (; x < W; x++)
        cost[x] = fmaAsSimd(weight, b[x] - cost[x], cost[x]);
}

void lumaDerivativeRow(const ImagePlanes& im, int y, float* out)
{
    const int W = im.cols(), cn = im.channels();
    const float* Y = im.planes[0].ptr<float>(y); // a grey plane is its own luma
    if (cn == 3)
    {
        // Y = kLumaR R + (kLumaG G + kLumaB B), one fma chain as the device's luma_derivative
        const float* B = im.planes[0].ptr<float>(y);
        const float* G = im.planes[1].ptr<float>(y);
        const float* R = im.planes[2].ptr<float>(y);
        thread_local std::vector<float> luma;
        luma.resize(W);
        float* l = luma.data();
        int x = 0;
#if CV_SIMD
        const v_float32 vb = vx_setall_f32(kLumaB), vg = vx_setall_f32(kLumaG), vr = vx_setall_f32(kLumaR);
        for (; x <= W - v_float32::nlanes; x += v_float32::nlanes)
            v_store(l + x, v_fma(vr, vx_load(R + x), v_fma(vg, vx_load(G + x), vb * vx_load(B + x))));
#endif
        for (; x < W; x++)
            l[x] = fmaAsSimd(kLumaR, R[x], fmaAsSimd(kLumaG, G[x], kLumaB * B[x]));
        Y = l;
    }
    if (W == 1)
    {
        out[0] = 0.f;
        return;
    }
    out[0] = 0.5f * (Y[1] - Y[0]);
    int x = 1;
#if CV_SIMD
    const v_float32 half = vx_setall_f32(0.5f);
    for (; x <= W - 1 - v_float32::nlanes; x += v_float32::nlanes)
        v_store(out + x, half * (vx_load(Y + x + 1) - vx_load(Y + x - 1)));
#endif
    for (; x < W - 1; x++)
        out[x] = 0.5f * (Y[x + 1] - Y[x - 1]);
    out[W - 1] = 0.5f * (Y[W - 1] - Y[W - 2]);
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
