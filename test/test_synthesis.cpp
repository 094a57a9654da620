// The whole chain: synthetic layered scenes with an exact centre view (every aggregator x
// mode), many views, per-stage times, persistence, and Middlebury regression (Teddy, Cones).
#include "test_validation_common.hpp"

namespace {
using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

const char* kAggregators[5] = { "sq", "sh", "bo", "tr", "aw" };

struct ModeCase { int mode; const char* name; };
const ModeCase kModes[2] = { { FORWARD_WARPING, "forward" }, { INVERSE_WARPING, "inverse" } };

// NRMSE (all) of the centre view of stereoview_test::layeredScene(), measured per
// aggregator (sq, sh, bo, tr, aw) and mode; thresholds = measured + 25 % + 0.02.
const double kSyntheticNrmse[2][5] = {
    /* forward */ { 1.3505, 1.4183, 1.3457, 1.4212, 1.2880 },
    /* inverse */ { 0.6212, 0.6258, 0.6505, 0.6379, 0.7289 },
};

TEST(Synthesis, SyntheticLayeredSceneCentreView)
{
    Scene sc = stereoview_test::layeredScene();
    Mat L, R, C, dl, dr, dc;
    sc.renderEnds(L, dl, R, dr);
    sc.render(0.5, C, dc);
    for (int m = 0; m < 2; m++)
        for (int a = 0; a < 5; a++)
        {
            Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator(kAggregators[a]), kModes[m].mode, 32);
            Mat view, disparity, holes;
            synth->synthesize(L, R, 0.5, view, disparity, holes);
            ASSERT_EQ(view.type(), L.type());
            ASSERT_EQ(disparity.type(), CV_32FC1);
            ASSERT_EQ(holes.type(), CV_8UC1);
            const double e = computeNRMSE(view, C);
            std::printf("synthetic %s %s nrmse_all %.4f holes %d\n", kModes[m].name, kAggregators[a], e, countNonZero(holes));
            const double ref = kSyntheticNrmse[m][a];
            if (ref > 0)
                EXPECT_LT(e, ref * 1.25 + 0.02) << kModes[m].name << " " << kAggregators[a];
            else
                ADD_FAILURE() << "no measured threshold for " << kModes[m].name << " " << kAggregators[a];
        }
}

// The one-shot function's defaults are the evaluation's choice (doc/evaluation.md): sgm, inverse
// warping, integer disparities, the estimated range; the same view as that ViewSynthesizer.
TEST(Synthesis, OneShotDefaultsAreTheSemiGlobalInverseChain)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    Mat byDefault, explicitChain;
    synthesize(I0, I1, byDefault);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sgm"), INVERSE_WARPING, 0);
    EXPECT_FALSE(vs->getSubpixelRefinement());
    vs->synthesize(I0, I1, 0.5, explicitChain);
    EXPECT_EQ(stereoview_test::maxAbsDiff(byDefault, explicitChain), 0.0);
    Mat trView;
    synthesize(I0, I1, trView, 0.5, "tr");
    EXPECT_GT(stereoview_test::maxAbsDiff(byDefault, trView), 0.0); // the default is not tr's chain
}

TEST(Synthesis, EndViewsGiveBackTheInputs)
{
    Scene sc = stereoview_test::layeredScene();
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    for (int m = 0; m < 2; m++)
    {
        Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator("tr"), kModes[m].mode, 32);
        Mat v0, v1;
        synth->synthesize(L, R, 0.0, v0);
        EXPECT_EQ(norm(v0, L, NORM_INF), 0.0) << kModes[m].name << " s=0";
        synth->synthesize(L, R, 1.0, v1);
        // forward warps from the left view: at s = 1 it is a real warp, not the right image
        if (kModes[m].mode == INVERSE_WARPING)
            EXPECT_EQ(norm(v1, R, NORM_INF), 0.0) << "inverse s=1";
        else
            EXPECT_LT(computeNRMSE(v1, R), 1.45) << "forward s=1"; // measured 1.156 (a real warp from D0 with holes filled); +25 %
    }
}

