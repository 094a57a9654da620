// Unified hole handling (paper 3.4.3) on both warping paths.
#include "test_validation_common.hpp"

#include <opencv2/calib3d.hpp>
#include <iostream>
#include <type_traits>

using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

namespace {


//! The large test scene: background d = 8, box d = 24, 320x160; at s = 0.5 all shifts are integers.
Scene bigScene(int channels = 3) { return stereoview_test::frontoParallelScene(channels, Size(320, 160), 8, 24); }

/** The pixels of `cols` on the rows where the hole mask equals the truly occluded pixels there
(the photometric test missed none of them, so each occlusion is one run). */
Mat completeRows(const Mat& holes, const Mat& occluded, Range cols)
{
    Mat out(holes.size(), CV_8U, Scalar(0));
    for (int y = 0; y < holes.rows; y++)
        if (countNonZero(holes.row(y).colRange(cols) != occluded.row(y).colRange(cols)) == 0)
            out.row(y).colRange(cols).setTo(255);
    return out;
}

struct Rendered
{
    Mat I0, D0, I1, D1, It, Dt;
    Rendered(const Scene& sc, double s)
    {
        sc.renderEnds(I0, D0, I1, D1);
        sc.render(s, It, Dt);
    }
};

} // namespace

// Inverse path with the true Ds: holes in the left band (right sample outside the image), the
// right band, occlusions on both sides of the box (left image on its left, right image on its
// right), plus punched holes in flat areas (no depth gap: colour-match branch). Each has an
// exact answer with integer shifts. Where the photometric test misses an occluded pixel (its
// two samples agree within l) the occlusion is split into runs bordered by that pixel, the
// gap test sees no gap and the colour match guesses on this noise texture: those rows are
// only counted, not required exact.
TEST(HoleHandling, InversePathEveryBranchIsExact)
{
    const Scene sc = bigScene();
    const double s = 0.5;
    Rendered r(sc, s);
    Mat view, holes, Ds;
    InverseWarper::create()->warp(r.I0, r.I1, r.Dt, s, view, holes, Ds);
    const Mat occluded = sc.visibleInBoth(s) == 0;
    const int W = sc.size.width;
    const Mat leftOcc = completeRows(holes, occluded, Range(70, 90));
    const Mat rightOcc = completeRows(holes, occluded, Range(190, 210));
    // colour-match holes: 3x3 blocks in the background and inside the box, away from the edges
    Mat punched(sc.size, CV_8U, Scalar(0));
    for (Point p : { Point(40, 20), Point(150, 70), Point(160, 60), Point(250, 130), Point(120, 50) })
        punched(Rect(p, Size(3, 3))).setTo(255);
    ASSERT_EQ(countNonZero(holes & punched), 0);
    holes |= punched;
    view.setTo(Scalar::all(0), holes); // the handler must write every hole
    const Mat before = view.clone(), holesBefore = holes.clone();
    // every branch has holes
    Mat band(sc.size, CV_8U, Scalar(0));
    band.colRange(0, 12).setTo(255);
    band.colRange(W - 12, W).setTo(255);
    EXPECT_GT(countNonZero(holes.colRange(0, 4)), 0);         // left band
    EXPECT_GT(countNonZero(holes.colRange(W - 4, W)), 0);     // right band
    EXPECT_GT(countNonZero(holes & leftOcc), 100);            // occlusion left of the box
    EXPECT_GT(countNonZero(holes & rightOcc), 100);           // occlusion right of the box

    Ptr<HoleHandler> hh = HoleHandler::create();
    hh->handle(r.I0, r.I1, s, view, holes, Ds);
    EXPECT_EQ(hh->getLastBorderWidth(), 24);
    EXPECT_EQ(countNonZero(Ds < 0), 0); // no holes remain: every disparity is valid
    EXPECT_EQ(countNonZero(stereoview_test::maxAbsDiffPerPixel(view, before) & (holesBefore == 0)), 0); // non-holes untouched
    const Mat wrong = stereoview_test::maxAbsDiffPerPixel(view, r.It) & holesBefore;
    EXPECT_EQ(countNonZero(wrong & band), 0);
    EXPECT_EQ(countNonZero(wrong & punched), 0);
    EXPECT_EQ(countNonZero(wrong & leftOcc), 0);
    EXPECT_EQ(countNonZero(wrong & rightOcc), 0);
    const int nHoles = countNonZero(holesBefore), wrongColour = countNonZero(wrong);
    const int wrongDisp = countNonZero((Ds != r.Dt) & holesBefore);
    const double nrmseBefore = computeNRMSE(before, r.It), nrmse = computeNRMSE(view, r.It);
    std::cout << "[ measured ] holes " << nHoles << " wrong colour " << wrongColour << " wrong disparity " << wrongDisp
              << " complete occlusion rows " << countNonZero(leftOcc.col(80)) << " + " << countNonZero(rightOcc.col(200))
              << " NRMSE before " << nrmseBefore << " after " << nrmse << std::endl;
    // measured: 2263 holes, 102 wrong (4.5 %, all in split occlusion runs), 0 wrong disparities,
    // NRMSE 2.50 -> 0.156
    EXPECT_LT(wrongColour, nHoles * 0.07);
    EXPECT_EQ(wrongDisp, 0);
    EXPECT_LT(nrmse, 0.25);
}

