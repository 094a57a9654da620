// Front end: WTA tie rule, median, the band-wise plane sweep against the plain per-plane
// chain, synthetic scenes with exact ground truth, and the disparity range estimate.
#include "test_validation_common.hpp"

namespace {
using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

TEST(WinnerTakesAll, StrictMinimumTiesToSmallerDisparity)
{
    Mat best(1, 3, CV_32F, Scalar(FLT_MAX)), disp(1, 3, CV_32F, Scalar(0));
    selectWinnerTakesAll(Mat((Mat_<float>(1, 3) << 5, 5, 5)), 0, best, disp);
    selectWinnerTakesAll(Mat((Mat_<float>(1, 3) << 5, 4, 6)), 1, best, disp); // tie at x=0 keeps d=0
    selectWinnerTakesAll(Mat((Mat_<float>(1, 3) << 5, 4, 1)), 2, best, disp); // tie at x=1 keeps d=1
    EXPECT_EQ(disp.at<float>(0, 0), 0.f);
    EXPECT_EQ(disp.at<float>(0, 1), 1.f);
    EXPECT_EQ(disp.at<float>(0, 2), 2.f);
    EXPECT_EQ(best.at<float>(0, 2), 1.f);
    // wide rows go through the SIMD path: same rule
    Mat c0(1, 67, CV_32F, Scalar(3)), c1(1, 67, CV_32F, Scalar(3)), b(1, 67, CV_32F, Scalar(FLT_MAX)), d(1, 67, CV_32F, Scalar(0));
    selectWinnerTakesAll(c0, 0, b, d);
    selectWinnerTakesAll(c1, 1, b, d);
    EXPECT_EQ(countNonZero(d), 0);
}

TEST(MedianRefinement, MatchesPlain3x3Median)
{
    RNG rng(5);
    Mat d(17, 23, CV_32F);
    rng.fill(d, RNG::UNIFORM, 0.f, 40.f);
    d.forEach<float>([](float& v, const int*) { v = std::floor(v); });
    Mat out;
    refineDisparityMedian(d, out);
    for (int y = 0; y < d.rows; y++)
        for (int x = 0; x < d.cols; x++)
        {
            std::vector<float> v;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++)
                    v.push_back(d.at<float>(std::min(std::max(y + dy, 0), d.rows - 1), std::min(std::max(x + dx, 0), d.cols - 1)));
            std::nth_element(v.begin(), v.begin() + 4, v.end());
            ASSERT_EQ(out.at<float>(y, x), v[4]) << x << "," << y;
        }
}

// The estimator's band-wise sweep must equal the plain whole-plane chain built from the
// public stages, for every aggregator and view position.
TEST(DisparityEstimator, BandSweepEqualsPlainChain)
{
    Scene sc = stereoview_test::layeredScene(3, Size(96, 80));
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    const int S = 30;
    // s = 0, 0.5, 1: SQ's fused sweep on its lattice; any other s: on transposed cost rows
    for (const char* name : { "sq", "sh", "bo", "tr", "aw" })
        for (double s : { 0.0, 0.5, 1.0, 1.0 / 3, 4.0 / 9, 0.3, 0.123 })
        {
            Ptr<CostAggregator> agg = createCostAggregator(name);
            if (agg->getWindowSize() > 33)
                continue;
            agg->setGuideImage(L);
            auto tad = TruncatedAbsoluteDifference::create(32);
            Mat best(L.size(), CV_32F, Scalar(FLT_MAX)), plain(L.size(), CV_32F, Scalar(0)), cost, a;
            for (int d = 0; d < S; d++)
            {
                tad->compute(L, R, d, s, cost);
                agg->aggregate(cost, a);
                selectWinnerTakesAll(a, d, best, plain);
            }
            Mat fast;
            DisparityEstimator::create(agg, S, 32, false)->compute(L, R, fast, s);
            ASSERT_EQ(fast.type(), CV_32FC1);
            EXPECT_EQ(norm(fast, plain, NORM_INF), 0.0) << name << " s=" << s;
        }
}

