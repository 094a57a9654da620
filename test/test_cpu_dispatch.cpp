// CPU dispatch (issue 14): the stages' hot loops (src/<name>.simd.hpp) are compiled for a
// baseline (SSE4.2 on x86, NEON on ARM) and for AVX2 and AVX-512, and CV_CPU_DISPATCH runs the
// best variant the CPU has. Here: the path that runs is the one expected, and the baseline
// gives the pictures of the best path (the OpenCL tests' tolerances: the variants differ in
// float rounding, e.g. a fused multiply-add on AVX2 where SSE4.2 rounds twice). CTest runs
// this file again with OPENCV_CPU_DISABLE lowering the best path (test/CMakeLists.txt), so
// every compiled variant is checked on a machine that has them all.
#include "test_precomp.hpp"
#include "ocl/ocl_test_common.hpp"
#include "precomp.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

//! cv::setUseOptimized(false) for a scope: cv::checkHardwareSupport then says no to every
//! optional instruction set, so CV_CPU_DISPATCH takes the baseline.
struct BaselineOnly
{
    const bool was = cv::useOptimized();
    BaselineOnly() { cv::setUseOptimized(false); }
    ~BaselineOnly() { cv::setUseOptimized(was); }
};

//! The variant CV_CPU_DISPATCH should pick: the first compiled one the CPU has.
std::string expectedPath()
{
    const std::string compiled = cv::stereoview::detail::cpuPathsCompiled();
    if (compiled.find("AVX512_SKX") != std::string::npos && cv::checkHardwareSupport(CV_CPU_AVX512_SKX))
        return "AVX512_SKX";
    if (compiled.find("AVX2") != std::string::npos && cv::checkHardwareSupport(CV_CPU_AVX2))
        return "AVX2";
    return "baseline";
}

TEST(CpuDispatch, RunsTheBestCompiledVariantTheCpuHas)
{
    const std::string best = cv::stereoview::detail::cpuPath();
    std::cout << "[ INFO     ] CPU path: " << best << " (compiled: " << cv::stereoview::detail::cpuPathsCompiled() << ")" << std::endl;
    EXPECT_EQ(best.rfind(expectedPath(), 0), 0u) << best;
    EXPECT_NE(best.find("-bit universal intrinsics"), std::string::npos) << best;
    {
        BaselineOnly b;
        const std::string base = cv::stereoview::detail::cpuPath();
        EXPECT_EQ(base.rfind("baseline", 0), 0u) << base;
    }
    EXPECT_EQ(std::string(cv::stereoview::detail::cpuPath()), best) << "setUseOptimized(true) restores the best path";
}

struct PathCase
{
    const char* aggregator;
    int mode;
};
inline void PrintTo(const PathCase& c, std::ostream* os)
{
    *os << c.aggregator << (c.mode == FORWARD_WARPING ? "_forward" : c.mode == INVERSE_WARPING ? "_inverse" : "_disparity_first");
}

class CpuDispatchChain : public ::testing::TestWithParam<PathCase> {};

// The whole chain (cost, aggregation, WTA, median, warping, holes) on the baseline against the
// best path. Tolerances as OCL_Synthesis.UMatMatchesMat: disparities identical except at
// float-rounding cost ties (< 0.5 % of the pixels), the view follows them (< 1 % of the pixels
// more than one grey level off). Measured here (layeredScene, 192x144, GCC 12): AVX-512 and
// AVX2 against SSE4.2, no pixel of any of the 15 cases differs; the margin is for cost ties
// that rounding may break otherwise on other scenes, CPUs or compilers.
TEST_P(CpuDispatchChain, BaselineGivesTheViewsOfTheBestPath)
{
    const PathCase p = GetParam();
    Pair pair(3);
    // one synthesizer each: nothing computed by one path (guide weights, ...) is reused by the other
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(p.aggregator), p.mode, 32);
    Ptr<ViewSynthesizer> vb = ViewSynthesizer::create(createCostAggregator(p.aggregator), p.mode, 32);
    Mat view, disp, holes, bview, bdisp, bholes;
    vs->synthesize(pair.left, pair.right, 0.5, view, disp, holes);
    {
        BaselineOnly b;
        vb->synthesize(pair.left, pair.right, 0.5, bview, bdisp, bholes);
    }
    if (expectedPath() == "baseline")
        std::cout << "[ INFO     ] only the baseline runs here: the comparison is with itself" << std::endl;
    ASSERT_EQ(bview.type(), view.type());
    const double fd = differingFraction(bdisp, disp), fh = differingFraction(bholes, holes),
                 fv = differingFraction(bview, view, 1.0);
    std::cout << "[ INFO     ] " << cv::stereoview::detail::cpuPath() << " against the baseline: disparities "
              << 100 * fd << " %, holes " << 100 * fh << " %, view " << 100 * fv << " % of the pixels differ" << std::endl;
    EXPECT_LT(fd, 0.005);
    EXPECT_LT(fh, 0.005);
    EXPECT_LT(fv, 0.01);
}

INSTANTIATE_TEST_CASE_P(
    Path, CpuDispatchChain,
    ::testing::Values(PathCase{ "sq", FORWARD_WARPING }, PathCase{ "sq", INVERSE_WARPING },
                      PathCase{ "sq", DISPARITY_FIRST_WARPING }, PathCase{ "sh", FORWARD_WARPING },
                      PathCase{ "sh", INVERSE_WARPING }, PathCase{ "bo", FORWARD_WARPING },
                      PathCase{ "bo", INVERSE_WARPING }, PathCase{ "tr", FORWARD_WARPING },
                      PathCase{ "tr", INVERSE_WARPING }, PathCase{ "tr", DISPARITY_FIRST_WARPING },
                      PathCase{ "aw", FORWARD_WARPING }, PathCase{ "aw", INVERSE_WARPING },
                      PathCase{ "sgm", FORWARD_WARPING }, PathCase{ "sgm", INVERSE_WARPING },
                      PathCase{ "sgm", DISPARITY_FIRST_WARPING }));

} // namespace
} // namespace stereoview_test
