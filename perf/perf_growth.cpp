// Growth/* experiments, for both frameworks (STEREOVIEW_PERF, perf_precomp.hpp): front-end time
// per W*H*S, window size, memory vs S, many views, holes, threads. Names (Google Benchmark):
//   Growth/WHS/<aggregator>/synthWxHxS, Growth/Window/<aggregator>/<w>,
//   Growth/Memory/<aggregator>/S<S>, Growth/Views/<aggregator>/<mode>/<n>,
//   Growth/Holes/teddy/<percent>, Growth/Threads/<aggregator>/<mode>/<threads>.
#include "perf_common.hpp"

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

static std::string str(double v)
{
    char b[32];
    std::snprintf(b, sizeof(b), "%g", v);
    return b;
}

// 1. Front-end time per disparity evaluation from Teddy size to 1080p (synthetic scenes, so
//    that only W, H and S change).
static std::vector<PerfCase> whsCases()
{
    std::vector<PerfCase> cases;
    for (const char* a : { "sq", "tr" })
        for (const char* scn : { "synth450x375x60", "synth900x750x120", "synth1280x720x96", "synth1920x1080x128" })
        {
            PerfCase c(scn, a);
            c.named(std::string(a) + "/" + scn);
            if (c.scene == "synth450x375x60")
                c.withMinTime(0.3);
            else
                c.withIterations(c.scene == "synth900x750x120" ? 4 : 2);
            cases.push_back(c);
        }
    return cases;
}
static void whsBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(c.aggregator), sc->numDisparities);
    Mat d;
    est->compute(sc->left, sc->right, d, 0.0);
    const double evals = (double)sc->left.total() * sc->numDisparities;
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    const double ms = run.loop([&] { ++frame; est->compute(sc->frameLeft(frame), sc->frameRight(frame), d, 0.0); }, evals);
    run.counter("evals", evals);
    run.counter("ns_per_eval", ms * 1e6 / evals);
}
STEREOVIEW_PERF(Growth_WHS, synth, "Growth/WHS", whsCases(), whsBody)

// 2. Window size: sq, sh, tr should be O(1) per pixel; aw is separable, O(r).
static std::vector<PerfCase> windowCases()
{
    std::vector<PerfCase> cases;
    for (const char* a : { "sq", "sh", "tr", "aw" })
        for (int w : { 5, 9, 17, 33 })
            cases.push_back(PerfCase("teddy", a).withValue(w).named(std::string(a) + "/" + str(w)));
    return cases;
}
static void windowBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Ptr<CostAggregator> agg = createCostAggregator(c.aggregator);
    agg->setWindowSize((int)c.value);
    Ptr<DisparityEstimator> est = DisparityEstimator::create(agg, sc->numDisparities);
    Mat d;
    est->compute(sc->left, sc->right, d, 0.0);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; est->compute(sc->frameLeft(frame), sc->frameRight(frame), d, 0.0); }, (double)sc->left.total() * sc->numDisparities);
    run.counter("window", c.value);
}
STEREOVIEW_PERF(Growth_Window, teddy, "Growth/Window", windowCases(), windowBody)

// 3. Peak memory at 1080p for S = 32 vs 256: must not grow with S (no cost volume).
static std::vector<PerfCase> memoryCases()
{
    std::vector<PerfCase> cases;
    for (const char* a : { "sq", "tr" })
        for (int S : { 32, 256 })
            cases.push_back(PerfCase("synth1080", a).withValue(S).named(std::string(a) + "/S" + str(S)).withIterations(1));
    return cases;
}
static void memoryBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const int S = (int)c.value;
    Mat d;
    if (run.peak([&] { DisparityEstimator::create(createCostAggregator(c.aggregator), S)->compute(sc->left, sc->right, d, 0.0); }))
        return;
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(c.aggregator), S);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; est->compute(sc->frameLeft(frame), sc->frameRight(frame), d, 0.0); }, (double)sc->left.total() * S);
    run.counter("S", S);
}
STEREOVIEW_PERF(Growth_Memory, synth1080, "Growth/Memory", memoryCases(), memoryBody)

