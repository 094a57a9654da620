// Growth experiments: time per W*H*S, window size, memory vs S, many views, holes, threads.
#include "perf_common.hpp"

#include <opencv2/imgproc.hpp>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

void applyTime(benchmark::internal::Benchmark* b, const std::string& sceneName); // perf_pipeline.cpp

void registerGrowth()
{
    // 1. Front-end time per disparity evaluation from Teddy size to 1080p (synthetic scenes,
    //    so that only W, H and S change).
    for (const char* an : { "sq", "tr" })
        for (const char* sn : { "synth450x375x60", "synth900x750x120", "synth1280x720x96", "synth1920x1080x128" })
        {
            const std::string a = an, scn = sn;
            auto* b = reg("Growth/WHS/" + a + "/" + scn, [a, scn](benchmark::State& st) {
                const ScenePair& sc = scene(scn);
                if (!sceneOk(st, sc)) return;
                Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(a), sc.numDisparities);
                Mat d;
                est->compute(sc.left, sc.right, d, 0.0);
                const double evals = (double)sc.left.total() * sc.numDisparities;
                timedLoop(st, [&] { est->compute(sc.left, sc.right, d, 0.0); }, evals);
                st.counters["evals"] = evals;
                st.counters["ns_per_eval"] = st.counters["ms"].value * 1e6 / evals;
            });
            if (scn == "synth450x375x60") b->MinTime(0.3); else b->Iterations(scn == "synth900x750x120" ? 4 : 2);
        }

    // 2. Window size: sq, sh, tr should be O(1) per pixel; aw is separable, O(r).
    for (const char* an : { "sq", "sh", "tr", "aw" })
        for (int w : { 5, 9, 17, 33 })
        {
            const std::string a = an;
            applyTime(reg("Growth/Window/" + a + "/" + std::to_string(w), [a, w](benchmark::State& st) {
                const ScenePair& sc = scene("teddy");
                if (!sceneOk(st, sc)) return;
                Ptr<CostAggregator> agg = createCostAggregator(a);
                agg->setWindowSize(w);
                Ptr<DisparityEstimator> est = DisparityEstimator::create(agg, sc.numDisparities);
                Mat d;
                est->compute(sc.left, sc.right, d, 0.0);
                timedLoop(st, [&] { est->compute(sc.left, sc.right, d, 0.0); }, (double)sc.left.total() * sc.numDisparities);
                st.counters["window"] = w;
            }), "teddy");
        }

    // 3. Peak memory at 1080p for S = 32 vs 256: must not grow with S (no cost volume).
    for (const char* an : { "sq", "tr" })
        for (int S : { 32, 256 })
        {
            const std::string a = an;
            const std::string nm = "Growth/Memory/" + a + "/S" + std::to_string(S);
            reg(nm, [nm, a, S](benchmark::State& st) {
                const ScenePair& sc = scene("synth1080");
                if (!sceneOk(st, sc)) return;
                Mat d;
                if (setPeak(st, nm, [&] { DisparityEstimator::create(createCostAggregator(a), S)->compute(sc.left, sc.right, d, 0.0); }))
                    return;
                Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(a), S);
                timedLoop(st, [&] { est->compute(sc.left, sc.right, d, 0.0); }, (double)sc.left.total() * S);
                st.counters["S"] = S;
            })->Iterations(1);
        }

    // 4. Many views: forward estimates D0 once for all views, inverse estimates Ds per view.
    for (const char* an : { "sq", "tr" })
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            for (int n : { 1, 8 })
            {
                const std::string a = an, m = mode == FORWARD_WARPING ? "forward" : "inverse";
                applyTime(reg("Growth/Views/" + a + "/" + m + "/" + std::to_string(n), [a, mode, n](benchmark::State& st) {
                    const ScenePair& sc = scene("teddy");
                    if (!sceneOk(st, sc)) return;
                    std::vector<double> pos;
                    if (n == 1)
                        pos.push_back(0.5);
                    else
                        for (int k = 1; k <= n; k++)
                            pos.push_back(k / (double)(n + 1));
                    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), mode, sc.numDisparities);
                    std::vector<Mat> views;
                    vs->synthesizeViews(sc.left, sc.right, pos, views);
                    timedLoop(st, [&] { vs->synthesizeViews(sc.left, sc.right, pos, views); }, 0);
                    st.counters["views"] = n;
                    st.counters["ms_per_view"] = st.counters["ms"].value / n;
                }), "teddy");
            }

    // 5. Hole handling time vs number of holes (random runs of 1..8 pixels on the inverse view).
    for (double pct : { 0.5, 2.0, 8.0, 32.0 })
    {
        char name[64];
        std::snprintf(name, sizeof(name), "Growth/Holes/teddy/%g", pct);
        applyTime(reg(name, [pct](benchmark::State& st) {
            const ScenePair& sc = scene("teddy");
            if (!sceneOk(st, sc)) return;
            Mat ds, view0, holes0, vd0;
            DisparityEstimator::create(createCostAggregator("sq"), sc.numDisparities)->compute(sc.left, sc.right, ds, sc.s);
            InverseWarper::create()->warp(sc.left, sc.right, ds, sc.s, view0, holes0, vd0);
            Mat holes(sc.left.size(), CV_8U, Scalar(0));
            RNG rng(7);
            const double target = pct / 100.0 * holes.total();
            while (countNonZero(holes) < target)
            {
                const int y = rng.uniform(0, holes.rows), x = rng.uniform(0, holes.cols), len = rng.uniform(1, 9);
                holes(Rect(x, y, std::min(len, holes.cols - x), 1)).setTo(255);
            }
            vd0.setTo(INVALID_DISPARITY, holes);
            timeHoleHandling(st, sc, view0, vd0, holes);
            st.counters["holes"] = countNonZero(holes);
            st.counters["hole_fraction"] = (double)countNonZero(holes) / holes.total();
        }), "teddy");
    }

    // 6. Threads: 1 vs 2 (cv::setNumThreads).
    for (const char* an : { "sq", "tr", "aw" })
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            for (int t : { 1, 2 })
            {
                const std::string a = an, m = mode == FORWARD_WARPING ? "forward" : "inverse";
                applyTime(reg("Growth/Threads/" + a + "/" + m + "/" + std::to_string(t), [a, mode, t](benchmark::State& st) {
                    const ScenePair& sc = scene("teddy");
                    if (!sceneOk(st, sc)) return;
                    const int before = getNumThreads();
                    setNumThreads(t);
                    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), mode, sc.numDisparities);
                    Mat view;
                    vs->synthesize(sc.left, sc.right, sc.s, view);
                    timedLoop(st, [&] { vs->synthesize(sc.left, sc.right, sc.s, view); }, (double)sc.left.total() * sc.numDisparities);
                    st.counters["threads"] = t;
                    setNumThreads(before);
                }), "teddy");
            }
}

} // namespace stereoview_perf
