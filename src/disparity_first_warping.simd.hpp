// This file is part of the stereoview module.
// Disparity-first warping, the CPU rows (projection, crack closing, texture) and the left-right
// check: a dispatched file (see cpu_path.simd.hpp), called through disparityFirstWarpCpu() and
// crossCheckDisparities() in disparity_first_warping.cpp. No include guard.
#include "precomp.hpp"
#include "warping.hpp" // sampleLinear
#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#include "warping_rows.hpp" // loadPlanes, storePlanes, LaneRows (one variant per translation unit)
#endif

#include <cstring>

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! crossCheckDisparities() (warping.hpp): the left-right check in place on CV_32FC1 D0 and D1
//! (I0, I1: the images, for the silhouette rule of the rejected runs; empty: the background).
void crossCheckDisparities(Mat& D0, Mat& D1, float gap, const Mat& I0, const Mat& I1);

//! fillInvalidDisparities() (warping.hpp): runs of invalid pixels of a CV_32FC1 map take the background neighbour.
void fillInvalidDisparities(Mat& D, const Mat& I, bool rightCamera, float edgeJump);

/** DisparityFirstWarper::warp() on the host, after the left-right check, for the views at the
positions s[i]: view[i] (of I0's type), hole mask H[i] (CV_8UC1) and, unless Ds[i] is empty, the
view's disparity Ds[i] (CV_32FC1) of the pair I0, I1 through the CV_32FC1 maps D0 and D1 (D1
empty: D0 projected to the right view), all of one size and allocated by the caller. What does
not depend on s (the right map from D0, the maps without their mixed pixels, the float planes
of the images, the maps' window maxima) is made once per row for all the views. fillRightOnly
(D1 empty): the pixels of the right view that D0 does not describe take the background
neighbour, and the right camera projects them; before that, with rightConsistency > 0, the
pixels of that map whose colour disagrees with the left pixel it sends them to by more than
rightConsistency (dropInconsistentRight()) count as not described. */
void disparityFirstWarpCpu(const Mat& I0, const Mat& I1, const Mat& D0, const Mat& D1, const std::vector<double>& s,
                           float colorThreshold, float gapThreshold, float mixedPixelThreshold, bool cubic,
                           bool photometricHoles, bool fillRightOnly, float rightConsistency, std::vector<Mat>& view,
                           std::vector<Mat>& H, std::vector<Mat>& Ds);

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
namespace {

/* Step 1, projection of one disparity row to the view. Source pixel x with a valid d lands
   at p(x) = x + kd*d (left: kd = -s, right: kd = 1 - s). Two neighbours x, x+1 of one surface
   (|d(x+1) - d(x)| <= gap, order kept: p(x+1) > p(x)) span the segment [p(x), p(x+1)], and every
   lattice pixel on it takes the linearly interpolated disparity: a surface that the change of
   view stretches leaves no cracks, and a slanted plane gets its exact disparity. A side of a
   pixel without such a neighbour (a depth edge, an invalid neighbour, the image border) extends
   it by half a pixel, (p - 0.5, p] or (p, p + 0.5]: an isolated pixel lands on round(p) =
   floor(p + 0.5), the nearest lattice pixel. The z-buffer keeps the larger disparity. */
inline void zwrite(float* z, int W, int xi, float d)
{
    // A max, not a branch: where the two cameras' surfaces meet (D1 projected over D0's nearly
    // equal values) "d > z" is a coin toss for the branch predictor.
    if ((unsigned)xi < (unsigned)W)
    {
        const float old = z[xi];
        z[xi] = d > old ? d : old;
    }
}

//! Scratch of projectRow(): the positions and the reciprocal segment lengths of one row.
struct ProjectScratch
{
    std::vector<float> P, inv;
    explicit ProjectScratch(int W) : P(W), inv(W) {}
};

void projectRow(const float* D, int W, float kd, float gap, float* z, ProjectScratch& scratch)
{
    // Positions and reciprocal segment lengths first, in loops the compiler vectorises (the
    // same expressions as inline: the results do not change, the divisions leave the loop below).
    float* P = scratch.P.data();
    float* inv = scratch.inv.data();
    for (int x = 0; x < W; x++)
        P[x] = (float)x + kd * D[x];
    for (int x = 0; x + 1 < W; x++)
        inv[x] = 1.f / (P[x + 1] - P[x]);
    bool segLeft = false; // x-1 and x form a segment
    // (p - 0.5, p] of source pixel x, when no left segment covered it
    auto leftHalfPixel = [&](int x) {
        const float p = P[x];
        for (int xi = cvFloor(p - 0.5f) + 1; xi <= cvFloor(p); xi++)
            zwrite(z, W, xi, D[x]);
    };
    // One source pixel: its half-pixel extensions and its segment to x + 1.
    auto pixel = [&](int x) {
        const float d = D[x];
        if (!(d >= 0.f))
        {
            segLeft = false;
            return; // invalid: does not project
        }
        const float p = P[x];
        const int fp = cvFloor(p);
        bool segRight = false;
        float q = 0.f, dn = 0.f;
        if (x + 1 < W)
        {
            dn = D[x + 1];
            q = P[x + 1];
            segRight = dn >= 0.f && std::abs(dn - d) <= gap && q > p;
        }
        if (!segLeft)
            leftHalfPixel(x);
        if (segRight)
        {
            // (p, q]: the interpolated disparity
            const float r = inv[x];
            const int fq = cvFloor(q);
            // one explicit fma, as the vector path below and the device's contracted form:
            // the value must not depend on the compiler's contraction of a*b + c
            for (int xi = fp + 1; xi <= fq; xi++)
                zwrite(z, W, xi, fmaAsSimd(dn - d, ((float)xi - p) * r, d));
        }
        else // (p, p + 0.5]
        {
            const int e = cvFloor(p + 0.5f);
            for (int xi = fp + 1; xi <= e; xi++)
                zwrite(z, W, xi, d);
        }
        segLeft = segRight;
    };
    int x = 0;
#if CV_SIMD
    // The usual case, VL source pixels at a time: valid, each with a segment to its right
    // neighbour (one surface) that holds exactly one lattice pixel, floor(p) + 1. A run of such
    // pixels writes consecutive lattice pixels, with one load, max and store; the same values as
    // the pixel loop. A pixel that is not like that (a depth edge, a stretched or squeezed
    // surface) goes through the pixel loop, after the run before it; so do the borders.
    const int VL = v_float32::nlanes;
    const v_float32 vzero = vx_setzero_f32(), vgap = vx_setall_f32(gap);
    const v_int32 vione = vx_setall_s32(1);
    const v_float32 vlane = laneIndicesF();
    while (x + VL < W)
    {
        const int first = cvFloor(P[x]) + 1; // the lattice pixel of lane 0's segment
        if (first < 0 || first + VL > W)
        {
            for (int i = 0; i < VL; i++)
                pixel(x++);
            continue;
        }
        const v_float32 d = vx_load(D + x), dn = vx_load(D + x + 1);
        const v_float32 p = vx_load(P + x);
        const v_int32 fp = v_floor(p), fq = v_floor(vx_load(P + x + 1));
        const v_float32 good = (d >= vzero) & (dn >= vzero) & (v_abs(dn - d) <= vgap) &
                               v_reinterpret_as_f32(fq - fp == vione);
        const int bad = v_signmask(~good);
        // the run: lanes before the first one that is not like that
        const int run = bad ? (int)trailingZeros32((unsigned)bad) : VL;
        if (run > 0)
        {
            if (!segLeft) // lane 0's, as in pixel()
                leftHalfPixel(x);
            const v_float32 xi = v_cvt_f32(fp + vione);
            const v_float32 val = v_fma(dn - d, (xi - p) * vx_load(inv + x), d);
            const v_float32 old = vx_load(z + first);
            // lanes past the run store back what they read (the pixel loop writes them later)
            const v_float32 mine = vlane < vx_setall_f32((float)run);
            v_store(z + first, v_select(mine & (val > old), val, old));
            segLeft = true;
            x += run;
        }
        if (run < VL)
            pixel(x++);
    }
#endif
    for (; x < W; x++)
        pixel(x);
}

/* Step 2, crack closing on the projected row. A pixel is "open" when it is empty or more than
   `gap` behind the disparities on both sides of its run (background seen through a crack of
   the foreground). A run of one or two open pixels between valid neighbours zl = z[a-1],
   zr = z[b] with |zl - zr| <= gap (one surface) takes their disparity, interpolated linearly.
   Longer runs and runs between neighbours further apart (a depth gap) are left as they are. */
void closeCracks(float* z, int W, float gap)
{
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vgap = vx_setall_f32(gap), vzero = vx_setzero_f32();
#endif
    for (int a = 1; a < W - 1; a++)
    {
#if CV_SIMD
        // VL pixels at a time where none is behind its left neighbour (most of a row): no crack
        // starts there and nothing is written, so skipping them changes nothing
        while (a + VL <= W - 1)
        {
            const v_float32 zl = vx_load(z + a - 1);
            if (v_check_any((zl >= vzero) & (vx_load(z + a) < zl - vgap)))
                break;
            a += VL;
        }
        if (a >= W - 1)
            break;
#endif
        const float zl = z[a - 1];
        if (!(zl >= 0.f) || z[a] >= zl - gap)
            continue; // z[a] is not behind its left neighbour: no crack starts here
        for (int len = 1; len <= 2; len++)
        {
            const int b = a + len;
            if (b >= W)
                break;
            const float zr = z[b];
            if (!(zr >= 0.f) || std::abs(zl - zr) > gap)
                continue;
            const float behind = std::min(zl, zr) - gap;
            bool open = true;
            for (int x = a; x < b && open; x++)
                open = z[x] < behind; // INVALID_DISPARITY (-1) < behind as well
            if (!open)
                continue;
            for (int x = a; x < b; x++)
                z[x] = zl + (zr - zl) * (float)(x - a + 1) / (float)(len + 1);
            break;
        }
    }
}

/* Visibility of the view point (disparity d) in one camera whose disparity row is D, at the
   sample position p: 0 = not seen (D at both lattice neighbours of p further than `gap` from d),
   1 = seen next to an occluding edge (D within kEdgeRadius px of p holds a disparity more than
   `gap` above d: the sample may be a mixed foreground/background pixel of that camera),
   2 = seen clearly. */
const int kEdgeRadius = 2;
inline int sees(const float* D, int W, float p, float d, float gap)
{
    const int i = (int)std::floor(p);
    const int i0 = std::min(std::max(i, 0), W - 1), i1 = std::min(std::max(i + 1, 0), W - 1);
    if (!(std::abs(D[i0] - d) <= gap || std::abs(D[i1] - d) <= gap))
        return 0;
    const int a = std::max(i - kEdgeRadius + 1, 0), b = std::min(i + kEdgeRadius, W - 1);
    const float limit = d + gap;
    for (int k = a; k <= b; k++)
        if (D[k] > limit)
            return 1;
    return 2;
}

/* Texture sample at p on a row: cubic convolution (Keys, a = -0.75 as cv::INTER_CUBIC) over
   the four lattice neighbours, replicated border. Sharper than linear interpolation at the
   half-pixel positions that s = 0.5 and odd disparities give; exact at integer p. */

template <typename T>
inline void sampleCubic(const T* row, int W, int cn, float p, float* out)
{
    const float fl = std::floor(p), t = p - fl;
    const int i = (int)fl;
    const float A = -0.75f;
    const float w0 = ((A * (t + 1.f) - 5.f * A) * (t + 1.f) + 8.f * A) * (t + 1.f) - 4.f * A;
    const float w1 = ((A + 2.f) * t - (A + 3.f)) * t * t + 1.f;
    const float u = 1.f - t;
    const float w2 = ((A + 2.f) * u - (A + 3.f)) * u * u + 1.f;
    const float w3 = 1.f - w0 - w1 - w2;
    const int Wm1 = W - 1;
    const int x0 = std::min(std::max(i - 1, 0), Wm1), x1 = std::min(std::max(i, 0), Wm1),
              x2 = std::min(std::max(i + 1, 0), Wm1), x3 = std::min(std::max(i + 2, 0), Wm1);
    for (int c = 0; c < cn; c++)
        out[c] = w0 * (float)row[x0 * cn + c] + w1 * (float)row[x1 * cn + c] + w2 * (float)row[x2 * cn + c] +
                 w3 * (float)row[x3 * cn + c];
}

struct Params
{
    int W, cn;
    float s, l, gap;
    bool cubic;
    bool photometricHoles; // seen by both, samples further apart than l: a hole (z keeps d)
    const float* g; // luma weights (B, G, R) or 1 for grey
};

/* Step 3, texture: per view pixel x with d = z[x], the left sample at x + s*d and the right one
   at x - (1-s)*d; blend where both cameras see the point and agree, one camera otherwise. */
template <typename T>
void textureRow(const Params& p, const T* I0, const T* I1, const float* D0, const float* D1, float* z, T* V,
                uchar* H, int xStart = 0)
{
    const int W = p.W, cn = p.cn;
    const float s = p.s, s1 = 1.f - p.s, Wm1 = (float)(W - 1);
    const bool preferLeft = s <= 0.5f;
    float v0[3], v1[3];
    for (int x = xStart; x < W; x++)
    {
        const float d = z[x];
        int visL = 0, visR = 0;
        float p0 = 0.f, p1 = 0.f;
        if (d >= 0.f)
        {
            p0 = (float)x + s * d;
            p1 = (float)x - s1 * d;
            visL = p0 <= Wm1 ? sees(D0, W, p0, d, p.gap) : 0;
            visR = p1 >= 0.f ? sees(D1, W, p1, d, p.gap) : 0;
            // a clear view beats one next to an occluding edge (mixed pixels at depth edges)
            if (visL == 2 && visR == 1)
                visR = 0;
            else if (visR == 2 && visL == 1)
                visL = 0;
        }
        const bool inL = visL > 0, inR = visR > 0;
        T* out = V + x * cn;
        if (!inL && !inR)
        {
            for (int c = 0; c < cn; c++)
                out[c] = T(0);
            H[x] = 255;
            z[x] = INVALID_DISPARITY;
            continue;
        }
        H[x] = 0;
        // photometric holes: both samples inside the images (whatever the visibility, which
        // estimated maps get wrong too) and further apart than l
        const bool test = p.photometricHoles && p0 <= Wm1 && p1 >= 0.f;
        if (inL || test)
            p.cubic ? sampleCubic(I0, W, cn, p0, v0) : sampleLinear(I0, W, cn, p0, v0);
        if (inR || test)
            p.cubic ? sampleCubic(I1, W, cn, p1, v1) : sampleLinear(I1, W, cn, p1, v1);
        bool blend = inL && inR;
        if (blend || test)
        {
            float diff = 0.f;
            for (int c = 0; c < cn; c++)
                diff += p.g[c] * std::abs(v0[c] - v1[c]);
            if (test && diff > p.l)
            {
                // InverseWarper's hole detection: the disparity (kept in z) is doubtful
                for (int c = 0; c < cn; c++)
                    out[c] = T(0);
                H[x] = 255;
                continue;
            }
            blend = blend && diff <= p.l;
        }
        if (blend)
            for (int c = 0; c < cn; c++)
                out[c] = saturate_cast<T>(s1 * v0[c] + s * v1[c]);
        else
        {
            const float* v = (inL && (preferLeft || !inR)) ? v0 : v1;
            for (int c = 0; c < cn; c++)
                out[c] = saturate_cast<T>(v[c]);
        }
    }
}

//! One row of a camera's image for the fill of unknown disparities: CV_8U or CV_32F, cn channels;
//! no row (the background throughout) for an empty image.
struct FillColours
{
    const uchar* row;
    int depth, cn;
    static FillColours of(const Mat& I, int y) { return FillColours{ I.empty() ? nullptr : I.ptr(y), I.depth(), I.channels() }; }
    //! Sum over the channels of |I(i) - I(j)|, in float (exact for 8-bit images).
    float distance(int i, int j) const
    {
        float s = 0.f;
        for (int c = 0; c < cn; c++)
            s += depth == CV_8U ? std::abs((float)row[i * cn + c] - (float)row[j * cn + c])
                                : std::abs(((const float*)row)[i * cn + c] - ((const float*)row)[j * cn + c]);
        return s;
    }
};

/* Runs of flagged pixels take the smaller (background) of the valid disparities on their two
   ends. With edgeJump > 0 and the camera's image row, a run on the side of a depth edge where its
   camera has no half-occlusions (its end on that side nearer than the other end by more than
   edgeJump: the left end for the left camera, `rightCamera` false; the right end for the right
   camera) is the nearer surface's silhouette first: from that end inwards, its pixels take the
   nearer disparity while their colour is at least as close to the nearer end's pixel as to the
   farther end's, and the rest of the run the farther one. */
void fillBackground(float* d, const uchar* flag, int W, bool rightCamera, float edgeJump, const FillColours& colours)
{
    int x = 0;
    while (x < W)
    {
        if (!flag[x])
        {
            x++;
            continue;
        }
        const int a = x;
        while (x < W && flag[x])
            x++;
        const float l = a > 0 ? d[a - 1] : -1.f, r = x < W ? d[x] : -1.f;
        const float v = l >= 0.f && r >= 0.f ? std::min(l, r) : std::max(l, r);
        int k0 = a, k1 = x; // the pixels [k0, k1) take v
        if (colours.row && edgeJump > 0.f && l >= 0.f && r >= 0.f && (rightCamera ? r - l : l - r) > edgeJump)
        {
            // from the nearer end inwards (the far end is the run's other neighbour)
            const int step = rightCamera ? -1 : 1, near = rightCamera ? x : a - 1, far = rightCamera ? a - 1 : x;
            int k = near + step;
            for (; k != far && colours.distance(k, near) <= colours.distance(k, far); k += step)
                d[k] = std::max(l, r);
            if (rightCamera)
                k1 = k + 1;
            else
                k0 = k;
        }
        for (int k = k0; k < k1; k++)
            d[k] = v >= 0.f ? v : INVALID_DISPARITY;
    }
}

//! The runs of invalid pixels of row d take the background neighbour (flag: W bytes of scratch).
void fillInvalidRow(float* d, uchar* flag, int W, bool rightCamera, float edgeJump, const FillColours& colours)
{
    for (int x = 0; x < W; x++)
        flag[x] = d[x] < 0.f;
    fillBackground(d, flag, W, rightCamera, edgeJump, colours);
}

/* Without D1 (DisparityFirstWarper::setRightConsistencyThreshold): the right camera's row d of
   D0 projected to s = 1 loses every pixel x whose colour I1(x) differs from the left sample
   I0(x + d(x)) (linear) by more than l (luma-weighted sum of the channels' absolute differences,
   the texture step's test). There the right camera sees a surface the left one does not (one
   beyond the left image's border, or hidden behind a nearer one in the left view), which the
   z-buffer of D0 cannot know; the fill then treats the pixel as the right camera's own. */
template <typename T>
void dropInconsistentRight(float* d, const T* I0, const T* I1, int W, int cn, const float* g, float l, int x0 = 0)
{
    float v0[3];
    for (int x = x0; x < W; x++)
    {
        if (!(d[x] >= 0.f))
            continue;
        sampleLinear(I0, W, cn, (float)x + d[x], v0);
        float diff = 0.f;
        for (int c = 0; c < cn; c++)
            diff += g[c] * std::abs(v0[c] - (float)I1[x * cn + c]);
        if (diff > l)
            d[x] = INVALID_DISPARITY;
    }
}

#if CV_SIMD
/* dropInconsistentRight() VL pixels at a time on the rows' float planes L, R (loadPlanes); the
   left samples of lanes on one or two runs of consecutive pixels are contiguous loads
   (LaneRows), the others gathers. Returns where the scalar tail starts. */
int dropInconsistentRightSimd(float* d, const float* const* L, const float* const* R, int W, int cn, const float* g,
                              float l)
{
    const int VL = v_float32::nlanes;
    const v_float32 vl = vx_setall_f32(l), vzero = vx_setzero_f32(), vinv = vx_setall_f32(INVALID_DISPARITY);
    const v_int32 vWm1 = vx_setall_s32(W - 1), vizero = vx_setzero_s32(), vione = vx_setall_s32(1);
    const v_int32 vlaneI = laneIndices();
    const v_float32 vlane = laneIndicesF();
    v_float32 vg[3];
    for (int c = 0; c < cn; c++)
        vg[c] = vx_setall_f32(g[c]);
    int x = 0;
    for (; x <= W - VL; x += VL)
    {
        const v_float32 dv = vx_load(d + x);
        const v_float32 valid = dv >= vzero;
        const v_float32 p = vx_setall_f32((float)x) + vlane + v_max(dv, vzero);
        const v_int32 i = v_floor(p);
        const v_float32 t = p - v_cvt_f32(i);
        const v_int32 a = v_min(v_max(i, vizero), vWm1), b = v_min(v_max(i + vione, vizero), vWm1);
        const LaneRows rows(i, vlaneI, 0, W - VL - 1);
        v_float32 diff = vzero;
        for (int c = 0; c < cn; c++)
        {
            const v_float32 lo = rows.at(L[c], a, 0), hi = rows.at(L[c], b, 1);
            diff = v_fma(vg[c], v_absdiff(lo + t * (hi - lo), vx_load(R[c] + x)), diff);
        }
        v_store(d + x, v_select(valid & (diff > vl), vinv, dv));
    }
    return x;
}
#endif

/* Mixed pixels (DisparityFirstWarper::setMixedPixelThreshold): out = the row D with every valid
   pixel that has a pixel nearer by more than `jump` within kEdgeRadius on its row made invalid.
   Such a pixel lies on the background side of a depth edge, and its colour may be partly the
   foreground's: it is neither projected nor taken as seen by its camera, so that the other
   camera, or the hole handling from the background, renders its place (no ghost contour beside
   the foreground). */
void dropMixedPixels(const float* D, int W, float jump, float* out)
{
    CV_StaticAssert(kEdgeRadius == 2, "dropMixedPixels: the vector loop is unrolled for kEdgeRadius = 2");
    // the nearest (largest) disparity within kEdgeRadius decides; invalid pixels (< 0) are never
    // nearer: d >= 0 > D - jump
    auto scalarAt = [&](int x) {
        const float d = D[x];
        float m = d;
        for (int k = std::max(x - kEdgeRadius, 0); k <= std::min(x + kEdgeRadius, W - 1); k++)
            m = std::max(m, D[k]);
        out[x] = d >= 0.f && m - d > jump ? INVALID_DISPARITY : d;
    };
    int x = 0;
    for (; x < std::min(kEdgeRadius, W); x++)
        scalarAt(x);
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vjump = vx_setall_f32(jump), vzero = vx_setzero_f32(), vinv = vx_setall_f32(INVALID_DISPARITY);
    for (; x + VL + kEdgeRadius <= W; x += VL)
    {
        const v_float32 d = vx_load(D + x);
        const v_float32 m = v_max(v_max(v_max(vx_load(D + x - 2), vx_load(D + x - 1)),
                                        v_max(vx_load(D + x + 1), vx_load(D + x + 2))),
                                  d);
        v_store(out + x, v_select((d >= vzero) & (m - d > vjump), vinv, d));
    }
#endif
    for (; x < W; x++)
        scalarAt(x);
}

#if CV_SIMD
//! mx[i] = the largest D over [i - kEdgeRadius + 1, i + kEdgeRadius] (clamped): the edge test of sees().
void windowMax(const float* D, int W, float* mx)
{
    CV_StaticAssert(kEdgeRadius == 2, "windowMax: the interior loop is unrolled for kEdgeRadius = 2");
    int i = 0;
    const int VL = v_float32::nlanes;
    for (; i < 1; i++)
        mx[i] = std::max(std::max(D[0], D[std::min(1, W - 1)]), D[std::min(2, W - 1)]);
    for (; i + VL + 2 <= W; i += VL)
        v_store(mx + i, v_max(v_max(vx_load(D + i - 1), vx_load(D + i)), v_max(vx_load(D + i + 1), vx_load(D + i + 2))));
    for (; i < W; i++)
    {
        const int a = std::max(i - kEdgeRadius + 1, 0), b = std::min(i + kEdgeRadius, W - 1);
        float m = D[a];
        for (int k = a + 1; k <= b; k++)
            m = std::max(m, D[k]);
        mx[i] = m;
    }
}

/* textureRow() with universal intrinsics, VL view pixels at a time, on float planes L, R of
   the inputs: the same tests and arithmetic (cubic weights included), lane by lane. Writes
   the float planes `out`, H and z for x < the returned end; the scalar loop does the rest. */
int textureRowSimd(const Params& p, const float* const* L, const float* const* R, const float* D0, const float* D1,
                   const float* mx0, const float* mx1, float* z, float* const* out, uchar* H)
{
    const int W = p.W, cn = p.cn, VL = v_float32::nlanes;
    const v_float32 vs = vx_setall_f32(p.s), vs1 = vx_setall_f32(1.f - p.s), vgap = vx_setall_f32(p.gap),
                    vl = vx_setall_f32(p.l), vzero = vx_setzero_f32(), vone = vx_setall_f32(1.f),
                    vWm1f = vx_setall_f32((float)(W - 1)), vinv = vx_setall_f32(INVALID_DISPARITY);
    const v_int32 vWm1 = vx_setall_s32(W - 1), vizero = vx_setzero_s32(), vione = vx_setall_s32(1);
    const bool preferLeft = p.s <= 0.5f;
    const v_int32 vlaneI = laneIndices();
    const v_float32 vlane = laneIndicesF();
    // the taps read beside a sample: [i - 1, i + 2] (cubic), [i, i + 1] (linear)
    const int tapsBefore = p.cubic ? 1 : 0, tapsAfter = p.cubic ? 2 : 1;
    v_float32 vg[3];
    for (int c = 0; c < cn; c++)
        vg[c] = vx_setall_f32(p.g[c]);
    const float A = -0.75f;
    const v_float32 vA = vx_setall_f32(A), vA2 = vx_setall_f32(A + 2.f), vA3 = vx_setall_f32(A + 3.f),
                    v5A = vx_setall_f32(5.f * A), v8A = vx_setall_f32(8.f * A), v4A = vx_setall_f32(4.f * A);
    int maskBuf[v_int32::nlanes];
    int x = 0;
    for (; x <= W - VL; x += VL)
    {
        const v_float32 d = vx_load(z + x);
        const v_float32 valid = d >= vzero;
        const v_float32 dd = v_max(d, vzero);
        const v_float32 xf = vx_setall_f32((float)x) + vlane;
        const v_float32 p0 = xf + vs * dd, p1 = xf - vs1 * dd;
        const v_int32 i0 = v_floor(p0), i1 = v_floor(p1);
        // Lanes whose samples lie on one or two runs of consecutive pixels (one surface, the
        // usual case), away from the borders: the table reads below are contiguous loads, the
        // same values as the clamped gathers (LaneRows, warping_rows.hpp).
        const LaneRows rows0(i0, vlaneI, tapsBefore, W - VL - tapsAfter), rows1(i1, vlaneI, tapsBefore, W - VL - tapsAfter);
        auto at0 = [&](const float* tab, const v_int32& idx, int off) { return rows0.at(tab, idx, off); };
        auto at1 = [&](const float* tab, const v_int32& idx, int off) { return rows1.at(tab, idx, off); };
        // visibility (sees()): 0 / 1 (next to an occluding edge) / 2
        const v_int32 a0 = v_min(v_max(i0, vizero), vWm1), b0 = v_min(v_max(i0 + vione, vizero), vWm1);
        const v_int32 a1 = v_min(v_max(i1, vizero), vWm1), b1 = v_min(v_max(i1 + vione, vizero), vWm1);
        const v_float32 lim = dd + vgap;
        v_float32 inL = valid & (p0 <= vWm1f) &
                        ((v_abs(at0(D0, a0, 0) - dd) <= vgap) | (v_abs(at0(D0, b0, 1) - dd) <= vgap));
        v_float32 inR = valid & (p1 >= vzero) &
                        ((v_abs(at1(D1, a1, 0) - dd) <= vgap) | (v_abs(at1(D1, b1, 1) - dd) <= vgap));
        const v_float32 edgeL = at0(mx0, a0, 0) > lim, edgeR = at1(mx1, a1, 0) > lim;
        // a clear view beats one next to an occluding edge
        const v_float32 clearL = inL & ~edgeL, clearR = inR & ~edgeR;
        const v_float32 dropR = clearL & inR & edgeR, dropL = clearR & inL & edgeL;
        inL = inL & ~dropL;
        inR = inR & ~dropR;
        // samples
        v_float32 v0[3], v1[3];
        const v_float32 t0 = p0 - v_cvt_f32(i0), t1 = p1 - v_cvt_f32(i1);
        if (p.cubic)
        {
            v_float32 w0[4], w1[4];
            const v_float32* tt[2] = { &t0, &t1 };
            v_float32* ww[2] = { w0, w1 };
            for (int k = 0; k < 2; k++)
            {
                const v_float32 t = *tt[k], tp = t + vone, u = vone - t;
                v_float32* w = ww[k];
                w[0] = ((vA * tp - v5A) * tp + v8A) * tp - v4A;
                w[1] = (vA2 * t - vA3) * t * t + vone;
                w[2] = (vA2 * u - vA3) * u * u + vone;
                w[3] = vone - w[0] - w[1] - w[2];
            }
            const v_int32 m10 = v_min(v_max(i0 - vione, vizero), vWm1), m20 = v_min(v_max(i0 + vione + vione, vizero), vWm1);
            const v_int32 m11 = v_min(v_max(i1 - vione, vizero), vWm1), m21 = v_min(v_max(i1 + vione + vione, vizero), vWm1);
            for (int c = 0; c < cn; c++)
            {
                v0[c] = w0[0] * at0(L[c], m10, -1) + w0[1] * at0(L[c], a0, 0) + w0[2] * at0(L[c], b0, 1) +
                        w0[3] * at0(L[c], m20, 2);
                v1[c] = w1[0] * at1(R[c], m11, -1) + w1[1] * at1(R[c], a1, 0) + w1[2] * at1(R[c], b1, 1) +
                        w1[3] * at1(R[c], m21, 2);
            }
        }
        else
            for (int c = 0; c < cn; c++)
            {
                const v_float32 l0 = at0(L[c], a0, 0), h0 = at0(L[c], b0, 1), l1 = at1(R[c], a1, 0), h1 = at1(R[c], b1, 1);
                v0[c] = l0 + t0 * (h0 - l0);
                v1[c] = l1 + t1 * (h1 - l1);
            }
        v_float32 diff = vzero;
        for (int c = 0; c < cn; c++)
            diff = v_fma(vg[c], v_absdiff(v0[c], v1[c]), diff);
        const v_float32 blend = inL & inR & (diff <= vl);
        const v_float32 useLeft = preferLeft ? inL : (inL & ~inR);
        const v_float32 any = inL | inR;
        // photometric holes: both samples inside, further apart than l; not rendered, z keeps d
        const v_float32 shown =
            p.photometricHoles ? any & ~((p0 <= vWm1f) & (p1 >= vzero) & ~(diff <= vl)) : any;
        for (int c = 0; c < cn; c++)
        {
            const v_float32 one = v_select(useLeft, v0[c], v1[c]);
            const v_float32 v = v_select(blend, vs1 * v0[c] + vs * v1[c], one);
            v_store(out[c] + x, v_select(shown, v, vzero));
        }
        v_store(z + x, v_select(any, d, vinv));
        v_store(maskBuf, v_reinterpret_as_s32(shown));
        for (int i = 0; i < VL; i++)
            H[x + i] = (uchar)~maskBuf[i]; // seen lanes are all ones -> 0, the others -> 255
    }
    return x;
}
#endif

} // namespace