// SH through the band sweep (box sums, the min over [x-t, x+t] x [y-t, y+t] clipped to the
// image, WTA): bit-identical to the plain chain of the public stages for shifts 0..9 (0: SQ's
// fused sweep), small and default windows, partial disparity passes (S = 17, 30), lattice and
// non-lattice s, sub-pixel on and off, and an image of several bands, so that the rows near band
// and image borders, whose windows and shifts are clipped, are covered.
TEST(DisparityEstimator, ShiftableSweepEqualsPlainChain)
{
    Scene sc = stereoview_test::layeredScene(3, Size(83, 230));
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    struct Case
    {
        int window, shift, S;
        double s;
        bool subpixel;
    };
    const Case cases[] = { { 11, 5, 30, 0.5, false }, { 11, 0, 17, 0.0, false }, { 3, 1, 17, 0.3, false },
                           { 5, 2, 30, 1.0, true },   { 11, 9, 30, 0.5, true },  { 7, 5, 17, 4.0 / 9, false } };
    for (const Case& c : cases)
    {
        Ptr<ShiftableWindowAggregator> agg = ShiftableWindowAggregator::create(c.window, c.shift);
        auto tad = TruncatedAbsoluteDifference::create(32);
        Mat best(L.size(), CV_32F, Scalar(FLT_MAX)), plain(L.size(), CV_32F, Scalar(0)), cost, a;
        for (int d = 0; d < c.S; d++)
        {
            tad->compute(L, R, d, c.s, cost);
            agg->aggregate(cost, a);
            selectWinnerTakesAll(a, d, best, plain);
        }
        Ptr<DisparityEstimator> est = DisparityEstimator::create(agg, c.S, 32, false);
        est->setSubpixelRefinement(c.subpixel);
        Mat fast;
        est->compute(L, R, fast, c.s);
        const String what = format("window %d shift %d S %d s %g subpixel %d", c.window, c.shift, c.S, c.s, (int)c.subpixel);
        if (!c.subpixel)
        {
            EXPECT_EQ(norm(fast, plain, NORM_INF), 0.0) << what;
            continue;
        }
        // Sub-pixel: within half a pixel of the plain chain's integer winners everywhere (the fit
        // itself is checked bit for bit by SubpixelSweepEqualsPlainChainAndFit).
        int differ = 0;
        for (int y = 0; y < L.rows; y++)
            for (int x = 0; x < L.cols; x++)
                differ += std::abs(fast.at<float>(y, x) - plain.at<float>(y, x)) > 0.5f;
        EXPECT_EQ(differ, 0) << what;
    }
}

// SQ's fused sweep (cost, box sums and WTA in one pass, whose stage times show no separate
// cost or selection) runs at every s, not only at 0, 0.5 and 1 (its half-pixel lattice): the
// eight views at s = k/9 of a multi-view display take it too; and with the front end's
// derivative term (the disparity-first mode's default), whose disparities equal the plain
// chain's (DerivativeTermEqualsPlainChain).
TEST(DisparityEstimator, BoxSweepIsFusedAtEveryViewPosition)
{
    Scene sc = stereoview_test::layeredScene(3, Size(96, 80));
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    auto fused = [&](double s, int mode, double derivativeWeight) {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sq"), mode, 30);
        vs->setDerivativeWeight(derivativeWeight);
        Mat view;
        vs->synthesize(L, R, s, view);
        const StageTimes t = vs->getLastStageTimes();
        return t.cost == 0.0 && t.selection == 0.0 && t.aggregation > 0.0;
    };
    if (!fused(0.5, INVERSE_WARPING, 0.0))
        STEREOVIEW_TEST_SKIP("this build has no fused box sweep (it needs AVX2 and FMA)");
    for (double s : { 0.0, 1.0, 1.0 / 3, 4.0 / 9, 8.0 / 9, 0.3, 0.123, 0.7071 })
    {
        EXPECT_TRUE(fused(s, INVERSE_WARPING, 0.0)) << "s = " << s;
        EXPECT_TRUE(fused(s, INVERSE_WARPING, 0.5)) << "s = " << s << ", derivative term";
    }
    EXPECT_TRUE(fused(0.5, DISPARITY_FIRST_WARPING, 0.5)) << "both front ends of the disparity-first mode";
    // the band chain still runs for other aggregators
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), INVERSE_WARPING, 30);
    Mat view;
    vs->synthesize(L, R, 4.0 / 9, view);
    EXPECT_GT(vs->getLastStageTimes().cost, 0.0);
}

