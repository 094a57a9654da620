// This file is part of the stereoview module.
// Semi-global aggregation (SGM, Hirschmueller 2008) on the module's TAD cost: not one of the
// paper's aggregators. It cannot stream plane by plane (the path recursion links the
// disparities of a pixel), so it holds one 16-bit W x H x S' volume and is driven by the front
// end through VolumeAggregation instead of BandAggregation.
//
// Layout: two passes over the rows.
//  - top to bottom: paths -> (running vector over x), down, down-right, down-left (the
//    previous row's L per direction in a W x S' row buffer); their sum is stored in the volume;
//  - bottom to top: paths <-, up, up-left, up-right, added to the volume; the WTA of each
//    pixel runs as soon as its sum is complete.
// 4 paths use -> <- and the two vertical ones. The 8-bit cost rows are computed per block of
// 16 rows (again in the second pass, so that no 8-bit volume is held), in groups of 16
// disparities: the groups of the next block run as tasks beside the paths of the current one
// (one worker runs the paths, the others compute the next block and the first one joins them
// when its paths are done). Everything after the cost is integer arithmetic (vectorised over
// d, 16-bit lanes: 8, 16 or 32 a vector in the SSE4.2, AVX2 and AVX-512 variants of
// aggregation_semiglobal.simd.hpp), so from the 8-bit cost on the result depends neither on the
// thread count nor on the variant (the float cost before it follows the variant's v_fma).
#include "aggregation_semiglobal.hpp"
#include "matching_cost.hpp" // tadCostRow

#include <atomic>
#include <mutex>

#include "aggregation_semiglobal.simd.hpp"
#include "aggregation_semiglobal.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! Each L_r <= 255 + P2, and 8 * (255 + 7936) = 65528 < 65535: the 16-bit sum never saturates.
const int kMaxP2 = 7936;

//! P2 adapted to the guide's step g = |I(p) - I(p-r)|, for g = 0..255 (both paths use it).
void penaltyTable(const SgmParams& p, int lut[256])
{
    for (int g = 0; g < 256; g++)
    {
        double v = p.P2;
        if (p.gradientScale > 0)
            v = std::floor(p.P2 / (1.0 + g / p.gradientScale));
        lut[g] = std::max(p.P1, std::min(p.P2, (int)v));
    }
}

// ---- the CPU paths and cost blocks: src/aggregation_semiglobal.simd.hpp ---------------------

void sgmPathAggregation(const SgmCostSource& source, const Mat& guide, const SgmParams& p, const int* lut,
                        Mat& volume, Mat& disparity, Mat* cache)
{
    CV_CPU_DISPATCH(sgmPathAggregation, (source, guide, p, lut, volume, disparity, cache), CV_CPU_DISPATCH_MODES_ALL);
}

void sgmCostBlock(const SgmCostInputs& in, int B, int k, int part, Mat& buffer)
{
    CV_CPU_DISPATCH(sgmCostBlock, (in, B, k, part, buffer), CV_CPU_DISPATCH_MODES_ALL);
}

//! The aggregator's matching cost (SgmCostInputs), rounded to 8 bits, per block of rows.
class TadCostSource CV_FINAL : public SgmCostSource
{
public:
    explicit TadCostSource(const SgmCostInputs& in) : in_(in) {}
    int blockRows() const CV_OVERRIDE { return 16; }
    //! Groups of 16 disparities (whole 16-byte lane groups: few shared cache lines).
    int blockParts() const CV_OVERRIDE { return (in_.S + 15) / 16; }
    void computeBlock(int k, int part, Mat& buffer) const CV_OVERRIDE
    {
        sgmCostBlock(in_, blockRows(), k, part, buffer);
    }

private:
    const SgmCostInputs in_;
};

// ---- OpenCL host code (kernels: src/opencl/aggregation_semiglobal.cl) -----------------------

//! The device volumes and planes of the semi-global front end, per thread.
struct SgmDeviceBuffers
{
    UMat plane, boxed, cost, sum, guide, lut, padMask;
    UMat dLeft, dRight, dPlane; // the luma derivatives and one packed plane of their TAD
};