/* Left-right consistency (crossCheck on, D0 and D1 given): a left pixel x whose match
   x - D0(x) in the right view has a disparity further than `gap` from D0(x) is rejected, and
   likewise a right pixel x1 whose match x1 + D1(x1) disagrees. Both maps are read before either
   is changed. Estimated maps are wrong at half-occlusions (the front end has no visibility
   model); a rejected run takes the smaller disparity of its two ends (the background, which
   is what a half-occlusion shows), as DIBR renderers fill StereoSGBM's rejected pixels.
   Measured (forward, venus/teddy/cones/Books/Moebius/Reindeer x tr/sq/bo, mean NRMSE all /
   nonocc): rejected pixels left as holes 2.571 / 1.717, filled with the background 2.543 / 1.621. */
void crossCheckDisparities(Mat& D0, Mat& D1, float gap, const Mat& I0, const Mat& I1)
{
    const int W = D0.cols;
    parallel_for_(Range(0, D0.rows), [&](const Range& r) {
        std::vector<uchar> bad0(W), bad1(W);
        for (int y = r.start; y < r.end; y++)
        {
            float* d0 = D0.ptr<float>(y);
            float* d1 = D1.ptr<float>(y);
            for (int x = 0; x < W; x++)
            {
                const float a = d0[x], b = d1[x];
                const int x1 = (int)std::floor((float)x - a + 0.5f), x0 = (int)std::floor((float)x + b + 0.5f);
                bad0[x] = a >= 0.f && !((unsigned)x1 < (unsigned)W && std::abs(d1[x1] - a) <= gap);
                bad1[x] = b >= 0.f && !((unsigned)x0 < (unsigned)W && std::abs(d0[x0] - b) <= gap);
            }
            for (int x = 0; x < W; x++)
            {
                if (bad0[x])
                    d0[x] = INVALID_DISPARITY;
                if (bad1[x])
                    d1[x] = INVALID_DISPARITY;
            }
            // the rejected runs take the background neighbour (half-occlusions are background),
            // a run beside a depth step where its camera has no half-occlusions the nearer
            // surface's silhouette first (fillBackground(); with the images)
            fillBackground(d0, bad0.data(), W, false, gap, FillColours::of(I0, y));
            fillBackground(d1, bad1.data(), W, true, gap, FillColours::of(I1, y));
        }
    });
}