// Sub-pixel refinement: the sweep (band chain, and SQ's fused sweep at any s) equals the
// plain chain of the public stages followed by the parabola fit written out here, bit for bit.
TEST(DisparityEstimator, SubpixelSweepEqualsPlainChainAndFit)
{
    Scene sc = stereoview_test::layeredScene(3, Size(96, 80));
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    const int S = 30;
    for (const String& name : getCostAggregatorNames())
        for (double s : { 0.0, 0.5, 0.3, 7.0 / 9 })
        {
            Ptr<CostAggregator> agg = createCostAggregator(name);
            agg->setGuideImage(L);
            if (name == "sgm")
                continue; // no per-plane chain: its sub-pixel fit is tested in test_aggregation_semiglobal.cpp
            auto tad = TruncatedAbsoluteDifference::create(32);
            std::vector<Mat> planes(S);
            Mat cost;
            for (int d = 0; d < S; d++)
            {
                tad->compute(L, R, d, s, cost);
                agg->aggregate(cost, planes[d]);
            }
            Mat plain(L.size(), CV_32F);
            for (int y = 0; y < L.rows; y++)
                for (int x = 0; x < L.cols; x++)
                {
                    int k = 0;
                    for (int d = 1; d < S; d++)
                        if (planes[d].at<float>(y, x) < planes[k].at<float>(y, x))
                            k = d; // strict: ties to the smaller d
                    float v = (float)k;
                    if (k > 0 && k < S - 1)
                    {
                        const float b = planes[k].at<float>(y, x), l = planes[k - 1].at<float>(y, x),
                                    a = planes[k + 1].at<float>(y, x);
                        const float denom = l - 2.f * b + a;
                        if (denom > 0.f)
                            v += 0.5f * (l - a) / denom;
                    }
                    plain.at<float>(y, x) = v;
                }
            Ptr<DisparityEstimator> est = DisparityEstimator::create(agg, S, 32, false);
            est->setSubpixelRefinement(true);
            Mat fast;
            est->compute(L, R, fast, s);
            EXPECT_EQ(norm(fast, plain, NORM_INF), 0.0) << name << " s=" << s;
        }
}

// On a slanted plane (fractional true disparities) the fit brings the disparity closer to the
// truth than the integer winner.
TEST(DisparityEstimator, SubpixelRefinesASlantedPlane)
{
    Scene sc = stereoview_test::layeredScene(3);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    Mat visible = sc.leftVisibleInRight();
    // the slanted background only, away from the boxes' edges
    Mat background = (truth < 11.f) & visible;
    erode(background, background, Mat(), Point(-1, -1), 6);
    for (const char* name : { "sq", "tr" })
    {
        double err[2];
        for (int sub = 0; sub < 2; sub++)
        {
            Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(name), 32);
            est->setSubpixelRefinement(sub != 0);
            Mat d;
            est->compute(L, R, d, 0.0);
            Mat e;
            absdiff(d, truth, e);
            err[sub] = mean(e, background)[0];
        }
        std::printf("%s slanted plane mean |d - truth|: integer %.3f, sub-pixel %.3f\n", name, err[0], err[1]);
        // measured integer 0.272 / 0.273, sub-pixel 0.176 / 0.135 (sq / tr): ratio 0.65 / 0.49;
        // the fit must keep at least a 20 % gain
        EXPECT_LT(err[1], 0.8 * err[0]) << name;
    }
}

TEST(DisparityEstimator, SyntheticFrontoParallelLayersAreExactAwayFromEdges)
{
    Scene sc = stereoview_test::frontoParallelScene(3);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    Mat visible = sc.leftVisibleInRight();
    Mat d;
    DisparityEstimator::create(SquareWindowAggregator::create(11), 32)->compute(L, R, d, 0.0);
    const double bad = stereoview_test::badRate(d, truth, visible);
    // measured 0.0013 (a few pixels of foreground fattening at the box edges); margin 0.009
    EXPECT_LT(bad, 0.01);
}

TEST(DisparityEstimator, ViewDependentDisparityOnTheVirtualLattice)
{
    // Inverse warping's Ds: the estimate at s = 0.5 matches the disparity seen from s = 0.5.
    Scene sc = stereoview_test::layeredScene(3);
    Mat L, R, C, dl, dr, dc;
    sc.renderEnds(L, dl, R, dr);
    sc.render(0.5, C, dc);
    Mat d;
    DisparityEstimator::create(SquareWindowAggregator::create(11), 32)->compute(L, R, d, 0.5);
    const double bad = stereoview_test::badRate(d, dc, dc > 0);
    // measured 0.036 (slanted background: integer WTA vs fractional truth, box edges); margin 0.024
    EXPECT_LT(bad, 0.06);
}