// Forward path from the left: disocclusions on the right of the box (right image) and the right
// border band (right image).
TEST(HoleHandling, ForwardPathDisocclusionsAndBorderAreExact)
{
    const Scene sc = bigScene();
    for (double s : { 0.5, 0.25 })
    {
        SCOPED_TRACE(cv::format("s = %g", s));
        Rendered r(sc, s);
        Mat view, holes, Ds;
        ForwardWarper::create()->warp(r.I0, r.I1, r.D0, s, view, holes, Ds);
        const Mat holesBefore = holes.clone();
        ASSERT_GT(countNonZero(holes), 0);
        Ptr<HoleHandler> hh = HoleHandler::create();
        hh->handle(r.I0, r.I1, s, view, holes, Ds);
        EXPECT_EQ(countNonZero(Ds < 0), 0);
        EXPECT_EQ(countNonZero(stereoview_test::maxAbsDiffPerPixel(view, r.It) & holesBefore), 0);
        EXPECT_EQ(countNonZero((Ds != r.Dt) & holesBefore), 0);
        EXPECT_EQ(computeNRMSE(view, r.It), 0.0);
    }
    // the mirror: from the right, disocclusions left of the box and the left band (left image)
    Rendered r(sc, 0.5);
    Mat view, holes, Ds;
    ForwardWarper::create(ForwardWarper::FROM_RIGHT)->warp(r.I0, r.I1, r.D1, 0.5, view, holes, Ds);
    HoleHandler::create()->handle(r.I0, r.I1, 0.5, view, holes, Ds);
    EXPECT_EQ(computeNRMSE(view, r.It), 0.0);
}

// Slanted surfaces (layeredScene): forward-warping cracks and punched holes where dL and dR
// differ by less than the gap: filled by colour matching, close to the true view.
TEST(HoleHandling, SlantedSceneColourMatchAndOcclusions)
{
    const Scene sc = stereoview_test::layeredScene();
    Rendered r(sc, 0.5);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(r.I0, r.I1, r.D0, 0.5, view, holes, Ds);
    for (Point p : { Point(20, 10), Point(90, 120), Point(170, 30) })
        holes(Rect(p, Size(4, 2))).setTo(255);
    const Mat holesBefore = holes.clone();
    const double before = computeNRMSE(view, r.It);
    Ptr<HoleHandler> hh = HoleHandler::create();
    hh->handle(r.I0, r.I1, 0.5, view, holes, Ds);
    EXPECT_EQ(hh->getLastBorderWidth(), 26);
    EXPECT_EQ(countNonZero(Ds < 0), 0);
    Mat dd;
    absdiff(Ds, r.Dt, dd);
    const double dispOk = (double)countNonZero((dd <= 1) & holesBefore) / countNonZero(holesBefore);
    const double nrmse = computeNRMSE(view, r.It), nrmseHoles = computeNRMSE(view, r.It, holesBefore);
    std::cout << "[ measured ] NRMSE before " << before << " after " << nrmse << " on holes " << nrmseHoles
              << " disparity within 1 px " << dispOk << std::endl;
    // measured: after 0.84 (the sub-pixel shifts of the splat on landed pixels dominate), on holes
    // 0.50, disparity within 1 px 0.959 (the misses: a 2-px strip of background between the two
    // boxes that neither camera sees, filled with the nearer box's disparity)
    EXPECT_LT(nrmse, 1.0);
    EXPECT_LT(nrmseHoles, 0.8);
    EXPECT_GT(dispOk, 0.94);
}

// A hand-made row: no depth gap (|2 - 4| <= 2), the colour average around the run is 100;
// the candidates differ, the one matching 100 wins; the source image is chosen the same way.
TEST(HoleHandling, ColourMatchChoosesDisparityAndSource)
{
    const int W = 40;
    Mat I0(1, W, CV_8U, Scalar(100)), I1(1, W, CV_8U, Scalar(0));
    I0.at<uchar>(0, 19) = 200;
    Mat view(1, W, CV_8U, Scalar(100)), D(1, W, CV_32F, Scalar(2.f)), holes(1, W, CV_8U, Scalar(0));
    D.colRange(20, W).setTo(4.f);
    holes.colRange(18, 20).setTo(255);
    Ptr<HoleHandler> hh = HoleHandler::create(0); // no border bands
    hh->handle(I0, I1, 0.5, view, holes, D);
    // x = 18: (dL = 2, left) samples I0(19) = 200, (dR = 4, left) samples I0(20) = 100
    EXPECT_EQ(D.at<float>(0, 18), 4.f);
    EXPECT_EQ(view.at<uchar>(0, 18), 100);
    // x = 19: (dL, left) samples I0(20) = 100: first candidate on ties
    EXPECT_EQ(D.at<float>(0, 19), 2.f);
    EXPECT_EQ(view.at<uchar>(0, 19), 100);
    // right image matching instead
    Mat view2(1, W, CV_8U, Scalar(0)), D2(1, W, CV_32F, Scalar(3.f));
    hh->handle(I0, I1, 0.5, view2, holes, D2);
    EXPECT_EQ(view2.at<uchar>(0, 18), 0);
    EXPECT_EQ(view2.at<uchar>(0, 19), 0);
    // with a depth gap the background side decides: dL = 2 < dR = 8 -> left image, d = 2
    Mat view3(1, W, CV_8U, Scalar(0)), D3(1, W, CV_32F, Scalar(2.f));
    D3.colRange(20, W).setTo(8.f);
    hh->handle(I0, I1, 0.5, view3, holes, D3);
    EXPECT_EQ(D3.at<float>(0, 18), 2.f);
    EXPECT_EQ(view3.at<uchar>(0, 18), 200); // I0(18 + 1)
    EXPECT_EQ(view3.at<uchar>(0, 19), 100); // I0(19 + 1)
    // dL = 8 > dR = 2 -> right image at x - (1-s) d = x - 1
    Mat view4(1, W, CV_8U, Scalar(100)), D4(1, W, CV_32F, Scalar(8.f));
    D4.colRange(20, W).setTo(2.f);
    I1.at<uchar>(0, 17) = 77;
    hh->handle(I0, I1, 0.5, view4, holes, D4);
    EXPECT_EQ(D4.at<float>(0, 18), 2.f);
    EXPECT_EQ(view4.at<uchar>(0, 18), 77);
    EXPECT_EQ(view4.at<uchar>(0, 19), 0);
}

