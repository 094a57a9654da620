// Disparity-first forward warping from both cameras: end views, synthetic planes with exact
// disparities (fronto-parallel and slanted), crack closing vs depth gaps, StereoSGBM input,
// validation, persistence, and the synthesizer mode built on it.
#include "test_common.hpp"
#include "warping.hpp" // detail::fillInvalidDisparities

#include <opencv2/calib3d.hpp>

using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;
using stereoview_test::Layer;

namespace {

// Measured mean absolute errors (grey levels) of the rendered pixels; tests allow +50 %.
const double kCubicMeanErr = 1.436;                // fronto-parallel, s = 0.5, odd d, cubic
const double kSlantedMeanErr[2] = { 2.836, 5.562 }; // slanted plane, s = 0.5 and 0.9, linear
// RejectedRunsTakeTheSilhouetteOnArt, measured NRMSE nonocc: the background throughout, the silhouette first
const double kArtBackground = 2.0189, kArtSilhouette = 1.3940;

//! A half-size 2005 scene's true disparity map (stored value / 2), unknown truth (0) invalid;
//! empty when the file cannot be read.
Mat trueHalfSizeDisparity(const std::string& file)
{
    const Mat g = stereoview_io::readGray(file);
    if (g.empty())
        return Mat();
    Mat D = g * 0.5;
    D.setTo(INVALID_DISPARITY, g == 0);
    return D;
}

//! A scene of one slanted textured plane over the whole image: d = d0 + slope * x0.
Scene slantedPlane(double d0, double slope, Size size = Size(192, 96))
{
    Scene sc;
    sc.size = size;
    sc.layers.push_back({ Rect2d(0, 0, 0, 0), d0, slope, 7u });
    return sc;
}

//! Pixels (255) next to a depth edge of the true view disparity (|step| > 1) or unknown there.
Mat nearDepthEdges(const Mat& D, int radius)
{
    Mat edge(D.size(), CV_8U, Scalar(0));
    for (int y = 0; y < D.rows; y++)
        for (int x = 0; x < D.cols; x++)
        {
            const float d = D.at<float>(y, x);
            const bool bad = d < 0 || (x + 1 < D.cols && std::abs(D.at<float>(y, x + 1) - d) > 1.f);
            if (bad)
                for (int k = -radius; k <= radius + 1; k++)
                    if (x + k >= 0 && x + k < D.cols)
                        edge.at<uchar>(y, x + k) = 255;
        }
    return edge;
}

struct Rendered
{
    Mat I0, D0, I1, D1;
};
Rendered renderInputs(const Scene& sc)
{
    Rendered r;
    sc.render(0.0, r.I0, r.D0);
    sc.render(1.0, r.I1, r.D1);
    return r;
}

} // namespace

TEST(DisparityFirstWarping, EndPositionsGiveTheInputsExactly)
{
    const Scene sc = stereoview_test::layeredScene();
    const Rendered in = renderInputs(sc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Mat view, holes, Ds;
    for (int withD1 = 0; withD1 < 2; withD1++)
    {
        SCOPED_TRACE(withD1 ? "D0 and D1" : "D0 only");
        const Mat D1 = withD1 ? in.D1 : Mat();
        w->warp(in.I0, in.I1, in.D0, D1, 0.0, view, holes, Ds);
        ASSERT_EQ(view.type(), in.I0.type());
        ASSERT_EQ(holes.type(), CV_8UC1);
        ASSERT_EQ(Ds.type(), CV_32FC1);
        EXPECT_EQ(norm(view, in.I0, NORM_INF), 0.0);
        EXPECT_EQ(countNonZero(holes), 0);
        EXPECT_EQ(norm(Ds, in.D0, NORM_INF), 0.0);
        w->warp(in.I0, in.I1, in.D0, D1, 1.0, view, holes, Ds);
        EXPECT_EQ(norm(view, in.I1, NORM_INF), 0.0);
        EXPECT_EQ(countNonZero(holes), 0);
        if (withD1)
        {
            EXPECT_EQ(norm(Ds, in.D1, NORM_INF), 0.0);
        }
    }
    // and through the synthesizer mode (estimated D0, D1), after hole handling
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), DISPARITY_FIRST_WARPING, 32);
    std::vector<Mat> views;
    vs->synthesizeViews(in.I0, in.I1, { 0.0, 1.0 }, views);
    ASSERT_EQ(views.size(), 2u);
    EXPECT_EQ(norm(views[0], in.I0, NORM_INF), 0.0);
    EXPECT_EQ(norm(views[1], in.I1, NORM_INF), 0.0);
}

// Fronto-parallel layers, integer disparities: the textures are linear between integer x0,
// so linear resampling reproduces the view up to the rounding of the 8-bit inputs and truth
// (<= 1 grey level; measured max 1) wherever the view is rendered. Holes only at
// disocclusions (pixels that the cameras used do not see) and within 2 px of depth edges (the
// scene's layer borders are sub-pixel: at s = 0.25 a background point half-way between a
// foreground and a background pixel of the left image is seen at the view but has no left
// pixel of its own; so the first pixel next to a disocclusion may be a hole too).
TEST(DisparityFirstWarping, FrontoParallelPlanesGiveTheTrueView)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 6, 21); // odd: half-pixel samples
    const Rendered in = renderInputs(sc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    w->setInterpolation(INTER_LINEAR); // exact on these piecewise-linear textures
    for (double s : { 0.25, 0.5, 0.75 })
        for (int withD1 = 0; withD1 < 2; withD1++)
        {
            SCOPED_TRACE(format("s = %g, %s", s, withD1 ? "D0 and D1" : "D0 only"));
            Mat C, Dc;
            sc.render(s, C, Dc);
            Mat view, holes, Ds;
            w->warp(in.I0, in.I1, in.D0, withD1 ? in.D1 : Mat(), s, view, holes, Ds);
            const Mat edges = nearDepthEdges(Dc, 2);
            Mat seen = withD1 ? (sc.visibleFromInput(s, true) | sc.visibleFromInput(s, false))
                              : sc.visibleFromInput(s, true);
            erode(seen, seen, Mat::ones(1, 3, CV_8U)); // the first pixel after a disocclusion: sub-pixel, see above
            const Mat err = stereoview_test::maxAbsDiffPerPixel(view, C);
            const Mat rendered = (holes == 0) & (edges == 0);
            double maxErr = 0;
            minMaxLoc(err, nullptr, &maxErr, nullptr, nullptr, rendered);
            EXPECT_LE(maxErr, 1.0);
            // holes only where the truth is disoccluded for the cameras used, or at an edge
            EXPECT_EQ(countNonZero((holes != 0) & (seen != 0) & (edges == 0)), 0);
            if (!withD1)
            {
                // the pixels only the right camera sees: D0 does not describe them, the fill
                // of unknown pixels gives them the background (exact here), so they are rendered
                Mat rightOnly = sc.visibleFromInput(s, false) & ~sc.visibleFromInput(s, true);
                erode(rightOnly, rightOnly, Mat::ones(1, 3, CV_8U));
                ASSERT_GT(countNonZero(rightOnly & (edges == 0)), 100);
                EXPECT_EQ(countNonZero((holes != 0) & (rightOnly != 0) & (edges == 0)), 0);
            }
            // the projected disparity is the true one where rendered
            Mat dErr;
            absdiff(Ds, Dc, dErr);
            double maxD = 0;
            minMaxLoc(dErr, nullptr, &maxD, nullptr, nullptr, rendered);
            EXPECT_LE(maxD, 1e-4);
            // after hole handling the view is complete
            HoleHandler::create()->handle(in.I0, in.I1, s, view, holes, Ds);
            const double e = computeNRMSE(view, C);
            std::printf("fronto-parallel s %.2f %s: holes %d, max err %.0f, NRMSE all after holes %.4f\n", s,
                        withD1 ? "D0,D1" : "D0", countNonZero(holes), maxErr, e);
        }
}

