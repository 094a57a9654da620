// This file is part of the stereoview module.
// Matching cost: truncated absolute difference, paper eq. 5-6.
#include "matching_cost.hpp"

namespace cv {
namespace stereoview {
namespace detail {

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


// ---- OpenCL host code (kernels: src/opencl/matching_cost.cl) --------------------------------

namespace {

//! The device buffers of this stage, per thread (see deviceScratch()).
struct CostBuffers
{
    UMat leftPix, rightPix, latticeLeft, latticeRight;
};

} // namespace

bool toPixels(const UMat& src, UMat& dst)
{
    const int cn = src.channels(), depth = src.depth();
    if (!((cn == 1 || cn == 3) && (depth == CV_8U || depth == CV_32F)))
        return false;
    dst.create(src.size(), cn == 3 ? CV_32FC4 : CV_32FC1);
    const String opts = format("-D CN=%d -D SRC_T=%s -D NPACK=1", cn, depth == CV_8U ? "uchar" : "float");
    Launch l("to_pixels", ocl::stereoview::matching_cost_oclsrc, opts);
    return l.args(KA::ReadOnlyNoSize(src), KA::WriteOnly(dst)).run(src.cols, src.rows);
}

DeviceImages::DeviceImages()
    : leftPix(deviceScratch<CostBuffers>().leftPix), rightPix(deviceScratch<CostBuffers>().rightPix)
{
}

bool DeviceImages::init(InputArray l, InputArray r)
{
    left = l.getUMat();
    right = r.getUMat();
    return toPixels(left, leftPix) && toPixels(right, rightPix);
}

CostLattice::CostLattice()
    : left(deviceScratch<CostBuffers>().latticeLeft), right(deviceScratch<CostBuffers>().latticeRight)
{
}

bool CostLattice::init(const UMat& leftPix, const UMat& rightPix, int cn, double s, int np)
{
    if (s == 0.0) { q = 1; la = 0; rb = 1; }
    else if (s == 1.0) { q = 1; la = 1; rb = 0; }
    else if (s == 0.5) { q = 2; la = 1; rb = 1; }
    else return false;
    npack = np;
    return build(leftPix, cn, left) && build(rightPix, cn, right);
}

String CostLattice::opts(int cn) const
{
    return format("-D CN=%d -D SRC_T=float -D NPACK=%d -D LATTICE -D Q=%d -D LA=%d -D RB=%d", cn, npack, q, la, rb);
}

bool CostLattice::build(const UMat& pix, int cn, UMat& lat) const
{
    lat.create(pix.rows * cn, q * pix.cols + 2 * (npack + 1), CV_32FC1);
    Launch l("build_lattice", ocl::stereoview::matching_cost_oclsrc, opts(cn));
    return l.args(KA::ReadOnlyNoSize(pix), KA::WriteOnlyNoSize(lat), pix.rows, pix.cols)
        .run((pix.cols + 3) / 4 + 1, pix.rows);
}

bool tadCostPacked(const UMat& L, const UMat& R, int cn, int d0, int npack, double s, int truncation,
                   const CostLattice* lattice, UMat& cost)
{
    CV_Assert(npack == 1 || npack == kPack); // one plane, or the sweep's eight lanes (int8 / float8)
    cost.create(L.size(), CV_32FC(npack));
    const float scale = 255.f / truncation, trunc = (float)truncation;
    if (lattice)
    {
        Launch l("tad_cost_lattice", ocl::stereoview::matching_cost_oclsrc, lattice->opts(cn));
        return l.args(KA::ReadOnlyNoSize(lattice->left), KA::ReadOnlyNoSize(lattice->right), KA::WriteOnly(cost), d0,
                      scale, trunc)
            .run(L.cols, L.rows);
    }
    Vec<int, kPack> iL, iR;
    Vec<float, kPack> fL, fR;
    for (int k = 0; k < npack; k++)
    {
        splitOffset(s * (d0 + k), iL[k], fL[k]);
        splitOffset(-(1.0 - s) * (d0 + k), iR[k], fR[k]);
    }
    const String opts = format("-D CN=%d -D SRC_T=float -D NPACK=%d", cn, npack);
    if (npack == 1)
    {
        Launch l("tad_cost", ocl::stereoview::matching_cost_oclsrc, opts);
        return l.args(KA::ReadOnlyNoSize(L), KA::ReadOnlyNoSize(R), KA::WriteOnly(cost), iL[0], fL[0], iR[0], fR[0],
                      scale, trunc)
            .run(L.cols, L.rows);
    }
    Launch l("tad_cost_x4", ocl::stereoview::matching_cost_oclsrc, opts);
    return l.args(KA::ReadOnlyNoSize(L), KA::ReadOnlyNoSize(R), KA::WriteOnly(cost), iL, fL, iR, fR, scale, trunc)
        .run((L.cols + 3) / 4, L.rows);
}

//! TruncatedAbsoluteDifference::compute() on the device: one cost plane (CV_32FC1 UMat).
static bool ocl_tadCost(InputArray left, InputArray right, int disparity, double s, int truncation, OutputArray _cost)
{
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _cost.create(left.size(), CV_32FC1);
    UMat cost = _cost.getUMat();
    return tadCostPacked(im.leftPix, im.rightPix, left.channels(), disparity, 1, s, truncation, nullptr, cost);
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
        detail::checkStoredName(fn, *this);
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
