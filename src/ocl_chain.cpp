// This file is part of the stereoview module.
// Host side of the OpenCL device chain; see ocl_chain.hpp. Kernels: src/opencl/*.cl,
// embedded at build time (cmake/cl2cpp.cmake) as cv::ocl::stereoview::<file>_oclsrc.
#include "ocl_chain.hpp"
#include "opencl_kernels_stereoview.hpp"

#include <atomic>
#include <map>
#include <mutex>

namespace cv {
namespace stereoview {
namespace detail {

namespace {
std::atomic<int64> g_launches(0);
}

int64 oclKernelLaunches()
{
    return g_launches.load();
}

namespace {

/* A program's source: common.cl, then for a last aggregation pass fused with the WTA
   (-D FUSE_WTA) disparity_selection.cl, then the stage's file; cl2cpp embeds each file on its
   own and OpenCL C cannot #include embedded text. Made once per combination. */
const ocl::ProgramSource& programSource(const ocl::ProgramSource& stage, bool withSelection)
{
    static std::mutex mtx;
    static std::map<std::pair<const ocl::ProgramSource*, bool>, ocl::ProgramSource> composed;
    std::lock_guard<std::mutex> lock(mtx);
    const auto key = std::make_pair(&stage, withSelection);
    auto it = composed.find(key);
    if (it == composed.end())
    {
        String code = ocl::stereoview::common_oclsrc.source() + "\n";
        if (withSelection)
            code += ocl::stereoview::disparity_selection_oclsrc.source() + "\n";
        it = composed.emplace(key, ocl::ProgramSource(code + stage.source())).first;
    }
    return it->second;
}

/* Programs are built once per (source, options, context) and kept: cv::ocl::Context caches
   them too, but keying by our own string avoids even its source hashing, and a failed build
   is remembered (no retry per call). Kernels are created per call from the cached program
   (clCreateKernel is cheap; a cv::ocl::Kernel object cannot be re-run while in flight). */
ocl::Program getProgram(const ocl::ProgramSource& stage, const String& opts, bool withSelection)
{
    static std::mutex mtx;
    static std::map<std::string, ocl::Program> cache;
    const ocl::Context& ctx = ocl::Context::getDefault();
    const std::string key = format("%p|%d|%p|", (const void*)&stage, (int)withSelection, ctx.ptr()) + opts;
    std::lock_guard<std::mutex> lock(mtx);
    auto it = cache.find(key);
    if (it != cache.end())
        return it->second;
    String err;
    ocl::Program prog(programSource(stage, withSelection), opts, err);
    // A failed build leaves prog empty: remembered, and the CPU path takes over.
    cache[key] = prog;
    return prog;
}

//! Where a fused last aggregation pass puts its WTA update (see wta_store()).
struct WtaTarget
{
    UMat* best;
    UMat* disp;
    int d0, nvalid;
    bool first;
};

struct Launch
{
    ocl::Kernel k;
    int n = 0; // arguments set so far
    Launch(const char* name, const ocl::ProgramSource& src, const String& opts) : Launch(name, src, opts, nullptr) {}
    //! Final aggregation pass: fused with the WTA update when `wta` is given.
    Launch(const char* name, const ocl::ProgramSource& src, const String& opts, const WtaTarget* wta)
    {
        ocl::Program p = getProgram(src, wta ? opts + " -D FUSE_WTA" : opts, wta != nullptr);
        if (p.ptr())
            k.create(name, p);
    }
    bool ok() const { return !k.empty(); }
    //! Appends arguments after those already set.
    template <typename... A>
    Launch& args(const A&... a)
    {
        if (ok())
            (void)std::initializer_list<int>{ (n = k.set(n, a), 0)... };
        return *this;
    }
    Launch& wta(const WtaTarget* w)
    {
        if (w)
            args(ocl::KernelArg::ReadWriteNoSize(*w->best), ocl::KernelArg::ReadWriteNoSize(*w->disp), w->d0, w->nvalid,
                 w->first ? 1 : 0);
        return *this;
    }
    /* Work-group size: 64 x 8 (2-D) or 64 (1-D), halved (rows first) until the kernel allows
       it. OpenCV rounds the global size up to a multiple (the kernels check their range).
       Left to the driver (a null local size), PoCL ran the AW passes, AW's weights and the
       cost kernel 2-3x slower at 450x375. */
    void localSize(int dims, size_t l[2]) const
    {
        size_t maxWG = k.workGroupSize();
        if (maxWG == 0)
            maxWG = ocl::Device::getDefault().maxWorkGroupSize();
        l[0] = 64;
        l[1] = dims == 2 ? 8 : 1;
        while (l[0] * l[1] > maxWG && l[0] * l[1] > 1)
        {
            if (l[1] > 1)
                l[1] /= 2;
            else
                l[0] /= 2;
        }
    }