// A slanted plane whose disparity falls to the right stretches in the view: at s = 1 from D0
// the left pixels land 1 + 0.2 px apart, so a one-pixel splat leaves a crack every ~5 px. The
// segment projection closes every one with the exact disparity (the plane's, to 1e-3 px). The
// texture is right within interpolation error: the left image samples the piecewise-linear
// texture at its kinks (exact up to rounding), the right image between them, so linear
// resampling of I1 departs from the texture (measured mean abs error, weighted by s in the
// blend: see kSlantedMeanErr; max 11 at s = 0.5, 37 at s = 0.9).
TEST(DisparityFirstWarping, SlantedPlaneHasNoCracks)
{
    const Scene sc = slantedPlane(50.0, -0.2); // d 50 .. 11.8 over 192 px
    const Rendered in = renderInputs(sc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    w->setInterpolation(INTER_LINEAR);
    for (double s : { 0.5, 0.9 })
    {
        SCOPED_TRACE(format("s = %g", s));
        Mat C, Dc;
        sc.render(s, C, Dc);
        Mat view, holes, Ds;
        w->warp(in.I0, in.I1, in.D0, Mat(), s, view, holes, Ds);
        // the left camera sees the whole view but a band at the right border (x + s*d > W-1)
        const Mat seen = sc.visibleFromInput(s, true);
        Mat inner = seen.clone();
        inner.colRange(inner.cols - 2, inner.cols).setTo(0);
        EXPECT_EQ(countNonZero((holes != 0) & (inner != 0)), 0);
        const Mat err = stereoview_test::maxAbsDiffPerPixel(view, C);
        const Mat rendered = (holes == 0) & (inner != 0);
        double maxErr = 0;
        minMaxLoc(err, nullptr, &maxErr, nullptr, nullptr, rendered);
        const double meanErr = mean(err, rendered)[0];
        EXPECT_LT(meanErr, (s == 0.5 ? kSlantedMeanErr[0] : kSlantedMeanErr[1]) * 1.5) << "max " << maxErr;
        Mat dErr;
        absdiff(Ds, Dc, dErr);
        double maxD = 0;
        minMaxLoc(dErr, nullptr, &maxD, nullptr, nullptr, rendered);
        // With D0 alone the right view's last ~12 columns are unknown to D0; setFillInvalid
        // gives them the background neighbour's d (constant 11.8 where the plane goes on
        // falling), and near the right border that guess wins the z-buffer by a little
        // (measured 0.015 px at s = 0.5). Without the fill the projection is exact.
        EXPECT_LE(maxD, 0.03);
        {
            Ptr<DisparityFirstWarper> exact = DisparityFirstWarper::create();
            exact->setInterpolation(INTER_LINEAR);
            exact->setFillInvalid(false);
            Mat v3, h3, D3;
            exact->warp(in.I0, in.I1, in.D0, Mat(), s, v3, h3, D3);
            absdiff(D3, Dc, dErr);
            minMaxLoc(dErr, nullptr, &maxD, nullptr, nullptr, (h3 == 0) & (inner != 0));
            EXPECT_LE(maxD, 1e-3);
            EXPECT_EQ(countNonZero((h3 != 0) & (inner != 0)), 0);
        }
        // the paper's single-pixel splat leaves the cracks (the reason for this warper)
        Mat v2, h2;
        ForwardWarper::create()->warp(in.I0, in.I1, in.D0, s, v2, h2);
        EXPECT_GT(countNonZero((h2 != 0) & (inner != 0)), 100);
        std::printf("slanted s %.2f: holes inside %d (splat %d), mean err %.3f, max err %.0f\n", s,
                    countNonZero((holes != 0) & (inner != 0)), countNonZero((h2 != 0) & (inner != 0)), meanErr, maxErr);
    }
}

// The default cubic interpolation is not exact on piecewise-linear textures (it is on
// integer positions): at s = 0.5 and odd d the samples sit half-way, where Keys' kernel
// departs from the linear ramp by 0.094 * (second difference). Bound: the measured mean
// absolute error (kCubicMeanErr) + 50 %.
TEST(DisparityFirstWarping, CubicInterpolationStaysClose)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 6, 21);
    const Rendered in = renderInputs(sc);
    Mat C, Dc;
    sc.render(0.5, C, Dc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    EXPECT_EQ(w->getInterpolation(), INTER_CUBIC);
    Mat view, holes, Ds;
    w->warp(in.I0, in.I1, in.D0, in.D1, 0.5, view, holes, Ds);
    const Mat rendered = (holes == 0) & (nearDepthEdges(Dc, 1) == 0);
    const Mat err = stereoview_test::maxAbsDiffPerPixel(view, C);
    const double meanErr = mean(err, rendered)[0];
    std::printf("cubic, fronto-parallel s 0.5: mean abs err %.3f\n", meanErr);
    EXPECT_LT(meanErr, kCubicMeanErr * 1.5);
}

