// The benchmark framework of opencv_perf_stereoview, the one build difference of the perf
// sources: inside OpenCV's tree (the ocv_define_module branch of CMakeLists.txt,
// __OPENCV_BUILD) OpenCV's perf framework (PERF_TEST_P, --perf_* options, summary.py);
// standalone Google Benchmark (perf_main.cpp). Every benchmark is written once, as a body
//   void body(PerfRun& run, const PerfCase& c)
// and registered for both with STEREOVIEW_PERF(Group, name, "Label", cases, body); `cases` is
// a std::vector<PerfCase>. Google Benchmark names each case Label/<path> (PerfCase::path(),
// the names scripts/perf_report.py pairs), OpenCV's framework Group_name.name/N (path).
// Counters (run.counter) are Google Benchmark counters standalone and test properties of the
// --gtest_output XML in OpenCV's tree; the peak-memory probe is standalone only.
#ifndef STEREOVIEW_PERF_PRECOMP_HPP
#define STEREOVIEW_PERF_PRECOMP_HPP

#include <opencv2/stereoview.hpp>
#include <opencv2/core.hpp>

#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace stereoview_perf {

//! A rectified input pair and the number of disparities to search.
struct ScenePair
{
    std::string name;
    cv::Mat left, right; // CV_8UC3, BGR
    cv::Mat nextLeft, nextRight; // the "next frame": left, right with pixel (0, 0) changed
    /** Frame i of the pair as a live stream: the scene for even i, the next frame for odd i. A
    guided aggregator keeps its per-frame data (AW weights, BO's map) when setGuideImage() gets
    the same pixels again, so a loop over one frame would time a still picture; alternating
    frames makes that data on every call, as real video does. */
    const cv::Mat& frameLeft(int64_t i) const { return (i & 1) ? nextLeft : left; }
    const cv::Mat& frameRight(int64_t i) const { return (i & 1) ? nextRight : right; }
    int numDisparities = 0;
    double s = 0.5;      // the view synthesized (centre)
    bool ok = false;
    std::string error;
};

/** "teddy" (450x375, S = 60), "conesH" (900x750, S = 120), "synth1080" (1920x1080, S = 128,
rendered), "synthWxHxS" (any size, rendered). Loaded once and cached (perf_scenes.cpp). */
const ScenePair& scene(const std::string& name);

/** Sets OPENCV_OPENCL_DEVICE=:CPU: unless it is set (OpenCV ignores PoCL, a CPU device,
otherwise), once; call it before anything that may initialise OpenCL (a Mat call of the module
or of imgproc does). perf_scenes.cpp. */
void useCpuOpenCLDeviceByDefault();

//! One case of a benchmark: the scene and, where they vary, the aggregator, a mode and a number.
struct PerfCase
{
    std::string scene, aggregator, mode;
    double value = 0;   //!< the varied number, where there is one (window size, S, views, ...)
    std::string name;   //!< the name after the label; empty: scene[/aggregator][/mode]
    int iterations = 0; //!< fixed number of timed calls (samples); 0: the framework's policy
    double minTime = 0; //!< Google Benchmark's minimum time (s); 0: the scene's (perf_main.cpp)

    PerfCase() {}
    PerfCase(const std::string& scene_, const std::string& aggregator_ = std::string(),
             const std::string& mode_ = std::string())
        : scene(scene_), aggregator(aggregator_), mode(mode_) {}
    //! The name after the label, without the leading '/'.
    std::string path() const
    {
        return !name.empty() ? name : scene + (aggregator.empty() ? "" : "/" + aggregator) + (mode.empty() ? "" : "/" + mode);
    }
    //! Builder: the same case with an explicit name / value / sample count / minimum time.
    PerfCase& named(const std::string& n) { name = n; return *this; }
    PerfCase& withValue(double v) { value = v; return *this; }
    PerfCase& withIterations(int n) { iterations = n; return *this; }
    PerfCase& withMinTime(double t) { minTime = t; return *this; }
};
inline std::ostream& operator<<(std::ostream& o, const PerfCase& c) { return o << c.path(); }
inline void PrintTo(const PerfCase& c, std::ostream* o) { *o << c; }

