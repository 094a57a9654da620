// Square window: the box filter against a plain clipped, renormalised reference.
#include "test_common.hpp"

namespace {
using namespace cv;
using namespace cv::stereoview;

Mat boxRef(const Mat& c, int R)
{
    Mat out(c.size(), CV_64F);
    for (int y = 0; y < c.rows; y++)
        for (int x = 0; x < c.cols; x++)
        {
            double s = 0;
            int n = 0;
            for (int v = std::max(0, y - R); v <= std::min(c.rows - 1, y + R); v++)
                for (int u = std::max(0, x - R); u <= std::min(c.cols - 1, x + R); u++, n++)
                    s += c.at<float>(v, u);
            out.at<double>(y, x) = s / n; // renormalised over the part inside the image
        }
    return out;
}

TEST(SquareWindow, MatchesClippedBoxReference)
{
    RNG rng(1);
    for (Size sz : { Size(37, 23), Size(70, 50), Size(11, 11), Size(300, 41) })
        for (int w : { 1, 3, 11, 21, 33 })
        {
            if (w > sz.width || w > sz.height)
                continue;
            Mat cost(sz, CV_32F);
            rng.fill(cost, RNG::UNIFORM, 0.f, 255.f);
            Mat agg, ref64, ref;
            SquareWindowAggregator::create(w)->aggregate(cost, agg);
            boxRef(cost, w / 2).convertTo(ref, CV_32F);
            EXPECT_LT(norm(agg, ref, NORM_INF), 2e-3) << sz << " w=" << w;
        }
}

TEST(SquareWindow, LongRowsDoNotDrift)
{
    RNG rng(2);
    for (Size sz : { Size(4096, 8), Size(8, 4096) })
    {
        Mat cost(sz, CV_32F);
        rng.fill(cost, RNG::UNIFORM, 0.f, 255.f);
        Mat agg, ref;
        SquareWindowAggregator::create(7)->aggregate(cost, agg);
        boxRef(cost, 3).convertTo(ref, CV_32F);
        EXPECT_LT(norm(agg, ref, NORM_INF), 2e-3) << sz;
    }
}

TEST(SquareWindow, ConstantStaysConstantAndPersists)
{
    Mat cost(30, 40, CV_32F, Scalar(123.f)), agg;
    auto sq = SquareWindowAggregator::create(11);
    sq->aggregate(cost, agg);
    EXPECT_LT(norm(agg, cost, NORM_INF), 1e-3);
    EXPECT_EQ(sq->getShortName(), "sq");
    EXPECT_FALSE(sq->usesGuideImage());

    sq->setWindowSize(15);
    auto back = stereoview_test::roundTrip(*sq);
    EXPECT_EQ(back->getWindowSize(), 15);
}

TEST(SquareWindow, RejectsBadWindows)
{
    EXPECT_THROW(SquareWindowAggregator::create(0), cv::Exception);
    EXPECT_THROW(SquareWindowAggregator::create(4), cv::Exception);
    EXPECT_THROW(SquareWindowAggregator::create(-3), cv::Exception);
    Mat cost(8, 8, CV_32F, Scalar(0)), agg;
    EXPECT_THROW(SquareWindowAggregator::create(11)->aggregate(cost, agg), cv::Exception); // larger than the image
    EXPECT_THROW(SquareWindowAggregator::create(3)->aggregate(Mat(8, 8, CV_8U), agg), cv::Exception);
}

} // namespace
