// This file is part of the stereoview module.
// Matching cost (paper eq. 5-6), internal: the CPU cost row the plane sweep reads, and the
// device form of the input images and of the packed cost planes (src/opencl/matching_cost.cl).
#ifndef OPENCV_STEREOVIEW_SRC_MATCHING_COST_HPP
#define OPENCV_STEREOVIEW_SRC_MATCHING_COST_HPP

#include "precomp.hpp"
#include "ocl_runtime.hpp"

namespace cv {
namespace stereoview {
namespace detail {

/** a*b + c rounded as this translation unit's v_fma rounds it: once where the variant has fused
multiply-add (AVX2, AVX-512, AArch64), twice otherwise (SSE4.2). The scalar parts of a stage
(borders, lattice rows) use it so that every pixel follows the vector body's formula in every
variant. `static`: each translation unit keeps its own, compiled with its own flags. */
static inline float fmaAsSimd(float a, float b, float c)
{
#if CV_SIMD128
    return v_fma(v_setall_f32(a), v_setall_f32(b), v_setall_f32(c)).get0();
#else
    return a * b + c;
#endif
}

/** One TAD cost row: cost[x] for x in [0, W) of image row y, disparity d, view position s.
Shared by TruncatedAbsoluteDifference::compute() and the estimator's plane sweep. */
void tadCostRow(const ImagePlanes& left, const ImagePlanes& right, int y, int d, double s,
                int truncation, float* cost);

/** Rows [y0, y1) of the horizontal derivative of the luma of `im` (B, G, R or grey planes), for
the derivative term of CostSettings (sgm's cost, and the front end's): out(x) = (Y(x+1) - Y(x-1)) / 2 with the
columns clamped at the borders, Y = kLumaR R + (kLumaG G + kLumaB B) in one fma chain (a grey
plane is its own Y). One plane of y1 - y0 rows (row y at y - y0) with the padding of `im`
(replicated), so that tadCostRow() reads it as a grey image; `out` keeps its storage. Made
per block of rows, so the derivative never costs a whole image of memory. */
void lumaDerivativeRows(const ImagePlanes& im, int y0, int y1, ImagePlanes& out);

/** Rows [y0, y1) of both images of a pair as float planes with `pad` replicated columns (row y0
at 0; toPlanes()), and with `derivative` their luma derivatives (lumaDerivativeRows()): what
the CPU sweeps read per band or block of rows, so that the whole pair's planes are never held.
The outputs keep their storage. */
void pairRowPlanes(const Mat& left, const Mat& right, int y0, int y1, int pad, bool derivative, ImagePlanes& L,
                   ImagePlanes& R, ImagePlanes& dL, ImagePlanes& dR);

/** The front end's matching cost settings: the TAD truncated at `truncation`, blended as
(1 - w) TAD + w TAD' with the TAD of the luma derivative (lumaDerivativeRows()) when
derivativeWeight w > 0, TAD' truncated at `derivativeTruncation` grey levels. */
struct CostSettings
{
    int truncation = 32;
    float derivativeWeight = 0.f;
    int derivativeTruncation = 2;
    CostSettings() {}
    CostSettings(int t, float w, int td) : truncation(t), derivativeWeight(w), derivativeTruncation(td) {}
};

/** cost[x] += w (TAD'[x] - cost[x]) for row `yd` of the derivative planes (lumaDerivativeRows()
rows, so yd is relative to their first row), disparity d at view position s: the blend of
CostSettings, one rounding (v_fma), after tadCostRow() of the colour row. */
void derivativeCostRow(const ImagePlanes& dLeft, const ImagePlanes& dRight, int yd, int d, double s, float weight,
                       int truncation, float* cost);

/** The (integer, fraction) split of a sample offset, as tadCostRow() makes it for the samples
x + s*d (left) and x - (1-s)*d (right): i = floor(offset), f = offset - i rounded to float,
in double, f in [0, 1). An offset within 1e-9 of an integer is that integer (f = 0): s*d in
double misses it by an ulp for s = 1/3, 8/9, 0.3 ..., which would interpolate with a weight
of 1e-15 or round f up to 1. The fused box sweep checks its lattice against this split. */
inline void splitOffset(double offset, int& i, float& f)
{
    const double r = std::floor(offset + 0.5);
    if (std::abs(offset - r) < 1e-9)
    {
        i = (int)r;
        f = 0.f;
        return;
    }
    const double fl = std::floor(offset);
    i = (int)fl;
    f = (float)(offset - fl);
    if (f >= 1.f) // offset - fl within half a float ulp of 1
    {
        i++;
        f = 0.f;
    }
}

//! Interleaved image -> float (CN=1) or float4 B,G,R,0 (CN=3) pixels (to_pixels).
bool toPixels(const UMat& src, UMat& dst);

//! lumaDerivativeRows() of the whole image on the device (luma_derivative): to_pixels() output -> CV_32FC1.
bool lumaDerivativeDevice(const UMat& pix, int cn, UMat& out);
/** The device form of derivativeCostRow() on a packed plane (CV_32FC(npack), disparities
d0..d0+npack-1): TAD' of the derivative images into `scratch`, then blend_cost into `cost`. */
bool derivativeCostPacked(const UMat& dLeft, const UMat& dRight, int d0, int npack, double s, float weight,
                          int truncation, UMat& scratch, UMat& cost);

//! The input pair on the device, as given and as to_pixels() output (kept per thread).
struct DeviceImages
{
    UMat left, right;
    UMat& leftPix;
    UMat& rightPix;
    DeviceImages();
    //! Uploads (or views) the pair and converts it; false when the kernels do not take it.
    bool init(InputArray left, InputArray right);
};

/** The sample lattice of s in {0, 0.5, 1} (tad_cost_lattice in matching_cost.cl): every sample
x + s*d, x - (1-s)*d lies on a lattice of step 1/q. Built once per frame from the pixels. */
struct CostLattice
{
    int q = 0, la = 0, rb = 0, npack = 0;
    UMat& left;
    UMat& right;
    CostLattice();
    //! False (nothing built) for other s: the cost then takes tad_cost_x4.
    bool init(const UMat& leftPix, const UMat& rightPix, int cn, double s, int npack);
    String opts(int cn) const;

private:
    bool build(const UMat& pix, int cn, UMat& lat) const;
};

/** Cost of disparities d0 .. d0+npack-1 into `cost` (CV_32FC(npack)); lanes whose disparity
is beyond the range are computed anyway (the WTA ignores them). With a lattice (s = 0, 0.5, 1)
one vector load per lane group and channel; otherwise four pixels per work-item. */
bool tadCostPacked(const UMat& L, const UMat& R, int cn, int d0, int npack, double s, int truncation,
                   const CostLattice* lattice, UMat& cost);

} // namespace detail
}} // namespace cv::stereoview
#endif
