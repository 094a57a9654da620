// Stage/* benchmarks: one module at a time, on Teddy and the 1080p synthetic pair, for both
// frameworks (STEREOVIEW_PERF, perf_precomp.hpp). Names (Google Benchmark):
//   Stage/cost/<scene>, Stage/aggregate/<scene>/<aggregator>, Stage/guide/<scene>/bo|aw, Stage/guide_same/<scene>/bo|aw,
//   Stage/wta/<scene>, Stage/median/<scene>, Stage/forward_warp/<scene>,
//   Stage/inverse_warp/<scene>, Stage/hole_handling/<scene>/forward|inverse.
#include "perf_common.hpp"

#include <opencv2/imgproc.hpp>

#include <cfloat>
#include <map>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

//! D0 of the square window (median on) per scene, for the back-end stages.
static const Mat& sceneD0(const ScenePair& sc)
{
    static std::map<std::string, Mat> cache;
    Mat& d = cache[sc.name];
    if (d.empty())
        DisparityEstimator::create(SquareWindowAggregator::create(), sc.numDisparities)->compute(sc.left, sc.right, d, 0.0);
    return d;
}
static const Mat& sceneDs(const ScenePair& sc)
{
    static std::map<std::string, Mat> cache;
    Mat& d = cache[sc.name];
    if (d.empty())
        DisparityEstimator::create(SquareWindowAggregator::create(), sc.numDisparities)->compute(sc.left, sc.right, d, sc.s);
    return d;
}

//! The scene x the aggregators with a per-plane aggregate() (sgm runs inside the front end only).
static std::vector<PerfCase> planeAggregatorCases(const char* scn)
{
    std::vector<PerfCase> cases;
    for (const std::string& a : aggregatorNames())
        if (aggregatesOnePlane(a))
            cases.push_back(PerfCase(scn, a));
    return cases;
}
static std::vector<PerfCase> modeCases(const char* scn)
{
    std::vector<PerfCase> cases;
    for (const char* m : { "forward", "inverse" })
        cases.push_back(PerfCase(scn, "", m));
    return cases;
}

// One registration per scene, so that the scene is part of the test name in OpenCV's framework.
#define STEREOVIEW_PERF_STAGE(group, label, cases, body)                                           \
    STEREOVIEW_PERF(group, teddy, label, cases("teddy"), body)                                     \
    STEREOVIEW_PERF(group, synth1080, label, cases("synth1080"), body)

//! One cost plane (TAD, odd d: interpolated samples at s = 0.5).
static void costBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create(32);
    Mat cost;
    const int d = sc->numDisparities / 2 + 1;
    run.loop([&] { tad->compute(sc->left, sc->right, d, sc->s, cost); }, (double)sc->left.total());
}
STEREOVIEW_PERF_STAGE(Stage_cost, "Stage/cost", sceneCase, costBody)

//! One plane through one aggregator (the guide set outside the timing).
static void aggregateBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat cost, out;
    TruncatedAbsoluteDifference::create(32)->compute(sc->left, sc->right, sc->numDisparities / 2, 0.0, cost);
    Ptr<CostAggregator> agg = createCostAggregator(c.aggregator);
    agg->setGuideImage(sc->left);
    agg->aggregate(cost, out);
    run.loop([&] { agg->aggregate(cost, out); }, (double)sc->left.total());
}
STEREOVIEW_PERF_STAGE(Stage_aggregate, "Stage/aggregate", planeAggregatorCases, aggregateBody)

//! The per-frame guide data of the aggregators that have any (bo: boundary maps, aw: weights).
static std::vector<PerfCase> guideCases(const char* scn)
{
    std::vector<PerfCase> cases;
    for (const char* a : { "bo", "aw" })
        cases.push_back(PerfCase(scn, a));
    return cases;
}
static void guideBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Ptr<CostAggregator> agg = createCostAggregator(c.aggregator);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { agg->setGuideImage(sc->frameLeft(++frame)); }, 0);
}
STEREOVIEW_PERF_STAGE(Stage_guide, "Stage/guide", guideCases, guideBody)

//! setGuideImage() with the same pixels again (another view, another call on one frame): the
//! guide data is kept, and what remains is recognising the pixels.
static void guideSameBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Ptr<CostAggregator> agg = createCostAggregator(c.aggregator);
    agg->setGuideImage(sc->left);
    run.loop([&] { agg->setGuideImage(sc->left); }, 0);
}
STEREOVIEW_PERF_STAGE(Stage_guide_same, "Stage/guide_same", guideCases, guideSameBody)

//! Winner-takes-all update with one plane.
static void wtaBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat cost, best(sc->left.size(), CV_32F, Scalar(FLT_MAX)), disp(sc->left.size(), CV_32F, Scalar(0));
    TruncatedAbsoluteDifference::create(32)->compute(sc->left, sc->right, 3, 0.0, cost);
    run.loop([&] { selectWinnerTakesAll(cost, 1, best, disp); }, (double)sc->left.total());
}
STEREOVIEW_PERF_STAGE(Stage_wta, "Stage/wta", sceneCase, wtaBody)

static void medianBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const Mat& d0 = sceneD0(*sc);
    Mat out;
    run.loop([&] { refineDisparityMedian(d0, out); }, 0);
}
STEREOVIEW_PERF_STAGE(Stage_median, "Stage/median", sceneCase, medianBody)

//! One warper on the scene's disparity map, with the hole fraction as a counter.
static void timeWarp(PerfRun& run, const ScenePair& sc, const Warper& w, const Mat& disparity)
{
    Mat view, holes, vd;
    run.loop([&] { w.warp(sc.left, sc.right, disparity, sc.s, view, holes, vd); }, 0);
    holeFractionCounter(run, holes);
}
static void forwardWarpBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    timeWarp(run, *sc, *ForwardWarper::create(), sceneD0(*sc));
}
STEREOVIEW_PERF_STAGE(Stage_forward_warp, "Stage/forward_warp", sceneCase, forwardWarpBody)
static void inverseWarpBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    timeWarp(run, *sc, *InverseWarper::create(), sceneDs(*sc));
}
STEREOVIEW_PERF_STAGE(Stage_inverse_warp, "Stage/inverse_warp", sceneCase, inverseWarpBody)

//! Hole handling of the forward (D0) or inverse (Ds) view.
static void holeHandlingBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat view0, holes, vd0;
    if (c.mode == "forward")
        ForwardWarper::create()->warp(sc->left, sc->right, sceneD0(*sc), sc->s, view0, holes, vd0);
    else
        InverseWarper::create()->warp(sc->left, sc->right, sceneDs(*sc), sc->s, view0, holes, vd0);
    timeHoleHandling(run, *sc, view0, vd0, holes);
    holeFractionCounter(run, holes);
}
STEREOVIEW_PERF_STAGE(Stage_hole_handling, "Stage/hole_handling", modeCases, holeHandlingBody)

} // namespace stereoview_perf
