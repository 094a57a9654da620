// This file is part of the stereoview module.
// Boundary-guided aggregation (BO), the CPU parts: the boundary map of a guide and the k
// iterations of a band. A dispatched file (see cpu_path.simd.hpp), called through
// symmetricNeighbourhoodFilter(), boundaryFromGradients() and boundaryGuidedBand() in
// aggregation_boundary.cpp. No include guard (cpu_include_simd_declarations.hpp).
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

/** One pass of the 3x3 symmetric nearest-neighbour filter (Harwood et al.): from each of the
four pixel pairs symmetric about the centre take the one closer to the centre value, output
the mean of the four. Border replicated. */
void symmetricNeighbourhoodFilter(const Mat& src, Mat& dst);

/** Central-difference gradients (grey levels per pixel, border replicated), their magnitude,
non-maximum suppression along the gradient direction quantised to 0/45/90/135 degrees, and the
threshold. Of two equal maxima side by side the first (left/upper) one is kept, so a step
edge gives a one-pixel line. */
void boundaryFromGradients(const Mat& smooth, double threshold, Mat& boundary);

/** k >= 1 iterations of the horizontal then the vertical 5-tap pass on the band [y0, y1) of
`cost` (rows from image row costRow0, BandAggregation::aggregateBand()), with the per-pixel
kernel codes and coefficients a/5 of both passes (H x W, H the image rows); the horizontal pass
in scratch buffer 0, the iterations between in buffer 1. */
void boundaryGuidedBand(const Mat& cost, int costRow0, int y0, int y1, int k, const Mat& codeH, const Mat& coefH,
                        const Mat& codeV, const Mat& coefV, Mat& out, BandScratch& scratch);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

//! The symmetric member of a pair (a, b) closer to the centre c; the mean on a tie.
inline float snnPick(float a, float b, float c)
{
    const float da = std::abs(a - c), db = std::abs(b - c);
    return da < db ? a : (db < da ? b : 0.5f * (a + b));
}
#if CV_SIMD
inline v_float32 snnPick(const v_float32& a, const v_float32& b, const v_float32& c)
{
    const v_float32 da = v_abs(a - c), db = v_abs(b - c);
    return v_select(da < db, a, v_select(db < da, b, (a + b) * vx_setall_f32(0.5f)));
}
#endif

/** One 5-tap pass at a border, on the in-image taps only, renormalised (the kernel's weights are
a, a, 1, 2 - a, 2 - a for the code a; the centre tap is always inside): `before` and `after` the
sums of the in-image taps on each side (nb and na of them), `centre` the centre tap:
(a before + centre + (2 - a) after) / (a nb + 1 + (2 - a) na). */
inline float clippedSums(float before, float centre, float after, float a, float nb, float na)
{
    return (a * before + centre + (2.f - a) * after) / (a * nb + 1.f + (2.f - a) * na);
}

/** Horizontal pass of one row: o[x] = sum of the chosen kernel over in[x-2..x+2].
`coef` holds a/5 per pixel: o = c0/5 + 2(c1+c2)/5 + (a/5)((c-2 + c-1) - (c1 + c2)). */
void horizontalPass(const float* in, float* o, const float* coef, const uchar* code, int W)
{
    auto border = [&](int x) {
        float before = 0.f, after = 0.f, nb = 0.f, na = 0.f;
        for (int k = 1; k <= 2; k++)
        {
            if (x - k >= 0)
            {
                before += in[x - k];
                nb += 1.f;
            }
            if (x + k < W)
            {
                after += in[x + k];
                na += 1.f;
            }
        }
        o[x] = clippedSums(before, in[x], after, (float)code[x], nb, na);
    };
    const int xb = std::min(W, 2), xe = std::max(xb, W - 2);
    for (int x = 0; x < xb; x++)
        border(x);
    int x = xb;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 fifth = vx_setall_f32(0.2f), twoFifths = vx_setall_f32(0.4f);
    for (; x <= xe - VL; x += VL)
    {
        const v_float32 before = vx_load(in + x - 2) + vx_load(in + x - 1);
        const v_float32 after = vx_load(in + x + 1) + vx_load(in + x + 2);
        v_store(o + x, v_fma(vx_load(coef + x), before - after,
                             v_fma(vx_load(in + x), fifth, after * twoFifths)));
    }
#endif
    for (; x < xe; x++)
    {
        const float before = in[x - 2] + in[x - 1], after = in[x + 1] + in[x + 2];
        o[x] = coef[x] * (before - after) + (0.2f * in[x] + 0.4f * after);
    }
    for (x = std::max(x, xe); x < W; x++)
        border(x);
}