    //! 2-D range cols x rows (or 1-D when rows == 0).
    bool run(int cols, int rows)
    {
        if (!ok() || n < 0)
            return false;
        size_t g[2] = { (size_t)cols, (size_t)std::max(rows, 1) };
        size_t l[2];
        localSize(rows > 0 ? 2 : 1, l);
        const bool r = k.run(rows > 0 ? 2 : 1, g, l, false);
        if (r)
            g_launches++;
        return r;
    }
};

using KA = ocl::KernelArg;

/* Device buffers of the chain's intermediates, kept per thread across calls by role. A
   fresh buffer costs a page-faulting first touch (on PoCL in our VM about 1 ms per
   450x375 plane, more than most kernels), so nothing inside the chain is allocated per call
   once the sizes are stable. Never handed to the caller: outputs go to the caller's arrays. */
UMat& scratchBuffer(const char* role)
{
    static thread_local std::map<std::string, UMat> buffers;
    return buffers[role];
}

//! Disparity lanes per work-item in the front end's plane sweep (float8).
constexpr int kPack = 8;

String typeOpt(int npack)
{
    return npack == 1 ? String("-D T=float -D NPACK=1") : format("-D T=float%d -D NPACK=%d", npack, npack);
}

//! Interleaved image -> float (CN=1) or float4 B,G,R,0 (CN=3) pixels, once per image.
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

//! The (integer, fraction) split of a sample offset, in double like tadCostRow().
inline void splitOffset(double offset, int& i, float& f)
{
    const double fl = std::floor(offset);
    i = (int)fl;
    f = (float)(offset - fl);
}

/** The sample lattice of s in {0, 0.5, 1} (tad_cost_lattice in matching_cost.cl): every sample
x + s*d, x - (1-s)*d lies on a lattice of step 1/q. Built once per frame from the pixels. */
struct CostLattice
{
    int q = 0, la = 0, rb = 0, npack = 0;
    UMat& left = scratchBuffer("lattice.left");
    UMat& right = scratchBuffer("lattice.right");

