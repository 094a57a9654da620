// Shiftable windows (paper 3.3.2): box + separable min filter against a plain reference.
#include "test_common.hpp"
#include "aggregation.hpp" // detail::bandAggregation, minRow: drive the internals directly

namespace {
using namespace cv;
using namespace cv::stereoview;

//! Clipped, renormalised box average of radius R, then the min over the in-image part of
//! the (2t+1)^2 square of shifts (= separable min, eqs. 9-10), all in double.
Mat shiftableRef(const Mat& c, int R, int t)
{
    const int H = c.rows, W = c.cols;
    Mat box(c.size(), CV_64F), out(c.size(), CV_64F);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
        {
            double s = 0;
            int n = 0;
            for (int v = std::max(0, y - R); v <= std::min(H - 1, y + R); v++)
                for (int u = std::max(0, x - R); u <= std::min(W - 1, x + R); u++, n++)
                    s += c.at<float>(v, u);
            box.at<double>(y, x) = s / n;
        }
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
        {
            double m = DBL_MAX;
            for (int v = std::max(0, y - t); v <= std::min(H - 1, y + t); v++)
                for (int u = std::max(0, x - t); u <= std::min(W - 1, x + t); u++)
                    m = std::min(m, box.at<double>(v, u));
            out.at<double>(y, x) = m;
        }
    return out;
}

// Tolerance 2e-3 absolute on costs in 0..255 (float box sums, as for SQ).
TEST(ShiftableWindow, MatchesBoxMinReference)
{
    RNG rng(11);
    for (Size sz : { Size(37, 23), Size(70, 50), Size(11, 11), Size(300, 41), Size(23, 160) })
        for (int w : { 1, 3, 11, 21 })
            for (int t : { 0, 1, 5, 9, 40 })
            {
                if (w > sz.width || w > sz.height)
                    continue;
                Mat cost(sz, CV_32F);
                rng.fill(cost, RNG::UNIFORM, 0.f, 255.f);
                Mat agg, ref;
                ShiftableWindowAggregator::create(w, t)->aggregate(cost, agg);
                shiftableRef(cost, w / 2, t).convertTo(ref, CV_32F);
                ASSERT_EQ(agg.type(), CV_32FC1);
                EXPECT_LT(norm(agg, ref, NORM_INF), 2e-3) << sz << " w=" << w << " t=" << t;
            }
}

TEST(ShiftableWindow, MinRowMatchesClippedMin)
{
    RNG rng(12);
    for (int W : { 1, 2, 5, 8, 17, 64, 101 })
        for (int R : { 0, 1, 3, 5, 8, 30, 200 })
        {
            std::vector<float> in(W), out(W);
            for (float& v : in)
                v = rng.uniform(0.f, 255.f);
            cv::stereoview::detail::minRow(in.data(), out.data(), W, R);
            for (int x = 0; x < W; x++)
            {
                float m = FLT_MAX;
                for (int u = std::max(0, x - R); u <= std::min(W - 1, x + R); u++)
                    m = std::min(m, in[u]);
                ASSERT_EQ(out[x], m) << "W=" << W << " R=" << R << " x=" << x;
            }
        }
}

// The band support the plane sweep gives SH: window radius + shift radius
// (any band split gives the whole plane: AggregatorRegistry.AnyBandSplitGivesTheWholePlane).
TEST(ShiftableWindow, BandSupportRadius)
{
    auto sh = ShiftableWindowAggregator::create(11, 5);
    const cv::stereoview::detail::BandAggregation* band = cv::stereoview::detail::bandAggregation(sh.get());
    ASSERT_TRUE(band != nullptr);
    EXPECT_EQ(band->supportRadius(), 10);
}

TEST(ShiftableWindow, PersistsAndNames)
{
    auto sh = ShiftableWindowAggregator::create();
    EXPECT_EQ(sh->getWindowSize(), 11);
    EXPECT_EQ(sh->getShiftRadius(), 5);

    sh->setWindowSize(7);
    sh->setShiftRadius(3);
    auto back = stereoview_test::roundTrip(*sh);
    EXPECT_EQ(back->getWindowSize(), 7);
    EXPECT_EQ(back->getShiftRadius(), 3);
    // A node of another aggregator is refused.
}

TEST(ShiftableWindow, RejectsBadParameters)
{
    EXPECT_THROW(ShiftableWindowAggregator::create(11, -1), cv::Exception);
    EXPECT_THROW(ShiftableWindowAggregator::create(4, 5), cv::Exception);
    EXPECT_THROW(ShiftableWindowAggregator::create(0, 5), cv::Exception);
    auto sh = ShiftableWindowAggregator::create();
    EXPECT_THROW(sh->setShiftRadius(-2), cv::Exception);
    EXPECT_EQ(sh->getShiftRadius(), 5); // unchanged, not clamped
    try
    {
        sh->setShiftRadius(-2);
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("shiftRadius"), std::string::npos) << e.err;
    }
    Mat agg;
    EXPECT_THROW(sh->aggregate(Mat(8, 8, CV_32F, Scalar(0)), agg), cv::Exception); // window > image
    EXPECT_THROW(sh->aggregate(Mat(20, 20, CV_8U, Scalar(0)), agg), cv::Exception); // not CV_32F
}

TEST(ShiftableWindow, EndToEndLayeredScene)
{
    const double bad = stereoview_test::layeredSceneBadRate(ShiftableWindowAggregator::create());
    // Measured: 0.0289 (192x144 layeredScene, S = 32, median on); threshold = measured + 0.02.
    EXPECT_LT(bad, 0.05) << "bad-pixel rate " << bad;
    std::cout << "[ sh ] layeredScene bad-pixel rate (>1 px, visible pixels): " << bad << std::endl;
}

} // namespace
