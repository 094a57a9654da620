// Inverse warping (paper 3.4.2) and photometric hole detection (eq. 21).
#include "test_common.hpp"

#include <iostream>

using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

TEST(InverseWarping, EndpointsGiveTheInputsBack)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Ptr<InverseWarper> iw = InverseWarper::create();
    Mat view, holes, Ds;
    iw->warp(I0, I1, D0, 0.0, view, holes, Ds);
    ASSERT_EQ(view.type(), I0.type());
    EXPECT_EQ(countNonZero(stereoview_test::maxAbsDiffPerPixel(view, I0)), 0);
    EXPECT_EQ(countNonZero(Ds != D0), 0);
    iw->warp(I0, I1, D1, 1.0, view, holes, Ds);
    EXPECT_EQ(countNonZero(stereoview_test::maxAbsDiffPerPixel(view, I1)), 0);
    // Also for float images, with any disparity map
    Mat I0f, I1f;
    I0.convertTo(I0f, CV_32F, 0.73);
    I1.convertTo(I1f, CV_32F, 0.91);
    Mat anyD(I0.size(), CV_32F);
    randu(anyD, 0, 30);
    iw->warp(I0f, I1f, anyD, 0.0, view, holes);
    EXPECT_EQ(norm(view, I0f, NORM_INF), 0.0);
    iw->warp(I0f, I1f, anyD, 1.0, view, holes);
    EXPECT_EQ(norm(view, I1f, NORM_INF), 0.0);
}

// With the true view disparity, fronto-parallel integer shifts: the blend is the true view on
// every pixel seen by both cameras; the photometric test flags (most of) the others.
TEST(InverseWarping, TrueViewDisparityGivesTrueViewAndOcclusions)
{
    const Scene sc = stereoview_test::frontoParallelScene();
    Mat I0, D0, I1, D1, It, Dt;
    sc.renderEnds(I0, D0, I1, D1);
    sc.render(0.5, It, Dt);
    Mat view, holes, Ds;
    InverseWarper::create(20.0)->warp(I0, I1, Dt, 0.5, view, holes, Ds);
    const Mat both = sc.visibleInBoth(0.5);
    const Mat occluded = both == 0;
    const Mat err = stereoview_test::maxAbsDiffPerPixel(view, It);
    EXPECT_EQ(countNonZero(err & both), 0); // exact where both cameras see the point
    const double equalFraction = 1.0 - (double)countNonZero(err) / err.total();
    const int nOcc = countNonZero(occluded), nHoles = countNonZero(holes);
    const int hit = countNonZero(holes & occluded);
    const double recall = (double)hit / nOcc, precision = (double)hit / nHoles;
    std::cout << "[ measured ] equal " << equalFraction << " occluded " << nOcc << " holes " << nHoles
              << " recall " << recall << " precision " << precision << std::endl;
    // measured: equal 0.932 (= the non-occluded fraction), recall 0.865 (the misses are occluded
    // pixels whose two samples happen to agree within l), precision 1.0
    EXPECT_GT(equalFraction, 0.92);
    EXPECT_GT(recall, 0.8);
    EXPECT_EQ(precision, 1.0);

    // l = 0 flags every inconsistency, a huge l none (except invalid disparities)
    Mat h0, hInf;
    InverseWarper::create(0.0)->warp(I0, I1, Dt, 0.5, view, h0);
    EXPECT_GE(countNonZero(h0), nHoles);
    EXPECT_EQ(countNonZero(h0 & both), 0);
    Mat Dti = Dt.clone();
    Dti(Rect(5, 5, 4, 4)).setTo(INVALID_DISPARITY);
    InverseWarper::create(1e9)->warp(I0, I1, Dti, 0.5, view, hInf, Ds);
    // a huge l leaves the invalid disparities and the samples outside an image
    int outside = 0;
    for (int y = 0; y < Dti.rows; y++)
        for (int x = 0; x < Dti.cols; x++)
        {
            const float d = Dti.at<float>(y, x);
            outside += d >= 0 && (x + 0.5 * d > Dti.cols - 1 || x - 0.5 * d < 0);
        }
    EXPECT_GT(outside, 0);
    EXPECT_EQ(countNonZero(hInf), 16 + outside);
    EXPECT_EQ(countNonZero(hInf(Rect(5, 5, 4, 4))), 16);
    EXPECT_EQ(Ds.at<float>(6, 6), INVALID_DISPARITY);
}