// Crack closing works on the projected map: a surface with one- or two-pixel gaps (here from
// invalid source pixels) is closed; the disocclusion behind a real depth step is not.
TEST(DisparityFirstWarping, CracksCloseDepthGapsStay)
{
    const Size size(64, 4);
    Mat I0(size, CV_8UC1), I1(size, CV_8UC1);
    for (int x = 0; x < size.width; x++)
    {
        I0.col(x).setTo(Scalar(3 * x));
        I1.col(x).setTo(Scalar(3 * x));
    }
    // one surface at d 4, with invalid source pixels: 1 wide at x0 = 10, 2 wide at 20..21, 3 wide at 30..32
    Mat D0(size, CV_32F, Scalar(4.f));
    D0.colRange(10, 11).setTo(INVALID_DISPARITY);
    D0.colRange(20, 22).setTo(INVALID_DISPARITY);
    D0.colRange(30, 33).setTo(INVALID_DISPARITY);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Mat view, holes, Ds;
    // by default the invalid runs take the background neighbour (d 4 on both ends): no holes
    w->warp(I0, I1, D0, Mat(), 0.5, view, holes, Ds);
    EXPECT_EQ(countNonZero(holes.row(1).colRange(2, 60)), 0);
    // without that, the invalid pixels project nothing: cracks of 1-2 px close, 3 px stay
    w->setFillInvalid(false);
    w->setMixedPixelThreshold(0.0); // the depth steps below keep their edge pixels (see MixedPixels...)
    w->warp(I0, I1, D0, Mat(), 0.5, view, holes, Ds);
    // s = 0.5: x0 lands at x0 - 2 (d 4) and x0 - 6 (d 12)
    const uchar* h = holes.ptr<uchar>(1);
    const float* d = Ds.ptr<float>(1);
    EXPECT_EQ(h[8], 0);
    EXPECT_FLOAT_EQ(d[8], 4.f);
    EXPECT_EQ(h[18], 0);
    EXPECT_EQ(h[19], 0);
    EXPECT_FLOAT_EQ(d[19], 4.f);
    EXPECT_EQ(h[28] | h[29] | h[30], 255) << "a three-pixel gap is not a crack";
    // a real depth step: foreground left, background right, disoccluded at s > 0
    Mat D0b(size, CV_32F, Scalar(12.f));
    D0b.colRange(30, 64).setTo(2.f);
    w->warp(I0, I1, D0b, Mat(), 0.5, view, holes, Ds);
    // foreground x0 = 29 lands at 23, background x0 = 30 at 29: 24..28 are a real hole (5 px)
    for (int x = 24; x <= 28; x++)
        EXPECT_EQ(holes.at<uchar>(1, x), 255) << "x = " << x;
    EXPECT_EQ(holes.at<uchar>(1, 23), 0);
    EXPECT_EQ(holes.at<uchar>(1, 29), 0);
    // a step of 3 px at s = 0.5 opens a 1.5 px gap: still a depth gap (3 > gapThreshold 2)
    Mat D0c(size, CV_32F, Scalar(7.f));
    D0c.colRange(30, 64).setTo(4.f);
    w->warp(I0, I1, D0c, Mat(), 0.5, view, holes, Ds);
    EXPECT_GT(countNonZero(holes.row(1).colRange(26, 29)), 0) << "a depth gap of 3 px must stay a hole";
    // ... and with gapThreshold 4 the same step is one surface
    w->setGapThreshold(4.0);
    w->warp(I0, I1, D0c, Mat(), 0.5, view, holes, Ds);
    EXPECT_EQ(countNonZero(holes.row(1).colRange(2, 60)), 0);
}

/* setMixedPixelThreshold (default 6): the background pixel beside a nearer neighbour (a step
   of more than the threshold) carries foreground colour in real images. It is neither
   projected nor seen, nor is the next background pixel (2 px, the visibility test's edge
   radius), so where only their camera sees them the view has holes there (for HoleHandler's
   background fill), not a ghost of the foreground's colour. Rows of 64 px: the
   background at d 2, a foreground at d 12 (or 6) on left columns 20..29, the left pixel 30 half
   foreground colour; the right camera is blinded (invalid D1, no fill) where it would see that
   point, so only the left camera could render it. */
TEST(DisparityFirstWarping, MixedPixelsAreNeitherProjectedNorSeen)
{
    const Size size(64, 4);
    auto background = [](int X) { return 100 + 2 * X; }; // colour of the background point at left x0 = X
    for (float fg : { 12.f, 6.f })
    {
        SCOPED_TRACE(format("foreground d %g, step %g", fg, fg - 2.f));
        Mat I0(size, CV_8UC1), I1(size, CV_8UC1), D0(size, CV_32F, Scalar(2.f)), D1(size, CV_32F, Scalar(2.f));
        const int f1 = 20 - (int)fg, f2 = 30 - (int)fg; // the foreground in the right view
        for (int x = 0; x < size.width; x++)
        {
            I0.col(x).setTo(Scalar(x >= 20 && x < 30 ? 20 : background(x)));
            I1.col(x).setTo(Scalar(x >= f1 && x < f2 ? 20 : background(x + 2)));
        }
        I0.col(30).setTo(Scalar((20 + background(30)) / 2)); // the mixed pixel
        D0.colRange(20, 30).setTo(fg);
        D1.colRange(f1, f2).setTo(fg);
        D1.colRange(24, 34).setTo(INVALID_DISPARITY); // the right camera does not see x0 = 30 (x1 = 28)
        Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
        EXPECT_EQ(w->getMixedPixelThreshold(), 6.0);
        w->setFillInvalid(false);
        Mat view, holes, Ds;
        // x0 = 30, 31, 32 (d 2) land at 29, 30, 31 at s = 0.5
        w->setMixedPixelThreshold(0.0);
        w->warp(I0, I1, D0, D1, 0.5, view, holes, Ds);
        EXPECT_EQ(holes.at<uchar>(1, 29), 0) << "off: the mixed pixel is rendered";
        EXPECT_EQ(view.at<uchar>(1, 29), (20 + background(30)) / 2);
        EXPECT_EQ(view.at<uchar>(1, 30), background(31));
        w->setMixedPixelThreshold(6.0);
        w->warp(I0, I1, D0, D1, 0.5, view, holes, Ds);
        EXPECT_EQ(holes.at<uchar>(1, 31), 0);
        EXPECT_EQ(view.at<uchar>(1, 31), background(32)) << "the background beyond 2 px of the step is rendered";
        if (fg - 2.f > 6.f)
        {
            // the two background pixels within 2 px of a step of 10 > 6 leave holes
            for (int x = 29; x <= 30; x++)
            {
                EXPECT_EQ(holes.at<uchar>(1, x), 255) << "x = " << x;
                EXPECT_EQ(Ds.at<float>(1, x), INVALID_DISPARITY) << "x = " << x;
            }
        }
        else
        {
            EXPECT_EQ(holes.at<uchar>(1, 29), 0) << "a step of 4 <= 6 is not a depth edge of mixed pixels";
            EXPECT_EQ(view.at<uchar>(1, 29), (20 + background(30)) / 2);
            EXPECT_EQ(view.at<uchar>(1, 30), background(31));
        }
        // the foreground itself is rendered either way
        EXPECT_EQ(countNonZero(holes.row(1).colRange(20 - (int)fg / 2, 30 - (int)fg / 2)), 0);
    }
}

