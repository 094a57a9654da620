// OpenCL (UMat) counterparts of the Synthesize / Disparity / Stage benchmarks on Teddy
// (450x375, S = 60), for both frameworks (STEREOVIEW_PERF, perf_precomp.hpp): the same names
// with "/ocl" appended, run in the same binary so that the CPU and device numbers come from
// one run; and Compare/teddy/<aggregator>/<mode>/ocl_vs_cpu, both paths alternately. Every
// timed call ends with cv::ocl::finish(); the counter "launches" is the number of kernels one
// call enqueues (0 = the device path did not run: the benchmark is skipped with that reason
// instead of reporting a CPU time under an /ocl name).
#include "perf_common.hpp"

#include <opencv2/core/ocl.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cfloat>
#include <cstdlib>
#include <map>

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
                     InputOutputArray viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth,
                     int fillMethod, bool boundarySmoothing);
}}} // namespace cv::stereoview::detail

namespace stereoview_perf {
namespace {
using namespace cv;
using namespace cv::stereoview;

namespace svd = cv::stereoview::detail;

//! At load time, before anything can initialise OpenCL (perf_scenes.cpp).
const bool kDeviceEnv = (useCpuOpenCLDeviceByDefault(), true);

bool oclReady(PerfRun& run)
{
    if (!ocl::useOpenCL())
    {
        run.skip("OpenCL is not in use (no device; PoCL needs OPENCV_OPENCL_DEVICE=:CPU:)");
        return false;
    }
    return true;
}

//! Timed loop of a device call: fn() then ocl::finish(); counts the kernels of one call.
void oclLoop(PerfRun& run, const std::function<void()>& fn, double evals)
{
    fn(); // warm-up: program builds (cached afterwards), buffers
    ocl::finish();
    const int64 before = svd::oclKernelLaunches();
    fn();
    ocl::finish();
    const int64 perCall = svd::oclKernelLaunches() - before;
    if (perCall == 0)
    {
        run.skip("no OpenCL kernel ran: the call took the CPU path");
        return;
    }
    run.loop([&] { fn(); ocl::finish(); }, evals);
    run.counter("launches", (double)perCall);
}

struct DeviceScene
{
    UMat left, right, d0, ds;
    const ScenePair* sc = nullptr;
};
//! The scene on the device with D0 and Ds of the square window; null after run.skip().
const DeviceScene* deviceScene(PerfRun& run, const PerfCase& c)
{
    static std::map<std::string, DeviceScene> cache;
    DeviceScene& d = cache[c.scene];
    if (!d.sc)
    {
        d.sc = &scene(c.scene);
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
    if (!sceneOrSkip(run, c) || !oclReady(run))
        return nullptr;
    return &d;
}

//! CPU time of the whole process (all threads, PoCL's workers included), ms.
double processCpuMs()
{
    rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

const char* const kModes[] = { "forward", "inverse", "disparity_first" };

//! teddy x every aggregator [x the three modes], named <...>/<tail>.
std::vector<PerfCase> oclCases(bool withModes, const char* tail, bool onePlaneOnly = false)
{
    std::vector<PerfCase> cases;
    for (const std::string& a : aggregatorNames())
    {
        if (onePlaneOnly && !aggregatesOnePlane(a))
            continue; // sgm: no per-plane aggregate()
        for (int k = 0; k < (withModes ? 3 : 1); k++)
        {
            PerfCase c("teddy", a, withModes ? kModes[k] : "");
            c.named(c.path() + "/" + tail);
            if (std::string(tail) == "ocl_vs_cpu")
                c.withIterations(a == "aw" ? 2 : 5);
            else
                c.withMinTime(0.4);
            cases.push_back(c);
        }
    }
    return cases;
}
std::vector<PerfCase> oclSceneCase(const char* mode = "")
{
    PerfCase c("teddy", "", mode);
    c.named(c.path() + "/ocl").withMinTime(0.4);
    return std::vector<PerfCase>(1, c);
}
std::vector<PerfCase> oclModeCases()
{
    std::vector<PerfCase> cases = oclSceneCase("forward"), inv = oclSceneCase("inverse");
    cases.push_back(inv[0]);
    return cases;
}

} // namespace

/* Compare/teddy/<aggregator>/<mode>/ocl_vs_cpu: the CPU path (Mat) and the device path (UMat)
   alternately in one timed call, so both see the same machine load; counters: the best wall
   time and the best process CPU time of each path, and their ratios (device / CPU). The time
   of the benchmark itself is that of the pair. */
static void compareBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    const int mode = modeOf(c.mode);
    Ptr<ViewSynthesizer> cpu = ViewSynthesizer::create(createCostAggregator(c.aggregator), mode, ds->sc->numDisparities);
    Ptr<ViewSynthesizer> dev = ViewSynthesizer::create(createCostAggregator(c.aggregator), mode, ds->sc->numDisparities);
    Mat view;
    UMat uview;
    cpu->synthesize(ds->sc->left, ds->sc->right, ds->sc->s, view);
    dev->synthesize(ds->left, ds->right, ds->sc->s, uview);
    ocl::finish();
    double wc = DBL_MAX, wo = DBL_MAX, pc = DBL_MAX, po = DBL_MAX;
    run.loop([&] {
        double p0 = processCpuMs();
        int64 t0 = getTickCount();
        cpu->synthesize(ds->sc->left, ds->sc->right, ds->sc->s, view);
        wc = std::min(wc, (getTickCount() - t0) * 1000.0 / getTickFrequency());
        pc = std::min(pc, processCpuMs() - p0);
        p0 = processCpuMs();
        t0 = getTickCount();
        dev->synthesize(ds->left, ds->right, ds->sc->s, uview);
        ocl::finish();
        wo = std::min(wo, (getTickCount() - t0) * 1000.0 / getTickFrequency());
        po = std::min(po, processCpuMs() - p0);
    }, 0);
    run.counter("cpu_ms", wc);
    run.counter("ocl_ms", wo);
    run.counter("ratio", wo / wc);
    run.counter("cpu_proc_ms", pc);
    run.counter("ocl_proc_ms", po);
    run.counter("proc_ratio", po / pc);
}
STEREOVIEW_PERF(OCL_Compare, teddy, "Compare", oclCases(true, "ocl_vs_cpu"), compareBody)

static void synthesizeBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(c.aggregator), modeOf(c.mode), ds->sc->numDisparities);
    UMat view;
    oclLoop(run, [&] { vs->synthesize(ds->left, ds->right, ds->sc->s, view); }, (double)ds->sc->left.total() * ds->sc->numDisparities);
    stageCounters(run, vs->getLastStageTimes());
}
STEREOVIEW_PERF(OCL_Synthesize, teddy, "Synthesize", oclCases(true, "ocl"), synthesizeBody)

