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
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {

namespace {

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
        toPlanes(image, guide_);
        updateWeights();
    }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        AggregatorBase::checkReady(costSize);
        if (guide_.planes.empty())
            CV_Error(Error::StsError, "stereoview: AdaptiveWeightsAggregator has no guide image; call "
                                      "setGuideImage() with the left view before aggregating");
        if (guide_.size() != costSize)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: AdaptiveWeightsAggregator guide image is %dx%d but the cost plane is %dx%d",
                       guide_.cols(), guide_.rows(), costSize.width, costSize.height));
    }

    int supportRadius() const CV_OVERRIDE { return radius(); }
    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE;

    String getShortName() const CV_OVERRIDE { return "aw"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.AdaptiveWeightsAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "gammaColor" << gs_ << "gammaProximity" << gp_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        if (!fn["gammaColor"].empty()) setGammaColor((double)fn["gammaColor"]);
        if (!fn["gammaProximity"].empty()) setGammaProximity((double)fn["gammaProximity"]);
    }

private:
    static void checkGamma(double v, const char* name)
    {
        if (!(v > 0.0) || !std::isfinite(v))
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: AdaptiveWeightsAggregator %s = %g must be finite and > 0", name, v));
    }
    //! Recomputes the weights of the current guide (no-op without one).
    void updateWeights();

    double gs_ = 17.6, gp_ = 40.0;
    ImagePlanes guide_;     // the guide as float planes, kept to recompute on parameter changes
    int weightRadius_ = -1; // r the weights were computed with
    // Normalised weights, blocked so that the passes read them as one sequential stream:
    // row y holds, for each block of kBlock pixels xb, the K = 2r+1 taps k (u = k - r), each
    // as kBlock consecutive floats: wH_(y, (xb*K + k)*kBlock + j) is tap k of pixel
    // x = xb*kBlock + j. Padding pixels (x >= W) and out-of-image taps have weight 0.
    Mat wH_, wV_;
};

//! Pixels per weight block: a multiple of every SIMD width (4, 8, 16 floats).
const int kBlock = 16;

inline int paddedWidth(int W) { return (W + kBlock - 1) / kBlock * kBlock; }

void AdaptiveWeightsAggregatorImpl::updateWeights()
{
    if (guide_.planes.empty())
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
        Mat taps(K, W, CV_32F);
        std::vector<float> d2(W), sum(W), arg(W);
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
            const float prox = (float)(std::abs(t) / gp_);
            std::fill(w, w + W, 0.f);
            if (xa >= xb)
                return;
            for (int x = xa; x < xb; x++)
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
            float* o = dst.ptr<float>(y);
            for (int xb = 0; xb < nb; xb++)
                for (int k = 0; k < K; k++)
                {
                    const float* p = taps.ptr<float>(k);
                    float* q = o + ((size_t)xb * K + k) * kBlock;
                    for (int j = 0; j < kBlock; j++)
                    {
                        const int x = xb * kBlock + j;
                        q[j] = x < W ? p[x] * sum[x] : 0.f;
                    }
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
}

/** One block of kBlock outputs: o[j] = sum_{k<nk} w[k*kBlock + j] * src[k][j].
`w` is the block's first used tap, sequential in memory. */
inline void weightedBlock(float* o, const float* w, const float* const* src, int nk)
{
#if CV_SIMD
    const int VL = v_float32::nlanes, NV = kBlock / v_float32::nlanes;
    v_float32 acc[kBlock / v_float32::nlanes];
    for (int j = 0; j < NV; j++)
        acc[j] = vx_setzero_f32();
    for (int k = 0; k < nk; k++, w += kBlock)
    {
        const float* sk = src[k];
        for (int j = 0; j < NV; j++)
            acc[j] = v_fma(vx_load(w + j * VL), vx_load(sk + j * VL), acc[j]);
    }
    for (int j = 0; j < NV; j++)
        v_store(o + j * VL, acc[j]);
#else
    float acc[kBlock] = {};
    for (int k = 0; k < nk; k++, w += kBlock)
        for (int j = 0; j < kBlock; j++)
            acc[j] += w[j] * src[k][j];
    for (int j = 0; j < kBlock; j++)
        o[j] = acc[j];
#endif
}

void AdaptiveWeightsAggregatorImpl::aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                                                  BandScratch& scratch) const
{
    const int W = cost.cols, n = cost.rows, r = radius(), K = 2 * r + 1;
    const int H = guide_.rows(), Wp = paddedWidth(W), nb = Wp / kBlock;
    CV_Assert(weightRadius_ == r && W == guide_.cols() && costRow0 >= 0 && costRow0 + n <= H);
    Mat hagg = scratch.get(0, n, Wp);        // horizontally aggregated rows, padded width
    Mat padded = scratch.get(1, 1, Wp + 2 * r); // one cost row with r zeros on each side
    float* cpad = padded.ptr<float>();
    AutoBuffer<const float*, 128> srcBuf(K); // on the stack for windows up to 127
    const float** src = srcBuf.data();

    // 1. Horizontal pass over every cost row of the band. The zero padding stands for the
    // out-of-image taps (their weights are 0), so every block runs the same SIMD loop.
    std::fill(cpad, cpad + Wp + 2 * r, 0.f);
    for (int i = 0; i < n; i++)
    {
        const int y = costRow0 + i;
        std::copy(cost.ptr<float>(i), cost.ptr<float>(i) + W, cpad + r);
        const float* w = wH_.ptr<float>(y);
        float* o = hagg.ptr<float>(i);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            for (int k = 0; k < K; k++)
                src[k] = cpad + x + k; // cost(x + k - r)
            weightedBlock(o + x, w + (size_t)xb * K * kBlock, src, K);
        }
    }

    // 2. Vertical pass on the horizontally aggregated rows, taps clipped to the image (the
    // band holds every in-image row of the window).
    float tail[kBlock];
    for (int y = y0; y < y1; y++)
    {
        const int ka = std::max(0, r - y), kb = std::min(K, H - y + r);
        const float* w = wV_.ptr<float>(y);
        float* o = out.ptr<float>(y - y0);
        for (int xb = 0; xb < nb; xb++)
        {
            const int x = xb * kBlock;
            for (int k = ka; k < kb; k++)
                src[k - ka] = hagg.ptr<float>(y + k - r - costRow0) + x;
            const float* wb = w + ((size_t)xb * K + ka) * kBlock;
            if (x + kBlock <= W)
                weightedBlock(o + x, wb, src, kb - ka);
            else
            {
                weightedBlock(tail, wb, src, kb - ka);
                std::copy(tail, tail + (W - x), o + x);
            }
        }
    }
}

} // namespace
} // namespace detail

Ptr<AdaptiveWeightsAggregator> AdaptiveWeightsAggregator::create(int windowSize, double gammaColor,
                                                                 double gammaProximity)
{
    return makePtr<detail::AdaptiveWeightsAggregatorImpl>(windowSize, gammaColor, gammaProximity);
}

}} // namespace cv::stereoview