/* The true D0, D1 of the six 2005 scenes (unknown truth invalid, the default fill) through
   DisparityFirstWarper + HoleHandler (FILL_FROM_VIEW_BACKGROUND), centre view: NRMSE all per
   scene at most the measured value + 3 %. The mixed-pixel rule is what brings the mean from
   1.047 (off) to 0.847, and filling the unknown runs on a depth edge's occluding side from the
   nearer surface's silhouette (by colour) instead of the background from 0.912 (every run the
   background: the maps filled beforehand, setFillInvalid(false)) to 0.847 (doc/evaluation.md,
   "True disparities + our back end"). With D0 alone (the defaults), per scene at most the
   measured value + 3 %; the colour test of the right camera's map made from D0 brings the mean
   from 1.430 (setRightConsistencyThreshold(0)) to 1.260. */
TEST(DisparityFirstWarping, TrueMapsOfTheMiddleburyScenes)
{
    SKIP_WITHOUT_MIDDLEBURY("Art/view3.png");
    struct TrueScene
    {
        const char *name, *d0, *d1;
        double nrmseOn, nrmseOff; // measured, mixedPixelThreshold 6 and 0
        double nrmseAlone;        // measured, D0 alone (defaults)
    };
    const TrueScene scenes[] = { { "Art", "disp1.png", "disp5.png", 1.1296, 1.9084, 1.8367 },
                                 { "Books", "disp1.png", "disp5.png", 0.7020, 0.7109, 0.7995 },
                                 { "Dolls", "disp1.png", "disp5.png", 0.6754, 0.7461, 1.4459 },
                                 { "Laundry", "disp1_.png", "disp5_.png", 0.9881, 1.0017, 1.3445 },
                                 { "Moebius", "disp1.png", "disp5.png", 0.7170, 0.7153, 0.9192 },
                                 { "Reindeer", "disp1.png", "disp5.png", 0.8667, 1.2001, 1.2156 } };
    double meanOn = 0, meanOff = 0, meanFilled = 0, meanAlone = 0, meanAloneOff = 0;
    for (const TrueScene& sc : scenes)
    {
        const std::string dir = stereoview_test::middleburyDir() + "/" + sc.name + "/";
        const Mat L = stereoview_io::readImage(dir + "view1.png"), C = stereoview_io::readImage(dir + "view3.png"),
                  R = stereoview_io::readImage(dir + "view5.png");
        const Mat D0 = trueHalfSizeDisparity(dir + sc.d0), D1 = trueHalfSizeDisparity(dir + sc.d1);
        ASSERT_FALSE(L.empty() || C.empty() || R.empty() || D0.empty() || D1.empty()) << sc.name;
        Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
        Ptr<HoleHandler> hh = HoleHandler::create();
        hh->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
        double e[2];
        for (int on = 0; on < 2; on++)
        {
            w->setMixedPixelThreshold(on ? 6.0 : 0.0);
            Mat view, holes, Ds;
            w->warp(L, R, D0, D1, 0.5, view, holes, Ds);
            hh->handle(L, R, 0.5, view, holes, Ds);
            e[on] = computeNRMSE(view, C);
        }
        // every unknown run filled from the background (the rule before 2026-12-20)
        Mat f0 = D0.clone(), f1 = D1.clone();
        cv::stereoview::detail::fillInvalidDisparities(f0, Mat(), false, 0.f);
        cv::stereoview::detail::fillInvalidDisparities(f1, Mat(), true, 0.f);
        w->setFillInvalid(false);
        Mat view, holes, Ds;
        w->warp(L, R, f0, f1, 0.5, view, holes, Ds);
        hh->handle(L, R, 0.5, view, holes, Ds);
        const double filled = computeNRMSE(view, C);
        // D0 alone, with and without the colour test of the right camera's map made from it
        w->setFillInvalid(true);
        double alone[2];
        for (int on = 0; on < 2; on++)
        {
            w->setRightConsistencyThreshold(on ? 15.0 : 0.0);
            w->warp(L, R, D0, 0.5, view, holes, Ds);
            hh->handle(L, R, 0.5, view, holes, Ds);
            alone[on] = computeNRMSE(view, C);
        }
        std::printf("true D0, D1 %-8s NRMSE all: mixed pixels kept %.4f, dropped %.4f; every unknown run filled %.4f; "
                    "true D0 alone %.4f, without the right map's colour test %.4f\n",
                    sc.name, e[0], e[1], filled, alone[1], alone[0]);
        EXPECT_LE(alone[1], sc.nrmseAlone * 1.03) << sc.name;
        meanAlone += alone[1] / 6;
        meanAloneOff += alone[0] / 6;
        EXPECT_LE(e[1], sc.nrmseOn * 1.03) << sc.name;
        EXPECT_LE(e[0], sc.nrmseOff * 1.03) << sc.name;
        meanOn += e[1] / 6;
        meanOff += e[0] / 6;
        meanFilled += filled / 6;
    }
    EXPECT_LE(meanOn, 0.8465 * 1.03);
    EXPECT_GT(meanOff - meanOn, 0.15) << "the mixed-pixel rule no longer pays (measured 1.047 -> 0.847)";
    EXPECT_GT(meanFilled - meanOn, 0.04) << "the edge runs' rule no longer pays (measured 0.912 -> 0.847)";
    EXPECT_LE(meanAlone, 1.2602 * 1.03);
    EXPECT_GT(meanAloneOff - meanAlone, 0.085) << "the right map's colour test no longer pays (measured 1.430 -> 1.260)";
}

/* The left-right check's rejected runs of estimated maps (the synthesizer's
   DISPARITY_FIRST_WARPING): with the images, a run beside a depth step where its camera has no
   half-occlusions is the nearer surface's silhouette first (detail::crossCheckDisparities). On
   Art (sq front ends at s = 0 and 1, 128 disparities; the renderer and hole handling with the
   chain's settings), NRMSE nonocc of the centre view at most the measured value + 3 %, and the rule
   must beat the background throughout by at least half the measured gain. */
