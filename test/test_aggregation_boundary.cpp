// Boundary-guided aggregation (paper 3.3.3): the iterated 5-tap kernels against a plain
// reference driven by the aggregator's own boundary map, the boundary map on simple guides,
// persistence, parameter checks, and the front end on the synthetic scene.
#include "test_common.hpp"
#include "aggregation.hpp" // detail::bandAggregation: drive bands directly
#include <functional>

namespace {
using namespace cv;
using namespace cv::stereoview;

/** k iterations of (horizontal pass, vertical pass) in double. A pass at p uses
wl = (0,0,1,2,2)/5 when a boundary pixel is at p-1 or p-2 (and none at p+1, p+2),
wr = (2,2,1,0,0)/5 in the mirror case, wf = (1,1,1,1,1)/5 otherwise; taps outside the
image are dropped and the kernel renormalised. */
Mat boundaryGuidedRef(const Mat& cost, const Mat& B, int k)
{
    const int H = cost.rows, W = cost.cols;
    Mat cur;
    cost.convertTo(cur, CV_64F);
    auto edge = [&](int x, int y) { return x >= 0 && x < W && y >= 0 && y < H && B.at<uchar>(y, x) != 0; };
    auto weights = [](bool before, bool after, double w[5]) {
        const double a = before == after ? 1 : (before ? 0 : 2);
        const double v[5] = { a, a, 1, 2 - a, 2 - a };
        for (int i = 0; i < 5; i++)
            w[i] = v[i];
    };
    for (int it = 0; it < k; it++)
    {
        Mat tmp(cost.size(), CV_64F), next(cost.size(), CV_64F);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
            {
                double w[5], s = 0, n = 0;
                weights(edge(x - 1, y) || edge(x - 2, y), edge(x + 1, y) || edge(x + 2, y), w);
                for (int u = -2; u <= 2; u++)
                    if (x + u >= 0 && x + u < W)
                    {
                        s += w[u + 2] * cur.at<double>(y, x + u);
                        n += w[u + 2];
                    }
                tmp.at<double>(y, x) = s / n;
            }
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
            {
                double w[5], s = 0, n = 0;
                weights(edge(x, y - 1) || edge(x, y - 2), edge(x, y + 1) || edge(x, y + 2), w);
                for (int v = -2; v <= 2; v++)
                    if (y + v >= 0 && y + v < H)
                    {
                        s += w[v + 2] * tmp.at<double>(y + v, x);
                        n += w[v + 2];
                    }
                next.at<double>(y, x) = s / n;
            }
        cur = next;
    }
    return cur;
}

//! A guide with real boundaries: random flat rectangles plus mild noise, colour.
Mat blockyGuide(Size sz, RNG& rng)
{
    Mat g(sz, CV_8UC3, Scalar(90, 120, 150));
    for (int i = 0; i < 6; i++)
    {
        Point p(rng.uniform(0, sz.width), rng.uniform(0, sz.height));
        Size s(rng.uniform(3, std::max(4, sz.width / 2)), rng.uniform(3, std::max(4, sz.height / 2)));
        rectangle(g, Rect(p, s), Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), FILLED);
    }
    Mat noise(sz, CV_8UC3);
    rng.fill(noise, RNG::UNIFORM, 0, 6);
    g += noise;
    return g;
}

// Tolerance 1e-3 absolute on costs in 0..255 (float passes, up to 2k = 20 of them).
TEST(BoundaryGuided, MatchesIteratedKernelReference)
{
    RNG rng(21);
    int withEdges = 0;
    for (Size sz : { Size(37, 23), Size(70, 50), Size(21, 21), Size(300, 41), Size(23, 160), Size(9, 9) })
        for (int w : { 1, 5, 9, 21 })
        {
            if (w > sz.width || w > sz.height)
                continue;
            auto bo = BoundaryGuidedAggregator::create(w);
            bo->setGuideImage(blockyGuide(sz, rng));
            Mat B;
            bo->getBoundaryMap(B);
            ASSERT_EQ(B.type(), CV_8UC1);
            ASSERT_EQ(B.size(), sz);
            withEdges += countNonZero(B) > 0;
            Mat cost(sz, CV_32F), agg, ref;
            rng.fill(cost, RNG::UNIFORM, 0.f, 255.f);
            bo->aggregate(cost, agg);
            boundaryGuidedRef(cost, B, (w - 1) / 4).convertTo(ref, CV_32F);
            ASSERT_EQ(agg.type(), CV_32FC1);
            EXPECT_LT(norm(agg, ref, NORM_INF), 1e-3) << sz << " w=" << w;
        }
    EXPECT_GT(withEdges, 10); // the reference really exercised wl / wr
}

// The band support the plane sweep gives BO: 2k rows, k = 5 smoothing passes at window 21
// (any band split gives the whole plane: AggregatorRegistry.AnyBandSplitGivesTheWholePlane).
TEST(BoundaryGuided, BandSupportRadius)
{
    auto bo = BoundaryGuidedAggregator::create(21);
    const cv::stereoview::detail::BandAggregation* band = cv::stereoview::detail::bandAggregation(bo.get());
    ASSERT_TRUE(band != nullptr);
    EXPECT_EQ(band->supportRadius(), 10);
}