//! What a benchmark body asks of the framework running it.
class PerfRun
{
public:
    virtual ~PerfRun() {}
    /** Times `fn` (one call per sample) until the framework has its samples; `evals`:
    disparity evaluations per call (a Mevals_per_s counter); `setup`, when given, runs before
    every sample outside the timing (inputs of an in-place call). Returns the mean wall time of
    one call in ms (0 when nothing ran). */
    virtual double loop(const std::function<void()>& fn, double evals,
                        const std::function<void()>& setup = std::function<void()>()) = 0;
    //! A named result beside the time.
    virtual void counter(const std::string& name, double value) = 0;
    //! Ends the benchmark as skipped, with the reason (does not return in OpenCV's framework).
    virtual void skip(const std::string& why) = 0;
    /** Google Benchmark: the peak-memory counter of `fn` as the first call of a child process;
    true in that child (the body must return at once). OpenCV's framework: false, nothing. */
    virtual bool peak(const std::function<void()>& fn) = 0;
};
typedef void (*PerfBody)(PerfRun&, const PerfCase&);

//! The scene of `c`, or false after run.skip() when it could not be loaded.
inline const ScenePair* sceneOrSkip(PerfRun& run, const PerfCase& c)
{
    const ScenePair& sc = scene(c.scene);
    if (!sc.ok)
    {
        run.skip("scene " + sc.name + ": " + sc.error);
        return nullptr;
    }
    return &sc;
}

} // namespace stereoview_perf

#ifdef __OPENCV_BUILD
// The benchmarks live in namespace stereoview_perf, not opencv_test.
#define CV_TEST_SKIP_NAMESPACE_CHECK
#include "opencv2/ts.hpp"
#include "opencv2/ts/ts_perf.hpp"

namespace stereoview_perf {
//! PerfRun on a perf::TestBase: `next`, `start`, `stop` are its next(), startTimer(), stopTimer().
class TsPerfRun CV_FINAL : public PerfRun
{
public:
    TsPerfRun(std::function<bool()> next, std::function<void()> start, std::function<void()> stop)
        : next_(next), start_(start), stop_(stop) {}
    double loop(const std::function<void()>& fn, double, const std::function<void()>& setup) CV_OVERRIDE
    {
        double total = 0;
        int n = 0;
        while (next_())
        {
            if (setup)
                setup();
            start_();
            const int64_t t0 = cv::getTickCount();
            fn();
            total += (double)(cv::getTickCount() - t0);
            stop_();
            n++;
        }
        return n ? total / n * 1e3 / cv::getTickFrequency() : 0.0;
    }
    void counter(const std::string& name, double value) CV_OVERRIDE
    {
        std::ostringstream v;
        v << value;
        ::testing::Test::RecordProperty(name, v.str());
    }
    void skip(const std::string& why) CV_OVERRIDE { throw ::cvtest::SkipTestException(why); }
    bool peak(const std::function<void()>&) CV_OVERRIDE { return false; }

private:
    std::function<bool()> next_;
    std::function<void()> start_, stop_;
};
} // namespace stereoview_perf

#define STEREOVIEW_PERF(group, name, label, cases, body)                                           \
    typedef ::perf::TestBaseWithParam< ::stereoview_perf::PerfCase> group;                         \
    PERF_TEST_P(group, name, ::testing::ValuesIn(cases))                                           \
    {                                                                                              \
        /* the Google Benchmark name, for scripts/perf_side_by_side.py */                          \
        RecordProperty("stereoview_name", std::string(label) + "/" + GetParam().path());          \
        if (GetParam().iterations > 0)                                                             \
            declare.iterations(GetParam().iterations);                                             \
        ::stereoview_perf::TsPerfRun run([this]() { return next(); }, [this]() { startTimer(); },  \
                                         [this]() { stopTimer(); });                               \
        body(run, GetParam());                                                                     \
        SANITY_CHECK_NOTHING();                                                                    \
    }
//! main(): OpenCV's perf main (its --perf_* options).
#define STEREOVIEW_PERF_MAIN() CV_PERF_TEST_MAIN(stereoview)
#else
namespace stereoview_perf {
/** Registers label/<case path> for every case, with the module's settings (real time, ms, the
case's sample count or minimum time, else the scene's); perf_main.cpp. Returns the number. */
int registerCases(const char* label, const std::vector<PerfCase>& cases, PerfBody body);
} // namespace stereoview_perf

#define STEREOVIEW_PERF(group, name, label, cases, body)                                           \
    static const int group##_##name##_registered = ::stereoview_perf::registerCases(label, cases, body);
//! main(): perf_main.cpp's (Google Benchmark).
#define STEREOVIEW_PERF_MAIN()
#endif

#endif