TEST(DisparityFirstWarping, RejectedRunsTakeTheSilhouetteOnArt)
{
    SKIP_WITHOUT_MIDDLEBURY("Art/view3.png");
    const std::string dir = stereoview_test::middleburyDir() + "/Art/";
    const Mat L = stereoview_io::readImage(dir + "view1.png"), C = stereoview_io::readImage(dir + "view3.png"),
              R = stereoview_io::readImage(dir + "view5.png");
    ASSERT_FALSE(L.empty() || C.empty() || R.empty());
    const Mat T0 = trueHalfSizeDisparity(dir + "disp1.png"), T1 = trueHalfSizeDisparity(dir + "disp5.png");
    ASSERT_FALSE(T0.empty() || T1.empty());
    Mat nonocc;
    computeNonOccludedMask(T0, T1, 0.5, nonocc);
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sq"), 128);
    est->setDerivativeWeight(0.5); // the disparity-first mode's front end
    Mat D0, D1;
    est->compute(L, R, D0, 0.0);
    est->compute(L, R, D1, 1.0);
    double e[2];
    for (int silhouette = 0; silhouette < 2; silhouette++)
    {
        Mat c0 = D0.clone(), c1 = D1.clone();
        cv::stereoview::detail::crossCheckDisparities(c0, c1, 2.f, silhouette ? L : Mat(), silhouette ? R : Mat());
        Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create(40.0);
        w->setFillInvalid(false);
        w->setPhotometricHoles(true);
        Ptr<HoleHandler> hh = HoleHandler::create();
        hh->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
        hh->setBoundarySmoothing(true);
        Mat view, holes, Ds;
        w->warp(L, R, c0, c1, 0.5, view, holes, Ds);
        hh->handle(L, R, 0.5, view, holes, Ds);
        e[silhouette] = computeNRMSE(view, C, nonocc);
    }
    std::printf("Art, sq, estimated D0, D1: NRMSE nonocc, rejected runs the background %.4f, the silhouette first "
                "%.4f\n", e[0], e[1]);
    EXPECT_LE(e[1], kArtSilhouette * 1.03);
    EXPECT_GT(e[0] - e[1], 0.5 * (kArtBackground - kArtSilhouette)) << "the silhouette rule no longer pays";
}

/* setFillInvalid (default on): a run of invalid pixels takes the smaller of the valid
   disparities at its two ends, the one end at the image border; a row without any valid pixel
   stays invalid. A run on the side of a depth step (ends differing by more than gapThreshold)
   where its camera has no half-occlusions (right of the nearer surface in D0, left of it in D1)
   is the nearer surface's silhouette first: from the nearer end inwards, the nearer disparity
   while the colour is at least as close to the nearer end's pixel as to the farther end's. At
   s = 0 the view's disparity is D0 as projected, so it shows the fill; at s = 1 D1's. The UMat
   path (test/ocl) agrees. */
TEST(DisparityFirstWarping, InvalidRunsTakeTheBackgroundNeighbour)
{
    const Size size(48, 3);
    Mat I(size, CV_8UC1, Scalar(50)); // background grey 50, the nearer surface 200
    I.row(0).colRange(20, 30).setTo(200);
    I.row(0).colRange(30, 33).setTo(190); // right of the surface: its silhouette, then background
    I.row(0).colRange(33, 36).setTo(60);
    I.row(0).colRange(14, 18).setTo(55);  // left of it: background, then its silhouette
    I.row(0).colRange(18, 20).setTo(195);
    Mat D0(size, CV_32F, Scalar(4.f));
    D0.row(0).colRange(20, 30).setTo(12.f);          // foreground
    D0.row(0).colRange(30, 36).setTo(INVALID_DISPARITY); // right of it
    D0.row(0).colRange(14, 20).setTo(INVALID_DISPARITY); // left of it
    D0.row(0).colRange(0, 3).setTo(INVALID_DISPARITY);   // at the border: its one end, 4
    D0.row(1).colRange(40, 48).setTo(INVALID_DISPARITY); // border, after a 9
    D0.row(1).colRange(30, 40).setTo(9.f);
    D0.row(2).setTo(INVALID_DISPARITY);                  // nothing valid
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    ASSERT_TRUE(w->getFillInvalid());
    Mat view, holes, Ds;
    w->warp(I, I, D0, D0, 0.0, view, holes, Ds);
    Mat expect = D0.clone();
    expect.row(0).colRange(0, 3).setTo(4.f);
    expect.row(1).colRange(40, 48).setTo(9.f);
    expect.row(2).setTo(INVALID_DISPARITY);
    // the left camera: its half-occlusion (left of the nearer surface) takes the background; the
    // run right of it, where it has none, is the silhouette while the colour says so
    Mat expectLeft = expect.clone();
    expectLeft.row(0).colRange(14, 20).setTo(4.f);
    expectLeft.row(0).colRange(30, 33).setTo(12.f);
    expectLeft.row(0).colRange(33, 36).setTo(4.f);
    EXPECT_EQ(norm(Ds, expectLeft, NORM_INF), 0.0);
    w->warp(I, I, D0, D0, 1.0, view, holes, Ds); // the view's disparity is D1 at s = 1
    Mat expectRight = expect.clone(); // mirrored for the right camera
    expectRight.row(0).colRange(30, 36).setTo(4.f);
    expectRight.row(0).colRange(14, 18).setTo(4.f);
    expectRight.row(0).colRange(18, 20).setTo(12.f);
    EXPECT_EQ(norm(Ds, expectRight, NORM_INF), 0.0);
    // the same colours as float, and as 3 channels: the same fill
    Mat If, I3;
    I.convertTo(If, CV_32F);
    cvtColor(I, I3, COLOR_GRAY2BGR);
    for (const Mat& J : { If, I3 })
    {
        w->warp(J, J, D0, D0, 0.0, view, holes, Ds);
        EXPECT_EQ(norm(Ds, expectLeft, NORM_INF), 0.0) << typeToString(J.type());
        w->warp(J, J, D0, D0, 1.0, view, holes, Ds);
        EXPECT_EQ(norm(Ds, expectRight, NORM_INF), 0.0) << typeToString(J.type());
    }
    // a step within gapThreshold is one surface: both runs filled
    w->setGapThreshold(8.5);
    w->warp(I, I, D0, D0, 0.0, view, holes, Ds);
    expect.row(0).colRange(14, 20).setTo(4.f);
    expect.row(0).colRange(30, 36).setTo(4.f);
    EXPECT_EQ(norm(Ds, expect, NORM_INF), 0.0);
    w->setGapThreshold(2.0);
    w->setFillInvalid(false);
    w->warp(I, I, D0, D0, 0.0, view, holes, Ds);
    EXPECT_EQ(norm(Ds, D0, NORM_INF), 0.0);
}

/* What the fill is for: a block of unknown disparities inside a textured background (as
   ground truth and StereoSGBM leave them) is rendered from the cameras, right to the
   interpolation error, instead of becoming a hole for HoleHandler. */
