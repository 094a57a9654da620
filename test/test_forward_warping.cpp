// Forward warping (paper 3.4.1): identities at s = 0 / 1, the true centre view, disocclusions.
#include "test_common.hpp"

using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

namespace {

int countDiff(const Mat& a, const Mat& b, const Mat& mask = Mat())
{
    Mat d;
    compare(a, b, d, CMP_NE);
    if (d.channels() > 1)
    {
        d = d.reshape(1, d.rows * d.cols);
        reduce(d, d, 1, REDUCE_MAX);
        d = d.reshape(1, a.rows);
    }
    if (!mask.empty())
        d &= mask;
    return countNonZero(d);
}

} // namespace

TEST(ForwardWarping, LeftViewAtZeroIsIdentity)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Ptr<ForwardWarper> fw = ForwardWarper::create(ForwardWarper::FROM_LEFT);
    Mat view, holes, Ds;
    fw->warp(I0, I1, D0, 0.0, view, holes, Ds);
    ASSERT_EQ(view.type(), I0.type());
    ASSERT_EQ(holes.type(), CV_8UC1);
    ASSERT_EQ(Ds.type(), CV_32FC1);
    EXPECT_EQ(countDiff(view, I0), 0);
    EXPECT_EQ(countNonZero(holes), 0);
    EXPECT_EQ(countDiff(Ds, D0), 0);

    // Invalid disparities do not splat: they are the holes at s = 0.
    Mat D0i = D0.clone();
    D0i(Rect(10, 20, 7, 3)).setTo(INVALID_DISPARITY);
    fw->warp(I0, I1, D0i, 0.0, view, holes, Ds);
    EXPECT_EQ(countNonZero(holes), 21);
    EXPECT_EQ(countNonZero(holes(Rect(10, 20, 7, 3))), 21);
    EXPECT_EQ(countDiff(view, I0, holes == 0), 0);
    EXPECT_EQ(Ds.at<float>(21, 12), INVALID_DISPARITY);
}

TEST(ForwardWarping, RightViewAtOneIsIdentity)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Ptr<ForwardWarper> fw = ForwardWarper::create(ForwardWarper::FROM_RIGHT);
    Mat view, holes, Ds;
    fw->warp(I0, I1, D1, 1.0, view, holes, Ds);
    EXPECT_EQ(countDiff(view, I1), 0);
    EXPECT_EQ(countNonZero(holes), 0);
    EXPECT_EQ(countDiff(Ds, D1), 0);
}

// Fronto-parallel, integer s*d: the splat reproduces the true view exactly where it lands, and
// its holes are exactly the view pixels the source camera does not see.
TEST(ForwardWarping, FrontoParallelCentreViewAndDisocclusionsAreExact)
{
    struct Case { double s, bg, fg; };
    for (const Case c : { Case{ 0.5, 6, 20 }, Case{ 0.25, 8, 20 }, Case{ 0.75, 8, 24 } })
    {
        SCOPED_TRACE(cv::format("s = %g, bg = %g, fg = %g", c.s, c.bg, c.fg));
        const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), c.bg, c.fg);
        Mat I0, D0, I1, D1, It, Dt;
        sc.renderEnds(I0, D0, I1, D1);
        sc.render(c.s, It, Dt);
        for (int src = 0; src < 2; src++)
        {
            SCOPED_TRACE(src == 0 ? "FROM_LEFT" : "FROM_RIGHT");
            Ptr<ForwardWarper> fw = ForwardWarper::create(src);
            Mat view, holes, Ds;
            fw->warp(I0, I1, src == 0 ? D0 : D1, c.s, view, holes, Ds);
            const Mat landed = holes == 0;
            EXPECT_EQ(countDiff(view, It, landed), 0);
            EXPECT_EQ(countDiff(Ds, Dt, landed), 0);
            // Disoccluded = not visible from the source camera.
            const Mat truthHoles = sc.visibleFromInput(c.s, src == 0) == 0;
            EXPECT_EQ(countDiff(holes, truthHoles), 0);
            EXPECT_GT(countNonZero(holes), 0);
            // Holes carry no disparity.
            EXPECT_EQ(countDiff(Ds == INVALID_DISPARITY, holes), 0);
        }
    }
}