TEST(DisparityEstimator, GreyAndColourAndPersistence)
{
    Scene sc = stereoview_test::frontoParallelScene(1);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    auto est = DisparityEstimator::create(SquareWindowAggregator::create(9), 32, 40, true);
    Mat d;
    est->compute(L, R, d);
    // measured 0.0008; margin 0.009
    EXPECT_LT(stereoview_test::badRate(d, truth, sc.leftVisibleInRight()), 0.01);
    EXPECT_EQ(est->getLastNumDisparities(), 32);

    auto back = DisparityEstimator::create();
    est->setSubpixelRefinement(true);
    stereoview_test::readBack(*est, *back);
    EXPECT_EQ(back->getNumDisparities(), 32);
    EXPECT_EQ(back->getTruncation(), 40);
    EXPECT_TRUE(back->getSubpixelRefinement());
    EXPECT_EQ(back->getAggregator()->getShortName(), "sq");
    EXPECT_EQ(back->getAggregator()->getWindowSize(), 9);
    EXPECT_EQ(back->getDerivativeWeight(), 0.0); // the paper's TAD by default
    est->setDerivativeWeight(0.25);
    est->setDerivativeTruncation(6);
    stereoview_test::readBack(*est, *back);
    EXPECT_EQ(back->getDerivativeWeight(), 0.25);
    EXPECT_EQ(back->getDerivativeTruncation(), 6);
    // a file written before the derivative term: the TAD alone
    FileStorage old("%YAML:1.0\n---\nformat: 1\nname: \"StereoView.DisparityEstimator\"\nnumDisparities: 32\n"
                    "truncation: 40\nmedianFilter: 1\n",
                    FileStorage::READ | FileStorage::MEMORY);
    back->read(old.root());
    EXPECT_EQ(back->getDerivativeWeight(), 0.0);
    EXPECT_EQ(back->getDerivativeTruncation(), 6); // absent: kept
    EXPECT_EQ(DisparityEstimator::create()->getDerivativeTruncation(), 2);
}

/** The derivative term of the paper's five: the band sweep against the plain chain of the public
stages, the cost plane made as (1 - w) TAD + w TAD' with TruncatedAbsoluteDifference on the
colour pair and on the pair's horizontal luma derivatives (float grey images). The blend here
rounds twice and the library's once (fma), and the luma is summed in another order, so a few
costs differ by an ulp and can move a tie: measured at least 99.99 % of the disparities equal;
bound 99 %. */
TEST(DisparityEstimator, DerivativeTermEqualsPlainChain)
{
    Scene sc = stereoview_test::layeredScene(3, Size(96, 80));
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    auto derivative = [](const Mat& im) {
        Mat f, luma(im.size(), CV_32F), out(im.size(), CV_32F);
        im.convertTo(f, CV_32F);
        for (int y = 0; y < im.rows; y++)
            for (int x = 0; x < im.cols; x++)
            {
                const Vec3f p = f.at<Vec3f>(y, x);
                luma.at<float>(y, x) = 0.299f * p[2] + (0.587f * p[1] + 0.114f * p[0]);
            }
        for (int y = 0; y < im.rows; y++)
            for (int x = 0; x < im.cols; x++)
                out.at<float>(y, x) = 0.5f * (luma.at<float>(y, std::min(x + 1, im.cols - 1)) -
                                              luma.at<float>(y, std::max(x - 1, 0)));
        return out;
    };
    const Mat DL = derivative(L), DR = derivative(R);
    const int S = 30, td = 3;
    const float w = 0.5f;
    double worst = 1.0;
    for (const char* name : { "sq", "sh", "bo", "tr", "aw" })
        for (double s : { 0.0, 0.5, 0.3 })
        {
            Ptr<CostAggregator> agg = createCostAggregator(name);
            if (agg->getWindowSize() > 33)
                continue;
            agg->setGuideImage(L);
            auto tad = TruncatedAbsoluteDifference::create(32), tadD = TruncatedAbsoluteDifference::create(td);
            Mat best(L.size(), CV_32F, Scalar(FLT_MAX)), plain(L.size(), CV_32F, Scalar(0)), cost, costD, a;
            for (int d = 0; d < S; d++)
            {
                tad->compute(L, R, d, s, cost);
                tadD->compute(DL, DR, d, s, costD);
                cost = cost + w * (costD - cost);
                agg->aggregate(cost, a);
                selectWinnerTakesAll(a, d, best, plain);
            }
            Ptr<DisparityEstimator> est = DisparityEstimator::create(agg, S, 32, false);
            est->setDerivativeWeight(w);
            est->setDerivativeTruncation(td);
            Mat fast, tadOnly;
            est->compute(L, R, fast, s);
            const double same = countNonZero(fast == plain) / (double)fast.total();
            worst = std::min(worst, same);
            EXPECT_GE(same, 0.99) << name << " s=" << s;
            est->setDerivativeWeight(0.0);
            est->compute(L, R, tadOnly, s);
            EXPECT_GT(norm(fast, tadOnly, NORM_INF), 0.0) << name << " s=" << s << ": the weight reaches the cost";
        }
    std::printf("front-end derivative term: at least %.2f %% of the disparities equal the plain chain's\n",
                100 * worst);
}