/** Vertical pass of one row: `r[k]` is the row at offset k - 2 (nullptr outside the image). */
void verticalPass(const float* const r[5], float* o, const float* coef, const uchar* code, int W)
{
    if (!r[0] || !r[1] || !r[3] || !r[4])
    {
        // a row within 2 of the top or bottom: the same in-image taps for the whole row
        const float* bt[2];
        const float* at[2];
        int nb = 0, na = 0;
        for (int k = 0; k < 2; k++)
        {
            if (r[k])
                bt[nb++] = r[k];
            if (r[3 + k])
                at[na++] = r[3 + k];
        }
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 vnb = vx_setall_f32((float)nb), vna = vx_setall_f32((float)na), one = vx_setall_f32(1.f),
                        two = vx_setall_f32(2.f), five = vx_setall_f32(5.f);
        for (; x <= W - VL; x += VL)
        {
            v_float32 before = vx_setzero_f32(), after = vx_setzero_f32();
            for (int k = 0; k < nb; k++)
                before += vx_load(bt[k] + x);
            for (int k = 0; k < na; k++)
                after += vx_load(at[k] + x);
            const v_float32 a = v_cvt_f32(v_round(vx_load(coef + x) * five)); // the code: coef = code / 5
            const v_float32 b = two - a;
            v_store(o + x, (a * before + vx_load(r[2] + x) + b * after) / (a * vnb + one + b * vna));
        }
#endif
        for (; x < W; x++)
        {
            float before = 0.f, after = 0.f;
            for (int k = 0; k < nb; k++)
                before += bt[k][x];
            for (int k = 0; k < na; k++)
                after += at[k][x];
            o[x] = clippedSums(before, r[2][x], after, (float)code[x], (float)nb, (float)na);
        }
        return;
    }
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 fifth = vx_setall_f32(0.2f), twoFifths = vx_setall_f32(0.4f);
    for (; x <= W - VL; x += VL)
    {
        const v_float32 before = vx_load(r[0] + x) + vx_load(r[1] + x);
        const v_float32 after = vx_load(r[3] + x) + vx_load(r[4] + x);
        v_store(o + x, v_fma(vx_load(coef + x), before - after,
                             v_fma(vx_load(r[2] + x), fifth, after * twoFifths)));
    }
#endif
    for (; x < W; x++)
    {
        const float before = r[0][x] + r[1][x], after = r[3][x] + r[4][x];
        o[x] = coef[x] * (before - after) + (0.2f * r[2][x] + 0.4f * after);
    }
}

} // namespace

void symmetricNeighbourhoodFilter(const Mat& src, Mat& dst)
{
    Mat padded;
    copyMakeBorder(src, padded, 1, 1, 1, 1, BORDER_REPLICATE);
    dst.create(src.size(), CV_32F);
    const int W = src.cols;
    // rows in parallel (a guide is made once per frame, on the frame's critical path)
    parallel_for_(Range(0, src.rows), [&](const Range& rows) {
    for (int y = rows.start; y < rows.end; y++)
    {
        const float* p0 = padded.ptr<float>(y) + 1;  // row above, p0[x] is (x, y-1)
        const float* p1 = padded.ptr<float>(y + 1) + 1;
        const float* p2 = padded.ptr<float>(y + 2) + 1;
        float* o = dst.ptr<float>(y);
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 quarter = vx_setall_f32(0.25f);
        for (; x <= W - VL; x += VL)
        {
            const v_float32 c = vx_load(p1 + x);
            v_float32 s = snnPick(vx_load(p0 + x), vx_load(p2 + x), c);
            s += snnPick(vx_load(p1 + x - 1), vx_load(p1 + x + 1), c);
            s += snnPick(vx_load(p0 + x - 1), vx_load(p2 + x + 1), c);
            s += snnPick(vx_load(p0 + x + 1), vx_load(p2 + x - 1), c);
            v_store(o + x, s * quarter);
        }
#endif
        for (; x < W; x++)
        {
            const float c = p1[x];
            o[x] = 0.25f * (snnPick(p0[x], p2[x], c) + snnPick(p1[x - 1], p1[x + 1], c) +
                            snnPick(p0[x - 1], p2[x + 1], c) + snnPick(p0[x + 1], p2[x - 1], c));
        }
    }
    });
}

