// Input validation of every public entry point: each invalid input must raise cv::Exception
// whose message names the parameter and the accepted values (asserted on substrings of
// cv::Exception::err, the message without OpenCV's file/line decoration).
//
// Accepted image types everywhere: CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 (finite, 0..255).
#include "test_common.hpp"

#include <gtest/gtest-spi.h>

#include <cmath>
#include <limits>

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

//! Uniform random image of any type, values 0..255 (deterministic per seed).
Mat randomImage(Size sz, int type, uint64 seed)
{
    Mat m(sz, type);
    RNG rng(seed);
    rng.fill(m, RNG::UNIFORM, Scalar::all(0), Scalar::all(256));
    return m;
}
//! A CV_32FC1 cost plane in [0, 255].
Mat randomCost(Size sz, uint64 seed) { return randomImage(sz, CV_32FC1, seed) * (255.0 / 256.0); }

/** Runs `f` and checks that it throws cv::Exception whose message (Exception::err) holds every
needle. Any other outcome is a failure at the caller's line. */
template <class F>
void expectCvError(F&& f, std::initializer_list<const char*> needles, const char* expr, const char* file, int line)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        for (const char* n : needles)
            if (e.err.find(n) == std::string::npos)
                ADD_FAILURE_AT(file, line) << expr << ": message \"" << e.err << "\" lacks \"" << n << "\"";
        return;
    }
    catch (const std::exception& e)
    {
        ADD_FAILURE_AT(file, line) << expr << ": threw a non-cv exception: " << e.what();
        return;
    }
    ADD_FAILURE_AT(file, line) << expr << ": did not throw";
}
#define EXPECT_CV_ERROR(stmt, ...) expectCvError([&]() { (void)(stmt); }, { __VA_ARGS__ }, #stmt, __FILE__, __LINE__)

const char* const kAcceptedTypes = "accepted: CV_8UC1, CV_8UC3";

// The aggregators at sizes that fit a 32x24 image.
std::vector<Ptr<CostAggregator>> smallAggregators()
{
    return { SquareWindowAggregator::create(5), ShiftableWindowAggregator::create(5, 2),
             BoundaryGuidedAggregator::create(5), TruncatedWindowsAggregator::create(9),
             AdaptiveWeightsAggregator::create(9) };
}

// ---------------------------------------------------------------------------------------------
// The shared image checks, applied to every stage that takes a stereo pair.

//! Calls `f(left, right)` with each invalid pair and checks the message.
template <class F>
void checkPairRejected(F f, const char* where)
{
    SCOPED_TRACE(where);
    const Size sz(32, 24);
    Mat a = randomImage(sz, CV_8UC3, 1), b = randomImage(sz, CV_8UC3, 2);
    EXPECT_CV_ERROR(f(Mat(), b), "left is empty");
    EXPECT_CV_ERROR(f(a, Mat()), "right is empty");
    EXPECT_CV_ERROR(f(a, randomImage(Size(31, 24), CV_8UC3, 3)), "left (32x24) and right (31x24) must have the same size");
    EXPECT_CV_ERROR(f(a, randomImage(sz, CV_8UC1, 3)), "must have the same type");
    EXPECT_CV_ERROR(f(a, randomImage(sz, CV_32FC3, 3)), "must have the same type");
    // Unsupported depths and channel counts, on both sides.
    const int bad[] = { CV_8UC2, CV_8UC4, CV_16UC1, CV_16SC3, CV_32SC1, CV_64FC1, CV_64FC3, CV_32FC2, CV_32FC4, CV_8SC1 };
    for (int t : bad)
    {
        SCOPED_TRACE(typeToString(t));
        Mat u(sz, t, Scalar::all(1));
        EXPECT_CV_ERROR(f(u, u), "left has type", kAcceptedTypes, "CV_32FC1, CV_32FC3");
        EXPECT_CV_ERROR(f(a, u), "right has type", kAcceptedTypes);
    }
    // Non-finite float pixels, grey and colour, left and right.
    for (int t : { CV_32FC1, CV_32FC3 })
    {
        Mat l = randomImage(sz, t, 4), r = randomImage(sz, t, 5);
        Mat ln = l.clone(), ri = r.clone();
        ln.ptr<float>(3)[7] = (float)kNaN;
        ri.ptr<float>(20)[2] = (float)kInf;
        EXPECT_CV_ERROR(f(ln, r), "left holds NaN or Inf", "finite");
        EXPECT_CV_ERROR(f(l, ri), "right holds NaN or Inf", "finite");
        Mat rm = r.clone();
        rm.ptr<float>(0)[0] = -(float)kInf;
        EXPECT_CV_ERROR(f(l, rm), "right holds NaN or Inf");
    }
}