// What the derivative term is for, on the paper's aggregators too: a right image brighter by a
// constant saturates every TAD; the derivative does not see the offset.
TEST(DisparityEstimator, DerivativeTermHoldsUnderABrightnessOffset)
{
    Scene sc = stereoview_test::layeredScene(3);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    Mat brighter = R + Scalar::all(40);
    const Mat visible = sc.leftVisibleInRight();
    for (const char* name : { "sq", "tr" })
    {
        Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(name), 32);
        Mat d0, d1;
        est->compute(L, brighter, d0, 0.0);
        est->setDerivativeWeight(1.0);
        est->compute(L, brighter, d1, 0.0);
        const double tad = stereoview_test::badRate(d0, truth, visible), der = stereoview_test::badRate(d1, truth, visible);
        std::printf("%s, right image +40, bad > 1 px: TAD %.3f, derivative alone %.3f\n", name, tad, der);
        // measured sq 0.894 / 0.050, tr 0.918 / 0.094 (the derivative alone has no colour to
        // match in flat areas); bounds 0.5 and 0.2
        EXPECT_GT(tad, 0.5) << name;
        EXPECT_LT(der, 0.2) << name;
    }
}

// "Model only what the scene requires": numDisparities = 0 estimates the range.
TEST(DisparityRange, CoversTheTrueRangeWithoutWastingMuch)
{
    struct Case { double bg, fg; Size size; };
    for (Case c : { Case{ 4, 12, Size(192, 144) }, Case{ 6, 20, Size(192, 144) }, Case{ 10, 45, Size(320, 200) },
                    Case{ 2, 70, Size(400, 240) } })
    {
        Scene sc = stereoview_test::frontoParallelScene(3, c.size, c.bg, c.fg);
        Mat L, R, dl, dr;
        sc.renderEnds(L, dl, R, dr);
        const int S = estimateDisparityRange(L, R);
        const int needed = (int)c.fg + 1; // disparities 0..fg
        EXPECT_GE(S, needed) << "fg=" << c.fg;
        // coarse level at most 256 wide (factor 1 or 2 here), margin 2.5 coarse pixels:
        // measured S - needed = 4, 4, 8, 7 for the four cases; bound measured + 2
        EXPECT_LE(S, needed + 10) << "fg=" << c.fg;

        auto est = DisparityEstimator::create(SquareWindowAggregator::create(11), 0);
        Mat d;
        est->compute(L, R, d);
        EXPECT_EQ(est->getLastNumDisparities(), S);
        // measured 0.0003..0.0013; margin ~0.009
        EXPECT_LT(stereoview_test::badRate(d, dl, sc.leftVisibleInRight()), 0.01) << "fg=" << c.fg;
    }
}

TEST(DisparityEstimator, RejectsBadInput)
{
    Mat L(20, 30, CV_8UC3, Scalar::all(0)), R = L.clone(), d;
    auto est = DisparityEstimator::create(SquareWindowAggregator::create(5), 10);
    EXPECT_THROW(est->compute(Mat(), R, d), cv::Exception);
    EXPECT_THROW(est->compute(L, Mat(20, 31, CV_8UC3), d), cv::Exception);
    EXPECT_THROW(est->compute(L, R, d, -0.1), cv::Exception);
    EXPECT_THROW(est->setNumDisparities(-1), cv::Exception);
    est->setNumDisparities(30); // not smaller than the width
    EXPECT_THROW(est->compute(L, R, d), cv::Exception);
    EXPECT_THROW(DisparityEstimator::create(SquareWindowAggregator::create(21), 10)->compute(L, R, d), cv::Exception);
    EXPECT_THROW(est->setTruncation(0), cv::Exception);
    for (double w : { -0.5, 1.01, std::nan("") })
        try
        {
            est->setDerivativeWeight(w);
            ADD_FAILURE() << "no cv::Exception for derivativeWeight " << w;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_NE(std::string(e.what()).find("derivativeWeight"), std::string::npos) << e.what();
        }
    EXPECT_THROW(est->setDerivativeTruncation(0), cv::Exception);
    EXPECT_THROW(est->setDerivativeTruncation(256), cv::Exception);
    EXPECT_EQ(est->getDerivativeWeight(), 0.0);
}

} // namespace

