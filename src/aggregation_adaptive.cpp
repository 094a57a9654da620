// This file is part of the stereoview module.
// Adaptive support weights (AW, paper 3.3.5, Yoon and Kweon [30]) in the separable form of
// Gong et al. [7]: a horizontal pass with per-pixel weights, then a vertical pass on its
// result, each normalised by its weight sum over the taps inside the image.
//
// Weights (eq. 17, read as Yoon and Kweon's product rather than the printed sum):
//   wH(x,y,u) = exp(-dc/gs) * exp(-|u|/gp),  dc = || I0(x,y) - I0(x+u,y) ||_2 (B,G,R; grey: |.|)
//   wV(x,y,v) likewise with I0(x,y+v).
// They depend only on the guide image: setGuideImage() computes them once (O(r W H), independent
// of the disparity range). An unnormalised weight is symmetric in its two pixels, so the CPU keeps
// only the taps towards +x and +y, in 16-bit fixed point, with one float normalisation factor
// per pixel and direction (AwWeights): 4r + 8 bytes per pixel, against 8 (2r + 1) for float
// weights of every tap (1920x1080, window 33: 143 MiB against 522 MiB).
// Out-of-image taps have weight 0. Per plane the cost is then 2 (2r+1) multiply-adds per pixel
// (O(r)), run in column strips whose horizontally aggregated rows stay in a ring of 2r+1 rows.
//
// OpenCL (aggregate() with a UMat output, CV_32FC1 cost, ocl::useOpenCL()): the weights are
// also kept on the device, in this instance's own UMats ([y*K + k][x], aw_weights kernel),
// made at the first UMat aggregate() after setGuideImage() or a parameter change, and each
// plane runs aw_horizontal + aw_vertical. Where the guide came from:
//  - a UMat guide (OpenCL in use): setGuideImage() keeps a device copy only; the CPU planes
//    and weights are made from it at the first CPU use (checkReady(), i.e. a Mat aggregate()
//    or the CPU plane sweep), so a UMat-only user never pays for the CPU weights;
//  - a Mat guide: the CPU weights are made in setGuideImage() as always; a UMat aggregate()
//    uploads the guide once (the copy setGuideImage() keeps, as given) and makes the device
//    weights from it. The float planes of the guide exist only while CPU weights are made.
#include "aggregation.hpp"
#include "matching_cost.hpp" // toPixels(): the guide on the device

#include <atomic>
#include <mutex>

#include "aggregation_adaptive.simd.hpp"
#include "aggregation_adaptive.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! |u| / gp of eq. 17 for the tap offsets u = -r..r (index u + r): the proximity terms of both
//! paths' weights, on the CPU and on the device.
std::vector<float> proximityTerms(int r, double gammaProximity)
{
    std::vector<float> t(2 * r + 1);
    for (int k = 0; k <= 2 * r; k++)
        t[k] = (float)(std::abs(k - r) / gammaProximity);
    return t;
}

// ---- the CPU weights and passes: src/aggregation_adaptive.simd.hpp --------------------------

void adaptiveSupportWeights(const ImagePlanes& guide, int guideRow0, int H, int r, float invGs, const float* proximity,
                            int a, int b, int vEnd, int c, int d, bool parallel, AwWeights& wt)
{
    CV_CPU_DISPATCH(adaptiveSupportWeights, (guide, guideRow0, H, r, invGs, proximity, a, b, vEnd, c, d, parallel, wt),
                    CV_CPU_DISPATCH_MODES_ALL);
}

//! Bytes of the whole-image CPU weights (AwWeights) of a W x H guide for radius r.
size_t wholeWeightBytes(Size size, int r)
{
    const size_t Wp = (size_t)(size.width + 15) / 16 * 16; // AwWeights::Wp
    return (size_t)size.height * ((size_t)r * (Wp + r) * 2 + (size_t)r * Wp * 2 + Wp * 2 * sizeof(float));
}

//! The weights of one band of rows, per worker thread (the band form of the CPU weights).
struct BandWeights
{
    uint64 generation = 0; // of the aggregator's guide state they were made for (0: none)
    int y0 = -1, y1 = -1;  // the band's output rows
    AwWeights wt;
    ImagePlanes guide;     // the guide rows they were made from
};

//! Generations of guide state, unique across aggregator instances (a band cache names one).
std::atomic<uint64> g_awGeneration(0);