// 4. Many views: forward estimates D0 once for all views, inverse estimates Ds per view.
//! aggregators x {forward, inverse} x values, named <aggregator>/<mode>/<value>.
static std::vector<PerfCase> aggregatorModeCases(const std::vector<std::string>& aggs, const std::vector<int>& values)
{
    std::vector<PerfCase> cases;
    for (const std::string& a : aggs)
        for (const char* m : { "forward", "inverse" })
            for (int v : values)
                cases.push_back(PerfCase("teddy", a, m).withValue(v).named(a + "/" + m + "/" + str(v)));
    return cases;
}
static void viewsBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const int n = (int)c.value;
    std::vector<double> pos;
    if (n == 1)
        pos.push_back(0.5);
    else
        for (int k = 1; k <= n; k++)
            pos.push_back(k / (double)(n + 1));
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(c.aggregator), modeOf(c.mode), sc->numDisparities);
    std::vector<Mat> views;
    vs->synthesizeViews(sc->left, sc->right, pos, views);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    const double ms = run.loop([&] { ++frame; vs->synthesizeViews(sc->frameLeft(frame), sc->frameRight(frame), pos, views); }, 0);
    run.counter("views", n);
    run.counter("ms_per_view", ms / n);
}
STEREOVIEW_PERF(Growth_Views, teddy, "Growth/Views", aggregatorModeCases({ "sq", "tr" }, { 1, 8 }), viewsBody)

// 5. Hole handling time vs number of holes (random runs of 1..8 pixels on the inverse view).
static std::vector<PerfCase> holeCases()
{
    std::vector<PerfCase> cases;
    for (double pct : { 0.5, 2.0, 8.0, 32.0 })
        cases.push_back(PerfCase("teddy").withValue(pct).named("teddy/" + str(pct)));
    return cases;
}
static void holesBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat ds, view0, holes0, vd0;
    DisparityEstimator::create(createCostAggregator("sq"), sc->numDisparities)->compute(sc->left, sc->right, ds, sc->s);
    InverseWarper::create()->warp(sc->left, sc->right, ds, sc->s, view0, holes0, vd0);
    Mat holes(sc->left.size(), CV_8U, Scalar(0));
    RNG rng(7);
    const double target = c.value / 100.0 * holes.total();
    while (countNonZero(holes) < target)
    {
        const int y = rng.uniform(0, holes.rows), x = rng.uniform(0, holes.cols), len = rng.uniform(1, 9);
        holes(Rect(x, y, std::min(len, holes.cols - x), 1)).setTo(255);
    }
    vd0.setTo(INVALID_DISPARITY, holes);
    timeHoleHandling(run, *sc, view0, vd0, holes);
    run.counter("holes", countNonZero(holes));
    holeFractionCounter(run, holes);
}
STEREOVIEW_PERF(Growth_Holes, teddy, "Growth/Holes", holeCases(), holesBody)

// 6. Threads: 1 vs 2 (cv::setNumThreads), restored after the benchmark.
static void threadsBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    struct Restore
    {
        int n;
        ~Restore() { setNumThreads(n); }
    } restore = { getNumThreads() };
    setNumThreads((int)c.value);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(c.aggregator), modeOf(c.mode), sc->numDisparities);
    Mat view;
    vs->synthesize(sc->left, sc->right, sc->s, view);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; vs->synthesize(sc->frameLeft(frame), sc->frameRight(frame), sc->s, view); }, (double)sc->left.total() * sc->numDisparities);
    run.counter("threads", c.value);
}
STEREOVIEW_PERF(Growth_Threads, teddy, "Growth/Threads", aggregatorModeCases({ "sq", "tr", "aw" }, { 1, 2 }), threadsBody)

} // namespace stereoview_perf