TEST(Synthesis, ManyViewsForwardReusesOneDisparity)
{
    Scene sc = stereoview_test::layeredScene();
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    const std::vector<double> s = { 0.0, 0.25, 0.5, 0.75, 1.0 };
    // bo and aw: their guide data is prepared once for all views of the frame, the same data
    // as one synthesize() per view prepares
    for (const char* agg : { "sq", "bo", "aw" })
    for (int m = 0; m < 2; m++)
    {
        Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator(agg), kModes[m].mode, 32);
        std::vector<Mat> views;
        synth->synthesizeViews(L, R, s, views);
        ASSERT_EQ(views.size(), s.size());
        const StageTimes many = synth->getLastStageTimes();
        for (size_t i = 0; i < s.size(); i++)
        {
            Mat one;
            synth->synthesize(L, R, s[i], one);
            EXPECT_EQ(norm(one, views[i], NORM_INF), 0.0) << agg << " " << kModes[m].name << " s=" << s[i];
        }
        const StageTimes single = synth->getLastStageTimes();
        EXPECT_GT(many.total, 0.0);
        EXPECT_GT(single.aggregation, 0.0);
        EXPECT_GE(many.total + 1e-9, many.cost + many.aggregation + many.selection + many.warping + many.holeHandling - 1.0);
    }
}

TEST(Synthesis, PersistsEveryParameter)
{
    Ptr<ViewSynthesizer> a = ViewSynthesizer::create(createCostAggregator("aw"), FORWARD_WARPING, 48, 64, false);
    a->setColorThreshold(12.5);
    a->setBorderWidth(30);
    a->setGapThreshold(3.0);
    a->setSubpixelRefinement(true);
    EXPECT_TRUE(a->getBoundarySmoothing()) << "on by default in every mode (doc/evaluation.md)";
    a->setBoundarySmoothing(false);
    a->getAggregator()->setWindowSize(21);
    Ptr<ViewSynthesizer> b = ViewSynthesizer::create();
    stereoview_test::readBack(*a, *b);
    EXPECT_FALSE(b->getBoundarySmoothing());
    EXPECT_EQ(b->getMode(), FORWARD_WARPING);
    EXPECT_EQ(b->getNumDisparities(), 48);
    EXPECT_EQ(b->getTruncation(), 64);
    EXPECT_FALSE(b->getMedianFilter());
    EXPECT_EQ(b->getColorThreshold(), 12.5);
    EXPECT_EQ(b->getBorderWidth(), 30);
    EXPECT_EQ(b->getGapThreshold(), 3.0);
    EXPECT_TRUE(b->getSubpixelRefinement());
    EXPECT_EQ(b->getAggregator()->getShortName(), "aw");
    EXPECT_EQ(b->getAggregator()->getWindowSize(), 21);
    EXPECT_EQ(b->getDerivativeWeight(), 0.0);

    // the derivative term: the disparity-first mode's default, and a value set after setMode()
    Ptr<ViewSynthesizer> c = ViewSynthesizer::create(createCostAggregator("tr"), DISPARITY_FIRST_WARPING, 32);
    EXPECT_EQ(c->getDerivativeWeight(), 0.5);
    c->setMode(INVERSE_WARPING);
    EXPECT_EQ(c->getDerivativeWeight(), 0.0);
    c->setMode(DISPARITY_FIRST_WARPING);
    c->setDerivativeWeight(0.3);
    c->setDerivativeTruncation(5);
    stereoview_test::readBack(*c, *b);
    EXPECT_EQ(b->getMode(), DISPARITY_FIRST_WARPING);
    EXPECT_EQ(b->getDerivativeWeight(), 0.3);
    EXPECT_EQ(b->getDerivativeTruncation(), 5);
}