// At s = 0 / 1 the view is one of the cameras: every fill comes from that image, at x itself.
TEST(HoleHandling, EndViewsFillFromTheirCamera)
{
    const Scene sc = stereoview_test::layeredScene();
    Rendered r(sc, 0.5);
    Mat noisy = r.D0.clone();
    RNG rng(3);
    for (int i = 0; i < 400; i++) // wrong disparities: photometric holes, gaps both ways
        noisy.at<float>(rng.uniform(0, noisy.rows), rng.uniform(0, noisy.cols)) = (float)rng.uniform(0, 30);
    Mat view, holes, Ds;
    InverseWarper::create()->warp(r.I0, r.I1, noisy, 0.0, view, holes, Ds);
    ASSERT_GT(countNonZero(holes), 100);
    HoleHandler::create()->handle(r.I0, r.I1, 0.0, view, holes, Ds);
    EXPECT_EQ(norm(view, r.I0, NORM_INF), 0.0);
    InverseWarper::create()->warp(r.I0, r.I1, noisy, 1.0, view, holes, Ds);
    HoleHandler::create()->handle(r.I0, r.I1, 1.0, view, holes, Ds);
    EXPECT_EQ(norm(view, r.I1, NORM_INF), 0.0);
    // forward from the left to s = 1: the holes take I1(x)
    ForwardWarper::create()->warp(r.I0, r.I1, r.D0, 1.0, view, holes, Ds);
    const Mat holesBefore = holes.clone();
    ASSERT_GT(countNonZero(holes), 100);
    HoleHandler::create()->handle(r.I0, r.I1, 1.0, view, holes, Ds);
    EXPECT_EQ(norm(view, r.I1, NORM_INF, holesBefore), 0.0);
}

TEST(HoleHandling, BorderWidthAutoAndOverride)
{
    const Scene sc = bigScene();
    Rendered r(sc, 0.5);
    Mat view, holes, Ds;
    InverseWarper::create()->warp(r.I0, r.I1, r.Dt, 0.5, view, holes, Ds);
    const Mat v0 = view.clone(), d0 = Ds.clone();
    // auto: ceil of the largest confident disparity
    Ptr<HoleHandler> hh = HoleHandler::create();
    EXPECT_EQ(hh->getBorderWidth(), -1);
    Mat va = v0.clone(), da = d0.clone();
    hh->handle(r.I0, r.I1, 0.5, va, holes, da);
    EXPECT_EQ(hh->getLastBorderWidth(), 24);
    Mat dFrac = d0.clone();
    dFrac.at<float>(80, 150) = 24.3f; // a confident pixel
    ASSERT_EQ(holes.at<uchar>(80, 150), 0);
    Mat vf = v0.clone();
    hh->handle(r.I0, r.I1, 0.5, vf, holes, dFrac);
    EXPECT_EQ(hh->getLastBorderWidth(), 25);
    // override: Bw = W puts the whole view in the two bands; the occlusion left of the box is
    // then in the left band and padded from the centre side (the box, d = 24), not d = 8.
    hh->setBorderWidth(sc.size.width);
    Mat vo = v0.clone(), dOver = d0.clone();
    hh->handle(r.I0, r.I1, 0.5, vo, holes, dOver);
    EXPECT_EQ(hh->getLastBorderWidth(), sc.size.width);
    const Mat occLeft = holes & completeRows(holes, sc.visibleInBoth(0.5) == 0, Range(70, 90));
    ASSERT_GT(countNonZero(occLeft), 100);
    EXPECT_EQ(countNonZero((da != 8) & occLeft), 0);
    EXPECT_EQ(countNonZero((dOver != 24) & occLeft), 0);
    // Bw = 0: no bands; the border holes are centre runs (one-sided where they touch the border)
    hh->setBorderWidth(0);
    Mat vz = v0.clone(), dz = d0.clone();
    hh->handle(r.I0, r.I1, 0.5, vz, holes, dz);
    EXPECT_EQ(hh->getLastBorderWidth(), 0);
    EXPECT_EQ(countNonZero(dz < 0), 0);
    EXPECT_LT(computeNRMSE(vz, r.It), 0.3);
}

