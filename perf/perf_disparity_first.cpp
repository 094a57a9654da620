// DisparityFirstWarper and the DISPARITY_FIRST_WARPING mode on Teddy, for both frameworks
// (STEREOVIEW_PERF, perf_precomp.hpp): the cost of one more view (warp + holes, D0 and D1
// given) and of many views per frame (front ends included). Names (Google Benchmark):
//   DisparityFirst/view/teddy/D0|D0_D1,
//   DisparityFirst/views/teddy/<aggregator>/forward|splat/<n>  (forward: disparity-first
//   mode, splat: the paper's forward warping).
#include "perf_common.hpp"

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

//! D0 (s = 0) and D1 (s = 1) of the truncated windows (the synthesizer's default), cached.
static void sceneD0D1(const ScenePair& sc, Mat& d0, Mat& d1)
{
    static Mat c0, c1;
    if (c0.empty())
    {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), DISPARITY_FIRST_WARPING,
                                                          sc.numDisparities);
        Mat v;
        vs->synthesize(sc.left, sc.right, 0.0, v, c0); // D0
        DisparityEstimator::create(createCostAggregator("tr"), sc.numDisparities)->compute(sc.left, sc.right, c1, 1.0);
    }
    d0 = c0;
    d1 = c1;
}

/** One more view: DisparityFirstWarper::warp (D0 and D1, or D0 alone) + HoleHandler::handle.
D0_D1 with the settings of the DISPARITY_FIRST_WARPING chain (checked maps without unknown
pixels: no fill pass; photometric holes at l = 40; holes from the view's background; boundary
smoothing), D0 with the defaults of both classes. */
static std::vector<PerfCase> viewCases()
{
    std::vector<PerfCase> cases;
    for (const char* m : { "D0", "D0_D1" })
        cases.push_back(PerfCase("teddy", "", m).withMinTime(0.4));
    return cases;
}
static void viewBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const bool withD1 = c.mode == "D0_D1";
    Mat d0, d1;
    sceneD0D1(*sc, d0, d1);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Ptr<HoleHandler> hh = HoleHandler::create();
    if (withD1)
    {
        w->setFillInvalid(false);
        w->setPhotometricHoles(true);
        w->setColorThreshold(40.0);
        hh->setFillMethod(HoleHandler::FILL_FROM_VIEW_BACKGROUND);
        hh->setBoundarySmoothing(true);
    }
    Mat view, holes, vd;
    double tWarp = 0, tHoles = 0;
    int64_t n = 0;
    run.loop([&] {
        const int64_t t0 = getTickCount();
        w->warp(sc->left, sc->right, d0, withD1 ? d1 : Mat(), sc->s, view, holes, vd);
        const int64_t t1 = getTickCount();
        hh->handle(sc->left, sc->right, sc->s, view, holes, vd);
        tWarp += (double)(t1 - t0);
        tHoles += (double)(getTickCount() - t1);
        n++;
    }, 0);
    if (n)
    {
        run.counter("t_warping", tWarp / n * 1e3 / getTickFrequency());
        run.counter("t_holes", tHoles / n * 1e3 / getTickFrequency());
    }
    holeFractionCounter(run, holes);
}
STEREOVIEW_PERF(DisparityFirst_view, teddy, "DisparityFirst/view", viewCases(), viewBody)

//! Many views per frame: synthesizeViews with N evenly spaced views, front ends included.
static std::vector<PerfCase> viewsCases()
{
    std::vector<PerfCase> cases;
    for (const char* a : { "sq", "tr" })
        for (const char* m : { "forward", "splat" })
            for (int n : { 1, 8 })
                cases.push_back(PerfCase("teddy", a, m).withValue(n).named(std::string("teddy/") + a + "/" + m + "/" + (n == 1 ? "1" : "8"))
                                    .withMinTime(0.4));
    return cases;
}
static void viewsBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const int nViews = (int)c.value;
    std::vector<double> pos(nViews, 0.5);
    for (int i = 0; i < nViews && nViews > 1; i++)
        pos[i] = (double)i / (nViews - 1);
    const int mode = c.mode == "forward" ? DISPARITY_FIRST_WARPING : FORWARD_WARPING;
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(c.aggregator), mode, sc->numDisparities);
    std::vector<Mat> views;
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; vs->synthesizeViews(sc->frameLeft(frame), sc->frameRight(frame), pos, views); }, 0);
    stageCounters(run, vs->getLastStageTimes());
}
STEREOVIEW_PERF(DisparityFirst_views, teddy, "DisparityFirst/views", viewsCases(), viewsBody)

} // namespace stereoview_perf