void adaptiveWeightsPasses(const AwWeights& wt, const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                           BandScratch& scratch)
{
    CV_CPU_DISPATCH(adaptiveWeightsPasses, (wt, cost, count, costRow0, y0, y1, out, scratch),
                    CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/aggregation_adaptive.cl) ------------------------

//! This stage's device buffers, per thread (see deviceScratch()).
struct AdaptiveDeviceBuffers
{
    UMat wH, wV;   // the front end's weights of the current frame
    UMat prox;     // proximity terms of the taps
    UMat planeTmp; // horizontal pass of the public aggregate() (not the front end's tmp1)
};

/** AW's separable weights from the guide as to_pixels() output ([y*K + k][x], K = 2r+1),
normalised, eight pixels per work-item (aw_weights). The proximity terms as the CPU path. */
bool deviceWeights(const UMat& pix, int cn, int r, double gammaColor, double gammaProximity, UMat& wH, UMat& wV)
{
    const Size size = pix.size();
    const int K = 2 * r + 1;
    const std::vector<float> prox = proximityTerms(r, gammaProximity);
    UMat& uprox = deviceScratch<AdaptiveDeviceBuffers>().prox;
    Mat(1, K, CV_32F, (void*)prox.data()).copyTo(uprox);
    wH.create(size.height * K, size.width, CV_32F);
    wV.create(size.height * K, size.width, CV_32F);
    const String wopts = format("-D R=%d -D CN=%d", r, cn);
    Launch l("aw_weights", ocl::stereoview::aggregation_adaptive_oclsrc, wopts);
    return l.args(KA::ReadOnlyNoSize(pix), KA::WriteOnlyNoSize(wH), KA::WriteOnlyNoSize(wV), size.height, size.width,
                  KA::PtrReadOnly(uprox), (float)(1.0 / gammaColor))
        .run((size.width + 7) / 8, size.height);
}

//! The weights of a guide image as given to setGuideImage() (CV_8U/CV_32F, 1 or 3 channels).
bool deviceWeightsOfGuide(const UMat& guide, int r, double gammaColor, double gammaProximity, UMat& wH, UMat& wV)
{
    const int cn = guide.channels();
    UMat pix; // the guide as float / float4 B,G,R,0 pixels, only while the weights are made
    if (guide.empty() || !toPixels(guide, pix))
        return false;
    return deviceWeights(pix, cn, r, gammaColor, gammaProximity, wH, wV);
}

//! aw_horizontal into `tmp`, then aw_vertical (fused with the WTA when `wta` is given).
bool devicePasses(const UMat& cost, const UMat& wH, const UMat& wV, const String& opts, UMat& tmp, UMat& out,
                  const WtaTarget* wta)
{
    tmp.create(cost.size(), cost.type());
    if (!wta)
        out.create(cost.size(), cost.type()); // may be `cost` itself: the horizontal pass reads it first
    Launch h("aw_horizontal", ocl::stereoview::aggregation_adaptive_oclsrc, opts);
    if (!h.args(KA::ReadOnlyNoSize(cost), KA::ReadOnlyNoSize(wH), KA::WriteOnly(tmp)).run(cost.cols, cost.rows))
        return false;
    Launch v("aw_vertical", ocl::stereoview::aggregation_adaptive_oclsrc, opts, wta);
    return v.args(KA::ReadOnlyNoSize(tmp), KA::ReadOnlyNoSize(wV), KA::WriteOnly(wta ? *wta->best : out))
        .wta(wta)
        .run(cost.cols, cost.rows);
}

//! The front end's pass: weights of this frame's guide pixels, made once in the constructor.
class AdaptiveWeightsDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    AdaptiveWeightsDevicePass(int r, int npack)
        : opts_(typeOpt(npack) + format(" -D R=%d", r)), r_(r), buffers_(deviceScratch<AdaptiveDeviceBuffers>())
    {
    }
    bool makeWeights(const UMat& guidePixels, int cn, double gammaColor, double gammaProximity)
    {
        return deviceWeights(guidePixels, cn, r_, gammaColor, gammaProximity, buffers_.wH, buffers_.wV);
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        return devicePasses(cost, buffers_.wH, buffers_.wV, opts_, deviceScratch<DeviceAggregationBuffers>().tmp1,
                            out, wta);
    }

private:
    String opts_;
    int r_;
    AdaptiveDeviceBuffers& buffers_;
};

// ---- the aggregator ---------------------------------------------------------------------