// Work only at holes: a view without holes comes back bit-exactly, whatever it holds.
TEST(HoleHandling, NoHolesLeavesViewUntouched)
{
    const Scene sc = bigScene();
    Rendered r(sc, 0.5);
    Mat view(sc.size, CV_8UC3);
    randu(view, 0, 256);
    Mat D(sc.size, CV_32F);
    randu(D, 0, 30);
    const Mat v0 = view.clone(), d0 = D.clone();
    Mat holes(sc.size, CV_8U, Scalar(0));
    HoleHandler::create()->handle(r.I0, r.I1, 0.5, view, holes, D);
    EXPECT_EQ(norm(view, v0, NORM_INF), 0.0);
    EXPECT_EQ(std::memcmp(D.data, d0.data, D.total() * sizeof(float)), 0);
    // float grey views too
    Mat g0, g1;
    cvtColor(r.I0, g0, COLOR_BGR2GRAY);
    cvtColor(r.I1, g1, COLOR_BGR2GRAY);
    g0.convertTo(g0, CV_32F);
    g1.convertTo(g1, CV_32F);
    Mat gv = g0.clone(), gd = d0.clone();
    HoleHandler::create()->handle(g0, g1, 0.5, gv, holes, gd);
    EXPECT_EQ(norm(gv, g0, NORM_INF), 0.0);
}

TEST(HoleHandling, GreyAndFloatImages)
{
    const Scene sc = bigScene(1);
    Rendered r(sc, 0.5);
    Mat I0f, I1f;
    r.I0.convertTo(I0f, CV_32F);
    r.I1.convertTo(I1f, CV_32F);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(I0f, I1f, r.D0, 0.5, view, holes, Ds);
    HoleHandler::create()->handle(I0f, I1f, 0.5, view, holes, Ds);
    Mat truth;
    r.It.convertTo(truth, CV_32F);
    EXPECT_EQ(norm(view, truth, NORM_INF), 0.0);
}

// cv::StereoSGBM (CV_16S x16, invalid = negative) -> ForwardWarper -> HoleHandler.
TEST(HoleHandling, StereoSGBMThroughForwardWarping)
{
    const Scene sc = stereoview_test::layeredScene();
    Rendered r(sc, 0.5);
    Ptr<StereoSGBM> sgbm = StereoSGBM::create(0, 32, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10, 0, 0);
    Mat d16;
    sgbm->compute(r.I0, r.I1, d16);
    ASSERT_EQ(d16.type(), CV_16SC1);
    ASSERT_GT(countNonZero(d16 < 0), 0); // SGBM leaves invalid pixels (left border at least)
    Mat D;
    d16.convertTo(D, CV_32F, 1.0 / 16);
    const double bad = computeBadPixelRate(d16, r.D0);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(r.I0, r.I1, d16, 0.5, view, holes, Ds);
    const int nHoles = countNonZero(holes);
    Ptr<HoleHandler> hh = HoleHandler::create();
    hh->handle(r.I0, r.I1, 0.5, view, holes, Ds);
    EXPECT_EQ(countNonZero(Ds < 0), 0);
    const double nrmse = computeNRMSE(view, r.It);
    std::cout << "[ measured ] SGBM bad " << bad << " holes " << nHoles << " Bw " << hh->getLastBorderWidth()
              << " NRMSE " << nrmse << std::endl;
    EXPECT_GE(hh->getLastBorderWidth(), 26);
    EXPECT_LE(hh->getLastBorderWidth(), 32);
    EXPECT_LT(nrmse, 1.5);
}

TEST(HoleHandling, RejectsBadInputs)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(64, 32));
    Rendered r(sc, 0.5);
    Mat view, holes, Ds;
    ForwardWarper::create()->warp(r.I0, r.I1, r.D0, 0.5, view, holes, Ds);
    Ptr<HoleHandler> hh = HoleHandler::create();
    auto call = [&](InputArray I0, InputArray I1, double s, Mat v, InputArray h, Mat d) { hh->handle(I0, I1, s, v, h, d); };
    EXPECT_THROW(call(Mat(), r.I1, 0.5, view.clone(), holes, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, -1, view.clone(), holes, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, std::nan(""), view.clone(), holes, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, Mat(), holes, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view(Rect(0, 0, 32, 32)).clone(), holes, Ds.clone()), cv::Exception);
    Mat vf;
    view.convertTo(vf, CV_32F);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, vf, holes, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes(Rect(0, 0, 32, 32)), Ds.clone()), cv::Exception);
    Mat h16;
    holes.convertTo(h16, CV_16U);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), h16, Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), Mat(), Ds.clone()), cv::Exception);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes, Mat()), cv::Exception);
    Mat d16;
    Ds.convertTo(d16, CV_16S, 16);
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes, d16), cv::Exception);
    Mat bad = Ds.clone();
    bad.at<float>(4, 4) = std::nanf("");
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes, bad), cv::Exception);
    bad = Ds.clone();
    bad.at<float>(4, 4) = -7.f;
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes, bad), cv::Exception);
    bad = Ds.clone();
    bad.at<float>(4, 4) = 1000.f;
    EXPECT_THROW(call(r.I0, r.I1, 0.5, view.clone(), holes, bad), cv::Exception);
    EXPECT_THROW(HoleHandler::create(-1, 0.0), cv::Exception);
    EXPECT_THROW(hh->setGapThreshold(-2), cv::Exception);
    EXPECT_THROW(hh->setGapThreshold(std::nan("")), cv::Exception);
    try
    {
        call(r.I0, r.I1, 0.5, view.clone(), holes(Rect(0, 0, 32, 32)), Ds.clone());
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("holeMask"), std::string::npos) << e.what();
    }
}