namespace {
// The estimate on every shared scene (issue 12, part 4): never below the true maximum (rounded)
// + 1, and within +15 % (at least +4 planes) of it except where stated. Measured S (needed):
// Art 127 (113), Books 123 (112), Dolls 119 (112), Laundry 127 (117), Moebius 123 (110),
// Reindeer 123 (102, +21 %), cones 60 (56), conesH 119 (112), teddy 54 (54), tsukuba 36 (29,
// +24 %), venus 26 (21, +24 %); the upper bound is the measured S + 2 (the estimate is
// deterministic; the margin absorbs a changed resize rounding).
TEST(DisparityRange, CoversMiddleburyRanges)
{
    struct C { const char* left; const char* right; const char* truth0; const char* truth1; double scale; int measured; };
    const C cases[] = {
        { "Art/view1.png", "Art/view5.png", "Art/disp1.png", "Art/disp5.png", 2, 127 },
        { "Books/view1.png", "Books/view5.png", "Books/disp1.png", "Books/disp5.png", 2, 123 },
        { "Dolls/view1.png", "Dolls/view5.png", "Dolls/disp1.png", "Dolls/disp5.png", 2, 119 },
        { "Laundry/view1.png", "Laundry/view5.png", "Laundry/disp1_.png", "Laundry/disp5_.png", 2, 127 },
        { "Moebius/view1.png", "Moebius/view5.png", "Moebius/disp1.png", "Moebius/disp5.png", 2, 123 },
        { "Reindeer/view1.png", "Reindeer/view5.png", "Reindeer/disp1.png", "Reindeer/disp5.png", 2, 123 },
        { "cones/im2.png", "cones/im6.png", "cones/disp2.pgm", "cones/disp6.pgm", 4, 60 },
        { "conesH/view1.png", "conesH/view5.png", "conesH/disp1.png", "conesH/disp5.png", 2, 119 },
        { "teddy/im2.png", "teddy/im6.png", "teddy/disp2.pgm", "teddy/disp6.pgm", 4, 54 },
        // Tsukuba's truth is for col3; col2-col4 disparity = 2 * value / 16
        { "tsukuba/scene1.row3.col2.ppm", "tsukuba/scene1.row3.col4.ppm", "tsukuba/truedisp.row3.col3.pgm", "", 8, 36 },
        { "venus/view1.png", "venus/view5.png", "venus/disp1__.png", "venus/disp5__.png", 8, 26 } };
    SKIP_WITHOUT_MIDDLEBURY(cases[0].left);
    const std::string dir = stereoview_test::middleburyDir() + "/";
    for (const C& c : cases)
    {
        cv::Mat L = stereoview_io::readImage(dir + c.left), R = stereoview_io::readImage(dir + c.right);
        double m0 = 0, m1 = 0;
        cv::minMaxLoc(stereoview_io::readGray(dir + c.truth0), nullptr, &m0);
        if (*c.truth1)
            cv::minMaxLoc(stereoview_io::readGray(dir + c.truth1), nullptr, &m1);
        const int needed = (int)std::floor(std::max(m0, m1) / c.scale + 0.5) + 1; // WTA must reach round(max)
        const int S = cv::stereoview::estimateDisparityRange(L, R);
        EXPECT_GE(S, needed) << c.left;
        EXPECT_LE(S, c.measured + 2) << c.left << " needed " << needed;
    }
}

// The estimate at 7200x6000 (Teddy upscaled 16x per axis: true maximum 52.75 * 16 = 844, 845 planes
// needed): measured 881 (the previous estimate gave 2069); bound +15 %.
TEST(DisparityRange, CoversAnUpscaledPair)
{
    SKIP_WITHOUT_MIDDLEBURY("teddy/im2.png");
    const std::string dir = stereoview_test::middleburyDir() + "/";
    cv::Mat L, R;
    cv::resize(stereoview_io::readImage(dir + "teddy/im2.png"), L, cv::Size(), 16, 16, cv::INTER_LINEAR);
    cv::resize(stereoview_io::readImage(dir + "teddy/im6.png"), R, cv::Size(), 16, 16, cv::INTER_LINEAR);
    ASSERT_EQ(L.size(), cv::Size(7200, 6000));
    const int needed = 845, S = cv::stereoview::estimateDisparityRange(L, R);
    EXPECT_GE(S, needed);
    EXPECT_LE(S, (int)std::ceil(1.15 * needed));
}
} // namespace