class AdaptiveWeightsAggregatorImpl CV_FINAL : public AggregatorBase<AdaptiveWeightsAggregator>
{
public:
    AdaptiveWeightsAggregatorImpl(int windowSize, double gammaColor, double gammaProximity)
        : AggregatorBase(windowSize)
    {
        setGammaColor(gammaColor);
        setGammaProximity(gammaProximity);
    }

    double getGammaColor() const CV_OVERRIDE { return gs_; }
    void setGammaColor(double gammaColor) CV_OVERRIDE
    {
        checkGamma(gammaColor, "gammaColor");
        gs_ = gammaColor;
        updateWeights();
    }
    double getGammaProximity() const CV_OVERRIDE { return gp_; }
    void setGammaProximity(double gammaProximity) CV_OVERRIDE
    {
        checkGamma(gammaProximity, "gammaProximity");
        gp_ = gammaProximity;
        updateWeights();
    }
    void setWindowSize(int windowSize) CV_OVERRIDE
    {
        AggregatorBase::setWindowSize(windowSize);
        updateWeights();
    }
    double getWeightMemoryLimit() const CV_OVERRIDE { return memLimit_; }
    void setWeightMemoryLimit(double mebibytes) CV_OVERRIDE
    {
        checkFiniteParameter(mebibytes, "AdaptiveWeightsAggregator weightMemoryLimit", false, "MiB");
        memLimit_ = mebibytes;
        updateWeights();
    }

    bool usesGuideImage() const CV_OVERRIDE { return true; }
    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImage(image, "guide image");
        std::lock_guard<std::mutex> lock(mutex_);
        if (image.isUMat() && ocl::useOpenCL())
        {
            // Kept on the device (a device-to-device copy: the guide as of this call); the
            // CPU planes and weights follow at the first CPU use.
            cpuWeightsValid_ = devWeightsValid_ = false;
            guideKey_.clear();
            try
            {
                image.copyTo(devGuide_);
                guideOnDevice_ = true;
                guideSize_ = devGuide_.size();
                hasGuide_ = true;
                return;
            }
            catch (const cv::Exception&) // no device copy: the CPU preparation below
            {
            }
        }
        {
            // The pixels of the last Mat guide again (another view, another call on this frame):
            // its weights, CPU and device, are kept. Otherwise guideKey_ now holds its copy.
            const Mat m = image.getMat();
            const bool same = guideKey_.matchOrStore(m);
            if (same && hasGuide_ && !guideOnDevice_ && cpuWeightsValid_)
                return;
            guideSize_ = m.size();
        }
        cpuWeightsValid_ = devWeightsValid_ = false;
        devGuide_.release();
        guideOnDevice_ = false;
        hasGuide_ = true;
        computeCpuWeights();
    }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        checkGuide(costSize);
        ensureCpuWeights(); // a UMat guide's CPU weights, at its first CPU use
    }
    void aggregate(InputArray cost, OutputArray aggregated) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        CV_OCL_RUN(aggregated.isUMat() && cost.type() == CV_32FC1 && !cost.empty(), aggregateOnDevice(cost, aggregated))
        aggregatePlane(*this, cost, aggregated);
    }

    int supportRadius() const CV_OVERRIDE { return radius(); }
    /** In the band form, bands of about 64 rows (a count that is a multiple of 4 and at least
    the default one): each worker holds the weights of one band (2r + 8 bytes per pixel and
    direction, for the band and its 2r margin rows), its cost and output planes. The passes
    give the same floats whatever the layout (no running sums: every output is its own
    weighted sum of whole cost rows). */
    int bandRows(int rows) const CV_OVERRIDE
    {
        const int R = radius(), h = bandHeight(rows, R);
        if (!bandWeights_)
            return h;
        const int n = std::max((rows + h - 1) / h, rows / 64 / 4 * 4);
        return std::min(rows, std::max((rows + n - 1) / n, 2 * R + 16));
    }
    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE;
    int planesPerPass() const CV_OVERRIDE { return 8; }
    void aggregateBands(const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                        BandScratch& scratch) const CV_OVERRIDE;

    //! The device sweep makes its weights from the guide pixels (no CPU weights for a UMat chain).
    bool guideOnHost() const CV_OVERRIDE { return false; }
    Ptr<DeviceAggregationPass> makeDevicePass(Size size, int npack, const UMat& guidePixels,
                                              int guideChannels) const CV_OVERRIDE
    {
        if (guidePixels.empty() || guidePixels.size() != size)
            return Ptr<DeviceAggregationPass>(); // the public aggregate() has its own hook below
        Ptr<AdaptiveWeightsDevicePass> pass = makePtr<AdaptiveWeightsDevicePass>(radius(), npack);
        return preparedPass(pass, pass->makeWeights(guidePixels, guideChannels, gs_, gp_));
    }
    String getShortName() const CV_OVERRIDE { return "aw"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.AdaptiveWeightsAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "gammaColor" << gs_ << "gammaProximity" << gp_ << "weightMemoryLimit" << memLimit_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        readParam(fn, "gammaColor", *this, &AdaptiveWeightsAggregatorImpl::setGammaColor);
        readParam(fn, "gammaProximity", *this, &AdaptiveWeightsAggregatorImpl::setGammaProximity);
        readParam(fn, "weightMemoryLimit", *this, &AdaptiveWeightsAggregatorImpl::setWeightMemoryLimit);
    }