    //! False (nothing built) for other s: the cost then takes tad_cost_x4.
    bool init(const UMat& leftPix, const UMat& rightPix, int cn, double s, int np)
    {
        if (s == 0.0) { q = 1; la = 0; rb = 1; }
        else if (s == 1.0) { q = 1; la = 1; rb = 0; }
        else if (s == 0.5) { q = 2; la = 1; rb = 1; }
        else return false;
        npack = np;
        return build(leftPix, cn, left) && build(rightPix, cn, right);
    }
    String opts(int cn) const
    {
        return format("-D CN=%d -D SRC_T=float -D NPACK=%d -D LATTICE -D Q=%d -D LA=%d -D RB=%d", cn, npack, q, la, rb);
    }

private:
    bool build(const UMat& pix, int cn, UMat& lat) const
    {
        lat.create(pix.rows * cn, q * pix.cols + 2 * (npack + 1), CV_32FC1);
        Launch l("build_lattice", ocl::stereoview::matching_cost_oclsrc, opts(cn));
        return l.args(KA::ReadOnlyNoSize(pix), KA::WriteOnlyNoSize(lat), pix.rows, pix.cols)
            .run((pix.cols + 3) / 4 + 1, pix.rows);
    }
};

/** Cost of disparities d0 .. d0+npack-1 into `cost` (CV_32FC(npack)); lanes whose disparity
is beyond the range are computed anyway (the WTA ignores them). With a lattice (s = 0, 0.5, 1)
one vector load per lane group and channel; otherwise four pixels per work-item. */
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

//! One (kernel, options) pass src -> dst over the whole plane, dst of src's type.
bool planePass(const char* name, const ocl::ProgramSource& src, const String& opts, const UMat& in, UMat& out,
               const WtaTarget* wta = nullptr)
{
    if (wta)
    {
        // Fused: the plane is not written; `out` only carries the size arguments.
        Launch l(name, src, opts, wta);
        return l.args(KA::ReadOnlyNoSize(in), KA::WriteOnly(*wta->best)).wta(wta).run(in.cols, in.rows);
    }
    out.create(in.size(), in.type());
    Launch l(name, src, opts);
    return l.args(KA::ReadOnlyNoSize(in), KA::WriteOnly(out)).run(in.cols, in.rows);
}

/** AW's separable weights from the guide as to_pixels() output ([y*K + k][x], K = 2r+1),
normalised, eight pixels per work-item (aw_weights). The proximity terms as the CPU path. */
bool awWeightsFromPixels(const UMat& pix, int cn, int r, double gammaColor, double gammaProximity, UMat& wH,
                         UMat& wV)
{
    const Size size = pix.size();
    const int K = 2 * r + 1;
    Mat prox(1, K, CV_32F);
    for (int k = 0; k < K; k++)
        prox.at<float>(k) = (float)(std::abs(k - r) / gammaProximity);
    UMat& uprox = scratchBuffer("aw.prox");
    prox.copyTo(uprox);
    wH.create(size.height * K, size.width, CV_32F);
    wV.create(size.height * K, size.width, CV_32F);
    const String wopts = format("-D R=%d -D CN=%d", r, cn);
    Launch l("aw_weights", ocl::stereoview::aggregation_adaptive_oclsrc, wopts);
    return l.args(KA::ReadOnlyNoSize(pix), KA::WriteOnlyNoSize(wH), KA::WriteOnlyNoSize(wV), size.height, size.width,
                  KA::PtrReadOnly(uprox), (float)(1.0 / gammaColor))
        .run((size.width + 7) / 8, size.height);
}

/** Device form of one aggregator: parameters read through the public interface, per-image
data (AW weights, BO kernel codes) computed once, scratch planes kept across planes. */
class DeviceAggregator
{
public:
    //! `guidePixels`: the guide image as to_pixels() output (AW); `guideChannels` its channels.
    bool init(const CostAggregator& agg, Size size, int npack, const UMat& guidePixels, int guideChannels)
    {
        name_ = agg.getShortName();
        npack_ = npack;
        r_ = agg.getWindowSize() / 2;
        const String t = typeOpt(npack);
        if (name_ == "sq" || name_ == "sh")
        {
            optsBox_ = t + format(" -D R=%d", r_);
            if (name_ == "sh")
            {
                const auto* sh = dynamic_cast<const ShiftableWindowAggregator*>(&agg);
                if (!sh)
                    return false;
                shift_ = sh->getShiftRadius();
                optsMin_ = t + format(" -D RT=%d", shift_);
            }
            return true;
        }
        if (name_ == "tr")
        {
            const auto* tr = dynamic_cast<const TruncatedWindowsAggregator*>(&agg);
            if (!tr)
                return false;
            // Coefficients exactly as makeCoeffs() in aggregation_truncated.cpp.
            const double falloff = tr->getFalloff();
            const double q = r_ == 0 ? 0.0 : std::exp(tr->getDistanceInPixels() ? -1.0 / falloff : -1.0 / (falloff * r_));
            double qr1 = std::pow(q, r_ + 1);
            if (qr1 < 1e-30)
                qr1 = 0.0;
            q_ = (float)q;
            nq_ = -(float)qr1;
            Mat inv(1, r_ + 1, CV_32F);
            double sum = 0.0, p = 1.0;
            for (int n = 1; n <= r_ + 1; n++)
            {
                sum += p;
                p *= q;
                inv.at<float>(n - 1) = (float)(1.0 / sum);
            }
            inv.copyTo(invGeo_);
            pa_ = (float)(255.0 * tr->getQuadrantPenalty());
            pb_ = (float)(255.0 * tr->getRectanglePenalty());
            optsTr_ = t + format(" -D R=%d", r_);
            return true;
        }
        if (name_ == "aw")
        {
            const auto* aw = dynamic_cast<const AdaptiveWeightsAggregator*>(&agg);
            if (!aw || guidePixels.empty() || guidePixels.size() != size)
                return false;
            optsAw_ = t + format(" -D R=%d", r_);
            return awWeightsFromPixels(guidePixels, guideChannels, r_, aw->getGammaColor(), aw->getGammaProximity(),
                                       wH_, wV_);
        }
        if (name_ == "bo")
        {
            const auto* bo = dynamic_cast<const BoundaryGuidedAggregator*>(&agg);
            if (!bo)
                return false;
            Mat bmap;
            bo->getBoundaryMap(bmap); // once per image, from the CPU guide preparation
            if (bmap.empty() || bmap.size() != size || bmap.type() != CV_8UC1)
                return false;
            UMat& ub = scratchBuffer("bo.boundary");
            bmap.copyTo(ub);
            iterations_ = (agg.getWindowSize() - 1) / 4;
            optsBo_ = t;
            if (iterations_ == 0)
                return true;
            codes_.create(size, CV_8UC2);
            Launch l("bo_codes", ocl::stereoview::aggregation_boundary_oclsrc, t);
            return l.args(KA::ReadOnlyNoSize(ub), KA::WriteOnly(codes_)).run(size.width, size.height);
        }
        return false;
    }

