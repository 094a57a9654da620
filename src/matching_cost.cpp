// This file is part of the stereoview module.
// Matching cost: truncated absolute difference, paper eq. 5-6.
#include "precomp.hpp"
#include "ocl_chain.hpp"

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! A sample position x + offset split into integer and fractional parts.
struct Shift
{
    int i;   // floor(offset)
    float f; // offset - i, in [0, 1)
    explicit Shift(double offset)
    {
        const double fl = std::floor(offset);
        i = (int)fl;
        f = (float)(offset - fl);
    }
};

inline float sampleClamped(const float* row, int W, int x, const Shift& sh)
{
    const int x0 = std::min(std::max(x + sh.i, 0), W - 1);
    if (sh.f == 0.f)
        return row[x0];
    const int x1 = std::min(std::max(x + sh.i + 1, 0), W - 1);
    return std::fma(sh.f, row[x1] - row[x0], row[x0]); // as the SIMD body: one rounding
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
    // [xb, xe): both samples (and their interpolation partners) inside the image.
    const int xb = std::min(W, std::max(0, std::max(-shL.i, -shR.i)));
    const int xe = std::max(xb, std::min(W, std::min(W - shL.i - (shL.f > 0), W - shR.i - (shR.f > 0))));

    // Scalar border part: the same operations as the SIMD body (explicit fma chain), so every
    // pixel of a plane follows one formula whatever the vector width.
    auto scalarAt = [&](int x) {
        float sum = 0.f;
        for (int c = 0; c < cn; c++)
            sum = std::fma(g[c], std::abs(sampleClamped(L[c], W, x, shL) - sampleClamped(R[c], W, x, shR)), sum);
        return scale * std::min(sum, trunc);
    };
    for (int x = 0; x < xb; x++)
        cost[x] = scalarAt(x);
    int x = xb;
    const bool interpL = shL.f > 0, interpR = shR.f > 0;
#if CV_SIMD // 8 lanes with the AVX2 baseline (STEREOVIEW_SIMD256)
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

} // namespace detail

namespace {

class TruncatedAbsoluteDifferenceImpl CV_FINAL : public TruncatedAbsoluteDifference
{
public:
    explicit TruncatedAbsoluteDifferenceImpl(int truncation) : truncation_(truncation)
    {
        detail::checkTruncation(truncation);
    }

    void compute(InputArray left, InputArray right, int disparity, double s, OutputArray _cost) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        detail::checkImagePair(left, right);
        detail::checkViewPosition(s);
        if (disparity < 0 || disparity >= left.cols())
            CV_Error_(Error::StsOutOfRange, ("stereoview: disparity = %d is outside 0..width-1 = %d",
                                             disparity, left.cols() - 1));
        CV_OCL_RUN(_cost.isUMat(), detail::ocl_tadCost(left, right, disparity, s, truncation_, _cost))
        thread_local detail::ImagePlanes L, R; // reused between calls (page faults, see toPlanes)
        detail::toPlanes(left, L);
        detail::toPlanes(right, R);
        _cost.create(left.size(), CV_32F);
        Mat cost = _cost.getMat();
        const int t = truncation_;
        // a lambda names the executing thread's thread_local: hand the workers references
        const detail::ImagePlanes &Lp = L, &Rp = R;
        parallel_for_(Range(0, cost.rows), [&](const Range& r) {
            for (int y = r.start; y < r.end; y++)
                detail::tadCostRow(Lp, Rp, y, disparity, s, t, cost.ptr<float>(y));
        });
    }

    int getTruncation() const CV_OVERRIDE { return truncation_; }
    void setTruncation(int truncation) CV_OVERRIDE
    {
        detail::checkTruncation(truncation);
        truncation_ = truncation;
    }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "truncation" << truncation_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        CV_Assert((String)fn["name"] == getDefaultName());
        setTruncation((int)fn["truncation"]);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.TruncatedAbsoluteDifference"; }

private:
    int truncation_;
};

} // namespace

Ptr<TruncatedAbsoluteDifference> TruncatedAbsoluteDifference::create(int truncation)
{
    return makePtr<TruncatedAbsoluteDifferenceImpl>(truncation);
}

}} // namespace cv::stereoview