// ---------------------------------------------------------------------------------------------
// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_Disparity, estimator)
{
    EXPECT_CV_ERROR(DisparityEstimator::create(Ptr<CostAggregator>(), -1), "numDisparities = -1", "0 (estimate) or positive");
    EXPECT_CV_ERROR(DisparityEstimator::create(Ptr<CostAggregator>(), 16, 0), "truncation = 0", "1..255");
    EXPECT_CV_ERROR(DisparityEstimator::create(Ptr<CostAggregator>(), 16, 256), "truncation = 256", "1..255");
    Ptr<DisparityEstimator> est = DisparityEstimator::create(SquareWindowAggregator::create(5), 8);
    EXPECT_CV_ERROR(est->setNumDisparities(-5), "numDisparities = -5", "0 (estimate) or positive");
    EXPECT_CV_ERROR(est->setTruncation(-1), "truncation = -1", "1..255");
    EXPECT_CV_ERROR(est->setAggregator(Ptr<CostAggregator>()), "aggregator must not be empty");
    EXPECT_EQ(est->getNumDisparities(), 8);
    EXPECT_EQ(est->getTruncation(), 32);

    Mat d;
    checkPairRejected([&](const Mat& l, const Mat& r) { est->compute(l, r, d, 0.0); }, "DisparityEstimator");
    Mat l = randomImage(Size(32, 24), CV_8UC3, 1), r = randomImage(Size(32, 24), CV_8UC3, 2);
    checkPositionRejected([&](double s) { est->compute(l, r, d, s); }, "DisparityEstimator");
    for (int n : { 32, 33, 1000 })
    {
        est->setNumDisparities(n);
        EXPECT_CV_ERROR(est->compute(l, r, d), "numDisparities = ", "1..width-1 = 31");
    }
    est->setNumDisparities(8);
    for (const Ptr<CostAggregator>& a : { createCostAggregator("sq"), createCostAggregator("sh"),
                                          createCostAggregator("bo"), createCostAggregator("tr"),
                                          createCostAggregator("aw") })
    {
        // Windows of the paper (11..33) on a 32x24 image: larger than the image height or width.
        SCOPED_TRACE(a->getShortName());
        est->setAggregator(a);
        if (a->getWindowSize() > 24)
            EXPECT_CV_ERROR(est->compute(l, r, d), "windowSize = ", "larger than the image");
        else
            EXPECT_NO_THROW(est->compute(l, r, d));
        Mat nl = randomImage(Size(20, 10), CV_8UC1, 1), nr = randomImage(Size(20, 10), CV_8UC1, 2);
        EXPECT_CV_ERROR(est->compute(nl, nr, d), "windowSize = ", "larger than the image");
    }
}

TEST(Validation_Disparity, estimateDisparityRangeAndOneCall)
{
    checkPairRejected([&](const Mat& l, const Mat& r) { estimateDisparityRange(l, r); }, "estimateDisparityRange");
    for (int w : { 1, 2 })
    {
        Mat l = randomImage(Size(w, 8), CV_8UC1, 1);
        EXPECT_CV_ERROR(estimateDisparityRange(l, l), "disparity range", "at least 3");
    }
    Mat d;
    checkPairRejected([&](const Mat& l, const Mat& r) { estimateDisparity(l, r, d, "sq", 8); }, "estimateDisparity");
    Mat l = randomImage(Size(32, 24), CV_8UC3, 1), r = randomImage(Size(32, 24), CV_8UC3, 2);
    checkPositionRejected([&](double s) { estimateDisparity(l, r, d, "sq", 8, s); }, "estimateDisparity");
    EXPECT_CV_ERROR(estimateDisparity(l, r, d, "xx", 8), "aggregator 'xx' is unknown", "accepted: sq");
    EXPECT_CV_ERROR(estimateDisparity(l, r, d, "sq", -1), "numDisparities = -1", "0 (estimate) or positive");
    EXPECT_CV_ERROR(estimateDisparity(l, r, d, "sq", 32), "numDisparities = 32", "1..width-1 = 31");
    EXPECT_CV_ERROR(estimateDisparity(l, r, d, "tr", 8), "windowSize = 33", "larger than the image");
}