    //! Aggregates `cost` into `out`, or, with `wta`, straight into the running minimum.
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta = nullptr)
    {
        if (name_ == "sq" || name_ == "sh")
        {
            if (!planePass("box_vertical", ocl::stereoview::aggregation_square_oclsrc, optsBox_, cost, tmp1_))
                return false;
            if (name_ == "sq" || shift_ == 0)
                return planePass("box_horizontal", ocl::stereoview::aggregation_square_oclsrc, optsBox_, tmp1_, out, wta);
            return planePass("box_horizontal", ocl::stereoview::aggregation_square_oclsrc, optsBox_, tmp1_, tmp2_) &&
                   planePass("min_horizontal", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, tmp2_, tmp1_) &&
                   planePass("min_vertical", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, tmp1_, out, wta);
        }
        if (name_ == "tr")
        {
            tmp1_.create(cost.size(), cost.type());
            tmp2_.create(cost.size(), cost.type());
            tmp3_.create(cost.size(), cost.type());
            tmp4_.create(cost.size(), cost.type());
            if (!wta)
                out.create(cost.size(), cost.type());
            Launch h("tr_horizontal", ocl::stereoview::aggregation_truncated_oclsrc, optsTr_);
            if (!h.args(KA::ReadOnlyNoSize(cost), KA::WriteOnlyNoSize(tmp1_), KA::WriteOnlyNoSize(tmp2_), cost.rows,
                        cost.cols, KA::PtrReadOnly(invGeo_), q_, nq_)
                     .run(cost.rows, 0))
                return false;
            Launch v("tr_vertical", ocl::stereoview::aggregation_truncated_oclsrc, optsTr_, wta);
            return v.args(KA::ReadOnlyNoSize(tmp1_), KA::ReadOnlyNoSize(tmp2_), KA::WriteOnlyNoSize(tmp3_),
                          KA::WriteOnlyNoSize(tmp4_), KA::WriteOnly(wta ? *wta->best : out), KA::PtrReadOnly(invGeo_),
                          q_, nq_, pa_, pb_)
                .wta(wta)
                .run(cost.cols, 0);
        }
        if (name_ == "aw")
        {
            tmp1_.create(cost.size(), cost.type());
            if (!wta)
                out.create(cost.size(), cost.type());
            Launch h("aw_horizontal", ocl::stereoview::aggregation_adaptive_oclsrc, optsAw_);
            if (!h.args(KA::ReadOnlyNoSize(cost), KA::ReadOnlyNoSize(wH_), KA::WriteOnly(tmp1_)).run(cost.cols, cost.rows))
                return false;
            Launch v("aw_vertical", ocl::stereoview::aggregation_adaptive_oclsrc, optsAw_, wta);
            return v.args(KA::ReadOnlyNoSize(tmp1_), KA::ReadOnlyNoSize(wV_), KA::WriteOnly(wta ? *wta->best : out))
                .wta(wta)
                .run(cost.cols, cost.rows);
        }
        if (name_ == "bo")
        {
            if (iterations_ == 0)
            {
                cost.copyTo(out);
                return !wta; // the caller runs the separate WTA
            }
            tmp1_.create(cost.size(), cost.type());
            tmp2_.create(cost.size(), cost.type());
            for (int i = 1; i <= iterations_; i++)
            {
                const UMat& src = i == 1 ? cost : tmp2_;
                const bool last = i == iterations_;
                const WtaTarget* w = last ? wta : nullptr;
                UMat& dst = last ? (wta ? *wta->best : out) : tmp2_;
                if (!w)
                    dst.create(cost.size(), cost.type());
                Launch h("bo_horizontal", ocl::stereoview::aggregation_boundary_oclsrc, optsBo_);
                if (!h.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(tmp1_))
                         .run(cost.cols, cost.rows))
                    return false;
                Launch v("bo_vertical", ocl::stereoview::aggregation_boundary_oclsrc, optsBo_, w);
                if (!v.args(KA::ReadOnlyNoSize(tmp1_), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(dst))
                         .wta(w)
                         .run(cost.cols, cost.rows))
                    return false;
            }
            return true;
        }
        return false;
    }

private:
    String name_, optsBox_, optsMin_, optsTr_, optsAw_, optsBo_;
    int npack_ = 1, r_ = 0, shift_ = 0, iterations_ = 0;
    float q_ = 0, nq_ = 0, pa_ = 0, pb_ = 0;
    UMat& invGeo_ = scratchBuffer("tr.invGeo");
    UMat& wH_ = scratchBuffer("aw.wH");
    UMat& wV_ = scratchBuffer("aw.wV");
    UMat& codes_ = scratchBuffer("bo.codes");
    UMat& tmp1_ = scratchBuffer("agg.tmp1");
    UMat& tmp2_ = scratchBuffer("agg.tmp2");
    UMat& tmp3_ = scratchBuffer("agg.tmp3");
    UMat& tmp4_ = scratchBuffer("agg.tmp4");
};

bool wtaUpdate(const UMat& cost, int npack, int d0, int nvalid, bool first, UMat& best, UMat& disp)
{
    Launch l("wta_update", ocl::stereoview::disparity_selection_oclsrc, format("-D NPACK=%d", npack));
    return l.args(KA::ReadOnlyNoSize(cost), KA::ReadWriteNoSize(best), KA::ReadWrite(disp), d0, nvalid, first ? 1 : 0)
        .run(cost.cols, cost.rows);
}

bool median3(const UMat& src, UMat& dst)
{
    return planePass("median3x3", ocl::stereoview::disparity_selection_oclsrc, "-D NPACK=1", src, dst);
}

inline void finishIf(bool timed)
{
    if (timed)
        ocl::finish();
}

//! Input images on the device, as given and as pixels.
struct DeviceImages
{
    UMat left, right;
    UMat& leftPix = scratchBuffer("pix.left");
    UMat& rightPix = scratchBuffer("pix.right");
    bool init(InputArray l, InputArray r)
    {
        left = l.getUMat();
        right = r.getUMat();
        return toPixels(left, leftPix) && toPixels(right, rightPix);
    }
};

bool frontEndDevice(const DeviceImages& im, InputArray leftArg, double s, int S, int truncation,
                    CostAggregator& aggregator, bool median, UMat& disparity, FrontEndTimes* times)
{
    const double tick = 1000.0 / getTickFrequency();
    int64 t = getTickCount();
    const Size size = im.left.size();
    const int cn = im.left.channels();
    // Per-image guide data, once per frame from I0: BO keeps its CPU boundary map (uploaded
    // once); AW weights are computed on the device from the guide pixels.
    if (aggregator.usesGuideImage() && aggregator.getShortName() != "aw")
        aggregator.setGuideImage(leftArg);
    // Eight disparity planes per float8 (the paper packed four into an RGBA texel). Measured on
    // PoCL: 8 lanes per work-item fill AVX registers (see doc/opencl.md).
    const int P = kPack;
    DeviceAggregator dev;
    if (!dev.init(aggregator, size, P, im.leftPix, cn))
        return false;
    finishIf(times);
    if (times)
        times->aggregation += (getTickCount() - t) * tick;

    CostLattice lattice;
    const bool useLattice = lattice.init(im.leftPix, im.rightPix, cn, s, P);
    UMat& cost = scratchBuffer("sweep.cost");
    UMat& agg = scratchBuffer("sweep.agg");
    UMat& best = scratchBuffer("sweep.best");
    UMat& raw = scratchBuffer("sweep.raw");
    best.create(size, CV_32F);
    raw.create(size, CV_32F);
    // One group of planes is timed stage by stage (synchronised); the others run
    // asynchronously and the sweep's wall time is split by the sampled shares.
    const int groups = (S + P - 1) / P, sampled = groups > 1 ? 1 : 0;
    double share[3] = { 1, 1, 1 };
    const int64 sweep0 = getTickCount();
    for (int g = 0; g < groups; g++)
    {
        const int d0 = P * g;
        const bool timed = times && g == sampled;
        finishIf(timed);
        int64 a = getTickCount();
        if (!tadCostPacked(im.leftPix, im.rightPix, cn, d0, P, s, truncation, useLattice ? &lattice : nullptr, cost))
            return false;
        finishIf(timed);
        int64 b = getTickCount();
        const WtaTarget wta = { &best, &raw, d0, std::min(P, S - d0), g == 0 };
        // Last aggregation pass fused with the WTA update; BO with k = 0 takes the separate one.
        int64 c = b;
        if (!dev.run(cost, agg, &wta))
        {
            if (!dev.run(cost, agg))
                return false;
            finishIf(timed);
            c = getTickCount();
            if (!wtaUpdate(agg, P, d0, wta.nvalid, wta.first, best, raw))
                return false;
        }
        finishIf(timed);
        int64 e = getTickCount();
        if (timed)
        {
            share[0] = (double)(b - a);
            share[1] = (double)((c == b ? e : c) - b);
            share[2] = c == b ? 0.0 : (double)(e - c);
        }
    }
    if (times)
    {
        ocl::finish();
        const double wall = (getTickCount() - sweep0) * tick;
        const double sum = share[0] + share[1] + share[2];
        times->cost += wall * share[0] / sum;
        times->aggregation += wall * share[1] / sum;
        times->selection += wall * share[2] / sum;
    }
    t = getTickCount();
    if (median)
    {
        if (!median3(raw, disparity))
            return false;
    }
    else
        raw.copyTo(disparity);
    finishIf(times);
    if (times)
        times->refinement += (getTickCount() - t) * tick;
    return true;
}

//! Device check of a user disparity map: CV_32FC1, finite, >= 0 or -1, below `width`.
bool disparityLooksValid(const UMat& D, int width)
{
    if (D.type() != CV_32FC1)
        return false;
    UMat& nan = scratchBuffer("check.nan");
    UMat& neg = scratchBuffer("check.neg");
    UMat& bad = scratchBuffer("check.bad");
    compare(D, D, nan, CMP_NE);
    compare(D, Scalar(0), neg, CMP_LT);
    compare(D, Scalar(INVALID_DISPARITY), bad, CMP_NE);
    bitwise_and(neg, bad, neg);
    compare(D, Scalar(width), bad, CMP_GE);
    bitwise_or(bad, neg, bad);
    bitwise_or(bad, nan, bad);
    return countNonZero(bad) == 0;
}

bool forwardWarpDevice(const DeviceImages& im, const UMat& D, double s, int source, UMat& view, UMat& hole,
                       UMat& vdisp)
{
    const bool fromLeft = source == ForwardWarper::FROM_LEFT;
    const UMat& src = fromLeft ? im.left : im.right;
    const Size size = src.size();
    view.create(size, src.type());
    hole.create(size, CV_8UC1);
    vdisp.create(size, CV_32FC1);
    UMat& from = scratchBuffer("forward.from");
    from.create(size, CV_32SC1);
    const bool fp64 = ocl::Device::getDefault().doubleFPConfig() > 0;
    String opts = format("-D CN=%d -D SRC_T=%s -D FROM_LEFT=%d", src.channels(),
                         src.depth() == CV_8U ? "uchar" : "float", fromLeft ? 1 : 0);
    if (fp64)
        opts += " -D USE_DOUBLE";
    Launch l("forward_splat", ocl::stereoview::forward_warping_oclsrc, opts);
    const double k = fromLeft ? s : 1.0 - s;
    if (!l.ok())
        return false;
    if (fp64)
        l.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole),
               KA::WriteOnlyNoSize(vdisp), KA::WriteOnlyNoSize(from), size.height, size.width, k);
    else
        l.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole),
               KA::WriteOnlyNoSize(vdisp), KA::WriteOnlyNoSize(from), size.height, size.width, (float)k);
    return l.run(size.height, 0);
}