//! 64x48 grey guide, 60 before the step (first bright row / column `step`), 180 from it on.
Mat stepGuide(bool vertical, int step, const Mat& noise = Mat())
{
    Mat guide(48, 64, CV_8U);
    for (int y = 0; y < guide.rows; y++)
        for (int x = 0; x < guide.cols; x++)
            guide.at<uchar>(y, x) = (uchar)(((vertical ? y : x) >= step ? 180 : 60) + (noise.empty() ? 0 : noise.at<uchar>(y, x)));
    return guide;
}

// A step in the guide gives a boundary line at the step and nothing in mild noise (0..3
// grey levels) around it.
TEST(BoundaryGuided, BoundaryMapOutlinesStepNotNoise)
{
    RNG rng(23);
    for (bool vertical : { false, true })
    {
        const int step = vertical ? 20 : 29;
        Mat noise(48, 64, CV_8U);
        rng.fill(noise, RNG::UNIFORM, 0, 4);
        auto bo = BoundaryGuidedAggregator::create();
        bo->setGuideImage(stepGuide(vertical, step, noise));
        Mat B;
        bo->getBoundaryMap(B);
        const int lines = vertical ? B.cols : B.rows;
        for (int i = 0; i < lines; i++)
        {
            const Mat line = vertical ? B.col(i) : B.row(i);
            int on = 0;
            for (int p = 0; p < (int)line.total(); p++)
                if (line.at<uchar>(p))
                {
                    on++;
                    EXPECT_TRUE(p == step - 1 || p == step) << "boundary off the step at " << p;
                }
            EXPECT_GE(on, 1) << "step not detected in line " << i;
        }
    }
}

// Across a straight boundary line the aggregation does not leak: only the boundary pixels
// themselves mix both sides. Without it (flat guide) the same cost is smeared across.
TEST(BoundaryGuided, StepEdgeBlocksAggregation)
{
    for (bool vertical : { false, true })
    {
        const int step = vertical ? 20 : 29;
        auto bo = BoundaryGuidedAggregator::create(21);
        bo->setGuideImage(stepGuide(vertical, step));
        Mat B;
        bo->getBoundaryMap(B);
        const Size sz = B.size();
        // One full line at step-1 or step (of two equal maxima the first is kept).
        int line = -1;
        for (int p : { step - 1, step })
            if (countNonZero(vertical ? B.row(p) : B.col(p)) == (vertical ? sz.width : sz.height))
                line = p;
        ASSERT_GE(line, 0) << (vertical ? "horizontal" : "vertical") << " step not detected";
        EXPECT_EQ(countNonZero(B), vertical ? sz.width : sz.height) << "boundaries off the step";

        Mat cost(sz, CV_32F), agg;
        for (int y = 0; y < sz.height; y++)
            for (int x = 0; x < sz.width; x++)
                cost.at<float>(y, x) = (vertical ? y : x) < line ? 0.f : 255.f;
        bo->aggregate(cost, agg);
        for (int y = 0; y < sz.height; y++)
            for (int x = 0; x < sz.width; x++)
            {
                if ((vertical ? y : x) != line)
                {
                    ASSERT_NEAR(agg.at<float>(y, x), cost.at<float>(y, x), 1e-3) << "leak at " << Point(x, y);
                }
            }

        bo->setGuideImage(Mat(sz, CV_8U, Scalar(100)));
        bo->getBoundaryMap(B);
        EXPECT_EQ(countNonZero(B), 0);
        bo->aggregate(cost, agg);
        EXPECT_GT(vertical ? agg.at<float>(line - 2, 10) : agg.at<float>(10, line - 2), 20.f);
    }
}

// Regression pin of the default threshold on Teddy (tuned by eye on this map: outlines, not
// texture). Measured: 6.47 % boundary pixels at 16 (11.3 % at 8, 3.9 % at 25).
TEST(BoundaryGuided, TeddyBoundaryDensity)
{
    SKIP_WITHOUT_MIDDLEBURY("teddy/im2.png");
    const Mat im = stereoview_io::readImage(stereoview_test::middleburyDir() + "/teddy/im2.png");
    ASSERT_FALSE(im.empty());
    auto bo = BoundaryGuidedAggregator::create();
    EXPECT_EQ(bo->getEdgeThreshold(), 16.0);
    bo->setGuideImage(im);
    Mat B;
    bo->getBoundaryMap(B);
    const double density = (double)countNonZero(B) / B.total();
    EXPECT_GT(density, 0.05);
    EXPECT_LT(density, 0.08);
}