// Slanted background, fractional sample positions: the inputs sample the texture at other
// positions than the truth (and the texture is noisy between lattice points), so linear
// resampling is close, not exact. Measured on layeredScene (192x144):
//   s = 0.5: NRMSE(both) 0.28, |err| <= 4 on 60 %, false holes 0.24 %, recall 0.80
//   s = 0.3: NRMSE(both) 0.19, |err| <= 4 on 84 %, false holes 1.96 %, recall 0.79
TEST(InverseWarping, SlantedSceneLinearResampling)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1, It, Dt;
    sc.renderEnds(I0, D0, I1, D1);
    for (double s : { 0.5, 0.3 })
    {
        SCOPED_TRACE(cv::format("s = %g", s));
        sc.render(s, It, Dt);
        Mat view, holes;
        InverseWarper::create()->warp(I0, I1, Dt, s, view, holes);
        const Mat both = sc.visibleInBoth(s);
        const Mat err = stereoview_test::maxAbsDiffPerPixel(view, It);
        const double nrmse = computeNRMSE(view, It, both);
        const double within4 = (double)countNonZero((err <= 4) & both) / countNonZero(both);
        const double falseHoles = (double)countNonZero(holes & both) / countNonZero(both);
        const Mat occluded = both == 0;
        const double recall = (double)countNonZero(holes & occluded) / countNonZero(occluded);
        std::cout << "[ measured ] s " << s << " NRMSE(both) " << nrmse << " within4 " << within4
                  << " false holes " << falseHoles << " recall " << recall << std::endl;
        EXPECT_LT(nrmse, 0.5);
        EXPECT_GT(within4, 0.5);
        EXPECT_LT(falseHoles, 0.03);
        EXPECT_GT(recall, 0.7);
    }
}

// The SIMD body and the scalar tail compute the same thing: widths that are not multiples of
// the vector length, colour and grey, give the same pixels as a reference loop.
TEST(InverseWarping, MatchesScalarReference)
{
    RNG rng(7);
    for (int cn : { 1, 3 })
        for (int W : { 1, 5, 17, 67 })
        {
            SCOPED_TRACE(cv::format("cn = %d, W = %d", cn, W));
            Mat I0(3, W, CV_32FC(cn)), I1(3, W, CV_32FC(cn)), D(3, W, CV_32F);
            rng.fill(I0, RNG::UNIFORM, 0, 255);
            rng.fill(I1, RNG::UNIFORM, 0, 255);
            rng.fill(D, RNG::UNIFORM, 0, std::max(1, W - 1));
            D.at<float>(1, 0) = INVALID_DISPARITY;
            const double s = 0.37, l = 20;
            Mat view, holes;
            InverseWarper::create(l)->warp(I0, I1, D, s, view, holes);
            const float g3[3] = { 0.114f, 0.587f, 0.299f }, g1[1] = { 1.f };
            const float* g = cn == 1 ? g1 : g3;
            auto sample = [&](const Mat& I, int y, double p, int c) {
                const int i = (int)std::floor(p);
                const double f = p - i;
                const int a = std::min(std::max(i, 0), W - 1), b = std::min(std::max(i + 1, 0), W - 1);
                const float* row = I.ptr<float>(y);
                return row[a * cn + c] + f * (row[b * cn + c] - row[a * cn + c]);
            };
            for (int y = 0; y < 3; y++)
                for (int x = 0; x < W; x++)
                {
                    const float d = D.at<float>(y, x);
                    double diff = 0;
                    for (int c = 0; c < cn; c++)
                    {
                        const double v0 = d >= 0 ? sample(I0, y, x + s * d, c) : 0, v1 = d >= 0 ? sample(I1, y, x - (1 - s) * d, c) : 0;
                        const double expect = d >= 0 ? (1 - s) * v0 + s * v1 : 0.0;
                        EXPECT_NEAR(view.ptr<float>(y)[x * cn + c], expect, 1e-3) << x << "," << y;
                        diff += g[c] * std::abs(v0 - v1);
                    }
                    const bool outside = d >= 0 && (x + s * d > W - 1 || x - (1 - s) * d < 0);
                    if (d < 0 || outside)
                    {
                        EXPECT_EQ(holes.at<uchar>(y, x), 255) << x << "," << y;
                    }
                    else if (std::abs(diff - l) > 1e-3)
                    {
                        EXPECT_EQ(holes.at<uchar>(y, x), diff > l ? 255 : 0) << x << "," << y << " diff " << diff;
                    }
                }
        }
}