//! Calls `f(s)` with each invalid view position; `name` is the parameter the message must name.
template <class F>
void checkPositionRejected(F f, const char* where, const char* name = "s = ")
{
    SCOPED_TRACE(where);
    for (double s : { -0.001, 1.001, -1.0, 2.0, kNaN, kInf, -kInf })
        EXPECT_CV_ERROR(f(s), name, "is outside [0, 1]");
}

// The checker itself: a missing throw, a wrong message and a foreign exception all fail.
void throwsCvError() { CV_Error(cv::Error::StsBadArg, "stereoview: x = 1 is outside 2..3"); }
void throwsNothing() {}
void throwsStd() { throw std::runtime_error("not cv"); }
TEST(Validation_Checker, failsWhenItShould)
{
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsNothing(), "x"), "did not throw");
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsCvError(), "y = "), "lacks \"y = \"");
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsStd(), "x"), "non-cv exception");
    EXPECT_CV_ERROR(throwsCvError(), "x = 1", "2..3");
}

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
TEST(Validation_Aggregation, factoriesAndSetters)
{
    for (int w : { 0, -1, -11, 2, 10, 32 })
    {
        SCOPED_TRACE(w);
        EXPECT_CV_ERROR(SquareWindowAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(ShiftableWindowAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(w), "windowSize = ");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(w), "windowSize = ", "odd and >= 1");
        for (const Ptr<CostAggregator>& a : smallAggregators())
        {
            const int before = a->getWindowSize();
            EXPECT_CV_ERROR(a->setWindowSize(w), "windowSize = ");
            EXPECT_EQ(a->getWindowSize(), before) << a->getShortName();
        }
    }
    // BO: 4k+1 only.
    for (int w : { 3, 7, 19, 23 })
    {
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(w), "windowSize = ", "4k+1");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setWindowSize(w), "windowSize = ", "4k+1");
    }
    EXPECT_CV_ERROR(ShiftableWindowAggregator::create(11, -1), "shiftRadius = -1", ">= 0");
    EXPECT_CV_ERROR(ShiftableWindowAggregator::create()->setShiftRadius(-3), "shiftRadius = -3", ">= 0");

    for (double v : { -1.0, kNaN, kInf, -kInf })
    {
        SCOPED_TRACE(v);
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(21, v), "edgeThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setEdgeThreshold(v), "edgeThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, 0.5, v), "quadrantPenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, 0.5, 0.04, v), "rectanglePenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setQuadrantPenalty(v), "quadrantPenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setRectanglePenalty(v), "rectanglePenalty = ", "finite and >= 0");
    }
    for (double v : { 0.0, -1.0, kNaN, kInf })
    {
        SCOPED_TRACE(v);
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, v), "falloff = ", "finite and > 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setFalloff(v), "falloff = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(33, v), "gammaColor = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(33, 17.6, v), "gammaProximity = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create()->setGammaColor(v), "gammaColor = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create()->setGammaProximity(v), "gammaProximity = ", "finite and > 0");
    }
    EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(21, 8.0, -1), "smoothingIterations = -1", ">= 0");
    EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setSmoothingIterations(-2), "smoothingIterations = -2", ">= 0");

    EXPECT_CV_ERROR(createCostAggregator("box"), "aggregator 'box' is unknown", "accepted: sq, sh, bo, tr, aw");
    EXPECT_CV_ERROR(createCostAggregator(""), "is unknown", "accepted: sq, sh, bo, tr, aw");
}