bool inverseWarpDevice(const DeviceImages& im, const UMat& D, double s, double l, UMat& view, UMat& hole)
{
    const Size size = im.left.size();
    const int cn = im.left.channels(), depth = im.left.depth();
    view.create(size, im.left.type());
    hole.create(size, CV_8UC1);
    String opts = format("-D CN=%d -D DST_T=%s", cn, depth == CV_8U ? "uchar -D DST_UCHAR" : "float");
    Launch k("inverse_warp", ocl::stereoview::inverse_warping_oclsrc, opts);
    return k.args(KA::ReadOnlyNoSize(im.leftPix), KA::ReadOnlyNoSize(im.rightPix), KA::ReadOnlyNoSize(D),
                  KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole), size.height, size.width, (float)s, (float)l)
        .run(size.width, size.height);
}

bool handleHolesDevice(const UMat& left, const UMat& right, double s, UMat& view, const UMat& hole, UMat& vdisp,
                       int borderWidth, double gap, bool validate, int* lastBorderWidth)
{
    const Size size = left.size();
    const int rows = size.height, cols = size.width;
    UMat& rowMax = scratchBuffer("holes.rowMax");
    UMat& rowBad = scratchBuffer("holes.rowBad");
    UMat& bwOut = scratchBuffer("holes.bw");
    UMat& disp0 = scratchBuffer("holes.disp0");
    rowMax.create(1, rows, CV_32F);
    rowBad.create(1, rows, CV_32S);
    bwOut.create(1, 1, CV_32S);
    const bool fp64 = ocl::Device::getDefault().doubleFPConfig() > 0;
    String opts = format("-D CN=%d -D T=%s", left.channels(), left.depth() == CV_8U ? "uchar -D T_UCHAR" : "float");
    if (fp64)
        opts += " -D USE_DOUBLE";
    Launch scan("hole_scan", ocl::stereoview::hole_handling_oclsrc, opts);
    if (!scan.args(KA::ReadOnlyNoSize(hole), KA::ReadOnlyNoSize(vdisp), KA::PtrWriteOnly(rowMax),
                   KA::PtrWriteOnly(rowBad), rows, cols)
             .run(rows, 0))
        return false;
    if (validate)
    {
        Mat bad = rowBad.getMat(ACCESS_READ);
        for (int y = 0; y < rows; y++)
            if (bad.at<int>(y) >= 0)
                return false; // the CPU path raises the error with the position
    }
    vdisp.copyTo(disp0); // confidence is decided on the disparities before the fill
    Launch fill("hole_fill", ocl::stereoview::hole_handling_oclsrc, opts);
    if (!fill.ok())
        return false;
#define HOLE_FILL_ARGS(sv)                                                                                           \
    fill.args(KA::ReadOnlyNoSize(left), KA::ReadOnlyNoSize(right), KA::ReadWriteNoSize(view), KA::ReadOnlyNoSize(hole), \
              KA::ReadOnlyNoSize(disp0), KA::ReadWriteNoSize(vdisp), KA::PtrReadOnly(rowMax), KA::PtrWriteOnly(bwOut),  \
              rows, cols, sv, (float)gap, borderWidth)
    if (fp64)
        HOLE_FILL_ARGS(s);
    else
        HOLE_FILL_ARGS((float)s);
#undef HOLE_FILL_ARGS
    if (!fill.run(rows, 0))
        return false;
    if (lastBorderWidth)
        *lastBorderWidth = bwOut.getMat(ACCESS_READ).at<int>(0);
    return true;
}

} // namespace