// Slanted background: rounding s*d moves a sample by up to half a pixel, and cracks open where
// round(s*d) steps. Non-hole pixels still match the true view up to that sub-pixel shift.
TEST(ForwardWarping, SlantedSceneMatchesTruthOnNonHoles)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1, It, Dt;
    sc.renderEnds(I0, D0, I1, D1);
    sc.render(0.5, It, Dt);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(I0, I1, D0, 0.5, view, holes, Ds);
    const Mat landed = holes == 0;
    // Projected disparity: the true one up to the 1 px rounding of the position (slope 6/192).
    Mat dd;
    absdiff(Ds, Dt, dd);
    double maxDd = 0;
    minMaxLoc(dd, nullptr, &maxDd, nullptr, nullptr, landed);
    EXPECT_LE(maxDd, 0.1);
    // Colour: measured mean |error| 7.5 grey levels on landed pixels (noisy texture x up to
    // half-pixel shifts).
    Mat e;
    absdiff(view, It, e);
    const double meanErr = mean(e, landed)[0];
    EXPECT_LT(meanErr, 10.0);
    // Disocclusions are holes: no landing in invisible areas but at the sub-pixel box edges,
    // where the rounded-position truth and the splat can disagree by one pixel (measured: 58,
    // one per row of the right box's trailing edge).
    const Mat invisible = sc.visibleFromInput(0.5, true) == 0;
    EXPECT_LE(countNonZero(invisible & landed), 65 + 58);
    // And the holes are few: disocclusions plus rounding cracks.
    EXPECT_LT(countNonZero(holes), countNonZero(invisible) + sc.size.height * 8);
}

TEST(ForwardWarping, LargerDisparityWins)
{
    // One row: x0 = 6 with d = 4 and x0 = 4 with d = 0 both land on xs = 4 at s = 0.5.
    Mat I0 = (Mat_<uchar>(1, 8) << 10, 20, 30, 40, 50, 60, 70, 80);
    Mat D0 = (Mat_<float>(1, 8) << 0, 0, 0, 0, 0, 0, 4, 0);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(I0, I0, D0, 0.5, view, holes, Ds);
    EXPECT_EQ(view.at<uchar>(0, 4), 70);
    EXPECT_EQ(Ds.at<float>(0, 4), 4.f);
    EXPECT_EQ(holes.at<uchar>(0, 6), 255); // nothing lands where x0 = 6 was
    EXPECT_EQ(Ds.at<float>(0, 6), INVALID_DISPARITY);
    EXPECT_EQ(view.at<uchar>(0, 6), 0);
    // Same with the order reversed in the row (the z-buffer, not the scan order, decides)
    Mat D0b = (Mat_<float>(1, 8) << 0, 0, 0, 0, 0, 0, 0, 0);
    D0b.at<float>(0, 2) = 0; // x0 = 2, d = 0 -> 2
    D0b.at<float>(0, 3) = 2; // x0 = 3, d = 2 -> round(1) = 1 -> 2: larger wins
    ForwardWarper::create()->warp(I0, I0, D0b, 0.5, view, holes, Ds);
    EXPECT_EQ(view.at<uchar>(0, 2), 40);
    EXPECT_EQ(holes.at<uchar>(0, 3), 255);
    // Rounding: x0 = 5 with d = 3 moves by round(1.5) = floor(2.0) = 2 and beats x0 = 3 (d = 0)
    Mat D0c = (Mat_<float>(1, 8) << 0, 0, 0, 0, 0, 3, 0, 0);
    ForwardWarper::create()->warp(I0, I0, D0c, 0.5, view, holes, Ds);
    EXPECT_EQ(view.at<uchar>(0, 3), 60);
}