TEST(Synthesis, AcceptsStereoSGBMStyleRangeEstimate)
{
    // numDisparities = 0: the range is estimated and reported.
    Scene sc = stereoview_test::frontoParallelScene();
    Mat L, R, dl, dr, C, dc;
    sc.renderEnds(L, dl, R, dr);
    sc.render(0.5, C, dc);
    Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator("tr"), INVERSE_WARPING, 0);
    Mat view;
    synth->synthesize(L, R, 0.5, view);
    EXPECT_GE(synth->getLastNumDisparities(), 21);
    EXPECT_LE(synth->getLastNumDisparities(), 35);
    EXPECT_LT(computeNRMSE(view, C), 0.5);
}

// Middlebury centre views (im2/im6 -> im4), NRMSE all, measured {forward, inverse} x
// {sq, sh, bo, tr, aw} with the synthesizer's defaults (boundary smoothing on, 2026-12-19);
// thresholds = measured + 5 %.
struct CentreScene { const char* name; int numDisparities; double nrmse[2][5]; };
const CentreScene kCentre[] = {
    { "teddy", 60, { { 2.2542, 2.3959, 2.0648, 1.9078, 1.4823 },
                 { 1.3332, 1.5371, 1.5059, 1.3760, 1.4114 } } },
    { "cones", 60, { { 2.9002, 3.2396, 2.9685, 3.0271, 2.7554 },
                 { 2.0540, 2.3558, 2.1566, 2.2078, 2.2785 } } },
};

class MiddleburySynthesis : public ::testing::TestWithParam<int> {};

TEST_P(MiddleburySynthesis, CentreViewNrmse)
{
    const CentreScene& sc = kCentre[GetParam()];
    const std::string base = std::string(sc.name) + "/";
    SKIP_WITHOUT_MIDDLEBURY(base + "im2.png");
    const std::string dir = stereoview_test::middleburyDir() + "/" + base;
    Mat L = stereoview_io::readImage(dir + "im2.png"), R = stereoview_io::readImage(dir + "im6.png");
    Mat C = stereoview_io::readImage(dir + "im4.png");
    for (int m = 0; m < 2; m++)
        for (int a = 0; a < 5; a++)
        {
            Mat view;
            ViewSynthesizer::create(createCostAggregator(kAggregators[a]), kModes[m].mode, sc.numDisparities)
                ->synthesize(L, R, 0.5, view);
            const double e = computeNRMSE(view, C);
            std::printf("%s %s %s nrmse_all %.4f\n", sc.name, kModes[m].name, kAggregators[a], e);
            if (m == 1) // paper 5.4: inverse beats forward for every aggregator (measured margin >= 0.07, Teddy aw)
            {
                EXPECT_LT(e, sc.nrmse[0][a]) << sc.name << " inverse vs forward " << kAggregators[a];
            }
            if (sc.nrmse[m][a] > 0)
            {
                EXPECT_LT(e, sc.nrmse[m][a] * 1.05) << sc.name << " " << kModes[m].name << " " << kAggregators[a];
            }
            else
                ADD_FAILURE() << "no measured threshold for " << sc.name << " " << kModes[m].name << " " << kAggregators[a];
        }
}

INSTANTIATE_TEST_CASE_P(Scenes, MiddleburySynthesis, ::testing::Range(0, 2),
                        [](const ::testing::TestParamInfo<int>& i) { return std::string(kCentre[i.param].name); });

} // namespace