private:
    static void checkGamma(double v, const char* name)
    {
        if (!(v > 0.0) || !std::isfinite(v))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: AdaptiveWeightsAggregator %s = %g must be finite and > 0", name, v));
    }
    /** Both passes of `count` planes of one band geometry (adaptiveWeightsPasses()): with the
    whole-image weights, or in the band form with this thread's weights of the band, made at its
    first plane (the sweep runs all planes of a band on one thread, one after the other). */
    void aggregatePlanes(const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                         BandScratch& scratch) const
    {
        if (!bandWeights_)
        {
            CV_Assert(weights_.r == radius());
            adaptiveWeightsPasses(weights_, cost, count, costRow0, y0, y1, out, scratch);
            return;
        }
        thread_local BandWeights band;
        if (band.generation != generation_ || band.y0 != y0 || band.y1 != y1)
        {
            // The rows the band's passes read: horizontal y0 - r .. y1 + r - 1, vertical taps
            // y0 - r .. y1 - 1, vertical factors y0 .. y1 - 1; the guide rows of all of them.
            const int H = guideSize_.height, r = radius();
            const int a = std::max(0, y0 - r), b = std::min(H, y1 + r);
            toPlanes(hostGuide_.rowRange(a, b), band.guide);
            const std::vector<float> proximity = proximityTerms(r, gp_);
            adaptiveSupportWeights(band.guide, a, H, r, (float)(1.0 / gs_), proximity.data(), a, b, y1, y0, y1, false,
                                   band.wt);
            band.generation = generation_;
            band.y0 = y0;
            band.y1 = y1;
        }
        adaptiveWeightsPasses(band.wt, cost, count, costRow0, y0, y1, out, scratch);
    }
    //! After a parameter change: the weights of the current guide are stale (CPU ones of a
    //! Mat guide are recomputed now, the others at their next use).
    void updateWeights();
    //! CPU weights of the current guide (no-op without one); under mutex_.
    void computeCpuWeights() const;
    //! The errors of the CPU path: window size, no guide, guide size != cost size.
    void checkGuide(Size costSize) const
    {
        AggregatorBase::checkReady(costSize);
        if (!hasGuide_)
            CV_Error(Error::StsError, "stereoview: AdaptiveWeightsAggregator has no guide image; call "
                                      "setGuideImage() with the left view before aggregating");
        if (guideSize_ != costSize)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: AdaptiveWeightsAggregator guide image is %dx%d but the cost plane is %dx%d",
                       guideSize_.width, guideSize_.height, costSize.width, costSize.height));
    }
    //! The CPU weights (from the device copy of a UMat guide) when they are stale.
    void ensureCpuWeights() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!cpuWeightsValid_)
            computeCpuWeights();
    }
    //! Device weights of the current guide (made when stale); false: take the CPU path.
    bool ensureDeviceWeights(UMat& wH, UMat& wV) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!devWeightsValid_)
        {
            if (devGuide_.empty())
            {
                if (guideKey_.image().empty())
                    return false;
                // Mat guide: uploaded once (its copy, as given), kept until the next guide.
                guideKey_.image().copyTo(devGuide_);
            }
            if (!deviceWeightsOfGuide(devGuide_, radius(), gs_, gp_, dwH_, dwV_))
                return false;
            // Another thread's queue may read them next: complete before they are handed out.
            ocl::finish();
            devWeightsValid_ = true;
        }
        wH = dwH_;
        wV = dwV_;
        return true;
    }
    //! aggregate() on the device: false (CPU path) when a kernel does not build or run.
    bool aggregateOnDevice(InputArray _cost, OutputArray _aggregated) const
    {
        checkGuide(_cost.size()); // the CPU path raises the same error again
        UMat wH, wV;
        if (!ensureDeviceWeights(wH, wV))
            return false;
        UMat cost = _cost.getUMat();
        _aggregated.create(cost.size(), CV_32FC1);
        UMat out = _aggregated.getUMat();
        return devicePasses(cost, wH, wV, typeOpt(1) + format(" -D R=%d", radius()),
                            deviceScratch<AdaptiveDeviceBuffers>().planeTmp, out, nullptr);
    }

    double gs_ = 17.6, gp_ = 40.0;
    /* Guide state. All of it is guarded by mutex_ where it changes lazily inside const
       methods (checkReady(), aggregate()); the band passes only read weights_ after
       checkReady() made them. */
    mutable std::mutex mutex_;
    bool hasGuide_ = false;
    Size guideSize_;
    bool guideOnDevice_ = false;          // given as a UMat: CPU planes and weights lazily
    mutable bool cpuWeightsValid_ = false;
    mutable bool devWeightsValid_ = false;
    mutable UMat devGuide_;               // the guide on the device (UMat guide, or uploaded Mat guide)
    mutable UMat dwH_, dwV_;              // device weights, [y*K + k][x]; this instance's own buffers
    GuideKey guideKey_;                   // the pixels of the last Mat guide
    mutable AwWeights weights_; // the CPU weights (16-bit, symmetric halves: see AwWeights)
    double memLimit_ = 64.0;    // MiB for whole-image CPU weights; above it the band form
    mutable bool bandWeights_ = false; // the band form: weights per band and call, from hostGuide_
    mutable Mat hostGuide_;     // the guide on the host (band form)
    mutable uint64 generation_ = 0; // of the guide state the CPU weights belong to (band caches)
};

