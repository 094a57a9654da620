// OpenCL (UMat) counterparts of the Synthesize / Disparity / Stage benchmarks on Teddy
// (450x375, S = 60): the same names with "/ocl" appended, run in the same binary so that the
// CPU and device numbers come from one run. Every timed call ends with cv::ocl::finish();
// the counter "launches" is the number of kernels one call enqueues (0 = the device path did
// not run: the benchmark reports an error instead of a CPU time under an /ocl name).
#include "perf_common.hpp"

#include <opencv2/core/ocl.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cfloat>
#include <cstdlib>

namespace cv {
namespace stereoview {
namespace detail {
// From src/ocl_runtime.hpp, src/warping.hpp, src/hole_handling.hpp (internal; the perf target does not see src/). The warpers' and the
// hole handler's public entry points reach these through their CV_OCL_RUN hooks.
int64 oclKernelLaunches();
bool ocl_forwardWarp(InputArray left, InputArray right, InputArray disparity, double s, int source,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);
bool ocl_inverseWarp(InputArray left, InputArray right, InputArray disparity, double s, double colorThreshold,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);
bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray view, InputArray holeMask,
                     InputOutputArray viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth);
}}} // namespace cv::stereoview::detail

namespace stereoview_perf {
namespace {
using namespace cv;
using namespace cv::stereoview;

namespace svd = cv::stereoview::detail;


//! OpenCV ignores PoCL (a CPU device) unless asked; set before OpenCV initialises OpenCL.
bool oclReady(benchmark::State& st)
{
    if (!ocl::useOpenCL())
    {
        st.SkipWithError("OpenCL is not in use (no device; PoCL needs OPENCV_OPENCL_DEVICE=:CPU:)");
        return false;
    }
    return true;
}

//! Timed loop of a device call: fn() then ocl::finish(); counts the kernels of one call.
void oclLoop(benchmark::State& st, const std::function<void()>& fn, double evals)
{
    fn(); // warm-up: program builds (cached afterwards), buffers
    ocl::finish();
    const int64 before = svd::oclKernelLaunches();
    fn();
    ocl::finish();
    const int64 perCall = svd::oclKernelLaunches() - before;
    if (perCall == 0)
    {
        st.SkipWithError("no OpenCL kernel ran: the call took the CPU path");
        return;
    }
    timedLoop(st, [&] { fn(); ocl::finish(); }, evals);
    st.counters["launches"] = (double)perCall;
}

void minTime(benchmark::internal::Benchmark* b)
{
    const char* env = std::getenv("STEREOVIEW_PERF_TIME_SCALE");
    b->MinTime(0.4 * (env && *env ? std::atof(env) : 1.0));
}

struct DeviceScene
{
    UMat left, right, d0, ds;
    const ScenePair* sc = nullptr;
};
const DeviceScene& deviceScene(const std::string& name)
{
    static std::map<std::string, DeviceScene> cache;
    DeviceScene& d = cache[name];
    if (!d.sc)
    {
        d.sc = &scene(name);
        if (d.sc->ok)
        {
            d.sc->left.copyTo(d.left);
            d.sc->right.copyTo(d.right);
            Mat m0, ms;
            DisparityEstimator::create(SquareWindowAggregator::create(), d.sc->numDisparities)->compute(d.sc->left, d.sc->right, m0, 0.0);
            DisparityEstimator::create(SquareWindowAggregator::create(), d.sc->numDisparities)->compute(d.sc->left, d.sc->right, ms, d.sc->s);
            m0.copyTo(d.d0);
            ms.copyTo(d.ds);
        }
    }
    return d;
}

//! CPU time of the whole process (all threads, PoCL's workers included), ms.
double processCpuMs()
{
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

//! The mode in benchmark names: forward (the paper's splat), inverse, disparity_first.
static std::string modeName(int mode)
{
    return mode == FORWARD_WARPING ? "forward" : mode == INVERSE_WARPING ? "inverse" : "disparity_first";
}

/* Compare/teddy/<aggregator>/<mode>/ocl_vs_cpu: the CPU path (Mat) and the device path (UMat)
   alternately in one loop, so both see the same machine load; counters: the best wall time
   and the best process CPU time of each path, and their ratios (device / CPU). */
void registerComparison(const std::string& scn)
{
    for (const String& an : getCostAggregatorNames())
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING, DISPARITY_FIRST_WARPING })
        {
            const std::string a = an, m = modeName(mode);
            reg("Compare/" + scn + "/" + a + "/" + m + "/ocl_vs_cpu", [scn, a, mode](benchmark::State& st) {
                const DeviceScene& ds = deviceScene(scn);
                if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
                Ptr<ViewSynthesizer> cpu = ViewSynthesizer::create(createCostAggregator(a), mode, ds.sc->numDisparities);
                Ptr<ViewSynthesizer> dev = ViewSynthesizer::create(createCostAggregator(a), mode, ds.sc->numDisparities);
                Mat view;
                UMat uview;
                cpu->synthesize(ds.sc->left, ds.sc->right, ds.sc->s, view);
                dev->synthesize(ds.left, ds.right, ds.sc->s, uview);
                ocl::finish();
                double wc = DBL_MAX, wo = DBL_MAX, pc = DBL_MAX, po = DBL_MAX;
                for (auto _ : st)
                {
                    double p0 = processCpuMs();
                    int64 t0 = getTickCount();
                    cpu->synthesize(ds.sc->left, ds.sc->right, ds.sc->s, view);
                    wc = std::min(wc, (getTickCount() - t0) * 1000.0 / getTickFrequency());
                    pc = std::min(pc, processCpuMs() - p0);
                    p0 = processCpuMs();
                    t0 = getTickCount();
                    dev->synthesize(ds.left, ds.right, ds.sc->s, uview);
                    ocl::finish();
                    wo = std::min(wo, (getTickCount() - t0) * 1000.0 / getTickFrequency());
                    po = std::min(po, processCpuMs() - p0);
                }
                st.counters["cpu_ms"] = wc;
                st.counters["ocl_ms"] = wo;
                st.counters["ratio"] = wo / wc;
                st.counters["cpu_proc_ms"] = pc;
                st.counters["ocl_proc_ms"] = po;
                st.counters["proc_ratio"] = po / pc;
            })->Iterations(a == "aw" ? 2 : 5);
        }
}

void registerOpenCL()
{
    const std::string scn = "teddy";
    registerComparison(scn);
    for (const String& an : getCostAggregatorNames())
    {
        const std::string a = an;
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING, DISPARITY_FIRST_WARPING })
        {
            const std::string m = modeName(mode);
            minTime(reg("Synthesize/" + scn + "/" + a + "/" + m + "/ocl", [scn, a, mode](benchmark::State& st) {
                const DeviceScene& ds = deviceScene(scn);
                if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
                Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), mode, ds.sc->numDisparities);
                UMat view;
                oclLoop(st, [&] { vs->synthesize(ds.left, ds.right, ds.sc->s, view); },
                        (double)ds.sc->left.total() * ds.sc->numDisparities);
                setStageCounters(st, vs->getLastStageTimes());
            }));
        }
        minTime(reg("Disparity/" + scn + "/" + a + "/ocl", [scn, a](benchmark::State& st) {
            const DeviceScene& ds = deviceScene(scn);
            if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
            Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(a), ds.sc->numDisparities);
            UMat d;
            oclLoop(st, [&] { est->compute(ds.left, ds.right, d, 0.0); }, (double)ds.sc->left.total() * ds.sc->numDisparities);
        }));
        if (!aggregatesOnePlane(a))
            continue; // sgm: no per-plane aggregate()
        minTime(reg("Stage/aggregate/" + scn + "/" + a + "/ocl", [scn, a](benchmark::State& st) {
            const DeviceScene& ds = deviceScene(scn);
            if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
            UMat cost, out;
            TruncatedAbsoluteDifference::create(32)->compute(ds.left, ds.right, ds.sc->numDisparities / 2, 0.0, cost);
            Ptr<CostAggregator> agg = createCostAggregator(a);
            agg->setGuideImage(ds.sc->left);
            oclLoop(st, [&] { agg->aggregate(cost, out); }, (double)ds.sc->left.total());
        }));
    }
    minTime(reg("Stage/cost/" + scn + "/ocl", [scn](benchmark::State& st) {
        const DeviceScene& ds = deviceScene(scn);
        if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
        Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create(32);
        UMat cost;
        const int d = ds.sc->numDisparities / 2 + 1; // odd: interpolated samples at s = 0.5
        oclLoop(st, [&] { tad->compute(ds.left, ds.right, d, ds.sc->s, cost); }, (double)ds.sc->left.total());
    }));
    minTime(reg("Stage/wta/" + scn + "/ocl", [scn](benchmark::State& st) {
        const DeviceScene& ds = deviceScene(scn);
        if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
        UMat cost, best(ds.left.size(), CV_32F, Scalar(FLT_MAX)), disp(ds.left.size(), CV_32F, Scalar(0));
        TruncatedAbsoluteDifference::create(32)->compute(ds.left, ds.right, 3, 0.0, cost);
        oclLoop(st, [&] { selectWinnerTakesAll(cost, 1, best, disp); }, (double)ds.sc->left.total());
    }));
    minTime(reg("Stage/median/" + scn + "/ocl", [scn](benchmark::State& st) {
        const DeviceScene& ds = deviceScene(scn);
        if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
        UMat out;
        oclLoop(st, [&] { refineDisparityMedian(ds.d0, out); }, 0);
    }));
    minTime(reg("Stage/forward_warp/" + scn + "/ocl", [scn](benchmark::State& st) {
        const DeviceScene& ds = deviceScene(scn);
        if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
        UMat view, holes, vd;
        oclLoop(st, [&] { svd::ocl_forwardWarp(ds.left, ds.right, ds.d0, ds.sc->s, ForwardWarper::FROM_LEFT, view, holes, vd); }, 0);
    }));
    minTime(reg("Stage/inverse_warp/" + scn + "/ocl", [scn](benchmark::State& st) {
        const DeviceScene& ds = deviceScene(scn);
        if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
        UMat view, holes, vd;
        oclLoop(st, [&] { svd::ocl_inverseWarp(ds.left, ds.right, ds.ds, ds.sc->s, 20.0, view, holes, vd); }, 0);
    }));
    for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
    {
        const std::string m = mode == FORWARD_WARPING ? "forward" : "inverse";
        minTime(reg("Stage/hole_handling/" + scn + "/" + m + "/ocl", [scn, mode](benchmark::State& st) {
            const DeviceScene& ds = deviceScene(scn);
            if (!sceneOk(st, *ds.sc) || !oclReady(st)) return;
            UMat view0, holes, vd0, view, vd;
            if (mode == FORWARD_WARPING)
                svd::ocl_forwardWarp(ds.left, ds.right, ds.d0, ds.sc->s, ForwardWarper::FROM_LEFT, view0, holes, vd0);
            else
                svd::ocl_inverseWarp(ds.left, ds.right, ds.ds, ds.sc->s, 20.0, view0, holes, vd0);
            // In place: the inputs are restored by a device copy inside the timed call (small
            // next to the fill; the CPU benchmark restores outside its timing).
            oclLoop(st, [&] {
                view0.copyTo(view);
                vd0.copyTo(vd);
                svd::ocl_handleHoles(ds.left, ds.right, ds.sc->s, view, holes, vd, -1, 2.0, nullptr);
            }, 0);
        }));
    }
}

// Registered at load time (perf_main.cpp's main() needs no change): the environment for
// PoCL first, before OpenCV initialises OpenCL.
const int kRegistered = [] {
    setenv("OPENCV_OPENCL_DEVICE", ":CPU:", 0);
    registerOpenCL();
    return 0;
}();

} // namespace
} // namespace stereoview_perf