// ---------------------------------------------------------------------------------------------
// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_Synthesis, parameters)
{
    EXPECT_CV_ERROR(ViewSynthesizer::create(Ptr<CostAggregator>(), 3), "mode = 3", "FORWARD_WARPING (0), INVERSE_WARPING (1)");
    EXPECT_CV_ERROR(ViewSynthesizer::create(Ptr<CostAggregator>(), -1), "mode = -1", "FORWARD_WARPING");
    EXPECT_CV_ERROR(ViewSynthesizer::create(Ptr<CostAggregator>(), INVERSE_WARPING, -1), "numDisparities = -1",
                    "0 (estimate) or positive");
    EXPECT_CV_ERROR(ViewSynthesizer::create(Ptr<CostAggregator>(), INVERSE_WARPING, 0, 0), "truncation = 0", "1..255");
    EXPECT_CV_ERROR(ViewSynthesizer::create(Ptr<CostAggregator>(), INVERSE_WARPING, 0, 300), "truncation = 300", "1..255");
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create();
    EXPECT_CV_ERROR(vs->setMode(5), "mode = 5", "FORWARD_WARPING");
    EXPECT_CV_ERROR(vs->setNumDisparities(-2), "numDisparities = -2", "0 (estimate) or positive");
    EXPECT_CV_ERROR(vs->setTruncation(256), "truncation = 256", "1..255");
    EXPECT_CV_ERROR(vs->setAggregator(Ptr<CostAggregator>()), "aggregator must not be empty");
    EXPECT_CV_ERROR(vs->setColorThreshold(-1), "colorThreshold = -1", "finite and >= 0");
    EXPECT_CV_ERROR(vs->setColorThreshold(kNaN), "colorThreshold = ", "finite and >= 0");
    EXPECT_CV_ERROR(vs->setGapThreshold(0), "gapThreshold = 0", "finite and > 0");
    EXPECT_EQ(vs->getMode(), INVERSE_WARPING);
    EXPECT_EQ(vs->getTruncation(), 32);
    EXPECT_EQ(vs->getColorThreshold(), 20.0);
    EXPECT_EQ(vs->getGapThreshold(), 2.0);
}

TEST(Validation_Synthesis, synthesize)
{
    const Size sz(32, 24);
    Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2), view, disp, holes;
    std::vector<Mat> views;
    for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
    {
        SCOPED_TRACE(mode);
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(SquareWindowAggregator::create(5), mode, 8);
        checkPairRejected([&](const Mat& a, const Mat& b) { vs->synthesize(a, b, 0.5, view, disp, holes); }, "synthesize");
        checkPositionRejected([&](double s) { vs->synthesize(l, r, s, view, disp, holes); }, "synthesize");
        checkPairRejected([&](const Mat& a, const Mat& b) { vs->synthesizeViews(a, b, { 0.25, 0.75 }, views); },
                          "synthesizeViews");
        checkPositionRejected([&](double s) { vs->synthesizeViews(l, r, { 0.5, s }, views); }, "synthesizeViews",
                              "positions[1] = ");
        EXPECT_CV_ERROR(vs->synthesizeViews(l, r, {}, views), "positions is empty");
        for (int n : { 32, 40 })
        {
            vs->setNumDisparities(n);
            EXPECT_CV_ERROR(vs->synthesize(l, r, 0.5, view), "numDisparities = ", "1..width-1 = 31");
            EXPECT_CV_ERROR(vs->synthesizeViews(l, r, { 0.5 }, views), "numDisparities = ", "1..width-1 = 31");
        }
        vs->setNumDisparities(8);
        vs->setAggregator(createCostAggregator("aw")); // 33x33 on 32x24
        EXPECT_CV_ERROR(vs->synthesize(l, r, 0.5, view), "windowSize = 33", "larger than the image");
        vs->setAggregator(SquareWindowAggregator::create(5));
        EXPECT_NO_THROW(vs->synthesize(l, r, 0.5, view, disp, holes));
        EXPECT_NO_THROW(vs->synthesizeViews(l, r, { 0.0, 0.5, 1.0 }, views));
    }
    // The one-call form.
    checkPairRejected([&](const Mat& a, const Mat& b) { synthesize(a, b, view, 0.5, "sq", INVERSE_WARPING, 8); },
                      "synthesize()");
    checkPositionRejected([&](double s) { synthesize(l, r, view, s, "sq", INVERSE_WARPING, 8); }, "synthesize()");
    EXPECT_CV_ERROR(synthesize(l, r, view, 0.5, "nope"), "aggregator 'nope' is unknown", "accepted: sq, sh, bo, tr, aw");
    EXPECT_CV_ERROR(synthesize(l, r, view, 0.5, "sq", 7), "mode = 7", "FORWARD_WARPING (0), INVERSE_WARPING (1)");
    EXPECT_CV_ERROR(synthesize(l, r, view, 0.5, "sq", INVERSE_WARPING, -3), "numDisparities = -3");
    EXPECT_CV_ERROR(synthesize(l, r, view, 0.5, "sq", INVERSE_WARPING, 32), "numDisparities = 32", "1..width-1 = 31");
    EXPECT_CV_ERROR(synthesize(l, r, view, 0.5, "tr", INVERSE_WARPING, 8), "windowSize = 33", "larger than the image");
}

