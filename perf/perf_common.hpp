// Google Benchmark helpers of the standalone opencv_perf_stereoview: timing, counters, peak
// memory (perf_main.cpp). Scenes and the framework-neutral registration: perf_precomp.hpp.
#ifndef STEREOVIEW_PERF_COMMON_HPP
#define STEREOVIEW_PERF_COMMON_HPP

#include "perf_precomp.hpp"
#include <benchmark/benchmark.h>
#include <opencv2/stereoview.hpp>
#include <opencv2/core.hpp>

#include <chrono>
#include <functional>
#include <string>

namespace stereoview_perf {

/** Extra resident memory one call needs, in MiB: VmHWM is reset to the current RSS by writing
"5" to /proc/self/clear_refs, then fn() runs, then (VmHWM - VmRSS before) is returned.
-1 when /proc does not allow it. Covers every thread of the process (they share the mm). */
double peakExtraMiB(const std::function<void()>& fn);

/** Runs the benchmark loop timing only `fn` (steady clock) and sets the counters:
ms (wall time per call), fps, and Mevals_per_s = evals * fps / 1e6 when evals > 0
(evals: disparity evaluations per call, W*H*S per estimated disparity map). */
void timedLoop(benchmark::State& state, const std::function<void()>& fn, double evals);

//! Registers a benchmark with the module's common settings (real time, milliseconds).
benchmark::internal::Benchmark* reg(const std::string& name, std::function<void(benchmark::State&)> fn);

/** Sets the peak-memory counter (MiB): the benchmark `name` is re-run in a child process
(`/proc/self/exe --benchmark_filter=^name$ --stereoview_probe=FILE`), where `fn` is the first
stereoview call of the process: the module keeps per-thread buffers between calls, which a
probe in this process would not see. Returns true in the child (the caller must return). */
bool setPeak(benchmark::State& state, const std::string& name, const std::function<void()>& fn);

//! Skips with a message when the scene could not be loaded.
inline bool sceneOk(benchmark::State& state, const ScenePair& sc)
{
    if (!sc.ok)
    {
        state.SkipWithError(("scene " + sc.name + ": " + sc.error).c_str());
        return false;
    }
    return true;
}

//! The last call's per-stage times (ms) as counters t_cost, t_aggregation, ..., t_holes.
inline void setStageCounters(benchmark::State& state, const cv::stereoview::StageTimes& t)
{
    state.counters["t_cost"] = t.cost;
    state.counters["t_aggregation"] = t.aggregation;
    state.counters["t_selection"] = t.selection;
    state.counters["t_refinement"] = t.refinement;
    state.counters["t_warping"] = t.warping;
    state.counters["t_holes"] = t.holeHandling;
}

//! Minimum time per scene (STEREOVIEW_PERF_TIME_SCALE scales it); perf_main.cpp.
void applyTime(benchmark::internal::Benchmark* b, const std::string& sceneName);

// Synthesize, Disparity, Peer: perf_pipeline.cpp (STEREOVIEW_PERF, both frameworks).
void registerStages();   // perf_stages.cpp: Stage/*
void registerGrowth();   // perf_growth.cpp: Growth/*
void registerDisparityFirst(); // perf_disparity_first.cpp: DisparityFirst/*

/** Times HoleHandler::handle() on a warped view: the handler works in place, so its inputs are
restored from view0 / viewDisparity0 outside the timed call. Sets the ms and fps counters. */
inline void timeHoleHandling(benchmark::State& st, const ScenePair& sc, const cv::Mat& view0,
                             const cv::Mat& viewDisparity0, const cv::Mat& holes)
{
    cv::Ptr<cv::stereoview::HoleHandler> hh = cv::stereoview::HoleHandler::create();
    cv::Mat view, vd;
    double total = 0;
    int64_t n = 0;
    for (auto _ : st)
    {
        st.PauseTiming();
        view0.copyTo(view);
        viewDisparity0.copyTo(vd);
        st.ResumeTiming();
        const auto t0 = std::chrono::steady_clock::now();
        hh->handle(sc.left, sc.right, sc.s, view, holes, vd);
        total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        n++;
    }
    if (n)
    {
        st.counters["ms"] = total / n * 1e3;
        st.counters["fps"] = n / total;
    }
}

/** False for an aggregator without a per-plane aggregate() (a volume aggregator such as sgm,
which runs inside the front end only): the Stage/aggregate benchmarks leave it out. */
inline bool aggregatesOnePlane(const std::string& name)
{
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

} // namespace stereoview_perf
#endif