/* Without D1 the right camera's map is D0 projected to s = 1. A box beyond the left image's
   right border (left-image x0 >= 156 of 160, d = 12, over a background at d = 4) fills the right
   view's last 16 columns, but D0 holds only its first 4 columns; the projection puts background
   where the right camera sees the box, and the fill of the rest of the row takes the background
   neighbour. The colour test (setRightConsistencyThreshold) drops the background pixels whose
   left colour disagrees with the right one, so that the fill carries the box's disparity in from
   its visible edge. In the view the box covers [150, 160); its columns [154, 160) are the ones
   D0 does not describe. Measured there: 222 / 288 pixels at d = 12 with the test (a row keeps
   the background where one of its four wrongly projected pixels passes the test by chance),
   0 without; mean per-pixel max error 14.5 against 70.0 grey levels. */
TEST(DisparityFirstWarping, RightConsistencyFindsWhatOnlyTheRightCameraSees)
{
    const Scene sc = stereoview_test::boxBeyondTheLeftBorder();
    Rendered in = renderInputs(sc);
    Mat C, Dc;
    sc.render(0.5, C, Dc);
    const Rect strip(154, 0, 6, 48);
    ASSERT_EQ(countNonZero(Dc(Rect(150, 0, 10, 48)) == 12.f), 10 * 48);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    w->setInterpolation(INTER_LINEAR);
    EXPECT_EQ(w->getRightConsistencyThreshold(), 15.0);
    int onBox[2];
    double err[2];
    for (int on = 0; on < 2; on++)
    {
        w->setRightConsistencyThreshold(on ? 15.0 : 0.0);
        Mat view, holes, Ds;
        w->warp(in.I0, in.I1, in.D0, 0.5, view, holes, Ds);
        onBox[on] = countNonZero(Ds(strip) == 12.f);
        err[on] = mean(stereoview_test::maxAbsDiffPerPixel(view, C)(strip))[0];
    }
    std::printf("box columns D0 misses: %d / %d pixels at d = 12 with the colour test, %d without; mean max error "
                "%.1f / %.1f\n", onBox[1], strip.area(), onBox[0], err[1], err[0]);
    EXPECT_GE(onBox[1], strip.area() * 7 / 10);
    EXPECT_EQ(onBox[0], 0);
    EXPECT_LT(err[1], err[0] * 0.5);
}

TEST(DisparityFirstWarping, UnknownDisparitiesAreRenderedFromTheCameras)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 6, 21);
    Rendered in = renderInputs(sc);
    const Rect unknown(60, 115, 16, 20); // in the background, below the box (rows 36..108)
    in.D0(unknown).setTo(INVALID_DISPARITY);
    in.D1(unknown).setTo(INVALID_DISPARITY);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    w->setInterpolation(INTER_LINEAR);
    Mat C, Dc, view, holes, Ds;
    sc.render(0.5, C, Dc);
    w->warp(in.I0, in.I1, in.D0, in.D1, 0.5, view, holes, Ds);
    // D0's block lands at x0 - 3 (d = 6), D1's at x1 + 3: the view's [63, 73) is unknown to both
    const Rect inView(unknown.x - 3, unknown.y, unknown.width + 6, unknown.height), both(63, 115, 10, 20);
    EXPECT_EQ(countNonZero(holes(inView)), 0);
    double maxErr = 0;
    minMaxLoc(stereoview_test::maxAbsDiffPerPixel(view, C)(inView), nullptr, &maxErr);
    EXPECT_LE(maxErr, 1.0);
    w->setFillInvalid(false);
    w->warp(in.I0, in.I1, in.D0, in.D1, 0.5, view, holes, Ds);
    EXPECT_EQ(countNonZero(holes(both)), both.area());
}

/* setPhotometricHoles, the rule itself: a rendered pixel whose samples I0(x + s d) and
   I1(x - (1-s) d), both inside, differ by more than colorThreshold (luma-weighted) is a hole
   that keeps its projected disparity; every other rendered pixel stays as it was. Even
   disparities at s = 0.5: integer sample positions, so the test recomputes the samples exactly.
   A thin strip of the background is given a wrong disparity in both maps (the maps agree, so
   it is projected as seen): without photometric holes it renders the wrong texture; with
   them its inconsistent pixels become holes between right neighbours, and HoleHandler's
   cameras' fill brings the strip much closer to the truth. Measured: printed. */
TEST(DisparityFirstWarping, PhotometricHolesCatchAWrongDisparity)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 6, 20);
    Rendered in = renderInputs(sc);
    const Rect strip(40, 112, 3, 24); // background (d = 6), below the box
    in.D0(strip).setTo(14.f);
    in.D1(strip - Point(14, 0)).setTo(14.f); // the same points, matched with d = 14
    Mat C, Dc;
    sc.render(0.5, C, Dc);
    const double l = 40.0;
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create(l, 2.0, INTER_LINEAR);
    Mat vOff, hOff, dOff, vOn, hOn, dOn;
    w->warp(in.I0, in.I1, in.D0, in.D1, 0.5, vOff, hOff, dOff);
    w->setPhotometricHoles(true);
    w->warp(in.I0, in.I1, in.D0, in.D1, 0.5, vOn, hOn, dOn);
    int photometric = 0;
    for (int y = 0; y < C.rows; y++)
        for (int x = 0; x < C.cols; x++)
        {
            if (hOff.at<uchar>(y, x))
            {
                ASSERT_NE(hOn.at<uchar>(y, x), 0) << x << "," << y; // an unseen pixel stays a hole
                continue;
            }
            const float d = dOff.at<float>(y, x);
            ASSERT_EQ(d, std::floor(d)) << "an integer disparity: exact samples";
            const int x0 = x + (int)(d / 2), x1 = x - (int)(d / 2);
            bool inconsistent = false;
            if (x0 < C.cols && x1 >= 0)
            {
                const Vec3b a = in.I0.at<Vec3b>(y, x0), b = in.I1.at<Vec3b>(y, x1);
                const double diff = 0.114 * std::abs(a[0] - b[0]) + 0.587 * std::abs(a[1] - b[1]) +
                                    0.299 * std::abs(a[2] - b[2]); // the module's luma weights
                if (std::abs(diff - l) < 1e-3)
                    continue; // on the threshold: float rounding decides
                inconsistent = diff > l;
            }
            ASSERT_EQ(hOn.at<uchar>(y, x) != 0, inconsistent) << x << "," << y;
            ASSERT_EQ(dOn.at<float>(y, x), d) << x << "," << y; // the disparity is kept
            if (inconsistent)
                photometric++;
            else
                ASSERT_EQ(vOn.at<Vec3b>(y, x), vOff.at<Vec3b>(y, x)) << x << "," << y;
        }
    // the wrong strip lands at x - 7 in the view; the only other inconsistent pixels are those
    // one camera sees (the other samples the occluder: half-occlusions become holes too)
    const Rect inView(strip.x - 7, strip.y, strip.width, strip.height);
    EXPECT_GT(countNonZero(hOn(inView)), inView.area() / 2);
    Mat expected = sc.visibleFromInput(0.5, true) != sc.visibleFromInput(0.5, false);
    expected(inView).setTo(255);
    EXPECT_EQ(countNonZero((hOn != 0) & (hOff == 0) & (expected == 0)), 0);
    EXPECT_GT(countNonZero((hOn != 0) & (hOff == 0) & (expected != 0)), 0);
    Ptr<HoleHandler> hh = HoleHandler::create();
    hh->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND); // as the synthesizer: cameras' fill here
    hh->handle(in.I0, in.I1, 0.5, vOff, hOff, dOff);
    hh->handle(in.I0, in.I1, 0.5, vOn, hOn, dOn);
    const double errOff = mean(stereoview_test::maxAbsDiffPerPixel(vOff, C)(inView))[0],
                 errOn = mean(stereoview_test::maxAbsDiffPerPixel(vOn, C)(inView))[0];
    std::printf("wrong strip: %d photometric holes, mean abs error %.2f without, %.2f with\n", photometric, errOff,
                errOn);
    EXPECT_LT(errOn, 0.5 * errOff);
}