TEST(Validation_Aggregation, aggregate)
{
    const Size sz(32, 24);
    Mat guide = randomImage(sz, CV_8UC3, 7), cost = randomCost(sz, 8), out;
    for (const Ptr<CostAggregator>& a : smallAggregators())
    {
        SCOPED_TRACE(a->getShortName());
        if (a->usesGuideImage())
        {
            // No guide yet.
            EXPECT_CV_ERROR(a->aggregate(cost, out), "no guide image", "setGuideImage()");
        }
        // setGuideImage: the image conventions.
        EXPECT_CV_ERROR(a->setGuideImage(Mat()), "guide image is empty");
        EXPECT_CV_ERROR(a->setGuideImage(Mat(sz, CV_16UC1, Scalar(1))), "guide image has type", kAcceptedTypes);
        EXPECT_CV_ERROR(a->setGuideImage(Mat(sz, CV_8UC4, Scalar(1))), "guide image has type", kAcceptedTypes);
        Mat nanGuide = randomImage(sz, CV_32FC3, 9);
        nanGuide.ptr<float>(5)[5] = (float)kNaN;
        EXPECT_CV_ERROR(a->setGuideImage(nanGuide), "guide image holds NaN or Inf");
        a->setGuideImage(guide);

        EXPECT_CV_ERROR(a->aggregate(Mat(), out), "cost is empty");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_8UC1, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_32FC3, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_64FC1, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        Mat nanCost = cost.clone(), infCost = cost.clone();
        nanCost.at<float>(3, 4) = (float)kNaN;
        infCost.at<float>(0, 31) = (float)kInf;
        EXPECT_CV_ERROR(a->aggregate(nanCost, out), "cost holds NaN or Inf");
        EXPECT_CV_ERROR(a->aggregate(infCost, out), "cost holds NaN or Inf");
        if (a->usesGuideImage())
        {
            EXPECT_CV_ERROR(a->aggregate(randomCost(Size(31, 24), 3), out), "guide image", "31x24");
            EXPECT_CV_ERROR(a->aggregate(randomCost(Size(32, 25), 3), out), "guide image", "32x25");
        }
        // Window larger than the plane (and the guide).
        Mat tiny = randomImage(Size(4, 24), CV_8UC3, 1);
        a->setGuideImage(tiny);
        EXPECT_CV_ERROR(a->aggregate(randomCost(tiny.size(), 2), out), "windowSize = ", "larger than the image");
        Mat flat = randomImage(Size(32, 3), CV_8UC3, 1);
        a->setGuideImage(flat);
        EXPECT_CV_ERROR(a->aggregate(randomCost(flat.size(), 2), out), "windowSize = ", "larger than the image");
        a->setGuideImage(guide);
        EXPECT_NO_THROW(a->aggregate(cost, out));
    }
}

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
TEST(Validation_Warping, factories)
{
    for (int src : { -1, 2, 100 })
    {
        EXPECT_CV_ERROR(ForwardWarper::create(src), "source = ", "FROM_LEFT", "FROM_RIGHT");
        EXPECT_CV_ERROR(ForwardWarper::create()->setSource(src), "source = ", "FROM_LEFT", "FROM_RIGHT");
    }
    for (double l : { -1.0, kNaN, kInf })
    {
        EXPECT_CV_ERROR(InverseWarper::create(l), "colorThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(InverseWarper::create()->setColorThreshold(l), "colorThreshold = ", "finite and >= 0");
    }
}

TEST(Validation_Warping, warp)
{
    const Size sz(32, 24);
    std::vector<Ptr<Warper>> warpers = { ForwardWarper::create(ForwardWarper::FROM_LEFT),
                                         ForwardWarper::create(ForwardWarper::FROM_RIGHT), InverseWarper::create() };
    Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2);
    Mat D(sz, CV_32F, Scalar(4)), view, holes, vd;
    for (const Ptr<Warper>& w : warpers)
    {
        SCOPED_TRACE(w->getDefaultName());
        checkPairRejected([&](const Mat& a, const Mat& b) { w->warp(a, b, D, 0.5, view, holes, vd); }, "warp");
        checkPositionRejected([&](double s) { w->warp(l, r, D, s, view, holes, vd); }, "warp");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(), 0.5, view, holes), "disparity", "is empty");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(Size(31, 24), CV_32F, Scalar(1)), 0.5, view, holes), "disparity",
                        "is 31x24 but the images are 32x24");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(Size(32, 23), CV_16S, Scalar(16)), 0.5, view, holes), "disparity",
                        "is 32x23 but the images are 32x24");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(sz, CV_8U, Scalar(1)), 0.5, view, holes), "disparity",
                        "accepted: CV_32FC1 (pixels) or CV_16SC1");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(sz, CV_32FC2, Scalar(1)), 0.5, view, holes), "disparity",
                        "accepted: CV_32FC1 (pixels) or CV_16SC1");
        for (float bad : { -2.f, -1.5f, -0.25f, (float)kNaN, (float)kInf, -(float)kInf })
        {
            SCOPED_TRACE(bad);
            Mat d = D.clone();
            d.at<float>(7, 9) = bad;
            EXPECT_CV_ERROR(w->warp(l, r, d, 0.5, view, holes), "(9, 7)", "finite and >= 0");
        }
        for (float beyond : { 32.f, 33.f, 1e6f, FLT_MAX })
        {
            SCOPED_TRACE(beyond);
            Mat d = D.clone();
            d.at<float>(0, 0) = beyond;
            EXPECT_CV_ERROR(w->warp(l, r, d, 0.5, view, holes), "disparity", "beyond the disparity range 0..32");
        }
        Mat d16(sz, CV_16S, Scalar(32 * 16)); // 32 px: beyond too
        EXPECT_CV_ERROR(w->warp(l, r, d16, 0.5, view, holes), "beyond the disparity range 0..32");
        Mat okd = D.clone();
        okd.at<float>(1, 1) = INVALID_DISPARITY;
        okd.at<float>(2, 2) = 31.9f;
        EXPECT_NO_THROW(w->warp(l, r, okd, 0.5, view, holes, vd));
    }
}

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
TEST(Validation_Metrics, imagesAndMasks)
{
    const Size sz(32, 24);
    Mat a = randomImage(sz, CV_8UC3, 1), b = randomImage(sz, CV_8UC3, 2);
    for (int k = 0; k < 2; k++)
    {
        auto metric = [k](InputArray x, InputArray y, InputArray m) {
            return k == 0 ? computeNRMSE(x, y, m) : computePSNR(x, y, m);
        };
        SCOPED_TRACE(k == 0 ? "NRMSE" : "PSNR");
        EXPECT_CV_ERROR(metric(Mat(), b, noArray()), "synthesized is empty");
        EXPECT_CV_ERROR(metric(a, Mat(), noArray()), "truth is empty");
        EXPECT_CV_ERROR(metric(a, randomImage(Size(32, 23), CV_8UC3, 1), noArray()),
                        "synthesized (32x24) and truth (32x23) must have the same size");
        EXPECT_CV_ERROR(metric(a, randomImage(sz, CV_8UC1, 1), noArray()), "must have the same type");
        EXPECT_CV_ERROR(metric(Mat(sz, CV_16UC3, Scalar(1)), Mat(sz, CV_16UC3, Scalar(1)), noArray()),
                        "synthesized has type", kAcceptedTypes);
        Mat f = randomImage(sz, CV_32FC1, 3), fn = f.clone();
        fn.at<float>(2, 2) = (float)kNaN;
        EXPECT_CV_ERROR(metric(fn, f, noArray()), "synthesized holds NaN or Inf");
        EXPECT_CV_ERROR(metric(f, fn, noArray()), "truth holds NaN or Inf");
        EXPECT_CV_ERROR(metric(a, b, Mat(Size(31, 24), CV_8U, Scalar(255))), "mask must be empty or CV_8UC1 of size 32x24");
        EXPECT_CV_ERROR(metric(a, b, Mat(sz, CV_32F, Scalar(1))), "mask must be empty or CV_8UC1 of size 32x24");
        EXPECT_NO_THROW(metric(a, b, Mat(sz, CV_8U, Scalar(255))));
    }
}

