// This file is part of the stereoview module.
// Boundary-guided aggregation (BO, paper 3.3.3; Gong and Yang's real-time variant): a boundary
// map computed once per guide image steers a per-pixel choice among three 5-tap kernels,
// iterated k times horizontally then vertically (window 4k + 1).
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {
namespace {

//! Kernel choice codes; the weights of tap offsets -2..+2 are (a, a, 1, 2-a, 2-a) / 5.
enum KernelCode : uchar { KERNEL_LEFT_EDGE = 0 /* wl */, KERNEL_FULL = 1 /* wf */, KERNEL_RIGHT_EDGE = 2 /* wr */ };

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

/** One pass of the 3x3 symmetric nearest-neighbour filter (Harwood et al.): from each of the
four pixel pairs symmetric about the centre take the one closer to the centre value, output
the mean of the four. Border replicated. */
void symmetricNeighbourhoodFilter(const Mat& src, Mat& dst)
{
    Mat padded;
    copyMakeBorder(src, padded, 1, 1, 1, 1, BORDER_REPLICATE);
    dst.create(src.size(), CV_32F);
    const int W = src.cols;
    for (int y = 0; y < src.rows; y++)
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
}

/** Central-difference gradients (grey levels per pixel, border replicated), their magnitude,
non-maximum suppression along the gradient direction quantised to 0/45/90/135 degrees, and the
threshold. Of two equal maxima side by side the first (left/upper) one is kept, so a step
edge gives a one-pixel line. */
void boundaryFromGradients(const Mat& smooth, double threshold, Mat& boundary)
{
    const int W = smooth.cols, H = smooth.rows;
    Mat padded, gx(H, W, CV_32F), gy(H, W, CV_32F), mag(H + 2, W + 2, CV_32F, Scalar(0));
    copyMakeBorder(smooth, padded, 1, 1, 1, 1, BORDER_REPLICATE);
    for (int y = 0; y < H; y++)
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
    const float thr = (float)threshold;
    const float tan22 = 0.41421356f, tan67 = 2.41421356f;
    const int step = (int)(mag.step / sizeof(float));
    boundary.create(H, W, CV_8U);
    for (int y = 0; y < H; y++)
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
}

//! Kernel code of a tap line: an edge "left" when a boundary pixel is at offset -1 or -2.
inline uchar kernelCode(bool edgeBefore, bool edgeAfter)
{
    return edgeBefore == edgeAfter ? KERNEL_FULL : (edgeBefore ? KERNEL_LEFT_EDGE : KERNEL_RIGHT_EDGE);
}

/** One 5-tap pass on the in-image taps of a line, renormalised: `c[k]` is the tap at offset
k - 2, `inside[k]` whether it lies in the image. */
inline float clippedTaps(const float* c, const bool* inside, uchar code)
{
    const float a = (float)code, w[5] = { a, a, 1.f, 2.f - a, 2.f - a };
    float s = 0.f, n = 0.f;
    for (int k = 0; k < 5; k++)
        if (inside[k])
        {
            s += w[k] * c[k];
            n += w[k];
        }
    return s / n; // the centre tap (weight 1) is always inside
}

/** Horizontal pass of one row: o[x] = sum of the chosen kernel over in[x-2..x+2].
`coef` holds a/5 per pixel: o = c0/5 + 2(c1+c2)/5 + (a/5)((c-2 + c-1) - (c1 + c2)). */
void horizontalPass(const float* in, float* o, const float* coef, const uchar* code, int W)
{
    auto border = [&](int x) {
        float c[5];
        bool inside[5];
        for (int k = 0; k < 5; k++)
        {
            const int xx = x + k - 2;
            inside[k] = xx >= 0 && xx < W;
            c[k] = inside[k] ? in[xx] : 0.f;
        }
        o[x] = clippedTaps(c, inside, code[x]);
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
        bool inside[5];
        for (int k = 0; k < 5; k++)
            inside[k] = r[k] != nullptr;
        for (int x = 0; x < W; x++)
        {
            float c[5];
            for (int k = 0; k < 5; k++)
                c[k] = inside[k] ? r[k][x] : 0.f;
            o[x] = clippedTaps(c, inside, code[x]);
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

// ---- OpenCL host code (kernels: src/opencl/aggregation_boundary.cl) ------------------------

//! This stage's device buffers, per thread (see deviceScratch()).
struct BoundaryDeviceBuffers
{
    UMat boundary, codes;
};

/** The boundary map (made on the host by setGuideImage(), uploaded once per frame) turned
into kernel codes (bo_codes), then k iterations of bo_horizontal + bo_vertical; the last
vertical pass fused with the WTA. */
class BoundaryGuidedDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    BoundaryGuidedDevicePass(int iterations, int npack)
        : iterations_(iterations), opts_(typeOpt(npack)), codes_(deviceScratch<BoundaryDeviceBuffers>().codes)
    {
    }
    bool makeCodes(const Mat& boundaryMap)
    {
        UMat& ub = deviceScratch<BoundaryDeviceBuffers>().boundary;
        boundaryMap.copyTo(ub);
        if (iterations_ == 0)
            return true;
        codes_.create(boundaryMap.size(), CV_8UC2);
        Launch l("bo_codes", ocl::stereoview::aggregation_boundary_oclsrc, opts_);
        return l.args(KA::ReadOnlyNoSize(ub), KA::WriteOnly(codes_)).run(boundaryMap.cols, boundaryMap.rows);
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        if (iterations_ == 0)
        {
            cost.copyTo(out);
            return !wta; // no pass to fuse: the caller runs the separate WTA
        }
        DeviceAggregationBuffers& buf = deviceScratch<DeviceAggregationBuffers>();
        buf.tmp1.create(cost.size(), cost.type());
        buf.tmp2.create(cost.size(), cost.type());
        for (int i = 1; i <= iterations_; i++)
        {
            const UMat& src = i == 1 ? cost : buf.tmp2;
            const bool last = i == iterations_;
            const WtaTarget* w = last ? wta : nullptr;
            UMat& dst = last ? (wta ? *wta->best : out) : buf.tmp2;
            if (!w)
                dst.create(cost.size(), cost.type());
            Launch h("bo_horizontal", ocl::stereoview::aggregation_boundary_oclsrc, opts_);
            if (!h.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(buf.tmp1))
                     .run(cost.cols, cost.rows))
                return false;
            Launch v("bo_vertical", ocl::stereoview::aggregation_boundary_oclsrc, opts_, w);
            if (!v.args(KA::ReadOnlyNoSize(buf.tmp1), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(dst))
                     .wta(w)
                     .run(cost.cols, cost.rows))
                return false;
        }
        return true;
    }

private:
    int iterations_;
    String opts_;
    UMat& codes_;
};

// ---- the aggregator ---------------------------------------------------------------------

class BoundaryGuidedAggregatorImpl CV_FINAL : public AggregatorBase<BoundaryGuidedAggregator>
{
public:
    BoundaryGuidedAggregatorImpl(int windowSize, double edgeThreshold, int smoothingIterations)
        : AggregatorBase(windowSize)
    {
        validateWindowSize(windowSize); // the base constructor only checked "odd, >= 1"
        checkEdgeThreshold(edgeThreshold);
        checkSmoothingIterations(smoothingIterations);
        edgeThreshold_ = edgeThreshold;
        smoothingIterations_ = smoothingIterations;
    }

    double getEdgeThreshold() const CV_OVERRIDE { return edgeThreshold_; }
    void setEdgeThreshold(double edgeThreshold) CV_OVERRIDE
    {
        checkEdgeThreshold(edgeThreshold);
        edgeThreshold_ = edgeThreshold;
        updateBoundaryMap();
    }
    int getSmoothingIterations() const CV_OVERRIDE { return smoothingIterations_; }
    void setSmoothingIterations(int iterations) CV_OVERRIDE
    {
        checkSmoothingIterations(iterations);
        smoothingIterations_ = iterations;
        updateBoundaryMap();
    }
    void getBoundaryMap(OutputArray boundaryMap) const CV_OVERRIDE
    {
        if (boundary_.empty())
            boundaryMap.release();
        else
            boundary_.copyTo(boundaryMap);
    }

    bool usesGuideImage() const CV_OVERRIDE { return true; }
    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImage(image, "guide image");
        toLuma(image, guideLuma_);
        updateBoundaryMap();
    }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        if (boundary_.empty())
            CV_Error(Error::StsError, "stereoview: BoundaryGuidedAggregator has no guide image; "
                                      "call setGuideImage() with the left view before aggregating");
        if (boundary_.size() != costSize)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: BoundaryGuidedAggregator: cost is %dx%d but the guide image is %dx%d",
                       costSize.width, costSize.height, boundary_.cols, boundary_.rows));
        AggregatorBase::checkReady(costSize);
    }

    int supportRadius() const CV_OVERRIDE { return 2 * iterations(); }

    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE
    {
        const int W = cost.cols, H = boundary_.rows, k = iterations();
        if (k == 0)
        {
            cost.rowRange(y0 - costRow0, y1 - costRow0).copyTo(out.rowRange(0, y1 - y0).colRange(0, W));
            return;
        }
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
                               coefH_.ptr<float>(y), codeH_.ptr<uchar>(y), W);
            for (int y = v0; y < v1; y++)
            {
                const float* r[5];
                for (int t = 0; t < 5; t++)
                {
                    const int yy = y + t - 2;
                    r[t] = yy >= 0 && yy < H ? horizontal.ptr<float>(yy - costRow0) : nullptr;
                }
                float* o = i == k ? out.ptr<float>(y - y0) : iterate.ptr<float>(y - costRow0);
                verticalPass(r, o, coefV_.ptr<float>(y), codeV_.ptr<uchar>(y), W);
            }
        }
    }

    Ptr<DeviceAggregationPass> makeDevicePass(Size size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        // The boundary map of the last setGuideImage() (the front end calls it, guideOnHost()).
        if (boundary_.empty() || boundary_.size() != size || boundary_.type() != CV_8UC1)
            return Ptr<DeviceAggregationPass>();
        Ptr<BoundaryGuidedDevicePass> pass = makePtr<BoundaryGuidedDevicePass>(iterations(), npack);
        return preparedPass(pass, pass->makeCodes(boundary_));
    }
    String getShortName() const CV_OVERRIDE { return "bo"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.BoundaryGuidedAggregator"; }

protected:
    void validateWindowSize(int windowSize) const CV_OVERRIDE
    {
        checkWindowSize(windowSize, "windowSize");
        if ((windowSize - 1) % 4 != 0)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: BoundaryGuidedAggregator windowSize = %d must be 4k+1 (1, 5, 9, ..., 21, ...): "
                       "k iterations of 5-tap kernels", windowSize));
    }
    void writeParams(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "edgeThreshold" << edgeThreshold_ << "smoothingIterations" << smoothingIterations_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        const double thr = fn["edgeThreshold"].empty() ? edgeThreshold_ : (double)fn["edgeThreshold"];
        const int n = fn["smoothingIterations"].empty() ? smoothingIterations_ : (int)fn["smoothingIterations"];
        checkEdgeThreshold(thr);
        checkSmoothingIterations(n);
        edgeThreshold_ = thr;
        smoothingIterations_ = n;
        updateBoundaryMap();
    }