TEST(DisparityFirstWarping, StereoSGBMInput)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 6, 20);
    const Rendered in = renderInputs(sc);
    Ptr<StereoSGBM> sgbm = StereoSGBM::create(0, 32, 5);
    Mat d16;
    sgbm->compute(in.I0, in.I1, d16);
    ASSERT_EQ(d16.type(), CV_16SC1);
    Mat d32;
    d16.convertTo(d32, CV_32F, 1.0 / 16);
    d32.setTo(INVALID_DISPARITY, d16 < 0);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Mat v16, h16, D16, v32, h32, D32;
    w->warp(in.I0, in.I1, d16, 0.5, v16, h16, D16);
    w->warp(in.I0, in.I1, d32, 0.5, v32, h32, D32);
    EXPECT_EQ(norm(v16, v32, NORM_INF), 0.0);
    EXPECT_EQ(norm(h16, h32, NORM_INF), 0.0);
    // the view is usable: after hole handling close to the truth
    HoleHandler::create()->handle(in.I0, in.I1, 0.5, v16, h16, D16);
    Mat C, Dc;
    sc.render(0.5, C, Dc);
    const double e = computeNRMSE(v16, C);
    std::printf("SGBM D0: NRMSE all %.4f\n", e);
    EXPECT_LT(e, 1.0);
}

/* Maps that neither the fill nor the left-right check changes are read in place: the caller's
   D0 and D1 stay as they were, and a viewDisparity output that is the very same Mat as D0 or
   D1 gives the view of separate outputs. */
