// libFuzzer target: the whole chain (synthesize(), ViewSynthesizer) and every stage on their
// own, with image sizes, types, parameters and pixels decoded from the fuzzer's input.
// Invalid input is expected to raise cv::Exception, which is caught; anything else (another
// exception type, a crash, a sanitizer report, NaN in an output) is a finding.
//
// Input layout (bytes; missing bytes read as 0, so any input is valid):
//   0 width-1 (% 48)      1 height-1 (% 48)    2 type selector     3 s selector
//   4 truncation          5 window selector    6 aggregator        7 mode
//   8 numDisparities      9 flags              10.. pixels of left, then right, then a
//   disparity/mask plane (cycled when the input is short).
#include <opencv2/stereoview.hpp>
#include <opencv2/core/ocl.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using namespace cv;
using namespace cv::stereoview;

struct Reader
{
    const uint8_t* data;
    size_t size, pos = 0;
    uint8_t u8() { return pos < size ? data[pos++] : 0; }
    //! Pixel bytes: the rest of the input, cycled; zeros when there is none.
    uint8_t pixel(size_t i) const
    {
        const size_t n = size > 10 ? size - 10 : 0;
        return n ? data[10 + i % n] : 0;
    }
};

double decodePosition(uint8_t b)
{
    switch (b)
    {
    case 250: return std::numeric_limits<double>::quiet_NaN();
    case 251: return std::numeric_limits<double>::infinity();
    case 252: return -1e-9;
    case 253: return 1.0 + 1e-9;
    case 254: return 0.0;
    case 255: return 1.0;
    default: return (b - 25) / 200.0; // -0.125 .. 1.12, mostly inside [0, 1]
    }
}

int decodeWindow(uint8_t b)
{
    // Mostly small odd windows; sometimes even, zero, negative or the paper's sizes.
    static const int special[] = { 0, -1, 2, 4, 11, 21, 33, 35, 49, 101 };
    return b < 200 ? 1 + 2 * (b % 8) : special[b % 10];
}

void fillImage(Mat& m, const Reader& r, size_t offset, bool specialFloats)
{
    const int depth = m.depth();
    const size_t n = m.total() * m.channels();
    for (size_t i = 0; i < n; i++)
    {
        const uint8_t b = r.pixel(offset + i);
        if (depth == CV_8U)
            m.ptr<uint8_t>()[i] = b;
        else if (depth == CV_32F)
        {
            float v = b + r.pixel(offset + i + 7) / 256.f;
            if (specialFloats && b == 0xFF && r.pixel(offset + i + 3) > 0xF0)
                v = std::numeric_limits<float>::quiet_NaN();
            m.ptr<float>()[i] = v;
        }
        else if (depth == CV_16U)
            m.ptr<uint16_t>()[i] = b;
    }
}

//! Fails loudly (so that libFuzzer records the input) when a finished output holds NaN/Inf.
void requireFinite(const Mat& m, const char* what)
{
    if (m.empty() || m.depth() != CV_32F)
        return;
    if (!checkRange(m, true, nullptr, -FLT_MAX, FLT_MAX))
    {
        fprintf(stderr, "fuzz_synthesize: %s holds NaN or Inf\n", what);
        abort();
    }
}