// s = 0 and s = 1 give back the input views.
// Forward warping at s = 0 splats every pixel onto itself: bit-exact. The other three cases go
// through hole handling; with a correct disparity every fill samples the input view itself, so
// the tolerance only covers disparity errors at object edges: at most 3 % of the pixels may
// differ by more than 2 grey levels, and the mean absolute difference must stay below 1.5
// (measured: forward s = 1: 1.5 % / 0.68; inverse: 0.35 % / 0.16).
TEST(Extremes_ViewPosition, endPositionsGiveTheInputViews)
{
    const Scene sc = frontoParallelScene(3, Size(160, 120), 4, 16);
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        for (double s : { 0.0, 1.0 })
        {
            SCOPED_TRACE(cv::format("mode %d, s = %g", mode, s));
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(Ptr<CostAggregator>(), mode, 24);
            Mat view, disp, holes;
            vs->synthesize(L, R, s, view, disp, holes);
            const Mat& truth = s == 0.0 ? L : R;
            ASSERT_EQ(view.type(), truth.type());
            if (mode == FORWARD_WARPING && s == 0.0)
            {
                EXPECT_EQ(maxAbsDiff(view, truth), 0.0);
                EXPECT_EQ(countNonZero(holes), 0);
            }
            double off = 0, meanAbs = 0;
            compareImages(view, truth, 2.0, off, meanAbs);
            EXPECT_LE(off, 0.03);
            EXPECT_LE(meanAbs, 1.5);
            // synthesizeViews gives the same views.
            std::vector<Mat> views;
            vs->synthesizeViews(L, R, { s }, views);
            ASSERT_EQ(views.size(), 1u);
            EXPECT_EQ(maxAbsDiff(views[0], view), 0.0);
        }
}

// Identical constant pairs (black, white, grey, saturated colour; 8-bit and float): every cost is
// 0, so ties everywhere must give disparity 0 exactly (ties go to the smaller d), and the
// synthesized view is the constant itself (exact).
TEST(Extremes_Aggregation, constantPairsGiveDisparityZero)
{
    const Size sz(48, 40);
    const Scalar values[] = { Scalar::all(0), Scalar::all(255), Scalar::all(128), Scalar(255, 0, 0), Scalar(0, 255, 255) };
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (const Scalar& v : values)
            for (const Ptr<CostAggregator>& a : defaultAggregators())
            {
                SCOPED_TRACE(a->getShortName() + " " + typeToString(type));
                Mat img(sz, type, v), d;
                DisparityEstimator::create(a, 12)->compute(img, img, d);
                ASSERT_TRUE(allFinite(d));
                EXPECT_EQ(countNonZero(d), 0);
                for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
                {
                    Mat view;
                    ViewSynthesizer::create(a, mode, 12)->synthesize(img, img, 0.5, view);
                    ASSERT_EQ(view.type(), type);
                    EXPECT_EQ(maxAbsDiff(view, img), 0.0);
                }
            }
}

