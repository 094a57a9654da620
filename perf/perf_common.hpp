// Helpers shared by the benchmark bodies of opencv_perf_stereoview, for both frameworks
// (PerfRun, PerfCase and STEREOVIEW_PERF: perf_precomp.hpp).
#ifndef STEREOVIEW_PERF_COMMON_HPP
#define STEREOVIEW_PERF_COMMON_HPP

#include "perf_precomp.hpp"
#include <opencv2/stereoview.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace stereoview_perf {

//! The one case of a benchmark that varies only with the scene.
inline std::vector<PerfCase> sceneCase(const char* scn) { return std::vector<PerfCase>(1, PerfCase(scn)); }

//! The last call's per-stage times (ms) as counters t_cost, t_aggregation, ..., t_holes.
inline void stageCounters(PerfRun& run, const cv::stereoview::StageTimes& t)
{
    run.counter("t_cost", t.cost);
    run.counter("t_aggregation", t.aggregation);
    run.counter("t_selection", t.selection);
    run.counter("t_refinement", t.refinement);
    run.counter("t_warping", t.warping);
    run.counter("t_holes", t.holeHandling);
}

//! The fraction of set pixels of a hole mask, as the counter hole_fraction.
inline void holeFractionCounter(PerfRun& run, const cv::Mat& holes)
{
    run.counter("hole_fraction", holes.empty() ? 0.0 : (double)cv::countNonZero(holes) / holes.total());
}

/** Times HoleHandler::handle() on a warped view: the handler works in place, so its inputs are
restored from view0 / viewDisparity0 before every sample, outside the timing. */
inline void timeHoleHandling(PerfRun& run, const ScenePair& sc, const cv::Mat& view0,
                             const cv::Mat& viewDisparity0, const cv::Mat& holes)
{
    cv::Ptr<cv::stereoview::HoleHandler> hh = cv::stereoview::HoleHandler::create();
    cv::Mat view, vd;
    run.loop([&] { hh->handle(sc.left, sc.right, sc.s, view, holes, vd); }, 0, [&] {
        view0.copyTo(view);
        viewDisparity0.copyTo(vd);
    });
}

/** False for an aggregator without a per-plane aggregate() (a volume aggregator such as sgm,
which runs inside the front end only): the Stage/aggregate benchmarks leave it out. */
inline bool aggregatesOnePlane(const std::string& name)
{
    useCpuOpenCLDeviceByDefault(); // case lists are made at load time: aggregate() may initialise OpenCL
    cv::Ptr<cv::stereoview::CostAggregator> a = cv::stereoview::createCostAggregator(name);
    const cv::Mat guide(8, 8, CV_8UC1, cv::Scalar(0)), cost(8, 8, CV_32FC1, cv::Scalar(0));
    cv::Mat out;
    a->setWindowSize(1);
    a->setGuideImage(guide);
    try
    {
        a->aggregate(cost, out);
    }
    catch (const cv::Exception& e)
    {
        if (e.code == cv::Error::StsNotImplemented)
            return false;
        throw;
    }
    return true;
}

//! The aggregators of the module's registry (getCostAggregatorNames()) as std::strings.
inline std::vector<std::string> aggregatorNames()
{
    std::vector<std::string> names;
    for (const cv::String& a : cv::stereoview::getCostAggregatorNames())
        names.push_back(a);
    return names;
}

//! The mode in benchmark names: forward (the paper's splat), inverse, disparity_first.
inline std::string modeName(int mode)
{
    return mode == cv::stereoview::FORWARD_WARPING ? "forward" : mode == cv::stereoview::INVERSE_WARPING ? "inverse" : "disparity_first";
}
inline int modeOf(const std::string& name)
{
    return name == "forward" ? cv::stereoview::FORWARD_WARPING
         : name == "inverse" ? cv::stereoview::INVERSE_WARPING : cv::stereoview::DISPARITY_FIRST_WARPING;
}

} // namespace stereoview_perf
#endif