TEST(ForwardWarping, GreyFloatAndFixedPointInputs)
{
    const Scene sc = stereoview_test::frontoParallelScene(1);
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Mat v8, h8, d8;
    ForwardWarper::create()->warp(I0, I1, D0, 0.5, v8, h8, d8);
    ASSERT_EQ(v8.type(), CV_8UC1);
    // CV_32F images give the same pixels
    Mat I0f, I1f, vf, hf, df;
    I0.convertTo(I0f, CV_32F);
    I1.convertTo(I1f, CV_32F);
    ForwardWarper::create()->warp(I0f, I1f, D0, 0.5, vf, hf, df);
    ASSERT_EQ(vf.type(), CV_32FC1);
    Mat v8f;
    v8.convertTo(v8f, CV_32F);
    EXPECT_EQ(countDiff(vf, v8f), 0);
    EXPECT_EQ(countDiff(hf, h8), 0);
    // CV_16S x16 (StereoBM/SGBM): same as pixels; negative = invalid
    Mat D16;
    D0.convertTo(D16, CV_16S, 16);
    D16(Rect(0, 0, 5, 5)).setTo(-16);
    Mat v16, h16, d16;
    ForwardWarper::create()->warp(I0, I1, D16, 0.5, v16, h16, d16);
    Mat D0i = D0.clone();
    D0i(Rect(0, 0, 5, 5)).setTo(INVALID_DISPARITY);
    Mat vi, hi, di;
    ForwardWarper::create()->warp(I0, I1, D0i, 0.5, vi, hi, di);
    EXPECT_EQ(countDiff(v16, vi), 0);
    EXPECT_EQ(countDiff(h16, hi), 0);
    EXPECT_EQ(countDiff(d16, di), 0);
    // viewDisparity is optional
    Mat v, h;
    ForwardWarper::create()->warp(I0, I1, D0, 0.5, v, h);
    EXPECT_EQ(countDiff(v, v8), 0);
}

TEST(ForwardWarping, RejectsBadInputs)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(64, 32));
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Ptr<ForwardWarper> fw = ForwardWarper::create();
    Mat v, h, d;
    EXPECT_THROW(fw->warp(Mat(), I1, D0, 0.5, v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1(Rect(0, 0, 32, 32)), D0, 0.5, v, h, d), cv::Exception);
    Mat grey;
    cvtColor(I1, grey, COLOR_BGR2GRAY);
    EXPECT_THROW(fw->warp(I0, grey, D0, 0.5, v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1, D0, -0.1, v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1, D0, 1.5, v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1, D0, std::nan(""), v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1, Mat(), 0.5, v, h, d), cv::Exception);
    EXPECT_THROW(fw->warp(I0, I1, D0(Rect(0, 0, 32, 32)), 0.5, v, h, d), cv::Exception);
    Mat D8;
    D0.convertTo(D8, CV_8U);
    EXPECT_THROW(fw->warp(I0, I1, D8, 0.5, v, h, d), cv::Exception);
    Mat bad = D0.clone();
    bad.at<float>(3, 3) = std::nanf("");
    EXPECT_THROW(fw->warp(I0, I1, bad, 0.5, v, h, d), cv::Exception);
    bad = D0.clone();
    bad.at<float>(3, 3) = -2.f;
    EXPECT_THROW(fw->warp(I0, I1, bad, 0.5, v, h, d), cv::Exception);
    bad = D0.clone();
    bad.at<float>(3, 3) = 64.f; // beyond the width
    EXPECT_THROW(fw->warp(I0, I1, bad, 0.5, v, h, d), cv::Exception);
    Mat I16;
    I0.convertTo(I16, CV_16U);
    EXPECT_THROW(fw->warp(I16, I16, D0, 0.5, v, h, d), cv::Exception);
    EXPECT_THROW(ForwardWarper::create(2), cv::Exception);
    EXPECT_THROW(fw->setSource(-1), cv::Exception);
    try
    {
        fw->warp(I0, I1, D0, 2.0, v, h, d);
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("s = 2"), std::string::npos) << e.what();
    }
}

TEST(ForwardWarping, WriteReadRoundTrip)
{
    Ptr<ForwardWarper> fw = ForwardWarper::create(ForwardWarper::FROM_RIGHT);
    EXPECT_EQ(fw->getDefaultName(), "StereoView.ForwardWarper");
    Ptr<ForwardWarper> back = ForwardWarper::create(ForwardWarper::FROM_LEFT);
    stereoview_test::readBack(*fw, *back);
    EXPECT_EQ(back->getSource(), (int)ForwardWarper::FROM_RIGHT);
}
