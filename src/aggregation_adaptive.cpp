// This file is part of the stereoview module.
// Adaptive support weights (AW, paper 3.3.5, Yoon and Kweon [30]) in the separable form of
// Gong et al. [7]: a horizontal pass with per-pixel weights, then a vertical pass on its
// result, each normalised by its weight sum over the taps inside the image.
//
// Weights (eq. 17, read as Yoon and Kweon's product rather than the printed sum):
//   wH(x,y,u) = exp(-dc/gs) * exp(-|u|/gp),  dc = || I0(x,y) - I0(x+u,y) ||_2 (B,G,R; grey: |.|)
//   wV(x,y,v) likewise with I0(x,y+v).
// They depend only on the guide image: setGuideImage() computes them once, already divided
// by their in-image sum, 2r+1 per pixel and direction (O(r W H) floats, independent of the
// disparity range), blocked [y][16-px block][tap][16 px] so that each pass streams them
// sequentially. Out-of-image taps have weight 0. Per plane the cost is then 2 (2r+1)
// multiply-adds per pixel (O(r)).
//
// OpenCL (aggregate() with a UMat output, CV_32FC1 cost, ocl::useOpenCL()): the weights are
// also kept on the device, in this instance's own UMats ([y*K + k][x], aw_weights kernel),
// made at the first UMat aggregate() after setGuideImage() or a parameter change, and each
// plane runs aw_horizontal + aw_vertical. Where the guide came from:
//  - a UMat guide (OpenCL in use): setGuideImage() keeps a device copy only; the CPU planes
//    and weights are made from it at the first CPU use (checkReady(), i.e. a Mat aggregate()
//    or the CPU plane sweep), so a UMat-only user never pays for the CPU weights;
//  - a Mat guide: the CPU weights are made in setGuideImage() as always; a UMat aggregate()
//    uploads the guide once (as float planes merged) and makes the device weights from it.
#include "aggregation.hpp"
#include "matching_cost.hpp" // toPixels(): the guide on the device

#include <mutex>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

//! |u| / gp of eq. 17 for tap offset u: the proximity term of both paths' weights.
inline float proximityTerm(int u, double gammaProximity)
{
    return (float)(std::abs(u) / gammaProximity);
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
    Mat prox(1, K, CV_32F);
    for (int k = 0; k < K; k++)
        prox.at<float>(k) = proximityTerm(k - r, gammaProximity);
    UMat& uprox = deviceScratch<AdaptiveDeviceBuffers>().prox;
    prox.copyTo(uprox);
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

    bool usesGuideImage() const CV_OVERRIDE { return true; }
    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImage(image, "guide image");
        std::lock_guard<std::mutex> lock(mutex_);
        cpuWeightsValid_ = devWeightsValid_ = false;
        if (image.isUMat() && ocl::useOpenCL())
        {
            // Kept on the device (a device-to-device copy: the guide as of this call); the
            // CPU planes and weights follow at the first CPU use.
            try
            {
                image.copyTo(devGuide_);
                planesValid_ = false;
                guideOnDevice_ = true;
                guideSize_ = devGuide_.size();
                hasGuide_ = true;
                return;
            }
            catch (const cv::Exception&) // no device copy: the CPU preparation below
            {
            }
        }
        devGuide_.release();
        guideOnDevice_ = false;
        toPlanes(image, guide_);
        planesValid_ = true;
        guideSize_ = guide_.size();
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
        fs << "gammaColor" << gs_ << "gammaProximity" << gp_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        readParam(fn, "gammaColor", *this, &AdaptiveWeightsAggregatorImpl::setGammaColor);
        readParam(fn, "gammaProximity", *this, &AdaptiveWeightsAggregatorImpl::setGammaProximity);
    }

