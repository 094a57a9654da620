// Adaptive weights aggregation (AW): against a brute-force double reference with explicit
// separable weights, persistence, parameter checks, guide handling, long rows, constant
// planes, and the synthetic scene end to end.
#include "test_common.hpp"

#include <opencv2/core/utility.hpp>
#include <cstdio>

namespace {

using cv::Mat;
using cv::Ptr;
using namespace cv::stereoview;
using stereoview_test::maxAbsDiff;
using stereoview_test::uniformCost;

//! Guide channel c at (y, x) as a double, from CV_8U or CV_32F, 1 or 3 channels.
double guideAt(const Mat& g, int y, int x, int c)
{
    const int cn = g.channels();
    return g.depth() == CV_8U ? (double)g.ptr<uchar>(y)[x * cn + c] : (double)g.ptr<float>(y)[x * cn + c];
}

/** Explicit weight exp(-dc/gs) * exp(-|t|/gp), dc the Euclidean distance of the two pixels;
with `q16` in the CPU path's documented number format, round(65535 w) / 65535. */
double awWeight(const Mat& g, int y, int x, int yb, int xb, int t, double gs, double gp, bool q16 = true)
{
    double d2 = 0;
    for (int c = 0; c < g.channels(); c++)
    {
        const double e = guideAt(g, y, x, c) - guideAt(g, yb, xb, c);
        d2 += e * e;
    }
    const double w = std::exp(-std::sqrt(d2) / gs) * std::exp(-std::abs(t) / gp);
    return q16 ? std::floor(w * 65535.0 + 0.5) / 65535.0 : w;
}

/** Plain reference: horizontal pass sum_u wH c(x+u) / sum_u wH over in-image u, then the
vertical pass on its result, likewise; with `q16` the weights are 16-bit fixed point, as the
CPU path keeps them (`false`: the exact maths). */
Mat referenceAW(const Mat& cost, const Mat& guide, int windowSize, double gs, double gp, bool q16 = true)
{
    const int r = windowSize / 2, H = cost.rows, W = cost.cols;
    std::vector<double> h((size_t)H * W);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
        {
            double num = 0, den = 0;
            for (int u = -r; u <= r; u++)
            {
                if (x + u < 0 || x + u >= W)
                    continue;
                const double w = awWeight(guide, y, x, y, x + u, u, gs, gp, q16);
                num += w * cost.at<float>(y, x + u);
                den += w;
            }
            h[(size_t)y * W + x] = num / den;
        }
    Mat out(cost.size(), CV_32F);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
        {
            double num = 0, den = 0;
            for (int v = -r; v <= r; v++)
            {
                if (y + v < 0 || y + v >= H)
                    continue;
                const double w = awWeight(guide, y, x, y + v, x, v, gs, gp, q16);
                num += w * h[(size_t)(y + v) * W + x];
                den += w;
            }
            out.at<float>(y, x) = (float)(num / den);
        }
    return out;
}

//! A guide with structure (blocks) and noise, so the weights vary strongly.
Mat randomGuide(cv::Size size, int type, uint64 seed)
{
    cv::RNG rng(seed);
    Mat g(size, CV_MAKETYPE(CV_32F, CV_MAT_CN(type)));
    rng.fill(g, cv::RNG::UNIFORM, 0.f, 40.f);
    for (int i = 0; i < 6; i++)
    {
        const cv::Rect rc(rng.uniform(0, size.width), rng.uniform(0, size.height), rng.uniform(3, size.width),
                          rng.uniform(3, size.height));
        cv::Mat roi = g(rc & cv::Rect(cv::Point(), size));
        roi += cv::Scalar(rng.uniform(0, 200), rng.uniform(0, 200), rng.uniform(0, 200));
    }
    Mat out;
    g.convertTo(out, type);
    return out;
}

/* Tolerance against the reference with the same 16-bit weights: float sums vs double loops
(1e-4), and the weights whose 65535 w lies within float rounding of cv::exp of a half, which
round to the other neighbour: each such weight moves a pass by at most 255 / 65535 = 3.9e-3
over its weight sum (>= 1). Measured worst: 1.9e-3 (MatchesBruteForceReference), 1.2e-3
(ParameterChangesRecomputeWeights); 4e-3. A wrong tap or factor is off by whole cost units. */
const double kTol = 4e-3;
/* Against the exact weights: each 16-bit weight is within 0.5 / 65535 of exp(...), so one pass is
off by at most 0.5 * 2r * 255 / 65535 (0.06 at r = 16, 0.12 for both). Measured worst on the
cases below: 0.0087 (gs 5, gp 10); 0.02 keeps a margin of 2.3 and still catches a wrong tap or
normalisation (errors of whole cost units). */
const double kQuantTol = 0.02;

TEST(AdaptiveWeights, MatchesBruteForceReference)
{
    struct Case
    {
        cv::Size size;
        int guideType, windowSize;
        double gs, gp;
    };
    const Case cases[] = {
        { cv::Size(37, 23), CV_8UC3, 5, 17.6, 40.0 },
        { cv::Size(37, 23), CV_8UC3, 21, 17.6, 40.0 },  // windows cross both borders
        { cv::Size(70, 50), CV_8UC3, 33, 17.6, 40.0 },  // defaults
        { cv::Size(70, 50), CV_8UC1, 33, 17.6, 40.0 },  // grey guide: dc = |difference|
        { cv::Size(70, 50), CV_32FC3, 33, 5.0, 10.0 },  // float guide, sharp weights
        { cv::Size(45, 40), CV_32FC1, 9, 100.0, 3.0 },
        { cv::Size(33, 33), CV_8UC3, 33, 17.6, 40.0 },  // window as large as the image
        { cv::Size(40, 35), CV_8UC3, 1, 17.6, 40.0 },   // r = 0: identity
        { cv::Size(131, 61), CV_8UC3, 17, 17.6, 40.0 }, // SIMD body plus scalar tails
    };
    int seed = 3;
    for (const Case& c : cases)
    {
        SCOPED_TRACE(cv::format("%dx%d type %d window %d gs %g gp %g", c.size.width, c.size.height, c.guideType,
                                c.windowSize, c.gs, c.gp));
        const Mat guide = randomGuide(c.size, c.guideType, seed++), cost = uniformCost(c.size, seed++);
        Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create(c.windowSize, c.gs, c.gp);
        agg->setGuideImage(guide);
        Mat out;
        agg->aggregate(cost, out);
        ASSERT_EQ(out.type(), CV_32FC1);
        ASSERT_EQ(out.size(), cost.size());
        EXPECT_LE(maxAbsDiff(out, referenceAW(cost, guide, c.windowSize, c.gs, c.gp)), kTol);
        EXPECT_LE(maxAbsDiff(out, referenceAW(cost, guide, c.windowSize, c.gs, c.gp, false)), kQuantTol);
    }
}

TEST(AdaptiveWeights, SeparableWeightsMatchReference)
{
    // The weights alone: a cost that is a unit impulse at (x0, y0) aggregates to
    // A(x, y) = wV(x,y,y0-y)/mV(x,y) * wH(x,y0,x0-x)/mH(x,y0): the separable normalised
    // weights, checked tap by tap against explicit ones (exp(-dc/gs)*exp(-|u|/gp)).
    const cv::Size sz(60, 45);
    const Mat guide = randomGuide(sz, CV_8UC3, 11);
    const int r = 16, x0 = 30, y0 = 5;
    Mat cost(sz, CV_32F, cv::Scalar(0)), out;
    cost.at<float>(y0, x0) = 1.f;
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    agg->setGuideImage(guide);
    agg->aggregate(cost, out);
    auto normWeight = [&](int y, int x, bool vertical, int t) {
        double den = 0;
        for (int k = -r; k <= r; k++)
        {
            const int yy = vertical ? y + k : y, xx = vertical ? x : x + k;
            if (yy >= 0 && yy < sz.height && xx >= 0 && xx < sz.width)
                den += awWeight(guide, y, x, yy, xx, k, 17.6, 40.0);
        }
        return awWeight(guide, y, x, vertical ? y + t : y, vertical ? x : x + t, t, 17.6, 40.0) / den;
    };
    double worst = 0;
    for (int y = 0; y < sz.height; y++)
        for (int x = 0; x < sz.width; x++)
        {
            double expected = 0;
            if (std::abs(y0 - y) <= r && std::abs(x0 - x) <= r)
                expected = normWeight(y, x, true, y0 - y) * normWeight(y0, x, false, x0 - x);
            worst = std::max(worst, std::abs(out.at<float>(y, x) - expected) / std::max(expected, 1e-3));
        }
    EXPECT_LE(worst, 1e-4); // relative (or absolute below 1e-3)
}

TEST(AdaptiveWeights, LongRowsAndColumns)
{
    // 4096-px rows and columns against the double reference (tolerance 1e-3 on 0..255).
    for (const cv::Size sz : { cv::Size(4096, 33), cv::Size(33, 4096) })
    {
        SCOPED_TRACE(cv::format("%dx%d", sz.width, sz.height));
        const Mat guide = randomGuide(sz, CV_8UC3, 21), cost = uniformCost(sz, 22);
        Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
        agg->setGuideImage(guide);
        Mat out;
        agg->aggregate(cost, out);
        EXPECT_LE(maxAbsDiff(out, referenceAW(cost, guide, 33, 17.6, 40.0)), kTol);
    }
}

TEST(AdaptiveWeights, BandsGiveSameResultAsOneBand)
{
    const cv::Size sz(90, 180);
    const Mat guide = randomGuide(sz, CV_8UC3, 5), cost = uniformCost(sz, 6);
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    agg->setGuideImage(guide);
    Mat multi, single;
    agg->aggregate(cost, multi);
    const int nt = cv::getNumThreads();
    cv::setNumThreads(1);
    agg->aggregate(cost, single);
    cv::setNumThreads(nt);
    EXPECT_LE(maxAbsDiff(multi, single), 1e-5);
}

TEST(AdaptiveWeights, ConstantPlaneStaysConstant)
{
    // Normalised weights sum to 1 (the centre weight is 1, so a sum is never zero), also
    // where the guide varies sharply and at the borders.
    const cv::Size sz(77, 41);
    const Mat guide = randomGuide(sz, CV_8UC3, 8);
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create(33, 1.0, 1.0); // very sharp weights
    agg->setGuideImage(guide);
    for (float v : { 0.f, 1.f, 200.f, 255.f })
    {
        Mat cost(sz, CV_32F, cv::Scalar(v)), out;
        agg->aggregate(cost, out);
        EXPECT_LE(maxAbsDiff(out, cost), 1e-3) << v;
    }
}

TEST(AdaptiveWeights, ParameterChangesRecomputeWeights)
{
    const cv::Size sz(50, 40);
    const Mat guide = randomGuide(sz, CV_8UC3, 13), cost = uniformCost(sz, 14);
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    agg->setGuideImage(guide);
    agg->setWindowSize(11);
    agg->setGammaColor(8.0);
    agg->setGammaProximity(5.0);
    Mat out;
    agg->aggregate(cost, out);
    EXPECT_LE(maxAbsDiff(out, referenceAW(cost, guide, 11, 8.0, 5.0)), kTol);
}

TEST(AdaptiveWeights, SameGuideKeepsWeightsNewPixelsMakeNewOnes)
{
    // setGuideImage() keeps the weights for the same pixels (another view or call on one frame)
    // and makes new ones when the pixels change, also in the same buffer (a capture writing its
    // frames in place) and for one changed byte: each result equals a fresh aggregator's.
    const cv::Size sz(64, 48);
    Mat guide = randomGuide(sz, CV_8UC3, 31);
    const Mat cost = uniformCost(sz, 32);
    auto fresh = [&](const Mat& g) {
        Ptr<AdaptiveWeightsAggregator> a = AdaptiveWeightsAggregator::create(9);
        a->setGuideImage(g);
        Mat o;
        a->aggregate(cost, o);
        return o;
    };
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create(9);
    agg->setGuideImage(guide);
    Mat first, again, next, changed;
    agg->aggregate(cost, first);
    agg->setGuideImage(guide.clone()); // the same pixels in another buffer
    agg->aggregate(cost, again);
    EXPECT_EQ(maxAbsDiff(again, first), 0.0);
    randomGuide(sz, CV_8UC3, 33).copyTo(guide); // the next frame, in the same buffer
    agg->setGuideImage(guide);
    agg->aggregate(cost, next);
    EXPECT_EQ(maxAbsDiff(next, fresh(guide)), 0.0);
    EXPECT_GT(maxAbsDiff(next, first), 1.0);
    guide.at<cv::Vec3b>(20, 30)[1] ^= 0x80; // one byte
    agg->setGuideImage(guide);
    agg->aggregate(cost, changed);
    EXPECT_EQ(maxAbsDiff(changed, fresh(guide)), 0.0);
    EXPECT_GT(maxAbsDiff(changed, next), 0.1);
    // Same pixels as another type: a new guide (CV_32F), as a fresh aggregator makes it.
    Mat asFloat;
    guide.convertTo(asFloat, CV_32F);
    agg->setGuideImage(asFloat);
    agg->aggregate(cost, again);
    EXPECT_EQ(maxAbsDiff(again, fresh(asFloat)), 0.0);
}

TEST(AdaptiveWeights, GuideRequiredAndSizeChecked)
{
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    EXPECT_TRUE(agg->usesGuideImage());
    const Mat cost = uniformCost(cv::Size(50, 40), 1);
    Mat out;
    try
    {
        agg->aggregate(cost, out);
        FAIL() << "no guide image: expected an exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("setGuideImage"), std::string::npos) << e.what();
    }
    agg->setGuideImage(randomGuide(cv::Size(51, 40), CV_8UC3, 2));
    EXPECT_THROW(agg->aggregate(cost, out), cv::Exception);
    EXPECT_THROW(agg->setGuideImage(Mat()), cv::Exception);
    EXPECT_THROW(agg->setGuideImage(Mat(40, 50, CV_16UC1, cv::Scalar(0))), cv::Exception);
    agg->setGuideImage(randomGuide(cv::Size(50, 40), CV_8UC1, 2));
    EXPECT_NO_THROW(agg->aggregate(cost, out));
}

/* The band form of the CPU weights (setWeightMemoryLimit(0): every band makes its own) gives
the floats of the whole-image weights: aggregate() and the front end, grey and colour guides,
8-bit and float, radii 1 to 16, images of fewer rows than a band and of many bands, a guide
changed in place between calls, and a switch of the form on one aggregator. */
TEST(AdaptiveWeights, BandFormGivesTheWholeImageFloats)
{
    struct Case
    {
        cv::Size size;
        int type, window;
    };
    const Case cases[] = { { cv::Size(37, 5), CV_8UC3, 3 },   { cv::Size(64, 40), CV_8UC1, 9 },
                           { cv::Size(90, 300), CV_8UC3, 33 }, { cv::Size(70, 260), CV_32FC3, 7 },
                           { cv::Size(41, 130), CV_32FC1, 33 } };
    for (const Case& c : cases)
    {
        Mat guide = randomGuide(c.size, c.type, 41);
        const Mat cost = uniformCost(c.size, 42);
        Ptr<AdaptiveWeightsAggregator> whole = AdaptiveWeightsAggregator::create(c.window),
                                       band = AdaptiveWeightsAggregator::create(c.window);
        EXPECT_DOUBLE_EQ(whole->getWeightMemoryLimit(), 64.0);
        band->setWeightMemoryLimit(0.0);
        whole->setGuideImage(guide);
        band->setGuideImage(guide);
        Mat a, b;
        whole->aggregate(cost, a);
        band->aggregate(cost, b);
        EXPECT_EQ(maxAbsDiff(a, b), 0.0) << c.size << " window " << c.window;
        EXPECT_LE(maxAbsDiff(b, referenceAW(cost, guide, c.window, 17.6, 40.0)), kTol) << c.size;
        // the next frame in the same buffer: new band weights
        randomGuide(c.size, c.type, 43).copyTo(guide);
        whole->setGuideImage(guide);
        band->setGuideImage(guide);
        whole->aggregate(cost, a);
        band->aggregate(cost, b);
        EXPECT_EQ(maxAbsDiff(a, b), 0.0) << c.size << " second frame";
        // switching the form of one aggregator
        band->setWeightMemoryLimit(1e6);
        band->aggregate(cost, b);
        EXPECT_EQ(maxAbsDiff(a, b), 0.0) << c.size << " back to whole-image weights";
        // a UMat guide (kept on the device while OpenCL is in use), aggregated on the CPU
        Ptr<AdaptiveWeightsAggregator> fromDevice = AdaptiveWeightsAggregator::create(c.window);
        fromDevice->setWeightMemoryLimit(0.0);
        fromDevice->setGuideImage(guide.getUMat(cv::ACCESS_READ));
        fromDevice->aggregate(cost, b);
        EXPECT_EQ(maxAbsDiff(a, b), 0.0) << c.size << " UMat guide";
    }
    // the front end: the sweep's bands (their own layout in the band form) and sub-pixel
    const stereoview_test::Scene sc = stereoview_test::frontoParallelScene(3, cv::Size(64, 520), 4, 14); // 6 bands, 8 in the band form
    Mat I0, I1, D;
    sc.render(0.0, I0, D);
    sc.render(1.0, I1, D);
    for (bool subpixel : { false, true })
    {
        Ptr<AdaptiveWeightsAggregator> band = AdaptiveWeightsAggregator::create(17);
        band->setWeightMemoryLimit(0.0);
        Ptr<DisparityEstimator> ew = DisparityEstimator::create(AdaptiveWeightsAggregator::create(17), 16),
                                eb = DisparityEstimator::create(band, 16);
        ew->setSubpixelRefinement(subpixel);
        eb->setSubpixelRefinement(subpixel);
        Mat dw, db;
        ew->compute(I0, I1, dw, 0.5);
        eb->compute(I0, I1, db, 0.5);
        EXPECT_EQ(maxAbsDiff(dw, db), 0.0) << "subpixel " << subpixel;
    }
}

TEST(AdaptiveWeights, WriteReadRoundTrip)
{
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create(21, 12.5, 30.0);
    agg->setWeightMemoryLimit(12.5);
    auto back = stereoview_test::roundTrip(*agg);
    EXPECT_EQ(back->getWindowSize(), 21);
    EXPECT_DOUBLE_EQ(back->getGammaColor(), 12.5);
    EXPECT_DOUBLE_EQ(back->getGammaProximity(), 30.0);
    EXPECT_DOUBLE_EQ(back->getWeightMemoryLimit(), 12.5);
}

TEST(AdaptiveWeights, Defaults)
{
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    EXPECT_EQ(agg->getWindowSize(), 33);
    EXPECT_DOUBLE_EQ(agg->getGammaColor(), 17.6);
    EXPECT_DOUBLE_EQ(agg->getGammaProximity(), 40.0);
    EXPECT_DOUBLE_EQ(agg->getWeightMemoryLimit(), 64.0);
}

TEST(AdaptiveWeights, BadParametersThrow)
{
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(AdaptiveWeightsAggregator::create(34), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(-1), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(33, 0.0), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(33, -3.0), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(33, nan), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(33, 17.6, 0.0), cv::Exception);
    EXPECT_THROW(AdaptiveWeightsAggregator::create(33, 17.6, inf), cv::Exception);
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    for (double bad : { -1.0, nan, inf })
    {
        try
        {
            agg->setWeightMemoryLimit(bad);
            ADD_FAILURE() << "weightMemoryLimit " << bad << ": expected an exception";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string(e.what()).find("weightMemoryLimit"), std::string::npos) << e.what();
        }
    }
    EXPECT_DOUBLE_EQ(agg->getWeightMemoryLimit(), 64.0) << "a rejected value changes nothing";
    try
    {
        agg->setGammaProximity(-1.0);
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("gammaProximity"), std::string::npos) << e.what();
    }
    EXPECT_THROW(agg->setGammaColor(inf), cv::Exception);
    EXPECT_DOUBLE_EQ(agg->getGammaColor(), 17.6);
    EXPECT_DOUBLE_EQ(agg->getGammaProximity(), 40.0);
}

TEST(AdaptiveWeights, SyntheticSceneEndToEnd)
{
    // Measured bad-pixel rate (> 1 px, visible pixels): 0.0024. Threshold: measured + 0.02.
    const double rate = stereoview_test::layeredSceneBadRate(AdaptiveWeightsAggregator::create());
    std::printf("[ AW scene ] bad pixels: %.4f\n", rate);
    EXPECT_LT(rate, 0.0024 + 0.02);
}

} // namespace
