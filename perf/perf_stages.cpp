// Stage/* benchmarks (one module at a time, Teddy and 1080p), Google Benchmark only for now:
// the in-tree perf binary runs perf_pipeline.cpp's benchmarks (see perf_precomp.hpp).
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

//! Times one warper on the scene's disparity map, with the hole fraction as a counter.
static void timeWarp(benchmark::State& st, const ScenePair& sc, const Warper& w, const Mat& disparity)
{
    Mat view, holes, vd;
    timedLoop(st, [&] { w.warp(sc.left, sc.right, disparity, sc.s, view, holes, vd); }, 0);
    st.counters["hole_fraction"] = (double)countNonZero(holes) / holes.total();
}

void registerStages()
{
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