TEST(InverseWarping, GreyAndFixedPointDisparity)
{
    const Scene sc = stereoview_test::frontoParallelScene(1);
    Mat I0, D0, I1, D1, It, Dt;
    sc.renderEnds(I0, D0, I1, D1);
    sc.render(0.5, It, Dt);
    Mat D16;
    Dt.convertTo(D16, CV_16S, 16);
    Mat v32, h32, v16, h16, d16;
    InverseWarper::create()->warp(I0, I1, Dt, 0.5, v32, h32);
    InverseWarper::create()->warp(I0, I1, D16, 0.5, v16, h16, d16);
    ASSERT_EQ(v16.type(), CV_8UC1);
    EXPECT_EQ(norm(v32, v16, NORM_INF), 0.0);
    EXPECT_EQ(norm(h32, h16, NORM_INF), 0.0);
    EXPECT_EQ(norm(d16, Dt, NORM_INF), 0.0);
}

TEST(InverseWarping, RejectsBadInputs)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(64, 32));
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Ptr<InverseWarper> iw = InverseWarper::create();
    Mat v, h;
    EXPECT_THROW(iw->warp(I0, Mat(), D0, 0.5, v, h), cv::Exception);
    EXPECT_THROW(iw->warp(I0, I1, D0, 1.01, v, h), cv::Exception);
    EXPECT_THROW(iw->warp(I0, I1, D0, std::nan(""), v, h), cv::Exception);
    EXPECT_THROW(iw->warp(I0, I1, D0.t(), 0.5, v, h), cv::Exception);
    Mat bad = D0.clone();
    bad.at<float>(0, 0) = std::numeric_limits<float>::infinity();
    EXPECT_THROW(iw->warp(I0, I1, bad, 0.5, v, h), cv::Exception);
    bad.at<float>(0, 0) = -0.5f;
    EXPECT_THROW(iw->warp(I0, I1, bad, 0.5, v, h), cv::Exception);
    bad.at<float>(0, 0) = 100.f;
    EXPECT_THROW(iw->warp(I0, I1, bad, 0.5, v, h), cv::Exception);
    EXPECT_THROW(InverseWarper::create(-1.0), cv::Exception);
    EXPECT_THROW(iw->setColorThreshold(std::nan("")), cv::Exception);
    try
    {
        iw->setColorThreshold(-3);
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("colorThreshold"), std::string::npos) << e.what();
    }
    EXPECT_EQ(iw->getColorThreshold(), 20.0);
}

TEST(InverseWarping, WriteReadRoundTrip)
{
    Ptr<InverseWarper> iw = InverseWarper::create(12.5);
    EXPECT_EQ(iw->getDefaultName(), "StereoView.InverseWarper");
    Ptr<InverseWarper> back = InverseWarper::create();
    stereoview_test::readBack(*iw, *back);
    EXPECT_EQ(back->getColorThreshold(), 12.5);
}
