// DisparityFirstWarper and the DISPARITY_FIRST_WARPING mode on Teddy: the cost of one more
// view (warp + holes, D0 and D1 given) and of many views per frame (front ends included).
#include "perf_common.hpp"

#include <chrono>

namespace stereoview_perf {
using namespace cv;
using namespace cv::stereoview;

namespace {

//! D0 (s = 0) and D1 (s = 1) of the truncated windows (the synthesizer's default), cached.
void sceneD0D1(const ScenePair& sc, Mat& d0, Mat& d1)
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

} // namespace

void registerDisparityFirst()
{
    const std::string scn = "teddy";
    // One more view: DisparityFirstWarper::warp (D0 and D1, or D0 alone) + HoleHandler::handle.
    for (int withD1 = 0; withD1 < 2; withD1++)
        reg(std::string("DisparityFirst/view/") + scn + (withD1 ? "/D0_D1" : "/D0"), [scn, withD1](benchmark::State& st) {
            const ScenePair& sc = scene(scn);
            if (!sceneOk(st, sc)) return;
            Mat d0, d1;
            sceneD0D1(sc, d0, d1);
            Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
            Ptr<HoleHandler> hh = HoleHandler::create();
            Mat view, holes, vd;
            double tWarp = 0, tHoles = 0;
            int64_t n = 0;
            timedLoop(st, [&] {
                const auto t0 = std::chrono::steady_clock::now();
                w->warp(sc.left, sc.right, d0, withD1 ? d1 : Mat(), sc.s, view, holes, vd);
                const auto t1 = std::chrono::steady_clock::now();
                hh->handle(sc.left, sc.right, sc.s, view, holes, vd);
                tWarp += std::chrono::duration<double>(t1 - t0).count();
                tHoles += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
                n++;
            }, 0);
            if (n)
            {
                st.counters["t_warping"] = tWarp / n * 1e3;
                st.counters["t_holes"] = tHoles / n * 1e3;
            }
            st.counters["hole_fraction"] = (double)countNonZero(holes) / holes.total();
        })->MinTime(0.4);
    // Many views per frame: synthesizeViews with N evenly spaced views, front ends included.
    for (const char* an : { "sq", "tr" })
        for (int mode : { DISPARITY_FIRST_WARPING, FORWARD_WARPING })
            for (int nViews : { 1, 8 })
            {
                const std::string a = an;
                const std::string m = mode == DISPARITY_FIRST_WARPING ? "forward" : "splat";
                reg("DisparityFirst/views/" + scn + "/" + a + "/" + m + "/" + std::to_string(nViews),
                    [scn, a, mode, nViews](benchmark::State& st) {
                        const ScenePair& sc = scene(scn);
                        if (!sceneOk(st, sc)) return;
                        std::vector<double> pos(nViews, 0.5);
                        for (int i = 0; i < nViews && nViews > 1; i++)
                            pos[i] = (double)i / (nViews - 1);
                        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), mode, sc.numDisparities);
                        std::vector<Mat> views;
                        timedLoop(st, [&] { vs->synthesizeViews(sc.left, sc.right, pos, views); }, 0);
                        setStageCounters(st, vs->getLastStageTimes());
                    })->MinTime(0.4);
            }
}

} // namespace stereoview_perf