TEST(HoleHandling, WriteReadRoundTrip)
{
    Ptr<HoleHandler> hh = HoleHandler::create(37, 3.5);
    hh->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    EXPECT_EQ(hh->getDefaultName(), "StereoView.HoleHandler");
    Ptr<HoleHandler> back = HoleHandler::create();
    EXPECT_EQ(back->getFillMethod(), HoleHandler::FILL_FROM_CAMERAS);
    stereoview_test::readBack(*hh, *back);
    EXPECT_EQ(back->getBorderWidth(), 37);
    EXPECT_EQ(back->getGapThreshold(), 3.5);
    EXPECT_EQ(back->getFillMethod(), HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    EXPECT_FALSE(back->getBoundarySmoothing());
    hh->setBoundarySmoothing(true);
    stereoview_test::readBack(*hh, *back);
    EXPECT_TRUE(back->getBoundarySmoothing());
}

/** The definition of setBoundarySmoothing, written out: a step between adjacent pixels of D
   larger than gap, recorded at the upper / left pixel; a pixel with a step in rows y-2..y+1,
   columns x-2..x+1 gets the [1 2 1] x [1 2 1] / 16 average of src (replicated border), rounded
   half up for 8-bit. */
template <typename T>
Mat boundarySmoothingRef(const Mat& src, const Mat& D, float gap)
{
    const int rows = D.rows, W = D.cols, cn = src.channels();
    Mat step(D.size(), CV_8U, Scalar(0));
    for (int y = 0; y < rows; y++)
        for (int x = 0; x < W; x++)
        {
            const float d = D.at<float>(y, x);
            if ((x + 1 < W && std::abs(D.at<float>(y, x + 1) - d) > gap) ||
                (y + 1 < rows && std::abs(D.at<float>(y + 1, x) - d) > gap))
                step.at<uchar>(y, x) = 1;
        }
    Mat out = src.clone();
    for (int y = 0; y < rows; y++)
        for (int x = 0; x < W; x++)
        {
            bool near = false;
            for (int v = std::max(y - 2, 0); v <= std::min(y + 1, rows - 1); v++)
                for (int u = std::max(x - 2, 0); u <= std::min(x + 1, W - 1); u++)
                    near = near || step.at<uchar>(v, u) != 0;
            if (!near)
                continue;
            for (int c = 0; c < cn; c++)
            {
                double sum = 0;
                for (int j = -1; j <= 1; j++)
                    for (int i = -1; i <= 1; i++)
                    {
                        const int yy = std::min(std::max(y + j, 0), rows - 1), xx = std::min(std::max(x + i, 0), W - 1);
                        sum += (2 - std::abs(i)) * (2 - std::abs(j)) * (double)src.ptr<T>(yy)[xx * cn + c];
                    }
                out.ptr<T>(y)[x * cn + c] = std::is_same<T, uchar>::value ? (T)(((int)sum + 8) >> 4) : (T)(sum / 16);
            }
        }
    return out;
}

/* A view without holes over a depth step (d = 10 | 20 at x = 100), a slanted surface (d rising
   by 1.8 px per pixel, every step below gapThreshold 2) and a small raised square: with
   setBoundarySmoothing only the pixels within two pixels of the steps change, exactly as the
   definition says; the slanted surface and the rest stay bit-exact; s = 0 and 1 change nothing. */
TEST(HoleHandling, BoundarySmoothingBlursOnlyWithinTwoPixelsOfADepthStep)
{
    const Size size(160, 48);
    Mat D(size, CV_32F, Scalar(10.f));
    D.colRange(100, 160).setTo(20.f);
    for (int x = 0; x < 30; x++)
        D.col(20 + x).setTo(5.f + 1.8f * x); // slanted: steps of 1.8 <= gap
    D(Rect(60, 20, 6, 6)).setTo(14.f);       // a raised square: steps of 4 on four sides
    for (int cn : { 3, 1 })
        for (int depth : { CV_8U, CV_32F })
        {
            Mat I(size, CV_MAKETYPE(CV_8U, cn));
            randu(I, 0, 256);
            I.convertTo(I, depth);
            const Mat holes(size, CV_8U, Scalar(0));
            Ptr<HoleHandler> hh = HoleHandler::create();
            EXPECT_FALSE(hh->getBoundarySmoothing()) << "the paper's hole handling by default";
            hh->setBoundarySmoothing(true);
            Mat view = I.clone(), vd = D.clone();
            hh->handle(I, I, 0.5, view, holes, vd);
            const Mat ref = depth == CV_8U ? boundarySmoothingRef<uchar>(I, D, 2.f) : boundarySmoothingRef<float>(I, D, 2.f);
            EXPECT_EQ(norm(view, ref, NORM_INF), 0.0) << "cn " << cn << " depth " << depth;
            EXPECT_EQ(std::memcmp(vd.data, D.data, D.total() * sizeof(float)), 0) << "the disparity is not changed";
            // which pixels changed: the step at x = 100 blurs columns 98..101, the square
            // rows/columns 58..67; nothing in the slanted part (columns 20..49) away from its ends
            Mat changed;
            compare(view.reshape(1, size.height), I.reshape(1, size.height), changed, CMP_NE);
            int outside = 0, inside = 0;
            for (int y = 0; y < size.height; y++)
                for (int x = 0; x < size.width; x++)
                {
                    bool any = false;
                    for (int c = 0; c < cn; c++)
                        any = any || changed.at<uchar>(y, x * cn + c) != 0;
                    const bool nearStep = (x >= 98 && x <= 101) || (x >= 58 && x <= 67 && y >= 18 && y <= 27);
                    const bool slantEnds = x <= 21 || (x >= 47 && x <= 51); // d 10 -> 5 and 57.2 -> 10
                    if (any && !nearStep && !slantEnds)
                        outside++;
                    if (any && nearStep)
                        inside++;
                }
            EXPECT_EQ(outside, 0);
            EXPECT_GT(inside, size.height * 4 * 3 / 4) << "random texture: most blurred pixels change";
            // without it, and at the end views, the view is untouched (no holes)
            for (double s : { 0.0, 1.0 })
            {
                Mat v2 = I.clone(), d2 = D.clone();
                hh->handle(I, I, s, v2, holes, d2);
                EXPECT_EQ(norm(v2, I, NORM_INF), 0.0) << "s = " << s;
            }
            hh->setBoundarySmoothing(false);
            Mat v3 = I.clone(), d3 = D.clone();
            hh->handle(I, I, 0.5, v3, holes, d3);
            EXPECT_EQ(norm(v3, I, NORM_INF), 0.0);
        }
}

/* The definition on random maps (disparity levels 0..3 apart by 0 or 3 px: steps everywhere)
   of sizes from one row up, 1 and 3 channels, 8U and 32F: the rows run in stripes that change
   the view in place, so the rows next to each stripe and the image borders must see the view
   before smoothing. */
TEST(HoleHandling, BoundarySmoothingMatchesItsDefinitionOnRandomMapsOfAnySize)
{
    RNG rng(20261220);
    for (const Size size : { Size(40, 1), Size(33, 2), Size(17, 3), Size(50, 5), Size(71, 17), Size(64, 40) })
        for (int cn : { 1, 3 })
            for (int depth : { CV_8U, CV_32F })
            {
                Mat D(size, CV_32F);
                for (int y = 0; y < size.height; y++)
                    for (int x = 0; x < size.width; x++)
                        D.at<float>(y, x) = 3.f * (float)rng.uniform(0, 4) * (rng.uniform(0, 3) == 0 ? 1.f : 0.f);
                Mat I(size, CV_MAKETYPE(CV_8U, cn));
                rng.fill(I, RNG::UNIFORM, 0, 256);
                I.convertTo(I, depth);
                Ptr<HoleHandler> hh = HoleHandler::create();
                hh->setBoundarySmoothing(true);
                Mat view = I.clone(), vd = D.clone();
                hh->handle(I, I, 0.5, view, Mat(size, CV_8U, Scalar(0)), vd);
                const Mat ref = depth == CV_8U ? boundarySmoothingRef<uchar>(I, D, 2.f) : boundarySmoothingRef<float>(I, D, 2.f);
                EXPECT_EQ(norm(view, ref, NORM_INF), 0.0) << size << " cn " << cn << " depth " << depth;
                EXPECT_GT(norm(view, I, NORM_L1), 0.0) << size << ": steps everywhere, the view changes";
            }
}

/* FILL_FROM_VIEW_BACKGROUND on a hole that neither camera sees: background (d = 5, colour A)
   above, below and left of it, a foreground column (d = 20, colour B) right of it; both
   cameras hold only colour C, so any camera lookup is wrong. The view's fill takes A and
   d = 5 (the foreground hits are more than gapThreshold above the smallest); the cameras' fill
   takes C. */
TEST(HoleHandling, ViewBackgroundFillTakesTheBackgroundAroundAHoleNoCameraSees)
{
    const int W = 60, H = 30;
    const Vec3b A(40, 60, 80), B(200, 190, 180), C(0, 0, 255);
    Mat I0(H, W, CV_8UC3, Scalar(C[0], C[1], C[2])), I1 = I0.clone();
    Mat view(H, W, CV_8UC3, Scalar(A[0], A[1], A[2])), D(H, W, CV_32F, Scalar(5.f)), holes(H, W, CV_8U, Scalar(0));
    view.colRange(30, 40).setTo(Scalar(B[0], B[1], B[2]));
    D.colRange(30, 40).setTo(20.f);
    const Rect hole(24, 10, 6, 10); // touches the foreground column on its right
    holes(hole).setTo(255);
    view(hole).setTo(Scalar::all(0));
    D(hole).setTo(INVALID_DISPARITY);

    Ptr<HoleHandler> cams = HoleHandler::create(0), fromView = HoleHandler::create(0);
    fromView->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    Mat vc = view.clone(), dc = D.clone(), vv = view.clone(), dv = D.clone();
    cams->handle(I0, I1, 0.5, vc, holes, dc);
    fromView->handle(I0, I1, 0.5, vv, holes, dv);
    for (int y = hole.y; y < hole.br().y; y++)
        for (int x = hole.x; x < hole.br().x; x++)
        {
            ASSERT_EQ(vc.at<Vec3b>(y, x), C) << x << "," << y;
            ASSERT_EQ(vv.at<Vec3b>(y, x), A) << x << "," << y;
            ASSERT_NEAR(dv.at<float>(y, x), 5.f, 1e-5) << x << "," << y;
        }
    // only hole pixels are written
    EXPECT_EQ(norm(vv, view, NORM_INF, holes == 0), 0.0);
    EXPECT_EQ(norm(dv, D, NORM_INF, holes == 0), 0.0);

    // the end views are cameras: the cameras' fill, bit-exactly
    for (double s : { 0.0, 1.0 })
    {
        Mat a = view.clone(), da = D.clone(), b = view.clone(), db = D.clone();
        cams->handle(I0, I1, s, a, holes, da);
        fromView->handle(I0, I1, s, b, holes, db);
        EXPECT_EQ(norm(a, b, NORM_INF), 0.0) << "s = " << s;
        EXPECT_EQ(norm(da, db, NORM_INF), 0.0) << "s = " << s;
    }
}

/* The search stops at R = max(16, ceil(dmax)) = 16 here: in a hole 60 px wide and as tall as
   the image, the pixels further than 16 px from every confident one keep the cameras' fill;
   those nearer take the view's colour, weighted towards the nearer hits. */
TEST(HoleHandling, ViewBackgroundFillSearchesAtMostTheRadius)
{
    const int W = 100, H = 8;
    Mat I0(H, W, CV_8UC1, Scalar(10)), I1(H, W, CV_8UC1, Scalar(10));
    Mat view(H, W, CV_8UC1, Scalar(0)), D(H, W, CV_32F, Scalar(4.f)), holes(H, W, CV_8U, Scalar(0));
    view.colRange(0, 40).setTo(100);
    holes.colRange(40, W).setTo(255);
    D.colRange(40, W).setTo(INVALID_DISPARITY);
    Ptr<HoleHandler> cams = HoleHandler::create(0), fromView = HoleHandler::create(0);
    fromView->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    Mat vc = view.clone(), dc = D.clone(), vv = view.clone(), dv = D.clone();
    cams->handle(I0, I1, 0.5, vc, holes, dc);
    fromView->handle(I0, I1, 0.5, vv, holes, dv);
    for (int y = 0; y < H; y++)
    {
        for (int x = 40; x < 40 + 16; x++)
            ASSERT_EQ(vv.at<uchar>(y, x), 100) << x << "," << y; // every hit is the colour 100
        for (int x = 40 + 16; x < W; x++)
        {
            ASSERT_EQ(vv.at<uchar>(y, x), vc.at<uchar>(y, x)) << x << "," << y;
            ASSERT_EQ(dv.at<float>(y, x), dc.at<float>(y, x)) << x << "," << y;
        }
    }
    EXPECT_EQ(vc.at<uchar>(0, 60), 10); // the cameras' fill: a camera's colour
}

TEST(HoleHandling, RejectsBadFillMethod)
{
    Ptr<HoleHandler> hh = HoleHandler::create();
    for (int m : { -1, 2 })
    {
        try
        {
            hh->setFillMethod(m);
            FAIL() << "no exception for " << m;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string(e.what()).find("fillMethod"), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(hh->getFillMethod(), HoleHandler::FILL_FROM_CAMERAS);
}

// ---------------------------------------------------------------------------------------------
// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_HoleHandling, handle)
{
    for (double g : { 0.0, -1.0, kNaN, kInf })
    {
        EXPECT_CV_ERROR(HoleHandler::create(-1, g), "gapThreshold = ", "finite and > 0");
        EXPECT_CV_ERROR(HoleHandler::create()->setGapThreshold(g), "gapThreshold = ", "finite and > 0");
    }
    const Size sz(32, 24);
    Ptr<HoleHandler> hh = HoleHandler::create();
    Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2);
    Mat view = l.clone(), mask(sz, CV_8U, Scalar(0)), vd(sz, CV_32F, Scalar(3));
    mask(Rect(10, 5, 4, 3)).setTo(255);
    checkPairRejected([&](const Mat& a, const Mat& b) {
        Mat v = a.empty() ? Mat() : a.clone(), d = vd.clone();
        hh->handle(a, b, 0.5, v, mask, d);
    }, "handle");
    checkPositionRejected([&](double s) {
        Mat v = view.clone(), d = vd.clone();
        hh->handle(l, r, s, v, mask, d);
    }, "handle");
    {
        Mat v, d = vd.clone();
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, mask, d), "view is empty");
        Mat vs = randomImage(Size(31, 24), CV_8UC3, 3), vt = randomImage(sz, CV_8UC1, 3);
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, vs, mask, d), "view is 31x24", "size and type of the inputs");
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, vt, mask, d), "view is 32x24", "size and type of the inputs");
    }
    {
        Mat v = view.clone(), d = vd.clone();
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, Mat(), d), "holeMask must be CV_8UC1 of the image size");
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, Mat(Size(32, 23), CV_8U, Scalar(0)), d),
                        "holeMask must be CV_8UC1 of the image size 32x24");
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, Mat(sz, CV_32F, Scalar(0)), d),
                        "holeMask must be CV_8UC1 of the image size 32x24");
    }
    {
        Mat v = view.clone(), empty, small(Size(33, 24), CV_32F, Scalar(1)), s16(sz, CV_16S, Scalar(16));
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, mask, empty), "viewDisparity must be CV_32FC1 of the image size");
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, mask, small), "viewDisparity must be CV_32FC1 of the image size");
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, mask, s16), "viewDisparity must be CV_32FC1 of the image size");
    }
    for (float bad : { -2.f, (float)kNaN, (float)kInf, 32.f, 1e9f })
    {
        SCOPED_TRACE(bad);
        Mat v = view.clone(), d = vd.clone();
        d.at<float>(4, 6) = bad;
        EXPECT_CV_ERROR(hh->handle(l, r, 0.5, v, mask, d), "viewDisparity(6, 4)", "finite, >= 0");
    }
    Mat v = view.clone(), d = vd.clone();
    d.at<float>(0, 0) = INVALID_DISPARITY;
    EXPECT_NO_THROW(hh->handle(l, r, 0.5, v, mask, d));
}