bool ocl_tadCost(InputArray left, InputArray right, int disparity, double s, int truncation, OutputArray _cost)
{
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _cost.create(left.size(), CV_32FC1);
    UMat cost = _cost.getUMat();
    return tadCostPacked(im.leftPix, im.rightPix, left.channels(), disparity, 1, s, truncation, nullptr, cost);
}

bool ocl_aggregate(const CostAggregator& aggregator, InputArray _cost, OutputArray _aggregated)
{
    if (_cost.type() != CV_32FC1 || _cost.empty())
        return false;
    const BandAggregation* band = bandAggregation(&aggregator);
    if (!band)
        return false;
    band->checkReady(_cost.size()); // same errors as the CPU path
    // AW has its own hook (AdaptiveWeightsAggregator::aggregate, through ocl_awAggregate): its
    // device weights belong to the instance, made from the guide it was given.
    if (aggregator.getShortName() == "aw")
        return false;
    DeviceAggregator dev;
    if (!dev.init(aggregator, _cost.size(), 1, UMat(), 0))
        return false;
    UMat cost = _cost.getUMat();
    _aggregated.create(cost.size(), CV_32FC1);
    UMat out = _aggregated.getUMat(); // in place is fine: every pass reads the cost before out is written
    return dev.run(cost, out);
}

bool ocl_selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _best, InputOutputArray _disp)
{
    if (!_best.isUMat() || !_disp.isUMat())
        return false;
    UMat cost = _cost.getUMat(), best = _best.getUMat(), disp = _disp.getUMat();
    return wtaUpdate(cost, 1, disparity, 1, false, best, disp);
}

