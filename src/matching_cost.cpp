// This file is part of the stereoview module.
// Matching cost: truncated absolute difference, paper eq. 5-6.
#include "matching_cost.hpp"
#include "matching_cost.simd.hpp"
#include "matching_cost.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void tadCostRow(const ImagePlanes& left, const ImagePlanes& right, int y, int d, double s,
                int truncation, float* cost)
{
    CV_CPU_DISPATCH(tadCostRow, (left, right, y, d, s, truncation, cost), CV_CPU_DISPATCH_MODES_ALL);
}

static void lumaDerivativeRow(const ImagePlanes& im, int y, float* out)
{
    CV_CPU_DISPATCH(lumaDerivativeRow, (im, y, out), CV_CPU_DISPATCH_MODES_ALL);
}

void derivativeCostRow(const ImagePlanes& dLeft, const ImagePlanes& dRight, int yd, int d, double s, float weight,
                       int truncation, float* cost)
{
    CV_CPU_DISPATCH(derivativeCostRow, (dLeft, dRight, yd, d, s, weight, truncation, cost), CV_CPU_DISPATCH_MODES_ALL);
}

void lumaDerivativeRows(const ImagePlanes& im, int y0, int y1, ImagePlanes& out)
{
    CV_Assert(im.channels() == 1 || im.channels() == 3);
    CV_Assert(0 <= y0 && y0 <= y1 && y1 <= im.rows());
    const int W = im.cols(), pad = im.pad;
    out.pad = pad;
    out.storage.resize(1);
    out.planes.resize(1);
    out.storage[0].create(std::max(y1 - y0, 1), W + 2 * pad, CV_32F); // kept when it fits
    out.planes[0] = out.storage[0](Rect(pad, 0, W, y1 - y0));
    for (int y = y0; y < y1; y++)
    {
        float* row = out.planes[0].ptr<float>(y - y0);
        lumaDerivativeRow(im, y, row);
        std::fill(row - pad, row, row[0]);
        std::fill(row + W, row + W + pad, row[W - 1]);
    }
}

void pairRowPlanes(const Mat& left, const Mat& right, int y0, int y1, int pad, bool derivative, ImagePlanes& L,
                   ImagePlanes& R, ImagePlanes& dL, ImagePlanes& dR)
{
    toPlanes(left.rowRange(y0, y1), L, pad);
    toPlanes(right.rowRange(y0, y1), R, pad);
    if (derivative)
    {
        lumaDerivativeRows(L, 0, y1 - y0, dL);
        lumaDerivativeRows(R, 0, y1 - y0, dR);
    }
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

bool lumaDerivativeDevice(const UMat& pix, int cn, UMat& out)
{
    out.create(pix.size(), CV_32FC1);
    Launch l("luma_derivative", ocl::stereoview::matching_cost_oclsrc,
             format("-D CN=%d -D SRC_T=float -D NPACK=%d", cn, kPack));
    return l.args(KA::ReadOnlyNoSize(pix), KA::WriteOnly(out)).run(pix.cols, pix.rows);
}

bool derivativeCostPacked(const UMat& dLeft, const UMat& dRight, int d0, int npack, double s, float weight,
                          int truncation, UMat& scratch, UMat& cost)
{
    if (!tadCostPacked(dLeft, dRight, 1, d0, npack, s, truncation, nullptr, scratch))
        return false;
    Launch l("blend_cost", ocl::stereoview::matching_cost_oclsrc, format("-D CN=1 -D SRC_T=float -D NPACK=%d", npack));
    return l.args(KA::ReadWrite(cost), KA::ReadOnlyNoSize(scratch), weight).run(cost.cols, cost.rows);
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
