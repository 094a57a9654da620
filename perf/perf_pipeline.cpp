// Synthesize / Disparity / Peer benchmarks on Teddy, conesH and a 1080p synthetic pair, for
// both frameworks (STEREOVIEW_PERF, perf_precomp.hpp): Google Benchmark standalone, OpenCV's
// perf framework in OpenCV's tree. Names (Google Benchmark):
//   Synthesize/<scene>/<aggregator>/<mode>, Disparity/<scene>/<aggregator>,
//   Peer/StereoBM|SGBM_3WAY|SGBM/<scene>.
#include "perf_common.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

static int peerDisparities(int S) { return std::max(64, (S + 15) / 16 * 16); }

//! The scene x every aggregator (the module's registry) [x mode].
static std::vector<PerfCase> aggregatorCases(const char* scn, bool withModes)
{
    std::vector<PerfCase> cases;
    for (const String& a : getCostAggregatorNames())
    {
        PerfCase c;
        c.scene = scn;
        c.aggregator = a;
        if (!withModes)
            cases.push_back(c);
        else
            for (const char* m : { "forward", "inverse" })
            {
                c.mode = m;
                cases.push_back(c);
            }
    }
    return cases;
}

// One registration per scene ("teddy", "conesH", "synth1080"), so that the scene is part of the
// test name in OpenCV's framework too (--gtest_filter=*teddy*).

//! The whole chain, one view at the scene's s, with the last call's stage times.
static void synthesizeBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const int mode = c.mode == "forward" ? FORWARD_WARPING : INVERSE_WARPING;
    Mat view;
    if (run.peak([&] { ViewSynthesizer::create(createCostAggregator(c.aggregator), mode, sc->numDisparities)->synthesize(sc->left, sc->right, sc->s, view); }))
        return;
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(c.aggregator), mode, sc->numDisparities);
    if (c.scene != "synth1080") // warm-up: guide data, buffers (1080p: the probe warmed the caches)
        vs->synthesize(sc->left, sc->right, sc->s, view);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; vs->synthesize(sc->frameLeft(frame), sc->frameRight(frame), sc->s, view); }, (double)sc->left.total() * sc->numDisparities);
    stageCounters(run, vs->getLastStageTimes());
}
STEREOVIEW_PERF(Synthesize, teddy, "Synthesize", aggregatorCases("teddy", true), synthesizeBody)
STEREOVIEW_PERF(Synthesize, conesH, "Synthesize", aggregatorCases("conesH", true), synthesizeBody)
STEREOVIEW_PERF(Synthesize, synth1080, "Synthesize", aggregatorCases("synth1080", true), synthesizeBody)

//! The front end only (D0, s = 0).
static void disparityBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat d;
    if (run.peak([&] { DisparityEstimator::create(createCostAggregator(c.aggregator), sc->numDisparities)->compute(sc->left, sc->right, d, 0.0); }))
        return;
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(c.aggregator), sc->numDisparities);
    if (c.scene != "synth1080")
        est->compute(sc->left, sc->right, d, 0.0);
    int64_t frame = 0; // a new frame per call (ScenePair::frameLeft)
    run.loop([&] { ++frame; est->compute(sc->frameLeft(frame), sc->frameRight(frame), d, 0.0); }, (double)sc->left.total() * sc->numDisparities);
}
STEREOVIEW_PERF(Disparity, teddy, "Disparity", aggregatorCases("teddy", false), disparityBody)
STEREOVIEW_PERF(Disparity, conesH, "Disparity", aggregatorCases("conesH", false), disparityBody)
STEREOVIEW_PERF(Disparity, synth1080, "Disparity", aggregatorCases("synth1080", false), disparityBody)

// --- peers: OpenCV's matchers on the same pair, same run ---

static void stereoBMBody(PerfRun& run, const PerfCase& c)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    Mat g0, g1, d;
    cvtColor(sc->left, g0, COLOR_BGR2GRAY);
    cvtColor(sc->right, g1, COLOR_BGR2GRAY);
    const int nd = peerDisparities(sc->numDisparities);
    if (run.peak([&] { StereoBM::create(nd, 15)->compute(g0, g1, d); }))
        return;
    Ptr<StereoBM> bm = StereoBM::create(nd, 15);
    bm->compute(g0, g1, d);
    run.loop([&] { bm->compute(g0, g1, d); }, (double)sc->left.total() * nd);
}
STEREOVIEW_PERF(Peer_StereoBM, teddy, "Peer/StereoBM", sceneCase("teddy"), stereoBMBody)
STEREOVIEW_PERF(Peer_StereoBM, conesH, "Peer/StereoBM", sceneCase("conesH"), stereoBMBody)
STEREOVIEW_PERF(Peer_StereoBM, synth1080, "Peer/StereoBM", sceneCase("synth1080"), stereoBMBody)

static void sgbmBody(PerfRun& run, const PerfCase& c, int mode)
{
    const ScenePair* sc = sceneOrSkip(run, c);
    if (!sc) return;
    const int nd = peerDisparities(sc->numDisparities), bs = 5, cn = 3;
    struct Make
    {
        int nd, bs, cn, mode;
        Ptr<StereoSGBM> operator()() const { return StereoSGBM::create(0, nd, bs, 8 * cn * bs * bs, 32 * cn * bs * bs, 0, 0, 0, 0, 0, mode); }
    } make = { nd, bs, cn, mode };
    Mat d;
    if (run.peak([&] { make()->compute(sc->left, sc->right, d); }))
        return;
    Ptr<StereoSGBM> sg = make();
    sg->compute(sc->left, sc->right, d);
    run.loop([&] { sg->compute(sc->left, sc->right, d); }, (double)sc->left.total() * nd);
}
static void sgbm3WayBody(PerfRun& run, const PerfCase& c) { sgbmBody(run, c, StereoSGBM::MODE_SGBM_3WAY); }
static void sgbmFullBody(PerfRun& run, const PerfCase& c) { sgbmBody(run, c, StereoSGBM::MODE_SGBM); }
STEREOVIEW_PERF(Peer_SGBM_3WAY, teddy, "Peer/SGBM_3WAY", sceneCase("teddy"), sgbm3WayBody)
STEREOVIEW_PERF(Peer_SGBM_3WAY, conesH, "Peer/SGBM_3WAY", sceneCase("conesH"), sgbm3WayBody)
STEREOVIEW_PERF(Peer_SGBM_3WAY, synth1080, "Peer/SGBM_3WAY", sceneCase("synth1080"), sgbm3WayBody)
STEREOVIEW_PERF(Peer_SGBM, teddy, "Peer/SGBM", sceneCase("teddy"), sgbmFullBody)
STEREOVIEW_PERF(Peer_SGBM, conesH, "Peer/SGBM", sceneCase("conesH"), sgbmFullBody)
STEREOVIEW_PERF(Peer_SGBM, synth1080, "Peer/SGBM", sceneCase("synth1080"), sgbmFullBody)

} // namespace stereoview_perf