private:
    static void checkEdgeThreshold(double t)
    {
        if (!(t >= 0.0) || !std::isfinite(t))
            CV_Error_(Error::StsOutOfRange, ("stereoview: edgeThreshold = %g must be finite and >= 0 "
                                             "(grey levels per pixel)", t));
    }
    static void checkSmoothingIterations(int n)
    {
        if (n < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: smoothingIterations = %d must be >= 0", n));
    }
    int iterations() const { return (windowSize_ - 1) / 4; }

    //! Boundary map and per-pixel kernel choice of the stored guide (no-op without one).
    void updateBoundaryMap()
    {
        if (guideLuma_.empty())
            return;
        Mat smooth, tmp;
        GaussianBlur(guideLuma_, smooth, Size(3, 3), 0, 0, BORDER_REPLICATE);
        for (int i = 0; i < smoothingIterations_; i++)
        {
            symmetricNeighbourhoodFilter(smooth, tmp);
            std::swap(smooth, tmp);
        }
        boundaryFromGradients(smooth, edgeThreshold_, boundary_);

        // Kernel choice, once per image: "an edge left of the centre" = a boundary pixel at
        // x-1 or x-2 (the taps the kernel may drop); likewise right, up (y-1, y-2) and down.
        const int W = boundary_.cols, H = boundary_.rows;
        codeH_.create(H, W, CV_8U);
        codeV_.create(H, W, CV_8U);
        coefH_.create(H, W, CV_32F);
        coefV_.create(H, W, CV_32F);
        for (int y = 0; y < H; y++)
        {
            const uchar* b = boundary_.ptr<uchar>(y);
            const uchar* um2 = y >= 2 ? boundary_.ptr<uchar>(y - 2) : nullptr;
            const uchar* um1 = y >= 1 ? boundary_.ptr<uchar>(y - 1) : nullptr;
            const uchar* dp1 = y + 1 < H ? boundary_.ptr<uchar>(y + 1) : nullptr;
            const uchar* dp2 = y + 2 < H ? boundary_.ptr<uchar>(y + 2) : nullptr;
            uchar* ch = codeH_.ptr<uchar>(y);
            uchar* cv = codeV_.ptr<uchar>(y);
            float* fh = coefH_.ptr<float>(y);
            float* fv = coefV_.ptr<float>(y);
            for (int x = 0; x < W; x++)
            {
                const bool left = (x >= 1 && b[x - 1]) || (x >= 2 && b[x - 2]);
                const bool right = (x + 1 < W && b[x + 1]) || (x + 2 < W && b[x + 2]);
                const bool up = (um1 && um1[x]) || (um2 && um2[x]);
                const bool down = (dp1 && dp1[x]) || (dp2 && dp2[x]);
                ch[x] = kernelCode(left, right);
                cv[x] = kernelCode(up, down);
                fh[x] = 0.2f * ch[x];
                fv[x] = 0.2f * cv[x];
            }
        }
    }

    double edgeThreshold_ = 16.0;
    int smoothingIterations_ = 4;
    Mat guideLuma_;            // CV_32F luma of the last guide image
    Mat boundary_;             // CV_8U, 255 on boundaries
    Mat codeH_, codeV_;        // CV_8U KernelCode per pixel, horizontal / vertical pass
    Mat coefH_, coefV_;        // CV_32F a/5 per pixel (the SIMD form of the kernel)
};

} // namespace
} // namespace detail

Ptr<BoundaryGuidedAggregator> BoundaryGuidedAggregator::create(int windowSize, double edgeThreshold,
                                                               int smoothingIterations)
{
    return makePtr<detail::BoundaryGuidedAggregatorImpl>(windowSize, edgeThreshold, smoothingIterations);
}

}} // namespace cv::stereoview