TEST(BoundaryGuided, ThresholdAndSmoothingChangeTheMap)
{
    RNG rng(24);
    const Mat guide = blockyGuide(Size(80, 60), rng);
    auto bo = BoundaryGuidedAggregator::create(21, 0.0);
    bo->setGuideImage(guide);
    Mat b0, b1, b2;
    bo->getBoundaryMap(b0);
    bo->setEdgeThreshold(30.0); // recomputed from the stored guide
    bo->getBoundaryMap(b1);
    EXPECT_LT(countNonZero(b1), countNonZero(b0));
    bo->setEdgeThreshold(0.0);
    bo->setSmoothingIterations(0);
    bo->getBoundaryMap(b2);
    EXPECT_GT(countNonZero(b2), 0);
    EXPECT_GT(norm(b2, b0, NORM_L1), 0.0); // noise survives without the SNN passes
}

TEST(BoundaryGuided, SameGuideKeepsMapNewPixelsMakeNewOne)
{
    // setGuideImage() keeps the boundary map for the same pixels and makes a new one when the
    // pixels change, also in the same buffer.
    Mat guide(40, 60, CV_8UC3, Scalar(50, 50, 50));
    guide(Rect(0, 0, 30, 40)).setTo(Scalar(200, 200, 200));
    Ptr<BoundaryGuidedAggregator> agg = BoundaryGuidedAggregator::create();
    agg->setGuideImage(guide);
    Mat first, again, next;
    agg->getBoundaryMap(first);
    agg->setGuideImage(guide.clone());
    agg->getBoundaryMap(again);
    EXPECT_EQ(cv::norm(first, again, NORM_INF), 0.0);
    guide.setTo(Scalar(50, 50, 50)); // the next frame, in the same buffer: no edge
    guide(Rect(0, 0, 60, 10)).setTo(Scalar(200, 200, 200));
    agg->setGuideImage(guide);
    agg->getBoundaryMap(next);
    Ptr<BoundaryGuidedAggregator> ref = BoundaryGuidedAggregator::create();
    ref->setGuideImage(guide);
    Mat expected;
    ref->getBoundaryMap(expected);
    EXPECT_EQ(cv::norm(next, expected, NORM_INF), 0.0);
    EXPECT_GT(cv::norm(next, first, NORM_L1), 0.0);
}

TEST(BoundaryGuided, PersistsAndNames)
{
    auto bo = BoundaryGuidedAggregator::create();
    EXPECT_EQ(bo->getWindowSize(), 21);
    EXPECT_EQ(bo->getSmoothingIterations(), 4);

    bo->setWindowSize(13);
    bo->setEdgeThreshold(5.5);
    bo->setSmoothingIterations(2);
    auto back = stereoview_test::roundTrip(*bo);
    EXPECT_EQ(back->getWindowSize(), 13);
    EXPECT_EQ(back->getEdgeThreshold(), 5.5);
    EXPECT_EQ(back->getSmoothingIterations(), 2);
}

std::string errorOf(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        return e.err;
    }
    return "";
}

TEST(BoundaryGuided, RejectsBadParameters)
{
    for (int w : { 19, 23, 3, 4, 0, -5 })
        EXPECT_NE(errorOf([&] { BoundaryGuidedAggregator::create(w); }).find("windowSize"), std::string::npos) << w;
    auto bo = BoundaryGuidedAggregator::create();
    EXPECT_THROW(bo->setWindowSize(11), cv::Exception);
    EXPECT_EQ(bo->getWindowSize(), 21);
    EXPECT_NO_THROW(bo->setWindowSize(1));
    EXPECT_NO_THROW(bo->setWindowSize(21));
    for (double t : { -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
        EXPECT_NE(errorOf([&] { bo->setEdgeThreshold(t); }).find("edgeThreshold"), std::string::npos) << t;
    EXPECT_THROW(BoundaryGuidedAggregator::create(21, -2.0), cv::Exception);
    EXPECT_NE(errorOf([&] { bo->setSmoothingIterations(-1); }).find("smoothingIterations"), std::string::npos);
    EXPECT_THROW(BoundaryGuidedAggregator::create(21, 8.0, -1), cv::Exception);
    EXPECT_EQ(bo->getSmoothingIterations(), 4);

    // Not ready: no guide, then a guide of another size.
    Mat cost(30, 40, CV_32F, Scalar(1)), agg;
    EXPECT_NE(errorOf([&] { bo->aggregate(cost, agg); }).find("setGuideImage"), std::string::npos);
    bo->setGuideImage(Mat(31, 40, CV_8UC3, Scalar::all(7)));
    EXPECT_THROW(bo->aggregate(cost, agg), cv::Exception);
    EXPECT_THROW(bo->setGuideImage(Mat()), cv::Exception);
    EXPECT_THROW(bo->setGuideImage(Mat(30, 40, CV_16U, Scalar(0))), cv::Exception);
}

TEST(BoundaryGuided, EndToEndLayeredScene)
{
    const double bad = stereoview_test::layeredSceneBadRate(BoundaryGuidedAggregator::create());
    // Measured: 0.0078 (192x144 layeredScene, S = 32, median on); threshold = measured + 0.02.
    EXPECT_LT(bad, 0.03) << "bad-pixel rate " << bad;
    std::cout << "[ bo ] layeredScene bad-pixel rate (>1 px, visible pixels): " << bad << std::endl;
}

} // namespace