// Tiny images (see the table in test_common.hpp).
TEST(Extremes_Tiny, frontEndAndSynthesis)
{
    Ptr<CostAggregator> one = SquareWindowAggregator::create(1);
    // 1x1 and one column: no disparity range fits (numDisparities must be in 1..width-1).
    for (Size sz : { Size(1, 1), Size(1, 9) })
    {
        Mat l = randomImage(sz, CV_8UC3, 1), d, view;
        EXPECT_THROW(DisparityEstimator::create(one, 0)->compute(l, l, d), cv::Exception);
        EXPECT_THROW(DisparityEstimator::create(one, 1)->compute(l, l, d), cv::Exception);
        EXPECT_THROW(ViewSynthesizer::create(one, INVERSE_WARPING, 1)->synthesize(l, l, 0.5, view), cv::Exception);
        EXPECT_THROW(estimateDisparityRange(l, l), cv::Exception);
    }
    // One row (and two columns) work with windowSize 1.
    for (Size sz : { Size(2, 1), Size(23, 1), Size(3, 2) })
    {
        SCOPED_TRACE(cv::format("%dx%d", sz.width, sz.height));
        Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2), d;
        for (int S : { 1, sz.width - 1 })
            for (const Ptr<CostAggregator>& a : aggregatorsOfSize(1))
            {
                DisparityEstimator::create(a, S)->compute(l, r, d, 0.5);
                ASSERT_EQ(d.size(), sz);
                ASSERT_TRUE(allFinite(d));
                for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
                {
                    Mat view, disp, holes;
                    ViewSynthesizer::create(a, mode, S)->synthesize(l, r, 0.3, view, disp, holes);
                    ASSERT_EQ(view.size(), sz);
                    ASSERT_EQ(view.type(), l.type());
                }
            }
        if (sz.width >= 3)
        {
            EXPECT_NO_THROW(estimateDisparityRange(l, r));
            Mat view;
            EXPECT_NO_THROW(ViewSynthesizer::create(one, FORWARD_WARPING, 0)->synthesize(l, r, 0.5, view));
        }
    }
}

// Disparity ranges of 1 and width - 1.
TEST(Extremes_Range, oneAndWidthMinusOne)
{
    const Scene sc = frontoParallelScene(3, Size(64, 48), 3, 9);
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    for (const Ptr<CostAggregator>& a : aggregatorsOfSize(9))
    {
        SCOPED_TRACE(a->getShortName());
        Mat d;
        DisparityEstimator::create(a, 1)->compute(L, R, d);
        EXPECT_EQ(countNonZero(d), 0); // only d = 0 searched
        for (double s : { 0.0, 0.5, 1.0 })
        {
            DisparityEstimator::create(a, 63)->compute(L, R, d, s);
            ASSERT_TRUE(allFinite(d));
            double mn, mx;
            minMaxLoc(d, &mn, &mx);
            EXPECT_GE(mn, 0.0);
            EXPECT_LE(mx, 62.0);
        }
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            for (int S : { 1, 63 })
            {
                Mat view;
                ViewSynthesizer::create(a, mode, S)->synthesize(L, R, 0.5, view);
                EXPECT_EQ(view.size(), L.size());
            }
    }
}

// Fuzzer findings (test/fuzz, scripts/fuzz.sh), kept as regression tests.

// fuzz_synthesize, seed nan_pixels_32f: 12x12 CV_32FC3, inverse warping, SQ 3x3, 3 disparities.
// UBSan flagged a misaligned 4-byte load in HoleHandler's SIMD scan of the hole mask (rows of
// 12 bytes: every other row starts off a 4-byte boundary). The load is OpenCV's own
// v_load_expand_q, unaligned by design on x86; the sanitizer builds now exclude
// -fsanitize=alignment (CMakeLists.txt, test/fuzz/CMakeLists.txt). Kept: odd row strides through
// the whole chain, all image types.
TEST(Extremes_Regression, fuzzUnalignedMaskRows)
{
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (int W : { 12, 13, 47 })
        {
            SCOPED_TRACE(cv::format("%s W = %d", typeToString(type).c_str(), W));
            Mat l = randomImage(Size(W, 12), type, 1), r = randomImage(Size(W, 12), type, 2);
            for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            {
                Mat view, disp, holes;
                ViewSynthesizer::create(SquareWindowAggregator::create(3), mode, 3)->synthesize(l, r, 0.5, view, disp,
                                                                                              holes);
                ASSERT_EQ(view.size(), l.size());
                Mat vf;
                view.convertTo(vf, CV_32F);
                EXPECT_TRUE(allFinite(vf));
                EXPECT_TRUE(allFinite(disp));
            }
        }
}

} // namespace
} // namespace stereoview_test