private:
    static void checkGamma(double v, const char* name)
    {
        if (!(v > 0.0) || !std::isfinite(v))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: AdaptiveWeightsAggregator %s = %g must be finite and > 0", name, v));
    }
    template <int P>
    void aggregateImpl(const Mat* cost, int costRow0, int y0, int y1, Mat* out, BandScratch& scratch) const;
    //! After a parameter change: the weights of the current guide are stale (CPU ones of a
    //! Mat guide are recomputed now, the others at their next use).
    void updateWeights();
    //! CPU weights of guide_ (no-op without planes); under mutex_.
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
    //! Makes guide_ (from the device copy) and the CPU weights when they are stale.
    void ensureCpuWeights() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (cpuWeightsValid_)
            return;
        if (!planesValid_)
        {
            toPlanes(devGuide_, guide_);
            planesValid_ = true;
        }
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
                if (!planesValid_)
                    return false;
                // Mat guide: uploaded once (its float planes, merged), kept until the next guide.
                Mat merged;
                merge(guide_.planes, merged);
                merged.copyTo(devGuide_);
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
       methods (checkReady(), aggregate()); the band passes only read guide_/wH_/wV_ after
       checkReady() made them. */
    mutable std::mutex mutex_;
    bool hasGuide_ = false;
    Size guideSize_;
    bool guideOnDevice_ = false;          // given as a UMat: CPU planes and weights lazily
    mutable bool planesValid_ = false;    // guide_ holds the current guide
    mutable bool cpuWeightsValid_ = false;
    mutable bool devWeightsValid_ = false;
    mutable UMat devGuide_;               // the guide on the device (UMat guide, or uploaded Mat guide)
    mutable UMat dwH_, dwV_;              // device weights, [y*K + k][x]; this instance's own buffers
    mutable ImagePlanes guide_;     // the guide as float planes, kept to recompute on parameter changes
    mutable int weightRadius_ = -1; // r the weights were computed with
    // Normalised weights, blocked so that the passes read them as one sequential stream:
    // row y holds, for each block of kBlock pixels xb, the K = 2r+1 taps k (u = k - r), each
    // as kBlock consecutive floats: wH_(y, (xb*K + k)*kBlock + j) is tap k of pixel
    // x = xb*kBlock + j. Padding pixels (x >= W) and out-of-image taps have weight 0.
    mutable Mat wH_, wV_;
};

//! Pixels per weight block: a multiple of every SIMD width (4, 8, 16 floats).
const int kBlock = 16;

inline int paddedWidth(int W) { return (W + kBlock - 1) / kBlock * kBlock; }

void AdaptiveWeightsAggregatorImpl::updateWeights()
{
    std::lock_guard<std::mutex> lock(mutex_);
    cpuWeightsValid_ = devWeightsValid_ = false;
    if (hasGuide_ && !guideOnDevice_)
        computeCpuWeights(); // as before for a Mat guide: ready for the (parallel) band passes
}