void boundaryFromGradients(const Mat& smooth, double threshold, Mat& boundary)
{
    const int W = smooth.cols, H = smooth.rows;
    Mat padded, gx(H, W, CV_32F), gy(H, W, CV_32F), mag(H + 2, W + 2, CV_32F, Scalar(0));
    copyMakeBorder(smooth, padded, 1, 1, 1, 1, BORDER_REPLICATE);
    parallel_for_(Range(0, H), [&](const Range& rows) {
    for (int y = rows.start; y < rows.end; y++)
    {
        const float* p0 = padded.ptr<float>(y) + 1;
        const float* p1 = padded.ptr<float>(y + 1) + 1;
        const float* p2 = padded.ptr<float>(y + 2) + 1;
        float* ox = gx.ptr<float>(y);
        float* oy = gy.ptr<float>(y);
        float* om = mag.ptr<float>(y + 1) + 1; // mag has a zero frame: out-of-image neighbours are 0
        int x = 0;
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 half = vx_setall_f32(0.5f);
        for (; x <= W - VL; x += VL)
        {
            const v_float32 dx = (vx_load(p1 + x + 1) - vx_load(p1 + x - 1)) * half;
            const v_float32 dy = (vx_load(p2 + x) - vx_load(p0 + x)) * half;
            v_store(ox + x, dx);
            v_store(oy + x, dy);
            v_store(om + x, v_sqrt(dx * dx + dy * dy));
        }
#endif
        for (; x < W; x++)
        {
            const float dx = 0.5f * (p1[x + 1] - p1[x - 1]), dy = 0.5f * (p2[x] - p0[x]);
            ox[x] = dx;
            oy[x] = dy;
            om[x] = std::sqrt(dx * dx + dy * dy);
        }
    }
    });
    const float thr = (float)threshold;
    const float tan22 = 0.41421356f, tan67 = 2.41421356f;
    const int step = (int)(mag.step / sizeof(float));
    boundary.create(H, W, CV_8U);
    parallel_for_(Range(0, H), [&](const Range& rows) {
    for (int y = rows.start; y < rows.end; y++)
    {
        const float* ox = gx.ptr<float>(y);
        const float* oy = gy.ptr<float>(y);
        const float* m = mag.ptr<float>(y + 1) + 1;
        uchar* b = boundary.ptr<uchar>(y);
        for (int x = 0; x < W; x++)
        {
            const float v = m[x];
            if (!(v >= thr) || v <= 0.f)
            {
                b[x] = 0;
                continue;
            }
            const float ax = std::abs(ox[x]), ay = std::abs(oy[x]);
            int off; // neighbour offset (in mag) along the gradient, towards -x / -y
            if (ay <= tan22 * ax)
                off = 1;
            else if (ay > tan67 * ax)
                off = step;
            else
                off = (ox[x] > 0) == (oy[x] > 0) ? step + 1 : step - 1;
            b[x] = (v > m[x - off] && v >= m[x + off]) ? 255 : 0;
        }
    }
    });
}

void boundaryGuidedBand(const Mat& cost, int costRow0, int y0, int y1, int k, const Mat& codeH, const Mat& coefH,
                        const Mat& codeV, const Mat& coefV, Mat& out, BandScratch& scratch)
{
    const int W = cost.cols, H = codeH.rows;
    // Headers copied: a later get() may grow the buffer vector.
    Mat horizontal = scratch.get(0, cost.rows, W), iterate = scratch.get(1, cost.rows, W);
    for (int i = 1; i <= k; i++)
    {
        // Rows still needed after this iteration shrink by 2 per pass: iteration i outputs
        // [y0 - 2(k-i), y1 + 2(k-i)) and reads 2 rows more on each side (clipped to the image).
        const int h0 = std::max(0, y0 - 2 * (k - i + 1)), h1 = std::min(H, y1 + 2 * (k - i + 1));
        const int v0 = std::max(0, y0 - 2 * (k - i)), v1 = std::min(H, y1 + 2 * (k - i));
        const Mat& src = i == 1 ? cost : iterate;
        for (int y = h0; y < h1; y++)
            horizontalPass(src.ptr<float>(y - costRow0), horizontal.ptr<float>(y - costRow0),
                           coefH.ptr<float>(y), codeH.ptr<uchar>(y), W);
        for (int y = v0; y < v1; y++)
        {
            const float* r[5];
            for (int t = 0; t < 5; t++)
            {
                const int yy = y + t - 2;
                r[t] = yy >= 0 && yy < H ? horizontal.ptr<float>(yy - costRow0) : nullptr;
            }
            float* o = i == k ? out.ptr<float>(y - y0) : iterate.ptr<float>(y - costRow0);
            verticalPass(r, o, coefV.ptr<float>(y), codeV.ptr<uchar>(y), W);
        }
    }
}

#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
