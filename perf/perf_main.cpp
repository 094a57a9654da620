// opencv_perf_stereoview, standalone: the Google Benchmark side of STEREOVIEW_PERF
// (perf_precomp.hpp), its timing and memory helpers, and main(); the only file that includes
// Google Benchmark. Scenes: perf_scenes.cpp. Benchmark names (paired by scripts/perf_report.py):
//   Synthesize/<scene>/<aggregator>/<mode>   whole chain, one view at the scene's s
//   Disparity/<scene>/<aggregator>           front end only (D0, s = 0)
//   Stage/<stage>/<scene>[/<aggregator>]     one module (one plane for cost/aggregate/wta)
//   Peer/StereoBM|SGBM_3WAY|SGBM/<scene>     OpenCV's calib3d matchers, same run
//   Growth/...                               scaling experiments (perf_growth.cpp)
//   DisparityFirst/...                       disparity-first views (perf_disparity_first.cpp)
//   .../ocl, Compare/...                     the UMat paths (opencl/perf_ocl_pipeline.cpp)
// Counters: ms, fps, Mevals_per_s (W*H*S*fps/1e6), peak_MiB (extra resident memory of one
// call on a fresh object, VmHWM after clear_refs; see peakExtraMiB()).
#include "perf_precomp.hpp"
#include "precomp.hpp" // detail::cpuPath()
#include <benchmark/benchmark.h>

#include <chrono>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <malloc.h>
#include <unistd.h>
#include <map>
#include <mutex>
#include <sstream>

namespace stereoview_perf {

static bool readStatusKiB(const char* key, long& value)
{
    std::ifstream f("/proc/self/status");
    std::string line;
    const size_t n = std::strlen(key);
    while (std::getline(f, line))
        if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':')
        {
            value = std::atol(line.c_str() + n + 1);
            return true;
        }
    return false;
}

/** Extra resident memory one call needs, in MiB: VmHWM is reset to the current RSS by writing
"5" to /proc/self/clear_refs, then fn() runs, then (VmHWM - VmRSS before) is returned.
-1 when /proc does not allow it. Covers every thread of the process (they share the mm). */
static double peakExtraMiB(const std::function<void()>& fn)
{
    long rss = 0, hwm = 0;
    malloc_trim(0); // give freed heap pages back, so that a call cannot reuse resident ones unseen
    {
        std::ofstream clear("/proc/self/clear_refs");
        if (!clear || !(clear << "5") || !clear.flush())
        {
            fn();
            return -1.0;
        }
    }
    if (!readStatusKiB("VmRSS", rss))
    {
        fn();
        return -1.0;
    }
    fn();
    if (!readStatusKiB("VmHWM", hwm))
        return -1.0;
    return std::max(0L, hwm - rss) / 1024.0;
}

/** Runs the benchmark loop timing only `fn` (steady clock; `setup` before each call, paused)
and sets the counters ms (wall time per call), fps, and Mevals_per_s = evals * fps / 1e6 when
evals > 0 (evals: disparity evaluations per call, W*H*S per estimated disparity map).
Returns ms. */
static double timedLoop(benchmark::State& state, const std::function<void()>& fn, double evals,
                        const std::function<void()>& setup)
{
    double total = 0;
    int64_t n = 0;
    for (auto _ : state)
    {
        if (setup)
        {
            state.PauseTiming();
            setup();
            state.ResumeTiming();
        }
        const auto t0 = std::chrono::steady_clock::now();
        fn();
        const auto t1 = std::chrono::steady_clock::now();
        total += std::chrono::duration<double>(t1 - t0).count();
        n++;
    }
    if (n == 0 || total <= 0)
        return 0.0;
    const double sec = total / n;
    state.counters["ms"] = sec * 1e3;
    state.counters["fps"] = 1.0 / sec;
    if (evals > 0)
        state.counters["Mevals_per_s"] = evals / sec / 1e6;
    return sec * 1e3;
}

static std::string g_probeFile; // set in a probe child (--stereoview_probe=FILE)

static std::string regexEscape(const std::string& s)
{
    std::string o;
    for (char c : s)
    {
        if (std::strchr("\\^$.|?*+()[]{}", c))
            o += '\\';
        o += c;
    }
    return o;
}