template <class F>
void expectOnlyCvErrors(F&& f)
{
    try
    {
        f();
    }
    catch (const cv::Exception&)
    {
        // Expected for invalid input.
    }
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    cv::setNumThreads(1); // deterministic replays, no thread pool noise under the sanitizers
    cv::ocl::setUseOpenCL(false);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    Reader r{ data, size };
    const int W = 1 + r.u8() % 48, H = 1 + r.u8() % 48;
    const uint8_t typeSel = r.u8();
    static const int types[] = { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3, CV_8UC1, CV_8UC3, CV_16UC1, CV_8UC4 };
    const int type = types[typeSel % 8];
    const bool mismatch = (typeSel & 0x30) == 0x30; // right of another size or type
    const double s = decodePosition(r.u8());
    const uint8_t tb = r.u8();
    const int truncation = tb == 0 ? 0 : (tb == 255 ? 256 : tb);
    const int window = decodeWindow(r.u8());
    const uint8_t aggSel = r.u8();
    const int mode = r.u8() % 4; // 3 is invalid
    const uint8_t nb = r.u8();
    const int numDisparities = nb >= 250 ? -(int)(nb - 249) : nb % 52; // -6..-1, 0 (estimate), 1..51
    const uint8_t flags = r.u8();

    Mat left(H, W, type), right;
    fillImage(left, r, 0, flags & 1);
    if (mismatch && (flags & 2))
        right.create(H, std::max(1, W - 1), type);
    else if (mismatch)
        right.create(H, W, type == CV_8UC1 ? CV_8UC3 : CV_8UC1);
    else
        right.create(H, W, type);
    fillImage(right, r, left.total() * left.channels(), flags & 1);
    const size_t aux = (left.total() + right.total()) * 3;

    // The aggregator, with decoded parameters (invalid ones throw in create()).
    Ptr<CostAggregator> agg;
    expectOnlyCvErrors([&] {
        switch ((aggSel & 7) % 7)
        {
        case 0: agg = SquareWindowAggregator::create(window); break;
        case 1: agg = ShiftableWindowAggregator::create(window, (aggSel >> 3) % 7 - 1); break;
        case 2: agg = BoundaryGuidedAggregator::create(window, (aggSel >> 3) % 20 - 1.0, (aggSel >> 5) % 6 - 1); break;
        case 3: agg = TruncatedWindowsAggregator::create(window, (aggSel >> 3) % 4 * 0.5, 0.04, 0.02, (aggSel & 0x80) != 0); break;
        case 4: agg = AdaptiveWeightsAggregator::create(window, (aggSel >> 3) % 5 * 10.0, 40.0); break;
        case 5: agg = SemiGlobalAggregator::create((aggSel & 8) ? 8 : 4, (aggSel >> 4) % 4 * 30 - 10, (aggSel >> 4) % 8 * 400,
                                                   (aggSel >> 6) % 2 * 64.0, window); break;
        default: agg = createCostAggregator((aggSel >> 3) % 2 ? "xx" : "sq"); break;
        }
    });

    // 1. The whole chain through an instance, and through the one-call form.
    expectOnlyCvErrors([&] {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(agg, mode, numDisparities, truncation, (flags & 4) != 0);
        Mat view, disparity, holes;
        vs->synthesize(left, right, s, view, disparity, holes);
        requireFinite(view, "synthesize view");
        requireFinite(disparity, "synthesize disparity");
        if (flags & 8)
        {
            std::vector<Mat> views;
            vs->synthesizeViews(left, right, { s, 1.0 - s, 0.5 }, views);
            for (const Mat& v : views)
                requireFinite(v, "synthesizeViews view");
        }
    });
    if (flags & 16)
        expectOnlyCvErrors([&] {
            static const std::vector<String> names = getCostAggregatorNames();
            Mat view;
            synthesize(left, right, view, s, names[aggSel % names.size()], mode, numDisparities);
            requireFinite(view, "synthesize() view");
        });

    // 2. The stages on their own.
    Mat cost;
    expectOnlyCvErrors([&] {
        TruncatedAbsoluteDifference::create(truncation)->compute(left, right, numDisparities, s, cost);
        requireFinite(cost, "TAD cost");
    });
    if (agg && !cost.empty())
        expectOnlyCvErrors([&] {
            agg->setGuideImage(left);
            Mat out;
            agg->aggregate(cost, out);
            requireFinite(out, "aggregated cost");
            Mat best(cost.size(), CV_32F, Scalar(FLT_MAX)), bestD(cost.size(), CV_32F, Scalar(0));
            selectWinnerTakesAll(out, numDisparities, best, bestD);
            Mat refined;
            refineDisparityMedian(bestD, refined);
        });
    expectOnlyCvErrors([&] {
        Mat d;
        DisparityEstimator::create(agg, numDisparities, truncation, (flags & 4) != 0)->compute(left, right, d, s);
        requireFinite(d, "DisparityEstimator disparity");
    });
    expectOnlyCvErrors([&] { (void)estimateDisparityRange(left, right); });

    // A disparity map from the bytes: mostly 0..W+2, sometimes invalid (-1), negative, NaN.
    Mat D(H, W, CV_32F), mask(H, W, CV_8U);
    for (int i = 0; i < H * W; i++)
    {
        const uint8_t b = r.pixel(aux + i);
        float v = (float)(b % (W + 3)) + ((b & 0x40) ? 0.5f : 0.f);
        if (b == 0xFE) v = INVALID_DISPARITY;
        if (b == 0xFD && (flags & 32)) v = -3.f;
        if (b == 0xFC && (flags & 32)) v = std::numeric_limits<float>::quiet_NaN();
        D.ptr<float>()[i] = v;
        mask.ptr<uint8_t>()[i] = (b & 3) == 0 ? 255 : 0;
    }
    if (flags & 64) // a valid map, so that the back end runs past its checks more often
        D.setTo(0, D >= (float)W);
    expectOnlyCvErrors([&] {
        Mat D32;
        convertDisparity(D, D32);
    });
    for (int w = 0; w < 3; w++)
        expectOnlyCvErrors([&] {
            Ptr<Warper> warper = w == 2 ? Ptr<Warper>(InverseWarper::create(flags & 128 ? 0.0 : 20.0))
                                        : Ptr<Warper>(ForwardWarper::create(w));
            Mat view, holes, vd;
            warper->warp(left, right, D, s, view, holes, vd);
            requireFinite(view, "warped view");
            Ptr<HoleHandler> hh = HoleHandler::create((aggSel >> 2) % 8 * 7 - 1, 2.0);
            hh->setBoundarySmoothing((aggSel & 1) != 0);
            hh->handle(left, right, s, view, w == 0 ? mask : holes, vd);
            requireFinite(view, "hole-filled view");
            requireFinite(vd, "hole-filled disparity");
            (void)computeNRMSE(view, left, flags & 2 ? mask : Mat());
            (void)computePSNR(view, right);
        });
    expectOnlyCvErrors([&] {
        Mat nonocc;
        computeNonOccludedMask(D, D, s, nonocc);
        (void)computeBadPixelRate(D, D, 1.0, nonocc);
    });
    return 0;
}