TEST(Validation_Metrics, disparities)
{
    const Size sz(32, 24);
    Mat d0(sz, CV_32F, Scalar(4)), d1(sz, CV_32F, Scalar(4)), mask;
    checkPositionRejected([&](double s) { computeNonOccludedMask(d0, d1, s, mask); }, "computeNonOccludedMask");
    EXPECT_CV_ERROR(computeNonOccludedMask(Mat(), d1, 0.5, mask), "leftDisparity is empty");
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, Mat(), 0.5, mask), "rightDisparity is empty");
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, Mat(Size(31, 24), CV_32F, Scalar(1)), 0.5, mask),
                    "rightDisparity is 31x24 but the images are 32x24");
    EXPECT_CV_ERROR(computeNonOccludedMask(Mat(sz, CV_8U, Scalar(1)), d1, 0.5, mask), "leftDisparity has type",
                    "accepted: CV_32FC1 (pixels) or CV_16SC1");
    Mat bad = d1.clone();
    bad.at<float>(1, 2) = (float)kNaN;
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, bad, 0.5, mask), "rightDisparity(2, 1)", "finite and >= 0");

    for (double t : { -1.0, kNaN, kInf })
        EXPECT_CV_ERROR(computeBadPixelRate(d0, d1, t), "threshold = ", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(Mat(), d1), "disparity is empty");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, Mat()), "truth is empty");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, Mat(Size(32, 25), CV_32F, Scalar(1))), "truth is 32x25 but the images are 32x24");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, bad), "truth(2, 1)", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(bad, d0), "disparity(2, 1)", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, d1, 1.0, Mat(Size(32, 23), CV_8U, Scalar(1))),
                    "mask must be empty or CV_8UC1 of size 32x24");
    EXPECT_NEAR(computeBadPixelRate(d0, d1), 0.0, 0.0);
}