TEST(DisparityFirstWarping, MapsReadInPlaceStayUnchangedAndMayBeTheOutput)
{
    const Scene sc = stereoview_test::frontoParallelScene(3, Size(128, 64), 6, 20);
    const Rendered in = renderInputs(sc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    w->setFillInvalid(false);
    Mat d0 = in.D0.clone(), d1 = in.D1.clone();
    d0(Rect(10, 10, 5, 3)).setTo(INVALID_DISPARITY); // unknown pixels stay unknown (no fill)
    const Mat d0Before = d0.clone(), d1Before = d1.clone();
    Mat v, h, ds;
    w->warp(in.I0, in.I1, d0, d1, 0.4, v, h, ds);
    EXPECT_EQ(std::memcmp(d0.data, d0Before.data, d0.total() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(d1.data, d1Before.data, d1.total() * sizeof(float)), 0);
    // the fill and the check work on copies
    Ptr<DisparityFirstWarper> filling = DisparityFirstWarper::create();
    filling->setCrossCheck(true);
    Mat vf, hf;
    filling->warp(in.I0, in.I1, d0, d1, 0.4, vf, hf);
    EXPECT_EQ(std::memcmp(d0.data, d0Before.data, d0.total() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(d1.data, d1Before.data, d1.total() * sizeof(float)), 0);
    for (int which = 0; which < 2; which++)
    {
        Mat a0 = d0Before.clone(), a1 = d1Before.clone(), va, ha;
        Mat& out = which == 0 ? a0 : a1;
        w->warp(in.I0, in.I1, a0, a1, 0.4, va, ha, out);
        EXPECT_EQ(norm(va, v, NORM_INF), 0.0) << (which == 0 ? "viewDisparity = D0" : "viewDisparity = D1");
        EXPECT_EQ(norm(ha, h, NORM_INF), 0.0);
        EXPECT_EQ(std::memcmp(out.data, ds.data, ds.total() * sizeof(float)), 0);
    }
}

TEST(DisparityFirstWarping, BadInputIsRejected)
{
    const Scene sc = stereoview_test::frontoParallelScene(1, Size(64, 32), 4, 8);
    const Rendered in = renderInputs(sc);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Mat v, h;
    auto expectError = [&](const Mat& D0, const Mat& D1, const char* what) {
        try
        {
            w->warp(in.I0, in.I1, D0, D1, 0.5, v, h);
            ADD_FAILURE() << "no exception for " << what;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    expectError(Mat(), in.D1, "leftDisparity (D0) is empty");
    expectError(in.D0(Rect(0, 0, 63, 32)).clone(), in.D1, "leftDisparity (D0) is 63x32");
    expectError(in.D0, in.D1(Rect(0, 0, 64, 31)).clone(), "rightDisparity (D1) is 64x31");
    Mat d16;
    in.D1.convertTo(d16, CV_16S, 16);
    expectError(in.D0, d16, "rightDisparity (D1) has type CV_16SC1 but leftDisparity (D0) CV_32FC1");
    Mat d8;
    in.D0.convertTo(d8, CV_8U);
    expectError(d8, Mat(), "leftDisparity (D0) has type CV_8UC1");
    Mat nan = in.D0.clone();
    nan.at<float>(3, 5) = std::numeric_limits<float>::quiet_NaN();
    expectError(nan, in.D1, "leftDisparity (D0)(5, 3) = nan");
    Mat neg = in.D1.clone();
    neg.at<float>(2, 7) = -3.f;
    expectError(in.D0, neg, "rightDisparity (D1)(7, 2) = -3");
    Mat big = in.D0.clone();
    big.at<float>(1, 1) = 64.f;
    expectError(big, in.D1, "beyond the disparity range");
    Mat inf = in.D1.clone();
    inf.at<float>(0, 0) = std::numeric_limits<float>::infinity();
    expectError(in.D0, inf, "rightDisparity (D1)(0, 0) = inf");
    EXPECT_THROW(w->warp(in.I0, in.I1, in.D0, in.D1, 1.5, v, h), cv::Exception);
    EXPECT_THROW(w->warp(in.I0, in.I1, in.D0, in.D1, std::nan(""), v, h), cv::Exception);
    try
    {
        w->setColorThreshold(-1);
        ADD_FAILURE() << "colorThreshold -1 accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("colorThreshold = -1"), std::string::npos) << e.what();
    }
    try
    {
        w->setGapThreshold(0);
        ADD_FAILURE() << "gapThreshold 0 accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("gapThreshold = 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(DisparityFirstWarper::create(std::nan("")), cv::Exception);
    EXPECT_THROW(DisparityFirstWarper::create(20, -2), cv::Exception);
    EXPECT_EQ(w->getColorThreshold(), 80.0);
    try
    {
        w->setInterpolation(INTER_NEAREST);
        ADD_FAILURE() << "INTER_NEAREST accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("interpolation = 0"), std::string::npos) << e.what();
    }
    EXPECT_EQ(w->getGapThreshold(), 2.0);
    // the thresholds in pixels or grey levels: negative, NaN or infinite rejected by name, the
    // value kept
    typedef void (DisparityFirstWarper::*Setter)(double);
    typedef double (DisparityFirstWarper::*Getter)() const;
    auto rejectsBadValues = [&](Setter set, Getter get, const std::string& name, double kept) {
        for (double bad : { -1.0, std::nan(""), std::numeric_limits<double>::infinity() })
        {
            try
            {
                ((*w).*set)(bad);
                ADD_FAILURE() << name << " " << bad << " accepted";
            }
            catch (const cv::Exception& e)
            {
                EXPECT_NE(std::string(e.what()).find(name + " = "), std::string::npos) << e.what();
            }
        }
        EXPECT_EQ(((*w).*get)(), kept) << name;
    };
    rejectsBadValues(&DisparityFirstWarper::setMixedPixelThreshold, &DisparityFirstWarper::getMixedPixelThreshold,
                     "mixedPixelThreshold", 6.0);
    rejectsBadValues(&DisparityFirstWarper::setRightConsistencyThreshold,
                     &DisparityFirstWarper::getRightConsistencyThreshold, "rightConsistencyThreshold", 15.0);
}

TEST(DisparityFirstWarping, ReadWriteRoundTrip)
{
    Ptr<DisparityFirstWarper> a = DisparityFirstWarper::create(35.0, 1.5, INTER_LINEAR);
    auto b = stereoview_test::roundTrip(*a);
    EXPECT_EQ(b->getColorThreshold(), 35.0);
    EXPECT_EQ(b->getInterpolation(), (int)INTER_LINEAR);
    EXPECT_EQ(b->getGapThreshold(), 1.5);
    EXPECT_TRUE(b->getFillInvalid());
    EXPECT_FALSE(b->getPhotometricHoles());
    EXPECT_EQ(b->getMixedPixelThreshold(), 6.0);
    EXPECT_EQ(b->getRightConsistencyThreshold(), 15.0);
    a->setFillInvalid(false);
    a->setPhotometricHoles(true);
    a->setMixedPixelThreshold(0.0);
    a->setRightConsistencyThreshold(22.5);
    auto c = stereoview_test::roundTrip(*a);
    EXPECT_FALSE(c->getFillInvalid());
    EXPECT_TRUE(c->getPhotometricHoles());
    EXPECT_EQ(c->getMixedPixelThreshold(), 0.0);
    EXPECT_EQ(c->getRightConsistencyThreshold(), 22.5);
    EXPECT_EQ(b->getDefaultName(), "StereoView.DisparityFirstWarper");
    // a node of another algorithm is refused
    Ptr<HoleHandler> hh = HoleHandler::create();
    EXPECT_THROW(stereoview_test::readBack(*hh, *b), cv::Exception);
    // the synthesizer keeps its mode
    Ptr<ViewSynthesizer> s1 = ViewSynthesizer::create(createCostAggregator("sq"), DISPARITY_FIRST_WARPING, 16);
    auto s2 = stereoview_test::roundTrip(*s1);
    EXPECT_EQ(s2->getMode(), DISPARITY_FIRST_WARPING);
}

// The synthesizer mode: D0 and D1 once per frame; every view of synthesizeViews equals the
// single-view synthesize() at its position, and beats the paper's splat on the layered scene.
TEST(DisparityFirstWarping, SynthesizerModeRendersManyViews)
{
    const Scene sc = stereoview_test::layeredScene();
    const Rendered in = renderInputs(sc);
    Mat C, Dc;
    sc.render(0.5, C, Dc);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), DISPARITY_FIRST_WARPING, 32);
    Ptr<ViewSynthesizer> splat = ViewSynthesizer::create(createCostAggregator("tr"), FORWARD_WARPING, 32);
    const std::vector<double> pos = { 0.0, 0.25, 0.5, 0.75, 1.0 };
    std::vector<Mat> views;
    vs->synthesizeViews(in.I0, in.I1, pos, views);
    ASSERT_EQ(views.size(), pos.size());
    for (size_t i = 0; i < pos.size(); i++)
    {
        Mat one, d, h;
        vs->synthesize(in.I0, in.I1, pos[i], one, d, h);
        EXPECT_EQ(norm(one, views[i], NORM_INF), 0.0) << "s = " << pos[i];
    }
    // the caller's views of the right size are written in place (no copy out), with the same pictures
    std::vector<const uchar*> buffers;
    std::vector<Mat> before;
    for (const Mat& v : views)
    {
        buffers.push_back(v.data);
        before.push_back(v.clone());
    }
    vs->synthesizeViews(in.I0, in.I1, pos, views);
    for (size_t i = 0; i < pos.size(); i++)
    {
        EXPECT_EQ(views[i].data, buffers[i]) << "s = " << pos[i];
        EXPECT_EQ(norm(views[i], before[i], NORM_INF), 0.0) << "s = " << pos[i];
    }
    Mat a, b;
    vs->synthesize(in.I0, in.I1, 0.5, a);
    splat->synthesize(in.I0, in.I1, 0.5, b);
    const double ea = computeNRMSE(a, C), eb = computeNRMSE(b, C);
    std::printf("layered scene centre view, tr: disparity-first %.4f, splat %.4f\n", ea, eb);
    EXPECT_LT(ea, eb);
    // UMat in and out (the device chain when OpenCL is in use): the same picture
    UMat uL, uR, uv;
    in.I0.copyTo(uL);
    in.I1.copyTo(uR);
    vs->synthesize(uL, uR, 0.5, uv);
    EXPECT_EQ(norm(uv.getMat(ACCESS_READ), a, NORM_INF), 0.0);
}