/** Sets the peak-memory counter (MiB): the benchmark `name` is re-run in a child process
(`/proc/self/exe --benchmark_filter=^name(/min_time:...|$) --stereoview_probe=FILE`: that benchmark
alone, not name/ocl beside it), where `fn` is the first
stereoview call of the process: the module keeps per-thread buffers between calls, which a
probe in this process would not see. Returns true in the child (the caller must return). */
static bool setPeak(benchmark::State& state, const std::string& name, const std::function<void()>& fn)
{
    if (!g_probeFile.empty())
    {
        // Process-wide one-time costs are not the call's: OpenCL platform discovery (the first
        // UMat-capable call loads PoCL), the TBB worker threads. A tiny pipeline run on a
        // 64x48 pair pays them (its per-thread buffers are a few KiB).
        {
            cv::Mat l(48, 64, CV_8UC3), r;
            cv::randu(l, 0, 255);
            r = l.clone();
            cv::Mat v;
            cv::stereoview::ViewSynthesizer::create(cv::stereoview::createCostAggregator("sq"), cv::stereoview::INVERSE_WARPING, 8)
                ->synthesize(l, r, 0.5, v);
        }
        const double v = peakExtraMiB(fn);
        std::ofstream(g_probeFile) << v << "\n";
        state.SkipWithError("memory probe");
        return true;
    }
    char tmpl[] = "/tmp/stereoview_probe_XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0)
        return false;
    close(fd);
    char exe[4096];
    const ssize_t len = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
    if (len <= 0)
        return false;
    exe[len] = 0;
    const std::string cmd = std::string("'") + exe + "' '--benchmark_filter=^" + regexEscape(name) +
                            "(/min_time:|/iterations:|/real_time|$)' --stereoview_probe=" +
                            tmpl + " >/dev/null 2>&1";
    double v = -1;
    if (std::system(cmd.c_str()) == 0)
        std::ifstream(tmpl) >> v;
    std::remove(tmpl);
    state.counters["peak_MiB"] = v;
    return false;
}

//! Registers a benchmark with the module's common settings (real time, milliseconds).
static benchmark::internal::Benchmark* reg(const std::string& name, std::function<void(benchmark::State&)> fn)
{
    return benchmark::RegisterBenchmark(name.c_str(), fn)->UseRealTime()->Unit(benchmark::kMillisecond);
}

/** Iteration policy of a case: its sample count or minimum time, else by scene;
STEREOVIEW_PERF_TIME_SCALE scales the minimum times. */
static void applyTime(benchmark::internal::Benchmark* b, const PerfCase& c)
{
    const char* env = std::getenv("STEREOVIEW_PERF_TIME_SCALE");
    const double k = env && *env ? std::atof(env) : 1.0;
    const std::string& sceneName = c.scene;
    if (c.iterations > 0)
        b->Iterations(c.iterations);
    else if (c.minTime > 0)
        b->MinTime(c.minTime * k);
    else if (sceneName == "teddy")
        b->MinTime(0.4 * k);
    else if (sceneName == "conesH")
        b->MinTime(0.25 * k);
    else
        b->Iterations(2); // 1080p: two timed calls (plus the memory probe)
}

namespace {
//! PerfRun on a benchmark::State.
class BenchmarkRun : public PerfRun
{
public:
    BenchmarkRun(benchmark::State& st, const std::string& name) : st_(st), name_(name) {}
    double loop(const std::function<void()>& fn, double evals, const std::function<void()>& setup) override
    {
        return timedLoop(st_, fn, evals, setup);
    }
    void counter(const std::string& name, double value) override { st_.counters[name] = value; }
    void skip(const std::string& why) override { st_.SkipWithError(why.c_str()); }
    bool peak(const std::function<void()>& fn) override { return setPeak(st_, name_, fn); }

private:
    benchmark::State& st_;
    std::string name_;
};
} // namespace

int registerCases(const char* label, const std::vector<PerfCase>& cases, PerfBody body)
{
    for (const PerfCase& c : cases)
    {
        const std::string name = std::string(label) + "/" + c.path();
        applyTime(reg(name, [name, c, body](benchmark::State& st) {
            BenchmarkRun run(st, name);
            body(run, c);
        }), c);
    }
    return (int)cases.size();
}

} // namespace stereoview_perf

int main(int argc, char** argv)
{
    // A memory probe child (see setPeak) runs one benchmark's first call and exits.
    for (int i = 1; i < argc; i++)
        if (std::strncmp(argv[i], "--stereoview_probe=", 19) == 0)
        {
            stereoview_perf::g_probeFile = argv[i] + 19;
            for (int j = i; j < argc - 1; j++)
                argv[j] = argv[j + 1];
            argc--;
            break;
        }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::AddCustomContext("threads", std::to_string(cv::getNumThreads()));
    benchmark::AddCustomContext("opencv", CV_VERSION);
    // the variant of the dispatched files (src/<name>.simd.hpp) the stages run
    benchmark::AddCustomContext("cpu_path", cv::stereoview::detail::cpuPath());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
