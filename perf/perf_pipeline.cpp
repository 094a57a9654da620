// Synthesize / Disparity / Stage / Peer benchmarks on Teddy, conesH and a 1080p synthetic pair.
#include "perf_common.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <map>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

static const char* kScenes[] = { "teddy", "conesH", "synth1080" };

//! Iteration policy per scene; STEREOVIEW_PERF_TIME_SCALE scales the minimum times.
void applyTime(benchmark::internal::Benchmark* b, const std::string& sceneName)
{
    const char* env = std::getenv("STEREOVIEW_PERF_TIME_SCALE");
    const double k = env && *env ? std::atof(env) : 1.0;
    if (sceneName == "teddy")
        b->MinTime(0.4 * k);
    else if (sceneName == "conesH")
        b->MinTime(0.25 * k);
    else
        b->Iterations(2); // 1080p: two timed calls (plus the memory probe)
}

static int peerDisparities(int S) { return std::max(64, (S + 15) / 16 * 16); }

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

//! Times one warper on the scene's disparity map, with the hole fraction as a counter.
static void timeWarp(benchmark::State& st, const ScenePair& sc, const Warper& w, const Mat& disparity)
{
    Mat view, holes, vd;
    timedLoop(st, [&] { w.warp(sc.left, sc.right, disparity, sc.s, view, holes, vd); }, 0);
    st.counters["hole_fraction"] = (double)countNonZero(holes) / holes.total();
}