/** The front end of semiGlobalAggregate() on the device: the 8-bit cost volume from the packed
TAD planes (box-filtered as the CPU source when R > 0), one launch per path direction, then the
WTA (and sub-pixel fit): one work-item per path line, 16 disparity lanes per vector as the CPU
path's AVX2 variant. Holds an 8-bit and a 16-bit W x H x Sp volume on the device. */
bool ocl_semiGlobalAggregate(const DeviceImages& im, const Mat& guide, const SgmParams& p, const SgmCostInputs& c,
                             bool subpixel, UMat& disparity)
{
    const double s = c.s;
    const int truncation = c.cost.truncation, R = c.R;
    const bool derivative = c.cost.derivativeWeight > 0.f;
    const Size size = im.left.size();
    const int W = size.width, H = size.height, Sp = sgmPaddedRange(p.S), cn = im.left.channels();
    const String opts = format("-D SP=%d%s", Sp, subpixel ? " -D SUBPIXEL" : "");
    const ocl::internal::ProgramEntry& src = ocl::stereoview::aggregation_semiglobal_oclsrc;
    SgmDeviceBuffers& b = deviceScratch<SgmDeviceBuffers>();
    b.cost.create(H, W * Sp, CV_8U);
    b.sum.create(H, W * Sp, CV_16U);
    guide.copyTo(b.guide);
    int lut[256];
    penaltyTable(p, lut);
    Mat(1, 256, CV_32S, lut).copyTo(b.lut);
    Mat pad(1, Sp, CV_16U, Scalar(0));
    pad.colRange(p.S, Sp).setTo(kSgmInf); // lanes d >= S never win a minimum
    pad.copyTo(b.padMask);

    if (derivative &&
        !(lumaDerivativeDevice(im.leftPix, cn, b.dLeft) && lumaDerivativeDevice(im.rightPix, cn, b.dRight)))
        return false;
    CostLattice lattice;
    const bool useLattice = lattice.init(im.leftPix, im.rightPix, cn, s, kPack);
    for (int d0 = 0; d0 < p.S; d0 += kPack)
    {
        if (!tadCostPacked(im.leftPix, im.rightPix, cn, d0, kPack, s, truncation, useLattice ? &lattice : nullptr,
                           b.plane))
            return false;
        if (derivative && !derivativeCostPacked(b.dLeft, b.dRight, d0, kPack, s, c.cost.derivativeWeight,
                                                c.cost.derivativeTruncation, b.dPlane, b.plane))
            return false;
        if (R > 0 && !deviceBoxPass(b.plane, R, kPack, b.boxed, nullptr))
            return false;
        Launch l("sgm_store_cost", src, opts);
        if (!l.args(KA::ReadOnlyNoSize(R > 0 ? b.boxed : b.plane), KA::WriteOnlyNoSize(b.cost), H, W, d0,
                    std::min(kPack, p.S - d0))
                 .run(W, H))
            return false;
    }
    // r = (dx, dy): -> <- and the vertical ones (4 paths), then the diagonals (8)
    static const int dirs[8][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 }, { 1, 1 }, { -1, 1 }, { 1, -1 }, { -1, -1 } };
    for (int i = 0; i < p.numPaths; i++)
    {
        const int dx = dirs[i][0], dy = dirs[i][1];
        const int lines = dy == 0 ? H : dx == 0 ? W : W + H - 1;
        Launch l("sgm_path", src, opts);
        if (!l.args(KA::ReadOnlyNoSize(b.cost), KA::ReadWriteNoSize(b.sum), KA::ReadOnlyNoSize(b.guide), H, W,
                    KA::PtrReadOnly(b.lut), KA::PtrReadOnly(b.padMask), lines, dx, dy, p.P1, i == 0 ? 1 : 0)
                 .run(lines, 0))
            return false;
    }
    Launch l("sgm_wta", src, opts);
    return l.args(KA::ReadOnlyNoSize(b.sum), KA::WriteOnly(disparity), p.S).run(W, H);
}

// ---- the aggregator ---------------------------------------------------------------------

void checkNumPaths(int numPaths)
{
    if (numPaths != 4 && numPaths != 8)
        CV_Error_(Error::StsOutOfRange, ("stereoview: SemiGlobalAggregator numPaths = %d; accepted: 4 or 8", numPaths));
}
void checkGradientScale(double gradientScale)
{
    if (!(gradientScale >= 0) || !std::isfinite(gradientScale))
        CV_Error_(Error::StsOutOfRange,
                  ("stereoview: SemiGlobalAggregator gradientScale = %g must be finite and >= 0 (0: constant P2)",
                   gradientScale));
}

