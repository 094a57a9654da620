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
// error 3e-5 on 0..255 at the defaults). Horizontal chains keep a double state (one row per
// lane of double vectors, or scalar); vertical chains are float SIMD across x and, for slow
// fall-offs where 1/(1-q) exceeds 64, restart from a direct sum every 64 rows. The CPU band
// is in aggregation_truncated.simd.hpp (one variant per vector width, chosen at run time).
#include "aggregation.hpp"
#include "aggregation_truncated.simd.hpp"
#include "aggregation_truncated.simd_declarations.hpp"

#include <climits>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! The recursion constants (TrCoeffs, aggregation_truncated.simd.hpp) of one set of parameters.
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

// ---- OpenCL host code (kernels: src/opencl/aggregation_truncated.cl) ------------------------

//! The device's inverse geometric sums, per thread (see deviceScratch()).
struct TruncatedDeviceBuffers
{
    UMat invGeo;
};

/** tr_horizontal (one-sided row sums) then tr_vertical (quadrants, rectangles, the min of
eq. 13; fused with the WTA), with the coefficients of makeCoeffs(), as the CPU path. */
class TruncatedWindowsDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    TruncatedWindowsDevicePass(const TrCoeffs& k, double a, double b, int npack)
        : r_(k.r), q_(k.q), nq_(-k.qr1), pa_((float)(255.0 * a)), pb_((float)(255.0 * b)),
          opts_(typeOpt(npack) + format(" -D R=%d", k.r)), invGeo_(deviceScratch<TruncatedDeviceBuffers>().invGeo)
    {
        Mat inv(1, r_ + 1, CV_32F);
        for (int n = 0; n <= r_; n++)
            inv.at<float>(n) = (float)k.invGeo[n];
        inv.copyTo(invGeo_);
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        DeviceAggregationBuffers& buf = deviceScratch<DeviceAggregationBuffers>();
        buf.tmp1.create(cost.size(), cost.type());
        buf.tmp2.create(cost.size(), cost.type());
        buf.tmp3.create(cost.size(), cost.type());
        buf.tmp4.create(cost.size(), cost.type());
        if (!wta)
            out.create(cost.size(), cost.type());
        Launch h("tr_horizontal", ocl::stereoview::aggregation_truncated_oclsrc, opts_);
        if (!h.args(KA::ReadOnlyNoSize(cost), KA::WriteOnlyNoSize(buf.tmp1), KA::WriteOnlyNoSize(buf.tmp2), cost.rows,
                    cost.cols, KA::PtrReadOnly(invGeo_), q_, nq_)
                 .run(cost.rows, 0))
            return false;
        Launch v("tr_vertical", ocl::stereoview::aggregation_truncated_oclsrc, opts_, wta);
        return v.args(KA::ReadOnlyNoSize(buf.tmp1), KA::ReadOnlyNoSize(buf.tmp2), KA::WriteOnlyNoSize(buf.tmp3),
                      KA::WriteOnlyNoSize(buf.tmp4), KA::WriteOnly(wta ? *wta->best : out), KA::PtrReadOnly(invGeo_),
                      q_, nq_, pa_, pb_)
            .wta(wta)
            .run(cost.cols, 0);
    }

private:
    int r_;
    float q_, nq_, pa_, pb_;
    String opts_;
    UMat& invGeo_;
};

// ---- the CPU band: src/aggregation_truncated.simd.hpp --------------------------------------

//! The widest compiled variant of truncatedWindowsBand this CPU runs.
void truncatedWindowsBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out, BandScratch& scratch,
                          const TrCoeffs& k, double quadrantPenalty, double rectanglePenalty)
{
    CV_CPU_DISPATCH(truncatedWindowsBand, (cost, costRow0, y0, y1, out, scratch, k, quadrantPenalty, rectanglePenalty),
                    CV_CPU_DISPATCH_MODES_ALL);
}

// ---- the aggregator ---------------------------------------------------------------------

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

    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, Falloff, falloff_, checkFalloff(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, QuadrantPenalty, a_, checkPenalty(value, "quadrantPenalty"))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, RectanglePenalty, b_, checkPenalty(value, "rectanglePenalty"))
    STEREOVIEW_IMPL_PROPERTY(bool, DistanceInPixels, inPixels_)

    int supportRadius() const CV_OVERRIDE { return radius(); }
    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE;

    Ptr<DeviceAggregationPass> makeDevicePass(Size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        return makePtr<TruncatedWindowsDevicePass>(makeCoeffs(radius(), falloff_, inPixels_), a_, b_, npack);
    }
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
        readParam(fn, "falloff", *this, &TruncatedWindowsAggregatorImpl::setFalloff);
        readParam(fn, "quadrantPenalty", *this, &TruncatedWindowsAggregatorImpl::setQuadrantPenalty);
        readParam(fn, "rectanglePenalty", *this, &TruncatedWindowsAggregatorImpl::setRectanglePenalty);
        readParam(fn, "distanceInPixels", *this, &TruncatedWindowsAggregatorImpl::setDistanceInPixels);
    }

private:
    static void checkPenalty(double v, const char* name)
    {
        if (!(v >= 0.0) || !std::isfinite(v))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: TruncatedWindowsAggregator %s = %g must be finite and >= 0 "
                       "(units of the cost normalised to [0, 1])", name, v));
    }
    static void checkFalloff(double falloff)
    {
        if (!(falloff > 0.0) || !std::isfinite(falloff))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: TruncatedWindowsAggregator falloff = %g must be finite and > 0", falloff));
    }

    double falloff_ = 0.5, a_ = 0.04, b_ = 0.02;
    bool inPixels_ = false;
};

void TruncatedWindowsAggregatorImpl::aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                                                   BandScratch& scratch) const
{
    truncatedWindowsBand(cost, costRow0, y0, y1, out, scratch, makeCoeffs(radius(), falloff_, inPixels_), a_, b_);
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