bool ocl_refineDisparityMedian(InputArray _disparity, OutputArray _refined)
{
    UMat src = _disparity.getUMat();
    _refined.create(src.size(), CV_32FC1);
    UMat dst = _refined.getUMat();
    if (dst.u == src.u)
    {
        UMat& copy = scratchBuffer("median.src"); // in place: the median reads neighbours
        src.copyTo(copy);
        return median3(copy, dst);
    }
    return median3(src, dst);
}

bool ocl_estimateFrontEnd(InputArray left, InputArray right, double s, int S, int truncation,
                          CostAggregator& aggregator, bool median, OutputArray _disparity, FrontEndTimes* times)
{
    if (times)
        *times = FrontEndTimes();
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _disparity.create(left.size(), CV_32FC1);
    UMat disparity = _disparity.getUMat();
    return frontEndDevice(im, left, s, S, truncation, aggregator, median, disparity, times);
}

bool ocl_forwardWarp(InputArray left, InputArray right, InputArray disparity, double s, int source,
                     OutputArray _view, OutputArray _holeMask, OutputArray _viewDisparity)
{
    UMat D = disparity.getUMat();
    if (!disparityLooksValid(D, left.cols()))
        return false; // the CPU path raises the proper error (or converts CV_16S)
    DeviceImages im;
    im.left = left.getUMat();
    im.right = right.getUMat();
    const UMat& src = source == ForwardWarper::FROM_LEFT ? im.left : im.right;
    _view.create(src.size(), src.type());
    _holeMask.create(src.size(), CV_8UC1);
    UMat view = _view.getUMat(), hole = _holeMask.getUMat();
    if (view.u == src.u || view.u == D.u)
        return false; // aliasing: the CPU path copies
    UMat vdisp;
    if (_viewDisparity.needed())
    {
        _viewDisparity.create(src.size(), CV_32FC1);
        vdisp = _viewDisparity.getUMat();
    }
    else
        vdisp = scratchBuffer("forward.vdisp");
    return forwardWarpDevice(im, D, s, source, view, hole, vdisp);
}

bool ocl_inverseWarp(InputArray left, InputArray right, InputArray disparity, double s, double l,
                     OutputArray _view, OutputArray _holeMask, OutputArray _viewDisparity)
{
    UMat D = disparity.getUMat();
    if (!disparityLooksValid(D, left.cols()))
        return false;
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _view.create(left.size(), left.type());
    _holeMask.create(left.size(), CV_8UC1);
    UMat view = _view.getUMat(), hole = _holeMask.getUMat();
    if (view.u == im.left.u || view.u == im.right.u || view.u == D.u)
        return false;
    if (!inverseWarpDevice(im, D, s, l, view, hole))
        return false;
    if (_viewDisparity.needed())
        D.copyTo(_viewDisparity);
    return true;
}

bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray _view, InputArray _holeMask,
                     InputOutputArray _viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth)
{
    if (!_view.isUMat() || !_viewDisparity.isUMat())
        return false;
    UMat I0 = left.getUMat(), I1 = right.getUMat(), H = _holeMask.getUMat();
    UMat& V = _view.getUMatRef();
    UMat& D = _viewDisparity.getUMatRef();
    if (V.u == I0.u || V.u == I1.u)
        return false; // aliasing: the CPU path clones
    return handleHolesDevice(I0, I1, s, V, H, D, borderWidth, gapThreshold, true, lastBorderWidth);
}

namespace {

//! The synthesizer's front end on the device into D, its stage times added to `st`.
bool synthFrontEnd(const ViewSynthesizer& vs, const DeviceImages& im, InputArray left, double s, UMat& D,
                   StageTimes& st)
{
    FrontEndTimes ft;
    D.create(im.left.size(), CV_32FC1);
    Ptr<CostAggregator> agg = vs.getAggregator();
    if (!frontEndDevice(im, left, s, vs.getLastNumDisparities(), vs.getTruncation(), *agg, vs.getMedianFilter(), D,
                        &ft))
        return false;
    st.cost += ft.cost;
    st.aggregation += ft.aggregation;
    st.selection += ft.selection;
    st.refinement += ft.refinement;
    return true;
}

/** One view from D (D0 splatted forward, or Ds sampled inversely) into `view`, then hole
handling; `holesBefore` (if needed) gets the hole mask before hole handling. */
bool synthRenderView(const ViewSynthesizer& vs, const DeviceImages& im, const UMat& D, double s, UMat& view,
                     OutputArray holesBefore, StageTimes& st)
{
    const double tick = 1000.0 / getTickFrequency();
    UMat& hole = scratchBuffer("synth.hole");
    UMat& vdisp = scratchBuffer("synth.vdisp");
    const int64 t = getTickCount();
    if (vs.getMode() == FORWARD_WARPING)
    {
        if (!forwardWarpDevice(im, D, s, ForwardWarper::FROM_LEFT, view, hole, vdisp))
            return false;
    }
    else
    {
        if (!inverseWarpDevice(im, D, s, vs.getColorThreshold(), view, hole))
            return false;
        D.copyTo(vdisp);
    }
    ocl::finish();
    const int64 t1 = getTickCount();
    st.warping += (t1 - t) * tick;
    if (holesBefore.needed())
        hole.copyTo(holesBefore);
    if (!handleHolesDevice(im.left, im.right, s, view, hole, vdisp, vs.getBorderWidth(), vs.getGapThreshold(), false,
                           nullptr))
        return false;
    ocl::finish();
    st.holeHandling += (getTickCount() - t1) * tick;
    return true;
}

} // namespace