// ---------------------------------------------------------------------------------------------
// UMat arguments (the OpenCL path when it is active, see test/ocl) are validated the same way,
// before any kernel runs.
TEST(Validation_UMat, sameChecksAsMat)
{
    const Size sz(32, 24);
    UMat l = randomImage(sz, CV_8UC3, 1).getUMat(ACCESS_READ), r = randomImage(sz, CV_8UC3, 2).getUMat(ACCESS_READ);
    Mat nanImg = randomImage(sz, CV_32FC3, 3);
    nanImg.at<Vec3f>(4, 4)[1] = (float)kNaN;
    UMat nanU = nanImg.getUMat(ACCESS_READ), rf = randomImage(sz, CV_32FC3, 4).getUMat(ACCESS_READ);
    UMat small = randomImage(Size(31, 24), CV_8UC3, 5).getUMat(ACCESS_READ);
    UMat view, disp, holes, cost;
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(SquareWindowAggregator::create(5), INVERSE_WARPING, 8);
    EXPECT_CV_ERROR(vs->synthesize(l, small, 0.5, view, disp, holes), "must have the same size");
    EXPECT_CV_ERROR(vs->synthesize(nanU, rf, 0.5, view, disp, holes), "left holds NaN or Inf");
    EXPECT_CV_ERROR(vs->synthesize(l, r, kNaN, view, disp, holes), "s = ", "is outside [0, 1]");
    vs->setNumDisparities(32);
    EXPECT_CV_ERROR(vs->synthesize(l, r, 0.5, view), "numDisparities = 32", "1..width-1 = 31");
    Ptr<DisparityEstimator> est = DisparityEstimator::create(SquareWindowAggregator::create(5), 8);
    EXPECT_CV_ERROR(est->compute(l, UMat(), disp), "right is empty");
    EXPECT_CV_ERROR(est->compute(l, r, disp, 1.5), "s = ", "is outside [0, 1]");
    est->setAggregator(createCostAggregator("tr"));
    EXPECT_CV_ERROR(est->compute(l, r, disp), "windowSize = 33", "larger than the image");
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create();
    EXPECT_CV_ERROR(tad->compute(l, r, 32, 0.0, cost), "disparity = 32", "0..width-1 = 31");
    EXPECT_CV_ERROR(tad->compute(nanU, rf, 1, 0.0, cost), "left holds NaN or Inf");
    Mat D(sz, CV_32F, Scalar(40));
    EXPECT_CV_ERROR(ForwardWarper::create()->warp(l, r, D.getUMat(ACCESS_READ), 0.5, view, holes),
                    "beyond the disparity range 0..32");
    EXPECT_CV_ERROR(InverseWarper::create()->warp(l, r, D.getUMat(ACCESS_READ), 0.5, view, holes),
                    "beyond the disparity range 0..32");
}

} // namespace
} // namespace stereoview_test

namespace {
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
} // namespace