void AdaptiveWeightsAggregatorImpl::computeCpuWeights() const
{
    if (!planesValid_ || guide_.planes.empty())
        return;
    const int H = guide_.rows(), W = guide_.cols(), cn = guide_.channels(), r = radius(), K = 2 * r + 1;
    const int Wp = paddedWidth(W), nb = Wp / kBlock;
    wH_.create(H, Wp * K, CV_32F);
    wV_.create(H, Wp * K, CV_32F);
    weightRadius_ = r;
    const float invGs = (float)(1.0 / gs_);

    // Rows are independent: once per frame, in parallel (never inside aggregateBand()).
    parallel_for_(Range(0, H), [&](const Range& range) {
        // Per-thread buffers: the K tap rows of one image row, unblocked.
        // Tap rows padded to Wp columns; the padding is zero from here on (weightRow writes [0, W)).
        const int Wpad = paddedWidth(W);
        Mat taps(K, Wpad, CV_32F, Scalar(0));
        std::vector<float> d2(W), sum(Wpad), arg(W);
        // Colour distance of guide(x, y) to guide(x + dx, yb) for x in [xa, xb), into d2.
        auto distance = [&](int y, int yb, int dx, int xa, int xb) {
            std::fill(d2.begin() + xa, d2.begin() + xb, 0.f);
            for (int c = 0; c < cn; c++)
            {
                const float* p = guide_.planes[c].ptr<float>(y);
                const float* pb = guide_.planes[c].ptr<float>(yb);
                for (int x = xa; x < xb; x++)
                {
                    const float e = pb[x + dx] - p[x];
                    d2[x] += e * e;
                }
            }
        };
        // Unnormalised weight row: exp(-sqrt(d2)/gs - |t|/gp) on [xa, xb), 0 elsewhere.
        auto weightRow = [&](float* w, int t, int xa, int xb) {
            const float prox = proximityTerm(t, gp_);
            std::fill(w, w + W, 0.f);
            if (xa >= xb)
                return;
            int x = xa;
#if CV_SIMD
            {
                const int VL = v_float32::nlanes;
                const v_float32 vg = vx_setall_f32(invGs), vp = vx_setall_f32(-prox);
                for (; x <= xb - VL; x += VL) // -(sqrt * invGs) - prox, one rounding as the scalar fma
                    v_store(arg.data() + x, v_fma(vx_setzero_f32() - v_sqrt(vx_load(d2.data() + x)), vg, vp));
            }
#endif
            for (; x < xb; x++)
                arg[x] = -std::sqrt(d2[x]) * invGs - prox;
            Mat in(1, xb - xa, CV_32F, arg.data() + xa), o(1, xb - xa, CV_32F, w + xa);
            exp(in, o);
        };
        // Divides the tap rows by their sum and stores them blocked into row y of `dst`.
        auto normaliseAndStore = [&](Mat& dst, int y) {
            std::fill(sum.begin(), sum.end(), 0.f);
            for (int k = 0; k < K; k++)
            {
                const float* p = taps.ptr<float>(k);
                for (int x = 0; x < W; x++)
                    sum[x] += p[x];
            }
            // The centre tap has weight exp(0) = 1, so the sum is >= 1, never zero.
            for (int x = 0; x < W; x++)
                sum[x] = 1.f / sum[x];
            // Padding pixels x >= W: factor 0 (the tap rows are zero there too).
            std::fill(sum.begin() + W, sum.end(), 0.f);
            float* o = dst.ptr<float>(y);
            for (int xb = 0; xb < nb; xb++)
                for (int k = 0; k < K; k++)
                {
                    const float* p = taps.ptr<float>(k) + xb * kBlock;
                    const float* f = sum.data() + xb * kBlock;
                    float* q = o + ((size_t)xb * K + k) * kBlock;
                    int j = 0;
#if CV_SIMD
                    for (; j < kBlock; j += v_float32::nlanes)
                        v_store(q + j, vx_load(p + j) * vx_load(f + j));
#endif
                    for (; j < kBlock; j++)
                        q[j] = p[j] * f[j];
                }
        };
        for (int y = range.start; y < range.end; y++)
        {
            for (int k = 0; k < K; k++)
            {
                // Horizontal tap u = t: valid where 0 <= x + t < W.
                const int t = k - r, xa = std::max(0, -t), xb = std::min(W, W - t);
                if (xa < xb)
                    distance(y, y, t, xa, xb);
                weightRow(taps.ptr<float>(k), t, xa, xb);
            }
            normaliseAndStore(wH_, y);
            for (int k = 0; k < K; k++)
            {
                // Vertical tap v = t: the whole row is valid when 0 <= y + t < H.
                const int t = k - r;
                const bool inside = y + t >= 0 && y + t < H;
                if (inside)
                    distance(y, y + t, 0, 0, W);
                weightRow(taps.ptr<float>(k), t, 0, inside ? W : 0);
            }
            normaliseAndStore(wV_, y);
        }
    });
    cpuWeightsValid_ = true;
}

/** One block of kBlock outputs of P planes at once (the weights are loaded once for all):
o[p][j] = sum_{k<nk} w[k*kBlock + j] * src_p[k][j] with src_p[k] = base[p] + k*stride[p].
`w` is the block's first used tap, sequential in memory. Each plane gets the same sequence
of operations whatever P is. */
template <int P>
inline void weightedBlocks(float* const* o, const float* w, const float* const* base, const size_t* stride, int nk)
{
#if CV_SIMD
    // One vector of the block at a time, so that P accumulators (P <= 8) and the weight stay
    // in registers; the block's weights (2 KB at r = 16) are re-read from L1 for each vector.
    const int VL = v_float32::nlanes, NV = kBlock / v_float32::nlanes;
    for (int j = 0; j < NV; j++)
    {
        v_float32 acc[P];
        for (int p = 0; p < P; p++)
            acc[p] = vx_setzero_f32();
        const float* wj = w + j * VL;
        for (int k = 0; k < nk; k++, wj += kBlock)
        {
            const v_float32 wk = vx_load(wj);
            for (int p = 0; p < P; p++)
                acc[p] = v_fma(wk, vx_load(base[p] + k * stride[p] + j * VL), acc[p]);
        }
        for (int p = 0; p < P; p++)
            v_store(o[p] + j * VL, acc[p]);
    }
#else
    for (int p = 0; p < P; p++)
    {
        float acc[kBlock] = {};
        const float* wp = w;
        for (int k = 0; k < nk; k++, wp += kBlock)
            for (int j = 0; j < kBlock; j++)
                acc[j] += wp[j] * base[p][k * stride[p] + j];
        for (int j = 0; j < kBlock; j++)
            o[p][j] = acc[j];
    }
#endif
}

