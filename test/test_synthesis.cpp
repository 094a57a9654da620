// The whole chain: synthetic layered scenes with an exact centre view (every aggregator x
// mode), many views, per-stage times, persistence, and Middlebury regression (Teddy, Cones).
#include "test_common.hpp"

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
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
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

TEST(Synthesis, EndViewsGiveBackTheInputs)
{
    Scene sc = stereoview_test::layeredScene();
    Mat L, R, dl, dr;
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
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
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
    const std::vector<double> s = { 0.0, 0.25, 0.5, 0.75, 1.0 };
    for (int m = 0; m < 2; m++)
    {
        Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator("sq"), kModes[m].mode, 32);
        std::vector<Mat> views;
        synth->synthesizeViews(L, R, s, views);
        ASSERT_EQ(views.size(), s.size());
        const StageTimes many = synth->getLastStageTimes();
        for (size_t i = 0; i < s.size(); i++)
        {
            Mat one;
            synth->synthesize(L, R, s[i], one);
            EXPECT_EQ(norm(one, views[i], NORM_INF), 0.0) << kModes[m].name << " s=" << s[i];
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
    a->getAggregator()->setWindowSize(21);
    Ptr<ViewSynthesizer> b = ViewSynthesizer::create();
    stereoview_test::readBack(*a, *b);
    EXPECT_EQ(b->getMode(), FORWARD_WARPING);
    EXPECT_EQ(b->getNumDisparities(), 48);
    EXPECT_EQ(b->getTruncation(), 64);
    EXPECT_FALSE(b->getMedianFilter());
    EXPECT_EQ(b->getColorThreshold(), 12.5);
    EXPECT_EQ(b->getBorderWidth(), 30);
    EXPECT_EQ(b->getGapThreshold(), 3.0);
    EXPECT_EQ(b->getAggregator()->getShortName(), "aw");
    EXPECT_EQ(b->getAggregator()->getWindowSize(), 21);
}

TEST(Synthesis, AcceptsStereoSGBMStyleRangeEstimate)
{
    // numDisparities = 0: the range is estimated and reported.
    Scene sc = stereoview_test::frontoParallelScene();
    Mat L, R, dl, dr, C, dc;
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
    sc.render(0.5, C, dc);
    Ptr<ViewSynthesizer> synth = ViewSynthesizer::create(createCostAggregator("tr"), INVERSE_WARPING, 0);
    Mat view;
    synth->synthesize(L, R, 0.5, view);
    EXPECT_GE(synth->getLastNumDisparities(), 21);
    EXPECT_LE(synth->getLastNumDisparities(), 35);
    EXPECT_LT(computeNRMSE(view, C), 0.5);
}

// Middlebury centre views (im2/im6 -> im4), NRMSE all, measured {forward, inverse} x
// {sq, sh, bo, tr, aw}; thresholds = measured + 5 %.
struct CentreScene { const char* name; int numDisparities; double nrmse[2][5]; };
const CentreScene kCentre[] = {
    { "teddy", 60, { { 2.3984, 2.5520, 2.2073, 1.9992, 1.5843 },
                 { 1.4469, 1.6228, 1.5863, 1.4489, 1.4586 } } },
    { "cones", 60, { { 3.1117, 3.4998, 3.2080, 3.2875, 2.9813 },
                 { 2.1736, 2.4523, 2.2832, 2.3068, 2.4261 } } },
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
            if (m == 1) // paper 5.4: inverse beats forward for every aggregator (measured margin >= 0.13)
                EXPECT_LT(e, sc.nrmse[0][a]) << sc.name << " inverse vs forward " << kAggregators[a];
            if (sc.nrmse[m][a] > 0)
                EXPECT_LT(e, sc.nrmse[m][a] * 1.05) << sc.name << " " << kModes[m].name << " " << kAggregators[a];
            else
                ADD_FAILURE() << "no measured threshold for " << sc.name << " " << kModes[m].name << " " << kAggregators[a];
        }
}

INSTANTIATE_TEST_CASE_P(Scenes, MiddleburySynthesis, ::testing::Range(0, 2),
                        [](const ::testing::TestParamInfo<int>& i) { return std::string(kCentre[i.param].name); });

} // namespace