class SemiGlobalAggregatorImpl CV_FINAL : public SemiGlobalAggregator, public VolumeAggregation
{
public:
    SemiGlobalAggregatorImpl(int numPaths, int P1, int P2, double gradientScale, int windowSize,
                             double derivativeWeight, int derivativeTruncation)
    {
        setNumPaths(numPaths);
        setPenalties(P1, P2);
        setGradientScale(gradientScale);
        setWindowSize(windowSize);
        setDerivativeWeight(derivativeWeight);
        setDerivativeTruncation(derivativeTruncation);
    }

    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        checkImage(image, "guide image");
        Mat luma;
        toLuma(image, luma);
        luma.convertTo(guide_, CV_8U); // rounded, saturated
    }
    void aggregate(InputArray, OutputArray) const CV_OVERRIDE
    {
        CV_Error(Error::StsNotImplemented,
                 "stereoview: SemiGlobalAggregator (sgm) aggregates the whole cost volume inside the front end "
                 "(DisparityEstimator, ViewSynthesizer, estimateDisparity, synthesize); aggregate() of one cost "
                 "plane is not defined for it (no neighbouring disparity planes)");
    }
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, WindowSize, windowSize_, checkWindowSize(value, "windowSize"))
    bool usesGuideImage() const CV_OVERRIDE { return true; }
    String getShortName() const CV_OVERRIDE { return "sgm"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.SemiGlobalAggregator"; }

    int getP1() const CV_OVERRIDE { return P1_; }
    void setP1(int P1) CV_OVERRIDE { setPenalties(P1, P2_); }
    int getP2() const CV_OVERRIDE { return P2_; }
    void setP2(int P2) CV_OVERRIDE { setPenalties(P1_, P2); }
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, NumPaths, numPaths_, checkNumPaths(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, GradientScale, gamma_, checkGradientScale(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, DerivativeWeight, derivativeWeight_,
                                     checkDerivativeWeight(value, "SemiGlobalAggregator "))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, DerivativeTruncation, derivativeTruncation_,
                                     checkDerivativeTruncation(value, "SemiGlobalAggregator "))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, CostMemoryLimit, costMemLimit_,
                                     checkFiniteParameter(value, "SemiGlobalAggregator costMemoryLimit", false, "MiB"))

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "windowSize" << windowSize_ << "numPaths" << numPaths_ << "P1" << P1_
           << "P2" << P2_ << "gradientScale" << gamma_ << "derivativeWeight" << derivativeWeight_
           << "derivativeTruncation" << derivativeTruncation_ << "costMemoryLimit" << costMemLimit_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        checkStoredName(fn, *this);
        setWindowSize((int)fn["windowSize"]);
        setNumPaths((int)fn["numPaths"]);
        setPenalties((int)fn["P1"], (int)fn["P2"]);
        setGradientScale((double)fn["gradientScale"]);
        // written before the derivative cost existed: that aggregator's cost, the TAD alone (as
        // FrontEndParams::readDerivative())
        setDerivativeWeight(fn["derivativeWeight"].empty() ? 0.0 : (double)fn["derivativeWeight"]);
        readParam(fn, "derivativeTruncation", *this, &SemiGlobalAggregatorImpl::setDerivativeTruncation);
        readParam(fn, "costMemoryLimit", *this, &SemiGlobalAggregatorImpl::setCostMemoryLimit);
    }

    void estimateWinners(const Mat& left, const Mat& right, int pad, double s, int S, int truncation,
                         bool subpixel, Mat& rawDisparity) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        static std::atomic<uint64> calls(0);
        const SgmParams p = params(left.size(), S);
        SgmCostInputs in = costInputs(s, S, truncation);
        in.left = &left;
        in.right = &right;
        in.pad = pad;
        in.call = ++calls;
        TadCostSource source(in);
        // The volume is kept between calls: a fresh 506 MiB volume (1080p, S = 128) cost about
        // 1.5 s of page faults per call on this VM. A second caller of the same instance at the
        // same time gets a volume of its own.
        std::unique_lock<std::mutex> lock(volumeMutex_, std::try_to_lock);
        Mat local, localCache;
        Mat& volume = lock.owns_lock() ? volume_ : local;
        // The 8-bit cost of the first pass, kept for the second when it fits costMemoryLimit
        // (else each pass computes it).
        const bool keepCost = (double)left.rows * left.cols * sgmPaddedRange(S) <= costMemLimit_ * 1048576.0;
        Mat& cache = lock.owns_lock() ? costCache_ : localCache;
        if (!keepCost)
            cache.release();
        semiGlobalAggregate(source, guide_, p, volume, rawDisparity, keepCost ? &cache : nullptr);
        if (subpixel)
            fitSubpixel(volume, S, rawDisparity);
    }

    bool estimateWinnersDevice(const DeviceImages& im, double s, int S, int truncation, bool subpixel,
                               UMat& rawDisparity) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const SgmParams p = params(im.left.size(), S);
        return ocl_semiGlobalAggregate(im, guide_, p, costInputs(s, S, truncation), subpixel, rawDisparity);
    }

