// The benchmark framework of opencv_perf_stereoview, the one build difference of the perf
// sources: inside OpenCV's tree (the ocv_define_module branch of CMakeLists.txt,
// __OPENCV_BUILD) OpenCV's perf framework (PERF_TEST_P, --perf_* options, summary.py);
// standalone Google Benchmark (perf_main.cpp). A benchmark is written once, as a body
//   void body(PerfRun& run, const PerfCase& c)
// and registered for both with STEREOVIEW_PERF(Group, name, "Label", cases, body); `cases` is
// a std::vector<PerfCase>. Google Benchmark names each case Label/<scene>[/<aggregator>][/<mode>]
// (the names scripts/perf_report.py pairs), OpenCV's framework Group_name.name/N (param).
#ifndef STEREOVIEW_PERF_PRECOMP_HPP
#define STEREOVIEW_PERF_PRECOMP_HPP

#include <opencv2/stereoview.hpp>
#include <opencv2/core.hpp>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace stereoview_perf {

//! A rectified input pair and the number of disparities to search.
struct ScenePair
{
    std::string name;
    cv::Mat left, right; // CV_8UC3, BGR
    int numDisparities = 0;
    double s = 0.5;      // the view synthesized (centre)
    bool ok = false;
    std::string error;
};

/** "teddy" (450x375, S = 60), "conesH" (900x750, S = 120), "synth1080" (1920x1080, S = 128,
rendered), "synthWxHxS" (any size, rendered). Loaded once and cached (perf_scenes.cpp). */
const ScenePair& scene(const std::string& name);

//! One case of a benchmark: the scene and, where it varies, the aggregator and a mode name.
struct PerfCase
{
    std::string scene, aggregator, mode;
    //! "/<scene>[/<aggregator>][/<mode>]"
    std::string suffix() const
    {
        return "/" + scene + (aggregator.empty() ? "" : "/" + aggregator) + (mode.empty() ? "" : "/" + mode);
    }
};
inline std::ostream& operator<<(std::ostream& o, const PerfCase& c) { return o << c.suffix().substr(1); }
inline void PrintTo(const PerfCase& c, std::ostream* o) { *o << c; }

//! What a benchmark body asks of the framework running it.
class PerfRun
{
public:
    virtual ~PerfRun() {}
    /** Times `fn` (one call per sample) until the framework has its samples; `evals`:
    disparity evaluations per call (a Mevals_per_s counter where the framework keeps counters). */
    virtual void loop(const std::function<void()>& fn, double evals) = 0;
    //! A named result beside the time (Google Benchmark counter; ignored by OpenCV's).
    virtual void counter(const std::string& name, double value) = 0;
    //! Ends the benchmark as skipped, with the reason.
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
    void loop(const std::function<void()>& fn, double) CV_OVERRIDE
    {
        while (next_())
        {
            start_();
            fn();
            stop_();
        }
    }
    void counter(const std::string&, double) CV_OVERRIDE {}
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
        ::stereoview_perf::TsPerfRun run([this]() { return next(); }, [this]() { startTimer(); },  \
                                         [this]() { stopTimer(); });                               \
        body(run, GetParam());                                                                     \
        SANITY_CHECK_NOTHING();                                                                    \
    }
//! main(): OpenCV's perf main (its --perf_* options).
#define STEREOVIEW_PERF_MAIN() CV_PERF_TEST_MAIN(stereoview)
#else
namespace stereoview_perf {
/** Registers label<case suffix> for every case, with the module's settings (real time, ms,
the per-scene minimum time); perf_main.cpp. Returns the number registered. */
int registerCases(const char* label, const std::vector<PerfCase>& cases, PerfBody body);
} // namespace stereoview_perf

#define STEREOVIEW_PERF(group, name, label, cases, body)                                           \
    static const int group##_##name##_registered = ::stereoview_perf::registerCases(label, cases, body);
//! main(): perf_main.cpp's (Google Benchmark).
#define STEREOVIEW_PERF_MAIN()
#endif

#endif
