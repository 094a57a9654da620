// Truncated windows aggregation (TR): against a brute-force double reference, persistence,
// parameter checks, long rows, constant planes, and the synthetic scene end to end.
#include "test_common.hpp"

#include <opencv2/core/utility.hpp>
#include <cfloat>
#include <cstdio>

namespace {

using cv::Mat;
using cv::Ptr;
using namespace cv::stereoview;
using stereoview_test::maxAbsDiff;
using stereoview_test::uniformCost;

/** Plain reference: the four quadrant windows by double loops over the clipped window,
explicit weights exp(-|u|/D) exp(-|v|/D) with D = g r (or g when inPixels), each divided by
its in-image weight sum; then the nine windows and eq. 16. Quadrants include the centre
row and column. */
Mat referenceTR(const Mat& cost, int windowSize, double g, double a, double b, bool inPixels)
{
    const int r = windowSize / 2, H = cost.rows, W = cost.cols;
    const double D = inPixels ? g : g * r;
    std::vector<double> w1(r + 1); // w1[u] = exp(-|u| / D)
    for (int u = 0; u <= r; u++)
        w1[u] = r == 0 ? 1.0 : std::exp(-u / D);
    Mat out(cost.size(), CV_32F);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
        {
            double Q[2][2]; // [vertical: 0 up, 1 down][horizontal: 0 left, 1 right]
            for (int sv = 0; sv < 2; sv++)
                for (int su = 0; su < 2; su++)
                {
                    double num = 0, den = 0;
                    for (int v = 0; v <= r; v++)
                        for (int u = 0; u <= r; u++)
                        {
                            const int yy = y + (sv ? v : -v), xx = x + (su ? u : -u);
                            if (yy < 0 || yy >= H || xx < 0 || xx >= W)
                                continue;
                            const double w = w1[u] * w1[v];
                            num += w * cost.at<float>(yy, xx);
                            den += w;
                        }
                    Q[sv][su] = num / den;
                }
            const double UL = Q[0][0], UR = Q[0][1], BL = Q[1][0], BR = Q[1][1];
            const double L = (UL + BL) / 2, U = (UL + UR) / 2, R = (UR + BR) / 2, B = (BL + BR) / 2;
            const double F = (U + B) / 2;
            const double ME = std::min(std::min(UL, UR), std::min(BL, BR));
            const double MR = std::min(std::min(L, U), std::min(R, B));
            out.at<float>(y, x) = (float)std::min(std::min(ME + 255 * a, MR + 255 * b), F);
        }
    return out;
}

struct TrCase
{
    cv::Size size;
    int windowSize;
    double g, a, b;
    bool inPixels;
};

// Tolerance: 1e-3 absolute on the 0..255 cost (float recursive filters vs double loops).
const double kTol = 1e-3;

TEST(TruncatedWindows, MatchesBruteForceReference)
{
    const TrCase cases[] = {
        { cv::Size(37, 23), 5, 0.5, 0.04, 0.02, false },
        { cv::Size(37, 23), 21, 0.5, 0.04, 0.02, false }, // windows cross both borders
        { cv::Size(70, 50), 33, 0.5, 0.04, 0.02, false }, // default window, crosses borders
        { cv::Size(70, 50), 33, 0.5, 0.04, 0.02, true },  // distance in pixels
        { cv::Size(70, 50), 33, 2.0, 0.0, 0.0, false },   // min over all nine windows
        { cv::Size(70, 50), 33, 0.5, 1e3, 1e3, false },   // full window F only
        { cv::Size(70, 50), 33, 0.25, 0.0, 1e3, false },  // min(ME, F)
        { cv::Size(33, 33), 33, 0.5, 0.04, 0.02, false }, // window as large as the image
        { cv::Size(40, 35), 1, 0.5, 0.04, 0.02, false },  // r = 0: identity
        { cv::Size(129, 97), 9, 0.7, 0.01, 0.03, false },
    };
    int seed = 1;
    for (const TrCase& c : cases)
    {
        SCOPED_TRACE(cv::format("%dx%d window %d g %g a %g b %g px %d", c.size.width, c.size.height, c.windowSize,
                                c.g, c.a, c.b, (int)c.inPixels));
        Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create(c.windowSize, c.g, c.a, c.b, c.inPixels);
        const Mat cost = uniformCost(c.size, seed++);
        Mat out;
        agg->aggregate(cost, out);
        ASSERT_EQ(out.type(), CV_32FC1);
        ASSERT_EQ(out.size(), cost.size());
        EXPECT_LE(maxAbsDiff(out, referenceTR(cost, c.windowSize, c.g, c.a, c.b, c.inPixels)), kTol);
    }
}

TEST(TruncatedWindows, BandsGiveSameResultAsOneBand)
{
    // Bands depend on the thread count: with one thread the plane may be a single band.
    const Mat cost = uniformCost(cv::Size(90, 180), 7);
    Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create();
    Mat multi, single;
    agg->aggregate(cost, multi);
    const int nt = cv::getNumThreads();
    cv::setNumThreads(1);
    agg->aggregate(cost, single);
    cv::setNumThreads(nt);
    EXPECT_LE(maxAbsDiff(multi, single), 1e-4);
    EXPECT_LE(maxAbsDiff(multi, referenceTR(cost, 33, 0.5, 0.04, 0.02, false)), kTol);
}

TEST(TruncatedWindows, LongRowsAndColumnsDoNotDrift)
{
    // 4096-px rows and columns: recursive filters vs the double reference, worst case over
    // every pixel. Tolerance 5e-4 on 0..255 (measured max error 3e-5 .. 5e-5).
    for (bool inPixels : { false, true })
        for (const cv::Size sz : { cv::Size(4096, 33), cv::Size(33, 4096) })
        {
            SCOPED_TRACE(cv::format("%dx%d inPixels %d", sz.width, sz.height, (int)inPixels));
            const Mat cost = uniformCost(sz, 99);
            Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create(33, 0.5, 0.04, 0.02, inPixels);
            Mat out;
            agg->aggregate(cost, out);
            const double err = maxAbsDiff(out, referenceTR(cost, 33, 0.5, 0.04, 0.02, inPixels));
            std::printf("[ TR 4096 %dx%d px %d ] max error %.2e\n", sz.width, sz.height, (int)inPixels, err);
            EXPECT_LE(err, 5e-4);
        }
    // A slow fall-off (q close to 1) is the worst case for rounding: errors decay as q^k
    // (measured 8e-5 .. 9e-5 with the restarted vertical chains; 3e-3 without).
    for (const cv::Size sz : { cv::Size(4096, 33), cv::Size(33, 4096) })
    {
        SCOPED_TRACE(cv::format("%dx%d g 50", sz.width, sz.height));
        const Mat cost = uniformCost(sz, 5);
        Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create(33, 50.0, 0.04, 0.02, false);
        Mat out;
        agg->aggregate(cost, out);
        const double err = maxAbsDiff(out, referenceTR(cost, 33, 50.0, 0.04, 0.02, false));
        std::printf("[ TR 4096 g=50 %dx%d ] max error %.2e\n", sz.width, sz.height, err);
        EXPECT_LE(err, 5e-4);
    }
}

TEST(TruncatedWindows, ConstantPlaneStaysConstant)
{
    // The penalties only add, so A = F = the constant (normalisers never zero, also at borders).
    for (float v : { 0.f, 1.f, 137.f, 255.f })
        for (const cv::Size sz : { cv::Size(37, 33), cv::Size(200, 90) })
        {
            Mat cost(sz, CV_32F, cv::Scalar(v)), out;
            TruncatedWindowsAggregator::create()->aggregate(cost, out);
            EXPECT_LE(maxAbsDiff(out, cost), 1e-3) << v;
        }
}

TEST(TruncatedWindows, WriteReadRoundTrip)
{
    Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create(21, 0.8, 0.05, 0.01, true);
    auto back = stereoview_test::roundTrip(*agg);
    EXPECT_EQ(back->getWindowSize(), 21);
    EXPECT_DOUBLE_EQ(back->getFalloff(), 0.8);
    EXPECT_DOUBLE_EQ(back->getQuadrantPenalty(), 0.05);
    EXPECT_DOUBLE_EQ(back->getRectanglePenalty(), 0.01);
    EXPECT_TRUE(back->getDistanceInPixels());
}

TEST(TruncatedWindows, Defaults)
{
    Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create();
    EXPECT_EQ(agg->getWindowSize(), 33);
    EXPECT_DOUBLE_EQ(agg->getFalloff(), 0.5);
    EXPECT_DOUBLE_EQ(agg->getQuadrantPenalty(), 0.04);
    EXPECT_DOUBLE_EQ(agg->getRectanglePenalty(), 0.02);
    EXPECT_FALSE(agg->getDistanceInPixels());
}

TEST(TruncatedWindows, BadParametersThrow)
{
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(TruncatedWindowsAggregator::create(32), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(0), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, 0.0), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, -1.0), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, nan), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, inf), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, 0.5, -0.01), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, 0.5, nan), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, 0.5, 0.04, -1e-9), cv::Exception);
    EXPECT_THROW(TruncatedWindowsAggregator::create(33, 0.5, 0.04, inf), cv::Exception);
    Ptr<TruncatedWindowsAggregator> agg = TruncatedWindowsAggregator::create();
    EXPECT_THROW(agg->setFalloff(0.0), cv::Exception);
    EXPECT_THROW(agg->setQuadrantPenalty(-1), cv::Exception);
    EXPECT_THROW(agg->setRectanglePenalty(nan), cv::Exception);
    EXPECT_THROW(agg->setWindowSize(4), cv::Exception);
    EXPECT_DOUBLE_EQ(agg->getFalloff(), 0.5); // unchanged after a refused value
    try
    {
        agg->setFalloff(-2.0);
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("falloff"), std::string::npos) << e.what();
    }
    // Window larger than the plane; wrong type.
    Mat small(20, 40, CV_32F, cv::Scalar(1)), out;
    EXPECT_THROW(agg->aggregate(small, out), cv::Exception);
    Mat bytes(40, 40, CV_8U, cv::Scalar(1));
    EXPECT_THROW(agg->aggregate(bytes, out), cv::Exception);
}

