// Matching cost: the TAD value (eq. 5-6) against hand-computed pixels and a plain reference.
#include "test_validation_common.hpp"

namespace {
using namespace cv;
using namespace cv::stereoview;

// Plain reference: linear interpolation at fractional positions, border replicated.
double sampleRef(const Mat& img, int y, double x, int c)
{
    const int W = img.cols, cn = img.channels();
    auto at = [&](int xi) { xi = std::min(std::max(xi, 0), W - 1); return (double)img.ptr<uchar>(y)[xi * cn + c]; };
    const double f = std::floor(x);
    const double a = at((int)f), b = at((int)f + 1);
    return a + (x - f) * (b - a);
}
double tadRef(const Mat& L, const Mat& R, int y, int x, int d, double s, int t)
{
    const int cn = L.channels();
    const double g3[3] = { 0.114, 0.587, 0.299 }; // B, G, R
    double sum = 0;
    for (int c = 0; c < cn; c++)
        sum += (cn == 1 ? 1.0 : g3[c]) * std::abs(sampleRef(L, y, x + s * d, c) - sampleRef(R, y, x - (1 - s) * d, c));
    return 255.0 / t * std::min(sum, (double)t);
}

TEST(MatchingCost, HandComputedPixels)
{
    // Colour: left (B,G,R) = (10, 100, 200) everywhere, right = (20, 90, 150) everywhere.
    Mat L(4, 8, CV_8UC3, Scalar(10, 100, 200)), R(4, 8, CV_8UC3, Scalar(20, 90, 150));
    Mat cost;
    auto tad = TruncatedAbsoluteDifference::create(32);
    tad->compute(L, R, 2, 0.0, cost);
    // g.|dI| = 0.114*10 + 0.587*10 + 0.299*50 = 21.96 < 32  ->  255/32 * 21.96
    EXPECT_NEAR(cost.at<float>(1, 3), 255.0 / 32 * 21.96, 1e-3);
    tad->setTruncation(16); // truncated: 255/16 * 16 = 255
    tad->compute(L, R, 2, 0.0, cost);
    EXPECT_NEAR(cost.at<float>(0, 0), 255.0, 1e-3);

    // Grey, fractional: s = 0.5, d = 3 -> left at x + 1.5, right at x - 1.5.
    Mat l = (Mat_<uchar>(1, 6) << 0, 10, 20, 30, 40, 50), r = (Mat_<uchar>(1, 6) << 5, 5, 5, 5, 5, 5);
    tad->setTruncation(255);
    tad->compute(l, r, 3, 0.5, cost);
    // x = 2: left sample at 3.5 -> 35; right sample at 0.5 -> 5; |35 - 5| = 30, scale 1.
    EXPECT_NEAR(cost.at<float>(0, 2), 30.0, 1e-4);
    // x = 5: left sample at 6.5 -> replicated border 50; |50 - 5| = 45.
    EXPECT_NEAR(cost.at<float>(0, 5), 45.0, 1e-4);
}

TEST(MatchingCost, MatchesReferenceForAllPositions)
{
    RNG rng(7);
    for (int cn : { 1, 3 })
    {
        Mat L(13, 71, CV_8UC(cn)), R(13, 71, CV_8UC(cn));
        rng.fill(L, RNG::UNIFORM, 0, 256);
        rng.fill(R, RNG::UNIFORM, 0, 256);
        auto tad = TruncatedAbsoluteDifference::create(32);
        for (double s : { 0.0, 0.25, 0.5, 0.7, 1.0 })
            for (int d : { 0, 1, 3, 10, 40, 70 })
                for (int t : { 1, 32, 255 })
                {
                    tad->setTruncation(t);
                    Mat cost;
                    tad->compute(L, R, d, s, cost);
                    ASSERT_EQ(cost.type(), CV_32FC1);
                    double maxErr = 0;
                    for (int y = 0; y < L.rows; y++)
                        for (int x = 0; x < L.cols; x++)
                            maxErr = std::max(maxErr, std::abs(cost.at<float>(y, x) - tadRef(L, R, y, x, d, s, t)));
                    // float interpolation and dot product on 0..255 values, scaled by up to 255
                    EXPECT_LT(maxErr, 2e-3 * 255.0 / t + 1e-3) << "cn=" << cn << " s=" << s << " d=" << d << " t=" << t;
                }
    }
}

TEST(MatchingCost, FloatInputEqualsByteInput)
{
    RNG rng(3);
    Mat L(20, 40, CV_8UC3), R(20, 40, CV_8UC3);
    rng.fill(L, RNG::UNIFORM, 0, 256);
    rng.fill(R, RNG::UNIFORM, 0, 256);
    Mat Lf, Rf, c8, c32;
    L.convertTo(Lf, CV_32F);
    R.convertTo(Rf, CV_32F);
    auto tad = TruncatedAbsoluteDifference::create(32);
    tad->compute(L, R, 5, 0.5, c8);
    tad->compute(Lf, Rf, 5, 0.5, c32);
    EXPECT_EQ(norm(c8, c32, NORM_INF), 0.0);
}

TEST(MatchingCost, PersistsTruncation)
{
    auto tad = TruncatedAbsoluteDifference::create(77);
    auto back = TruncatedAbsoluteDifference::create();
    stereoview_test::readBack(*tad, *back);
    EXPECT_EQ(back->getTruncation(), 77);
}

TEST(MatchingCost, RejectsBadParameters)
{
    Mat L(8, 8, CV_8UC1, Scalar(0)), R = L.clone();
    Mat cost;
    EXPECT_THROW(TruncatedAbsoluteDifference::create(0), cv::Exception);
    EXPECT_THROW(TruncatedAbsoluteDifference::create(256), cv::Exception);
    auto tad = TruncatedAbsoluteDifference::create();
    EXPECT_THROW(tad->compute(L, R, -1, 0.0, cost), cv::Exception);
    EXPECT_THROW(tad->compute(L, R, 8, 0.0, cost), cv::Exception);
    EXPECT_THROW(tad->compute(L, R, 1, 1.5, cost), cv::Exception);
    EXPECT_THROW(tad->compute(L, R, 1, std::nan(""), cost), cv::Exception);
    EXPECT_THROW(tad->compute(L, Mat(8, 9, CV_8UC1), 1, 0.0, cost), cv::Exception);
    EXPECT_THROW(tad->compute(L, Mat(8, 8, CV_8UC3), 1, 0.0, cost), cv::Exception);
    try
    {
        tad->setTruncation(300);
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("truncation"), std::string::npos);
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_MatchingCost, truncation)
{
    for (int t : { 0, -1, 256, 1000, std::numeric_limits<int>::min() })
    {
        EXPECT_CV_ERROR(TruncatedAbsoluteDifference::create(t), "truncation = ", "1..255");
        Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create();
        EXPECT_CV_ERROR(tad->setTruncation(t), "truncation = ", "1..255");
        EXPECT_EQ(tad->getTruncation(), 32); // unchanged after a rejected value
    }
    EXPECT_NO_THROW(TruncatedAbsoluteDifference::create(1));
    EXPECT_NO_THROW(TruncatedAbsoluteDifference::create(255));
}

TEST(Validation_MatchingCost, compute)
{
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create();
    Mat cost;
    checkPairRejected([&](const Mat& l, const Mat& r) { tad->compute(l, r, 1, 0.0, cost); }, "TAD compute");
    Mat l = randomImage(Size(32, 24), CV_8UC3, 1), r = randomImage(Size(32, 24), CV_8UC3, 2);
    checkPositionRejected([&](double s) { tad->compute(l, r, 1, s, cost); }, "TAD compute");
    for (int d : { -1, 32, 33, -1000 })
        EXPECT_CV_ERROR(tad->compute(l, r, d, 0.0, cost), "disparity = ", "0..width-1 = 31");
    EXPECT_NO_THROW(tad->compute(l, r, 31, 0.5, cost));
}

// Truncation 1 and 255 against the formula evaluated in double: |C - Cref| <= 1e-3 (0..255).
TEST(Extremes_Truncation, oneAnd255MatchTheFormula)
{
    const Size sz(40, 6);
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (int t : { 1, 255 })
            for (int d : { 0, 3, 39 })
            {
                SCOPED_TRACE(cv::format("%s t = %d d = %d", typeToString(type).c_str(), t, d));
                Mat l = randomImage(sz, type, 11), r = randomImage(sz, type, 12);
                // Equal pixels somewhere, to see the zero cost as well.
                l.row(2).copyTo(r.row(2));
                Mat cost;
                TruncatedAbsoluteDifference::create(t)->compute(l, r, d, 0.0, cost);
                ASSERT_EQ(cost.type(), CV_32FC1);
                const int cn = CV_MAT_CN(type);
                Mat lf, rf;
                l.convertTo(lf, CV_64F);
                r.convertTo(rf, CV_64F);
                const double g3[3] = { 0.114, 0.587, 0.299 }, g1[1] = { 1.0 };
                const double* g = cn == 1 ? g1 : g3;
                double maxErr = 0;
                for (int y = 0; y < sz.height; y++)
                    for (int x = 0; x < sz.width; x++)
                    {
                        const int xr = std::max(0, x - d);
                        double sum = 0;
                        for (int c = 0; c < cn; c++)
                            sum += g[c] * std::abs(lf.ptr<double>(y)[x * cn + c] - rf.ptr<double>(y)[xr * cn + c]);
                        const double ref = 255.0 / t * std::min(sum, (double)t);
                        maxErr = std::max(maxErr, std::abs(ref - cost.at<float>(y, x)));
                    }
                EXPECT_LE(maxErr, 1e-3);
                double mn, mx;
                minMaxLoc(cost, &mn, &mx);
                EXPECT_GE(mn, 0.0);
                EXPECT_LE(mx, 255.0);
            }
}

} // namespace
} // namespace stereoview_test