void registerPipeline()
{
    for (const char* sn : kScenes)
    {
        const std::string scn = sn;
        for (const String& an : getCostAggregatorNames()) // the module's registry
        {
            const std::string a = an;
            for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            {
                const std::string m = mode == FORWARD_WARPING ? "forward" : "inverse";
                const std::string nm = "Synthesize/" + scn + "/" + a + "/" + m;
                applyTime(reg(nm, [nm, scn, a, mode](benchmark::State& st) {
                    const ScenePair& sc = scene(scn);
                    if (!sceneOk(st, sc)) return;
                    Mat view;
                    if (setPeak(st, nm, [&] { ViewSynthesizer::create(createCostAggregator(a), mode, sc.numDisparities)->synthesize(sc.left, sc.right, sc.s, view); }))
                        return;
                    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), mode, sc.numDisparities);
                    if (scn != "synth1080") // warm-up: guide data, buffers (1080p: the probe warmed the caches)
                        vs->synthesize(sc.left, sc.right, sc.s, view);
                    timedLoop(st, [&] { vs->synthesize(sc.left, sc.right, sc.s, view); },
                              (double)sc.left.total() * sc.numDisparities);
                    setStageCounters(st, vs->getLastStageTimes());
                }), scn);
            }
            const std::string nm = "Disparity/" + scn + "/" + a;
            applyTime(reg(nm, [nm, scn, a](benchmark::State& st) {
                const ScenePair& sc = scene(scn);
                if (!sceneOk(st, sc)) return;
                Mat d;
                if (setPeak(st, nm, [&] { DisparityEstimator::create(createCostAggregator(a), sc.numDisparities)->compute(sc.left, sc.right, d, 0.0); }))
                    return;
                Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(a), sc.numDisparities);
                if (scn != "synth1080")
                    est->compute(sc.left, sc.right, d, 0.0);
                timedLoop(st, [&] { est->compute(sc.left, sc.right, d, 0.0); }, (double)sc.left.total() * sc.numDisparities);
            }), scn);
        }

        // --- peers: OpenCV's matchers on the same pair, same run ---
        const std::string nmBM = "Peer/StereoBM/" + scn;
        applyTime(reg(nmBM, [nmBM, scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            Mat g0, g1, d;
            cvtColor(sc.left, g0, COLOR_BGR2GRAY);
            cvtColor(sc.right, g1, COLOR_BGR2GRAY);
            const int nd = peerDisparities(sc.numDisparities);
            if (setPeak(st, nmBM, [&] { StereoBM::create(nd, 15)->compute(g0, g1, d); }))
                return;
            Ptr<StereoBM> bm = StereoBM::create(nd, 15);
            bm->compute(g0, g1, d);
            timedLoop(st, [&] { bm->compute(g0, g1, d); }, (double)sc.left.total() * nd);
        }), scn);
        for (int mode : { (int)StereoSGBM::MODE_SGBM_3WAY, (int)StereoSGBM::MODE_SGBM })
        {
            const std::string m = mode == StereoSGBM::MODE_SGBM ? "SGBM" : "SGBM_3WAY";
            const std::string nm = "Peer/" + m + "/" + scn;
            applyTime(reg(nm, [nm, scn, mode](benchmark::State& st) {
                const ScenePair& sc = scene(scn);
                if (!sceneOk(st, sc)) return;
                const int nd = peerDisparities(sc.numDisparities), bs = 5, cn = 3;
                auto make = [&] { return StereoSGBM::create(0, nd, bs, 8 * cn * bs * bs, 32 * cn * bs * bs, 0, 0, 0, 0, 0, mode); };
                Mat d;
                if (setPeak(st, nm, [&] { make()->compute(sc.left, sc.right, d); }))
                    return;
                Ptr<StereoSGBM> sg = make();
                sg->compute(sc.left, sc.right, d);
                timedLoop(st, [&] { sg->compute(sc.left, sc.right, d); }, (double)sc.left.total() * nd);
            }), scn);
        }
    }

    // --- stages, one module at a time (Teddy and 1080p) ---
    for (const char* sn : { "teddy", "synth1080" })
    {
        const std::string scn = sn;
        applyTime(reg("Stage/cost/" + scn, [scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create(32);
            Mat cost;
            const int d = sc.numDisparities / 2 + 1; // odd: interpolated samples at s = 0.5
            timedLoop(st, [&] { tad->compute(sc.left, sc.right, d, sc.s, cost); }, (double)sc.left.total());
        }), scn);
        for (const String& an : getCostAggregatorNames()) // the module's registry
        {
            const std::string a = an;
            if (!aggregatesOnePlane(a))
                continue; // sgm: no per-plane aggregate(); it runs inside the front end (Disparity/*/sgm)
            applyTime(reg("Stage/aggregate/" + scn + "/" + a, [scn, a](benchmark::State& st) {
                const ScenePair& sc = scene(scn);
                if (!sceneOk(st, sc)) return;
                Mat cost, out;
                TruncatedAbsoluteDifference::create(32)->compute(sc.left, sc.right, sc.numDisparities / 2, 0.0, cost);
                Ptr<CostAggregator> agg = createCostAggregator(a);
                agg->setGuideImage(sc.left);
                agg->aggregate(cost, out);
                timedLoop(st, [&] { agg->aggregate(cost, out); }, (double)sc.left.total());
            }), scn);
            if (a == "bo" || a == "aw")
                applyTime(reg("Stage/guide/" + scn + "/" + a, [scn, a](benchmark::State& st) {
                    const ScenePair& sc = scene(scn);
                    if (!sceneOk(st, sc)) return;
                    Ptr<CostAggregator> agg = createCostAggregator(a);
                    timedLoop(st, [&] { agg->setGuideImage(sc.left); }, 0);
                }), scn);
        }
        applyTime(reg("Stage/wta/" + scn, [scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            Mat cost, best(sc.left.size(), CV_32F, Scalar(FLT_MAX)), disp(sc.left.size(), CV_32F, Scalar(0));
            TruncatedAbsoluteDifference::create(32)->compute(sc.left, sc.right, 3, 0.0, cost);
            timedLoop(st, [&] { selectWinnerTakesAll(cost, 1, best, disp); }, (double)sc.left.total());
        }), scn);
        applyTime(reg("Stage/median/" + scn, [scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            const Mat& d0 = sceneD0(sc);
            Mat out;
            timedLoop(st, [&] { refineDisparityMedian(d0, out); }, 0);
        }), scn);
        applyTime(reg("Stage/forward_warp/" + scn, [scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            timeWarp(st, sc, *ForwardWarper::create(), sceneD0(sc));
        }), scn);
        applyTime(reg("Stage/inverse_warp/" + scn, [scn](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            timeWarp(st, sc, *InverseWarper::create(), sceneDs(sc));
        }), scn);
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        {
            const std::string m = mode == FORWARD_WARPING ? "forward" : "inverse";
            applyTime(reg("Stage/hole_handling/" + scn + "/" + m, [scn, mode](benchmark::State& st) {
                const ScenePair& sc = scene(scn);
                if (!sceneOk(st, sc)) return;
                Mat view0, holes, vd0;
                if (mode == FORWARD_WARPING)
                    ForwardWarper::create()->warp(sc.left, sc.right, sceneD0(sc), sc.s, view0, holes, vd0);
                else
                    InverseWarper::create()->warp(sc.left, sc.right, sceneDs(sc), sc.s, view0, holes, vd0);
                timeHoleHandling(st, sc, view0, vd0, holes);
                st.counters["hole_fraction"] = (double)countNonZero(holes) / holes.total();
            }), scn);
        }
    }
}

} // namespace stereoview_perf