static void disparityBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(c.aggregator), ds->sc->numDisparities);
    UMat d;
    oclLoop(run, [&] { est->compute(ds->left, ds->right, d, 0.0); }, (double)ds->sc->left.total() * ds->sc->numDisparities);
}
STEREOVIEW_PERF(OCL_Disparity, teddy, "Disparity", oclCases(false, "ocl"), disparityBody)

static void aggregateBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat cost, out;
    TruncatedAbsoluteDifference::create(32)->compute(ds->left, ds->right, ds->sc->numDisparities / 2, 0.0, cost);
    Ptr<CostAggregator> agg = createCostAggregator(c.aggregator);
    agg->setGuideImage(ds->sc->left);
    oclLoop(run, [&] { agg->aggregate(cost, out); }, (double)ds->sc->left.total());
}
STEREOVIEW_PERF(OCL_Stage_aggregate, teddy, "Stage/aggregate", oclCases(false, "ocl", true), aggregateBody)

static void costBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create(32);
    UMat cost;
    const int d = ds->sc->numDisparities / 2 + 1; // odd: interpolated samples at s = 0.5
    oclLoop(run, [&] { tad->compute(ds->left, ds->right, d, ds->sc->s, cost); }, (double)ds->sc->left.total());
}
STEREOVIEW_PERF(OCL_Stage_cost, teddy, "Stage/cost", oclSceneCase(), costBody)

static void wtaBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat cost, best(ds->left.size(), CV_32F, Scalar(FLT_MAX)), disp(ds->left.size(), CV_32F, Scalar(0));
    TruncatedAbsoluteDifference::create(32)->compute(ds->left, ds->right, 3, 0.0, cost);
    oclLoop(run, [&] { selectWinnerTakesAll(cost, 1, best, disp); }, (double)ds->sc->left.total());
}
STEREOVIEW_PERF(OCL_Stage_wta, teddy, "Stage/wta", oclSceneCase(), wtaBody)

static void medianBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat out;
    oclLoop(run, [&] { refineDisparityMedian(ds->d0, out); }, 0);
}
STEREOVIEW_PERF(OCL_Stage_median, teddy, "Stage/median", oclSceneCase(), medianBody)

static void forwardWarpBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat view, holes, vd;
    oclLoop(run, [&] { svd::ocl_forwardWarp(ds->left, ds->right, ds->d0, ds->sc->s, ForwardWarper::FROM_LEFT, view, holes, vd); }, 0);
}
STEREOVIEW_PERF(OCL_Stage_forward_warp, teddy, "Stage/forward_warp", oclSceneCase(), forwardWarpBody)

static void inverseWarpBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat view, holes, vd;
    oclLoop(run, [&] { svd::ocl_inverseWarp(ds->left, ds->right, ds->ds, ds->sc->s, 20.0, view, holes, vd); }, 0);
}
STEREOVIEW_PERF(OCL_Stage_inverse_warp, teddy, "Stage/inverse_warp", oclSceneCase(), inverseWarpBody)

static void holeHandlingBody(PerfRun& run, const PerfCase& c)
{
    const DeviceScene* ds = deviceScene(run, c);
    if (!ds) return;
    UMat view0, holes, vd0, view, vd;
    if (c.mode == "forward")
        svd::ocl_forwardWarp(ds->left, ds->right, ds->d0, ds->sc->s, ForwardWarper::FROM_LEFT, view0, holes, vd0);
    else
        svd::ocl_inverseWarp(ds->left, ds->right, ds->ds, ds->sc->s, 20.0, view0, holes, vd0);
    // In place: the inputs are restored by a device copy inside the timed call (small next to
    // the fill; the CPU benchmark restores outside its timing).
    oclLoop(run, [&] {
        view0.copyTo(view);
        vd0.copyTo(vd);
        svd::ocl_handleHoles(ds->left, ds->right, ds->sc->s, view, holes, vd, -1, 2.0, nullptr,
                             HoleHandler::FILL_FROM_CAMERAS, false);
    }, 0);
}
STEREOVIEW_PERF(OCL_Stage_hole_handling, teddy, "Stage/hole_handling", oclModeCases(), holeHandlingBody)

} // namespace stereoview_perf