bool ocl_synthesize(const ViewSynthesizer& vs, InputArray left, InputArray right, double s, OutputArray _view,
                    OutputArray _disparity, OutputArray _holeMask, StageTimes& result)
{
    const double tick = 1000.0 / getTickFrequency();
    const int64 t0 = getTickCount();
    // Filled here and handed over on success only: a fallback to the CPU path starts clean.
    StageTimes times;
    times.rangeEstimation = result.rangeEstimation; // from the caller's prepare()
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    UMat& D = scratchBuffer("synth.D");
    if (!synthFrontEnd(vs, im, left, vs.getMode() == FORWARD_WARPING ? 0.0 : s, D, times))
        return false;
    _view.create(im.left.size(), im.left.type());
    UMat view = _view.getUMat();
    if (view.u == im.left.u || view.u == im.right.u)
        return false; // the view aliases an input: the CPU path copies
    if (!synthRenderView(vs, im, D, s, view, _holeMask, times))
        return false;
    if (_disparity.needed())
        D.copyTo(_disparity);
    times.total = (getTickCount() - t0) * tick;
    result = times;
    return true;
}

bool ocl_synthesizeViews(const ViewSynthesizer& vs, InputArray left, InputArray right,
                         const std::vector<double>& positions, OutputArrayOfArrays views, StageTimes& times)
{
    if (views.kind() != _InputArray::STD_VECTOR_UMAT || positions.empty())
        return false;
    const double tick = 1000.0 / getTickFrequency();
    const int64 t0 = getTickCount();
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    const Size size = im.left.size();
    const int type = im.left.type(), n = (int)positions.size();
    // Every output first, so that a view aliasing an input is found before anything is written
    // (the CPU path computes all views before it copies them out).
    views.create(n, 1, type);
    for (int i = 0; i < n; i++)
    {
        views.create(size, type, i);
        const UMat& v = views.getUMatRef(i);
        if (v.u == im.left.u || v.u == im.right.u)
            return false;
    }
    const bool forward = vs.getMode() == FORWARD_WARPING;
    StageTimes st; // committed to `times` only on success (the CPU fallback sums into it)
    st.rangeEstimation = times.rangeEstimation;
    UMat& D = scratchBuffer("synth.D");
    if (forward && !synthFrontEnd(vs, im, left, 0.0, D, st)) // D0 once, reused by every view
        return false;
    for (int i = 0; i < n; i++)
    {
        if (!forward && !synthFrontEnd(vs, im, left, positions[i], D, st)) // Ds on the view's lattice
            return false;
        if (!synthRenderView(vs, im, D, positions[i], views.getUMatRef(i), noArray(), st))
            return false;
    }
    st.total = (getTickCount() - t0) * tick;
    times = st;
    return true;
}

bool ocl_awWeights(const UMat& guide, int r, double gammaColor, double gammaProximity, UMat& wH, UMat& wV)
{
    const int cn = guide.channels();
    UMat pix; // the guide as float / float4 B,G,R,0 pixels, only while the weights are made
    if (guide.empty() || !toPixels(guide, pix))
        return false;
    return awWeightsFromPixels(pix, cn, r, gammaColor, gammaProximity, wH, wV);
}

bool ocl_awAggregate(const UMat& cost, const UMat& wH, const UMat& wV, int r, UMat& out)
{
    const int K = 2 * r + 1;
    if (cost.type() != CV_32FC1 || cost.empty() || wH.type() != CV_32FC1 || wV.type() != CV_32FC1 ||
        wH.cols != cost.cols || wV.cols != cost.cols || wH.rows != cost.rows * K || wV.rows != cost.rows * K)
        return false;
    const String opts = typeOpt(1) + format(" -D R=%d", r);
    UMat& tmp = scratchBuffer("aw.api.tmp"); // horizontal pass result; not the front end's agg.tmp1
    tmp.create(cost.size(), CV_32FC1);
    out.create(cost.size(), CV_32FC1); // may be `cost` itself: the horizontal pass reads it first
    Launch h("aw_horizontal", ocl::stereoview::aggregation_adaptive_oclsrc, opts);
    if (!h.args(KA::ReadOnlyNoSize(cost), KA::ReadOnlyNoSize(wH), KA::WriteOnly(tmp)).run(cost.cols, cost.rows))
        return false;
    Launch v("aw_vertical", ocl::stereoview::aggregation_adaptive_oclsrc, opts);
    return v.args(KA::ReadOnlyNoSize(tmp), KA::ReadOnlyNoSize(wV), KA::WriteOnly(out)).run(cost.cols, cost.rows);
}

} // namespace detail
}} // namespace cv::stereoview