TEST(TruncatedWindows, SyntheticSceneEndToEnd)
{
    // Measured bad-pixel rates (> 1 px, visible pixels): |u|/r reading (default) 0.0266;
    // u in pixels 0.0516. Threshold: measured + 0.02.
    const double rate = stereoview_test::layeredSceneBadRate(TruncatedWindowsAggregator::create());
    const double ratePx = stereoview_test::layeredSceneBadRate(TruncatedWindowsAggregator::create(33, 0.5, 0.04, 0.02, true));
    std::printf("[ TR scene ] bad pixels: distance |u|/r %.4f, |u| in pixels %.4f\n", rate, ratePx);
    EXPECT_LT(rate, 0.0266 + 0.02);
    EXPECT_LT(ratePx, 0.0516 + 0.02);
    EXPECT_LT(rate, ratePx); // the |u|/r reading is the better one here
}

TEST(TruncatedWindows, TeddyDistanceUnitReadings)
{
    // The spec's "measure the other reading once": teddy, 60 disparities, truth disp2 / 4,
    // non-zero truth (occluded pixels included). Measured: |u|/r 0.1934; in pixels 0.4968.
    // Thresholds: measured + 0.03.
    SKIP_WITHOUT_MIDDLEBURY("teddy/im2.png");
    const std::string dir = stereoview_test::middleburyDir() + "/teddy/";
    const Mat left = stereoview_io::readImage(dir + "im2.png"), right = stereoview_io::readImage(dir + "im6.png");
    Mat truth = stereoview_io::readGray(dir + "disp2.pgm") / 4.0;
    double rates[2];
    for (int px = 0; px < 2; px++)
    {
        Mat disp;
        DisparityEstimator::create(TruncatedWindowsAggregator::create(33, 0.5, 0.04, 0.02, px != 0), 60)
            ->compute(left, right, disp, 0.0);
        rates[px] = stereoview_test::badRate(disp, truth);
    }
    std::printf("[ TR teddy ] bad pixels (all, > 1 px): distance |u|/r %.4f, |u| in pixels %.4f\n", rates[0],
                rates[1]);
    EXPECT_LT(rates[0], 0.1934 + 0.03);
    EXPECT_LT(rates[1], 0.4968 + 0.03);
}

} // namespace