/* Unknown disparities (DisparityFirstWarper::setFillInvalid): a run of invalid pixels on a row
   takes the smaller of the valid disparities on its two ends (the one end there is, at the
   image border; a row without any stays invalid), as DIBR renderers fill the invalid pixels
   of StereoSGBM and of ground truth before projecting. */
void fillInvalidDisparities(Mat& D, const Mat& I, bool rightCamera, float edgeJump)
{
    const int W = D.cols;
    CV_Assert(I.empty() || (I.size() == D.size() && (I.depth() == CV_8U || I.depth() == CV_32F)));
    parallel_for_(Range(0, D.rows), [&](const Range& r) {
        std::vector<uchar> bad(W);
        for (int y = r.start; y < r.end; y++)
        {
            fillInvalidRow(D.ptr<float>(y), bad.data(), W, rightCamera, edgeJump, FillColours::of(I, y));
        }
    });
}

void disparityFirstWarpCpu(const Mat& I0, const Mat& I1, const Mat& D0, const Mat& D1, const std::vector<double>& s,
                           float colorThreshold, float gapThreshold, float mixedPixelThreshold, bool cubic,
                           bool photometricHoles, bool fillRightOnly, float rightConsistency, std::vector<Mat>& view,
                           std::vector<Mat>& H, std::vector<Mat>& Ds)
{
    static const float gray[1] = { 1.f };
    static const float luma[3] = { kLumaB, kLumaG, kLumaR };
    const int W = I0.cols, type = I0.type(), nViews = (int)s.size();
    CV_Assert(view.size() == s.size() && H.size() == s.size() && Ds.size() == s.size());
    const bool haveD1 = !D1.empty();
    Params p;
    p.W = W;
    p.cn = CV_MAT_CN(type);
    p.s = 0.f; // per view below
    p.l = colorThreshold;
    p.gap = gapThreshold;
    p.g = p.cn == 1 ? gray : luma;
    p.cubic = cubic;
    p.photometricHoles = photometricHoles;
    const bool is8u = CV_MAT_DEPTH(type) == CV_8U;
    bool between = false; // a view that is neither camera
    for (double v : s)
        between = between || (v != 0.0 && v != 1.0);

    const int cn = p.cn;
    // D1 empty: the right camera's disparity is D0 projected to s = 1; with fillRightOnly its
    // unknown pixels (seen by the right camera only) take the background neighbour, and it is
    // projected to the view like a given D1
    const bool projectD1 = haveD1 || fillRightOnly;
    const bool mixed = mixedPixelThreshold > 0.f;
    // the colour test of the right map made from D0 (it reads the images' rows too)
    const bool testRight = !haveD1 && fillRightOnly && rightConsistency > 0.f;
    parallel_for_(Range(0, I0.rows), [&](const Range& r) {
        std::vector<float> zbuf(W), rbuf(W), mbuf(mixed ? 2 * W : 0);
        std::vector<uchar> unknown(fillRightOnly && !haveD1 ? W : 0);
        ProjectScratch proj(W);
        float* z = zbuf.data();
#if CV_SIMD
        // per-row float planes of the inputs and the view, window maxima of D0, D1
        std::vector<float> buf((size_t)W * (3 * cn + 2));
        float* Lp[3];
        float* Rp[3];
        float* Op[3];
        for (int c = 0; c < cn; c++)
        {
            Lp[c] = buf.data() + (size_t)c * W;
            Rp[c] = buf.data() + (size_t)(cn + c) * W;
            Op[c] = buf.data() + (size_t)(2 * cn + c) * W;
        }
        float* mx0 = buf.data() + (size_t)3 * cn * W;
        float* mx1 = mx0 + W;
#endif
        for (int y = r.start; y < r.end; y++)
        {
            const float* d0 = D0.ptr<float>(y);
#if CV_SIMD
            if (between || testRight)
            {
                if (is8u)
                {
                    loadPlanes(I0.ptr<uchar>(y), cn, W, Lp);
                    loadPlanes(I1.ptr<uchar>(y), cn, W, Rp);
                }
                else
                {
                    loadPlanes(I0.ptr<float>(y), cn, W, Lp);
                    loadPlanes(I1.ptr<float>(y), cn, W, Rp);
                }
            }
#endif
            // the right camera's disparity: D1, or D0 projected to s = 1
            const float* d1 = nullptr;
            if (haveD1)
                d1 = D1.ptr<float>(y);
            else
            {
                std::fill(rbuf.begin(), rbuf.end(), INVALID_DISPARITY);
                projectRow(d0, W, -1.f, p.gap, rbuf.data(), proj);
                closeCracks(rbuf.data(), W, p.gap);
                if (fillRightOnly)
                {
                    if (testRight)
                    {
                        int x0 = 0;
#if CV_SIMD
                        x0 = dropInconsistentRightSimd(rbuf.data(), Lp, Rp, W, cn, p.g, rightConsistency);
#endif
                        if (is8u)
                            dropInconsistentRight(rbuf.data(), I0.ptr<uchar>(y), I1.ptr<uchar>(y), W, cn, p.g,
                                                  rightConsistency, x0);
                        else
                            dropInconsistentRight(rbuf.data(), I0.ptr<float>(y), I1.ptr<float>(y), W, cn, p.g,
                                                  rightConsistency, x0);
                    }
                    fillInvalidRow(rbuf.data(), unknown.data(), W, true, p.gap, FillColours::of(I1, y));
                }
                d1 = rbuf.data();
            }
            for (int v = 0; v < nViews; v++)
                if (s[v] == 0.0 || s[v] == 1.0)
                {
                    // the view is one of the cameras: its image, its disparity (exact)
                    const bool l = s[v] == 0.0;
                    const Mat& I = l ? I0 : I1;
                    const float* d = l ? d0 : d1;
                    std::memcpy(view[v].ptr(y), I.ptr(y), (size_t)W * I.elemSize());
                    std::memset(H[v].ptr(y), 0, W);
                    if (!Ds[v].empty())
                        std::memcpy(Ds[v].ptr(y), d, W * sizeof(float));
                }
            if (!between)
                continue;
            // the row's data of every view between the cameras
            if (mixed)
            {
                // both cameras' maps without their mixed pixels, for the projection and the texture
                dropMixedPixels(d0, W, mixedPixelThreshold, mbuf.data());
                dropMixedPixels(d1, W, mixedPixelThreshold, mbuf.data() + W);
                d0 = mbuf.data();
                d1 = mbuf.data() + W;
            }
#if CV_SIMD
            windowMax(d0, W, mx0);
            windowMax(d1, W, mx1);
#endif
            for (int v = 0; v < nViews; v++)
            {
                if (s[v] == 0.0 || s[v] == 1.0)
                    continue;
                Params pv = p;
                pv.s = (float)s[v];
                uchar* h = H[v].ptr<uchar>(y);
                std::fill(zbuf.begin(), zbuf.end(), INVALID_DISPARITY);
                projectRow(d0, W, -pv.s, pv.gap, z, proj);
                if (projectD1)
                    projectRow(d1, W, 1.f - pv.s, pv.gap, z, proj);
                closeCracks(z, W, pv.gap);
                int x0 = 0;
#if CV_SIMD
                x0 = textureRowSimd(pv, Lp, Rp, d0, d1, mx0, mx1, z, Op, h);
                if (is8u)
                    storePlanes(Op, cn, x0, view[v].ptr<uchar>(y));
                else
                    storePlanes(Op, cn, x0, view[v].ptr<float>(y));
#endif
                if (is8u)
                    textureRow<uchar>(pv, I0.ptr<uchar>(y), I1.ptr<uchar>(y), d0, d1, z, view[v].ptr<uchar>(y), h, x0);
                else
                    textureRow<float>(pv, I0.ptr<float>(y), I1.ptr<float>(y), d0, d1, z, view[v].ptr<float>(y), h, x0);
                if (!Ds[v].empty())
                    std::memcpy(Ds[v].ptr(y), z, W * sizeof(float));
            }
        }
    });
}
#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