void AdaptiveWeightsAggregatorImpl::updateWeights()
{
    std::lock_guard<std::mutex> lock(mutex_);
    cpuWeightsValid_ = devWeightsValid_ = false;
    if (hasGuide_ && !guideOnDevice_)
        computeCpuWeights(); // as before for a Mat guide: ready for the (parallel) band passes
}

void AdaptiveWeightsAggregatorImpl::computeCpuWeights() const
{
    // The guide's float planes only while the weights are made (a 1920x1080 colour guide's are
    // 24 MiB): from the copy of a Mat guide or the device copy of a UMat one.
    const bool fromDevice = guideOnDevice_;
    if (!hasGuide_ || (fromDevice ? devGuide_.empty() : guideKey_.image().empty()))
        return;
    const int r = radius();
    generation_ = ++g_awGeneration;
    if ((double)wholeWeightBytes(guideSize_, r) > memLimit_ * 1048576.0)
    {
        // The band form: no whole-image weights; each band makes its own from the guide.
        weights_ = AwWeights();
        if (fromDevice)
            devGuide_.copyTo(hostGuide_);
        else
            hostGuide_ = guideKey_.image();
        bandWeights_ = true;
        cpuWeightsValid_ = true;
        return;
    }
    bandWeights_ = false;
    hostGuide_.release();
    ImagePlanes guide;
    if (fromDevice)
        toPlanes(devGuide_, guide);
    else
        toPlanes(guideKey_.image(), guide);
    const std::vector<float> proximity = proximityTerms(r, gp_);
    const int H = guide.rows();
    adaptiveSupportWeights(guide, 0, H, r, (float)(1.0 / gs_), proximity.data(), 0, H, H, 0, H, true, weights_);
    cpuWeightsValid_ = true;
}

void AdaptiveWeightsAggregatorImpl::aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                                                  BandScratch& scratch) const
{
    aggregatePlanes(&cost, 1, costRow0, y0, y1, &out, scratch);
}

void AdaptiveWeightsAggregatorImpl::aggregateBands(const Mat* cost, int count, int costRow0, int y0, int y1,
                                                   Mat* out, BandScratch& scratch) const
{
    // The weights are read once per group of up to 8 planes (the pass is bound by reading them).
    aggregatePlanes(cost, count, costRow0, y0, y1, out, scratch);
}

} // namespace
} // namespace detail

Ptr<AdaptiveWeightsAggregator> AdaptiveWeightsAggregator::create(int windowSize, double gammaColor,
                                                                 double gammaProximity)
{
    return makePtr<detail::AdaptiveWeightsAggregatorImpl>(windowSize, gammaColor, gammaProximity);
}

}} // namespace cv::stereoview