TEST(Validation_Disparity, selectionAndRefinement)
{
    const Size sz(16, 8);
    Mat cost = randomCost(sz, 1), best(sz, CV_32F, Scalar(FLT_MAX)), disp(sz, CV_32F, Scalar(0));
    EXPECT_CV_ERROR(selectWinnerTakesAll(Mat(), 0, best, disp), "cost must be a non-empty CV_32FC1");
    EXPECT_CV_ERROR(selectWinnerTakesAll(Mat(sz, CV_8U, Scalar(0)), 0, best, disp), "cost must be a non-empty CV_32FC1");
    EXPECT_CV_ERROR(selectWinnerTakesAll(cost, -1, best, disp), "disparity = -1", ">= 0");
    Mat bestSmall(Size(15, 8), CV_32F, Scalar(FLT_MAX));
    EXPECT_CV_ERROR(selectWinnerTakesAll(cost, 0, bestSmall, disp), "bestCost must be CV_32FC1 of the cost's size");
    Mat bestInt(sz, CV_32S, Scalar(0));
    EXPECT_CV_ERROR(selectWinnerTakesAll(cost, 0, bestInt, disp), "bestCost must be CV_32FC1 of the cost's size");
    Mat dispSmall(Size(16, 7), CV_32F, Scalar(0)), dispShort(sz, CV_16S, Scalar(0));
    EXPECT_CV_ERROR(selectWinnerTakesAll(cost, 0, best, dispSmall), "bestDisparity must be CV_32FC1 of the cost's size");
    EXPECT_CV_ERROR(selectWinnerTakesAll(cost, 0, best, dispShort), "bestDisparity must be CV_32FC1 of the cost's size");
    EXPECT_NO_THROW(selectWinnerTakesAll(cost, 3, best, disp));

    Mat refined;
    EXPECT_CV_ERROR(refineDisparityMedian(Mat(), refined), "disparity must be a non-empty CV_32FC1");
    EXPECT_CV_ERROR(refineDisparityMedian(Mat(sz, CV_16SC1, Scalar(0)), refined), "disparity must be a non-empty CV_32FC1");
    EXPECT_CV_ERROR(refineDisparityMedian(Mat(sz, CV_32FC3, Scalar(0)), refined), "disparity must be a non-empty CV_32FC1");
}

TEST(Validation_Disparity, convertDisparity)
{
    const Size sz(16, 8);
    Mat out;
    EXPECT_CV_ERROR(convertDisparity(Mat(), out), "disparity is empty");
    for (int t : { CV_8UC1, CV_32SC1, CV_64FC1, CV_32FC2, CV_16UC1 })
        EXPECT_CV_ERROR(convertDisparity(Mat(sz, t, Scalar(1)), out), "disparity has type",
                        "accepted: CV_32FC1 (pixels) or CV_16SC1");
    for (float bad : { -2.f, -0.5f, (float)kNaN, (float)kInf, -(float)kInf })
    {
        SCOPED_TRACE(bad);
        Mat d(sz, CV_32F, Scalar(3));
        d.at<float>(2, 5) = bad;
        EXPECT_CV_ERROR(convertDisparity(d, out), "disparity(5, 2)", "finite and >= 0");
    }
    Mat ok(sz, CV_32F, Scalar(3));
    ok.at<float>(1, 1) = INVALID_DISPARITY;
    EXPECT_NO_THROW(convertDisparity(ok, out));
    Mat s16(sz, CV_16S, Scalar(-16));
    EXPECT_NO_THROW(convertDisparity(s16, out));
    EXPECT_EQ(out.at<float>(0, 0), INVALID_DISPARITY);
}

// NaN must not pass silently through the public WTA and median.
TEST(Validation_NaN, WinnerTakesAllAndMedianRejectNaN)
{
    cv::Mat cost(4, 4, CV_32F, cv::Scalar(1)), best(4, 4, CV_32F, cv::Scalar(FLT_MAX)), disp(4, 4, CV_32F, cv::Scalar(0));
    cost.at<float>(2, 2) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(cv::stereoview::selectWinnerTakesAll(cost, 0, best, disp), cv::Exception);
    cv::Mat d(5, 5, CV_32F, cv::Scalar(3)), out;
    d.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
    try
    {
        cv::stereoview::refineDisparityMedian(d, out);
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("disparity"), std::string::npos);
        EXPECT_NE(e.err.find("NaN"), std::string::npos);
    }
}

TEST(Extremes_Truncation, estimatorAtOneAnd255)
{
    const Scene sc = frontoParallelScene(3, Size(96, 72), 3, 10);
    Mat L, R, dl, dr;
    sc.renderEnds(L, dl, R, dr);
    for (int t : { 1, 255 })
    {
        SCOPED_TRACE(t);
        Mat d;
        DisparityEstimator::create(SquareWindowAggregator::create(7), 16, t)->compute(L, R, d);
        ASSERT_TRUE(allFinite(d));
        double mn, mx;
        minMaxLoc(d, &mn, &mx);
        EXPECT_GE(mn, 0.0);
        EXPECT_LE(mx, 15.0);
        // Textured scene: even t = 1 (a census-like 0/255 cost) finds most disparities.
        EXPECT_LT(badRate(d, dl), 0.25);
    }
}

} // namespace
} // namespace stereoview_test