template <int P>
void AdaptiveWeightsAggregatorImpl::aggregateImpl(const Mat* cost, int costRow0, int y0, int y1, Mat* out,
                                                  BandScratch& scratch) const
{
    const int W = cost[0].cols, n = cost[0].rows, r = radius(), K = 2 * r + 1;
    const int H = guide_.rows(), Wp = paddedWidth(W), nb = Wp / kBlock;
    CV_Assert(weightRadius_ == r && W == guide_.cols() && costRow0 >= 0 && costRow0 + n <= H);
    // Per plane p: horizontally aggregated rows (padded width) in buffer 2p, one cost row
    // with r zeros on each side in buffer 2p+1. Headers are copied after all get() calls.
    for (int p = 0; p < P; p++)
    {
        scratch.get(2 * p, n, Wp);
        scratch.get(2 * p + 1, 1, Wp + 2 * r);
    }
    Mat hagg[P];
    float* cpad[P];
    const float* base[P];
    float* o[P];
    for (int p = 0; p < P; p++)
    {
        hagg[p] = scratch.buffers[2 * p];
        cpad[p] = scratch.buffers[2 * p + 1].ptr<float>();
    }
    size_t hstep[P], one[P];
    for (int p = 0; p < P; p++)
    {
        hstep[p] = hagg[p].step1();
        one[p] = 1;
    }

    // 1. Horizontal pass over every cost row of the band. The zero padding stands for the
    // out-of-image taps (their weights are 0), so every block runs the same SIMD loop.
    for (int p = 0; p < P; p++)
        std::fill(cpad[p], cpad[p] + Wp + 2 * r, 0.f);
    for (int i = 0; i < n; i++)
    {
        const int y = costRow0 + i;
        for (int p = 0; p < P; p++)
            std::copy(cost[p].ptr<float>(i), cost[p].ptr<float>(i) + W, cpad[p] + r);
        const float* w = wH_.ptr<float>(y);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            for (int p = 0; p < P; p++)
            {
                base[p] = cpad[p] + x; // tap k reads cost(x + k - r)
                o[p] = hagg[p].template ptr<float>(i) + x;
            }
            weightedBlocks<P>(o, w + (size_t)xb * K * kBlock, base, one, K);
        }
    }

    // 2. Vertical pass on the horizontally aggregated rows, taps clipped to the image (the
    // band holds every in-image row of the window).
    float tail[P][kBlock];
    for (int y = y0; y < y1; y++)
    {
        const int ka = std::max(0, r - y), kb = std::min(K, H - y + r);
        const float* w = wV_.ptr<float>(y);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            const bool full = x + kBlock <= W;
            for (int p = 0; p < P; p++)
            {
                base[p] = hagg[p].template ptr<float>(y + ka - r - costRow0) + x;
                o[p] = full ? out[p].ptr<float>(y - y0) + x : tail[p];
            }
            weightedBlocks<P>(o, w + ((size_t)xb * K + ka) * kBlock, base, hstep, kb - ka);
            if (!full)
                for (int p = 0; p < P; p++)
                    std::copy(tail[p], tail[p] + (W - x), out[p].ptr<float>(y - y0) + x);
        }
    }
}

void AdaptiveWeightsAggregatorImpl::aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                                                  BandScratch& scratch) const
{
    aggregateImpl<1>(&cost, costRow0, y0, y1, &out, scratch);
}

void AdaptiveWeightsAggregatorImpl::aggregateBands(const Mat* cost, int count, int costRow0, int y0, int y1,
                                                   Mat* out, BandScratch& scratch) const
{
    // The weights are read once per group of planes (the pass is bound by reading them).
    int p = 0;
    for (; p + 8 <= count; p += 8)
        aggregateImpl<8>(cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 4 <= count; p += 4)
        aggregateImpl<4>(cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p + 2 <= count; p += 2)
        aggregateImpl<2>(cost + p, costRow0, y0, y1, out + p, scratch);
    for (; p < count; p++)
        aggregateImpl<1>(cost + p, costRow0, y0, y1, out + p, scratch);
}

} // namespace
} // namespace detail

Ptr<AdaptiveWeightsAggregator> AdaptiveWeightsAggregator::create(int windowSize, double gammaColor,
                                                                 double gammaProximity)
{
    return makePtr<detail::AdaptiveWeightsAggregatorImpl>(windowSize, gammaColor, gammaProximity);
}

}} // namespace cv::stereoview