// A large scene, uniform background disparity 8 and a box at 40, s = 0.5. The holes handed to
// HoleHandler are exactly the view pixels not visible in both inputs plus runs inside the
// background and the box, so every branch runs: left border band (left image), right border
// band (right image), occlusion with the background on the left (left image) and on the right
// (right image), no-gap colour matching, runs from a border into the centre (one side only)
// and a row without a confident pixel. The true view is
// known; every fill samples a surface point that the chosen image shows, so the fill must be
// exact up to 8-bit rounding: |diff| <= 1 on every hole pixel of the branches above, and the
// inferred disparity must be the true one (background 8) within 0.5.
TEST(Extremes_HoleHandling, everyBranchOnALargeUniformScene)
{
    const int W = 512, Hh = 384;
    for (int channels : { 3, 1 })
    {
        SCOPED_TRACE(channels);
        const Scene sc = frontoParallelScene(channels, Size(W, Hh), 8, 40);
        const double s = 0.5;
        Mat L, R, V, dl, dr, dv;
        sc.renderEnds(L, dl, R, dr);
        sc.render(s, V, dv);
        Mat mask(V.size(), CV_8U, Scalar(0));
        enum Branch { NONE, LEFT_ONLY, RIGHT_ONLY, MATCH_RUN, ONE_SIDED };
        Mat branch(V.size(), CV_8U, Scalar(NONE));
        for (int y = 0; y < Hh; y++)
            for (int x = 0; x < W; x++)
            {
                const float d = dv.at<float>(y, x);
                const int x0 = (int)std::lround(x + s * d), x1 = (int)std::lround(x - (1 - s) * d);
                const bool inL = x0 >= 0 && x0 < W && dl.at<float>(y, x0) == d;
                const bool inR = x1 >= 0 && x1 < W && dr.at<float>(y, x1) == d;
                ASSERT_TRUE(inL || inR);
                if (!(inL && inR))
                {
                    mask.at<uchar>(y, x) = 255;
                    branch.at<uchar>(y, x) = inL ? LEFT_ONLY : RIGHT_ONLY;
                }
            }
        // No-gap runs: 6 pixels inside the background (row 20) and inside the box (row Hh/2).
        for (int y : { 20, Hh / 2 })
        {
            const int x0 = y == 20 ? W / 2 : (int)(0.45 * W);
            mask(Rect(x0, y, 6, 1)).setTo(255);
            branch(Rect(x0, y, 6, 1)).setTo(MATCH_RUN);
        }
        // Runs from an image border into the centre (past the 20-px band): one side only.
        mask(Rect(0, 10, 30, 1)).setTo(255);
        branch(Rect(20, 10, 10, 1)).setTo(ONE_SIDED);
        mask(Rect(W - 30, 12, 30, 1)).setTo(255);
        branch(Rect(W - 30, 12, 10, 1)).setTo(ONE_SIDED);
        const int emptyRow = Hh - 3; // a row without any confident pixel
        mask.row(emptyRow).setTo(255);
        branch.row(emptyRow).setTo(NONE);

        Mat view = V.clone(), disp = dv.clone();
        view.setTo(Scalar::all(0), mask);
        disp.setTo(INVALID_DISPARITY, mask);
        Ptr<HoleHandler> hh = HoleHandler::create();
        hh->handle(L, R, s, view, mask, disp);
        EXPECT_EQ(hh->getLastBorderWidth(), 40);

        int counts[5] = { 0, 0, 0, 0, 0 }, bad[5] = { 0, 0, 0, 0, 0 }, badD = 0, leftBand = 0, rightBand = 0;
        for (int y = 0; y < Hh; y++)
            for (int x = 0; x < W; x++)
            {
                const int b = branch.at<uchar>(y, x);
                if (b == NONE)
                    continue;
                counts[b]++;
                leftBand += x < 20;
                rightBand += x >= W - 20;
                double m = 0;
                for (int c = 0; c < channels; c++)
                    m = std::max(m, std::abs((double)view.ptr<uchar>(y)[x * channels + c] - V.ptr<uchar>(y)[x * channels + c]));
                bad[b] += m > 1;
                badD += std::abs(disp.at<float>(y, x) - dv.at<float>(y, x)) > 0.5f;
            }
        EXPECT_GT(counts[LEFT_ONLY], 1000);
        EXPECT_GT(counts[RIGHT_ONLY], 1000);
        EXPECT_EQ(counts[MATCH_RUN], 12);
        EXPECT_EQ(counts[ONE_SIDED], 20);
        EXPECT_EQ(bad[ONE_SIDED], 0);
        EXPECT_GT(leftBand, 0);
        EXPECT_GT(rightBand, 0);
        EXPECT_EQ(bad[LEFT_ONLY], 0);
        EXPECT_EQ(bad[RIGHT_ONLY], 0);
        EXPECT_EQ(bad[MATCH_RUN], 0);
        EXPECT_EQ(badD, 0);
        // The empty row: disparity 0 everywhere, colours finite (8-bit anyway).
        EXPECT_EQ(countNonZero(disp.row(emptyRow)), 0);

        // End to end on the same scene with the true D0: forward splat + hole handling gives
        // the true view up to rounding: at most 0.5 % of the pixels off by more than 1.
        Mat fv, fh, fd;
        ForwardWarper::create()->warp(L, R, dl, s, fv, fh, fd);
        EXPECT_GT(countNonZero(fh), 0);
        hh->handle(L, R, s, fv, fh, fd);
        double off = 0, meanAbs = 0;
        compareImages(fv, V, 1.0, off, meanAbs);
        EXPECT_LE(off, 0.005);
    }
}

} // namespace
} // namespace stereoview_test