private:
    //! The cost settings of one call (the planes are the caller's).
    SgmCostInputs costInputs(double s, int S, int truncation) const
    {
        SgmCostInputs in;
        in.s = s;
        in.S = S;
        in.R = windowSize_ / 2;
        in.cost = CostSettings(truncation, (float)derivativeWeight_, derivativeTruncation_);
        return in;
    }

    //! The checked parameters of one call on images of `size` with S disparities.
    SgmParams params(Size size, int S) const
    {
        if (guide_.empty())
            CV_Error(Error::StsError, "stereoview: SemiGlobalAggregator has no guide image; call setGuideImage() "
                                      "with the left view first");
        if (guide_.size() != size)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: SemiGlobalAggregator guide image is %dx%d, the images are %dx%d", guide_.cols,
                       guide_.rows, size.width, size.height));
        if (S < 1)
            CV_Error_(Error::StsOutOfRange, ("stereoview: numDisparities = %d must be >= 1", S));
        checkWindowSize(windowSize_, "windowSize", size);
        SgmParams p;
        p.S = S;
        p.P1 = P1_;
        p.P2 = P2_;
        p.gradientScale = gamma_;
        p.numPaths = numPaths_;
        return p;
    }

    //! Sub-pixel winners from the summed path costs around each integer winner.
    static void fitSubpixel(const Mat& volume, int S, Mat& disparity)
    {
        const int Sp = sgmPaddedRange(S), W = disparity.cols;
        parallel_for_(Range(0, disparity.rows), [&](const Range& r) {
            for (int y = r.start; y < r.end; y++)
            {
                const ushort* v = volume.ptr<ushort>(y);
                float* d = disparity.ptr<float>(y);
                for (int x = 0; x < W; x++)
                {
                    const int k = (int)d[x];
                    if (k <= 0 || k >= S - 1)
                        continue; // a winner at either end of the range stays integer
                    const ushort* c = v + (size_t)x * Sp + k;
                    d[x] += subpixelOffset((float)c[-1], (float)c[0], (float)c[1]);
                }
            }
        });
    }

    void setPenalties(int P1, int P2)
    {
        if (P1 < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: SemiGlobalAggregator P1 = %d must be >= 0", P1));
        if (P2 < P1)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: SemiGlobalAggregator P2 = %d must be >= P1 = %d (set P2 first to raise both)", P2, P1));
        if (P2 > kMaxP2)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: SemiGlobalAggregator P2 = %d exceeds %d (8 paths x (255 + P2) must fit 16 bits)", P2,
                       kMaxP2));
        P1_ = P1;
        P2_ = P2;
    }

    int numPaths_ = 8, P1_ = 64, P2_ = 2048, windowSize_ = 3, derivativeTruncation_ = 3;
    double gamma_ = 64.0, derivativeWeight_ = 0.5;
    Mat guide_; // CV_8UC1 luma of the guide image
    mutable std::mutex volumeMutex_;
    mutable Mat volume_; // the summed path costs of the last call, reused
    mutable Mat costCache_; // the 8-bit cost of the last call's first pass (costMemoryLimit), reused
    double costMemLimit_ = 64.0; // MiB
};

} // namespace

void semiGlobalAggregate(const SgmCostSource& source, const Mat& guide, const SgmParams& p, Mat& volume,
                         Mat& disparity, Mat* costCache)
{
    CV_Assert(guide.type() == CV_8UC1 && !guide.empty());
    CV_Assert(p.S >= 1 && (p.numPaths == 4 || p.numPaths == 8) && p.P1 >= 0 && p.P2 >= p.P1 && p.P2 <= kMaxP2);
    const int H = guide.rows, W = guide.cols, Sp = sgmPaddedRange(p.S);
    volume.create(H, W * Sp, CV_16U);
    disparity.create(H, W, CV_32F);
    if (costCache)
        costCache->create(H, W * Sp, CV_8U);
    int lut[256];
    penaltyTable(p, lut);
    sgmPathAggregation(source, guide, p, lut, volume, disparity, costCache);
}

} // namespace detail

Ptr<SemiGlobalAggregator> SemiGlobalAggregator::create(int numPaths, int P1, int P2, double gradientScale,
                                                       int windowSize, double derivativeWeight,
                                                       int derivativeTruncation)
{
    return makePtr<detail::SemiGlobalAggregatorImpl>(numPaths, P1, P2, gradientScale, windowSize, derivativeWeight,
                                                     derivativeTruncation);
}

}} // namespace cv::stereoview
