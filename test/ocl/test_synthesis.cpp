// The whole chain on the device (ViewSynthesizer::synthesize with UMat in and out): every
// aggregator x warping mode against the CPU path, and the fallback with OpenCL disabled.
#include "ocl_test_common.hpp"
#include "test_validation_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct SynthCase
{
    const char* aggregator;
    int mode;
};
inline void PrintTo(const SynthCase& c, std::ostream* os) { *os << c.aggregator << (c.mode == cv::stereoview::FORWARD_WARPING ? "_forward" : "_inverse"); }


class OCL_Synthesis : public ::testing::TestWithParam<SynthCase> {};

// Tolerances: disparities identical except at float-rounding cost ties (< 0.5 % of the
// pixels); the view follows them: < 1 % of the pixels differ by more than one grey level.
TEST_P(OCL_Synthesis, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const SynthCase p = GetParam();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(p.aggregator), p.mode, 32);
    Mat view, disp, holes;
    vs->synthesize(pair.left, pair.right, 0.5, view, disp, holes);
    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), uview, udisp, uholes;
    const int64_t before = launches();
    vs->synthesize(uL, uR, 0.5, uview, udisp, uholes);
    EXPECT_GT(launches() - before, 4 * 3 + 2) << "the chain did not run on the device";
    ASSERT_EQ(uview.type(), view.type());
    EXPECT_LT(differingFraction(udisp.getMat(ACCESS_READ), disp), 0.005);
    EXPECT_LT(differingFraction(uholes.getMat(ACCESS_READ), holes), 0.005);
    EXPECT_LT(differingFraction(uview.getMat(ACCESS_READ), view, 1.0), 0.01);
    const StageTimes t = vs->getLastStageTimes();
    EXPECT_GT(t.total, 0.0);
    EXPECT_GE(t.total, t.cost + t.aggregation + t.selection + t.warping);
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_Synthesis,
                        ::testing::Values(SynthCase{ "sq", FORWARD_WARPING }, SynthCase{ "sq", INVERSE_WARPING },
                                          SynthCase{ "sh", FORWARD_WARPING }, SynthCase{ "sh", INVERSE_WARPING },
                                          SynthCase{ "bo", FORWARD_WARPING }, SynthCase{ "bo", INVERSE_WARPING },
                                          SynthCase{ "tr", FORWARD_WARPING }, SynthCase{ "tr", INVERSE_WARPING },
                                          SynthCase{ "aw", FORWARD_WARPING }, SynthCase{ "aw", INVERSE_WARPING },
                                          SynthCase{ "sgm", FORWARD_WARPING }, SynthCase{ "sgm", INVERSE_WARPING }));

// setUseOpenCL(false): UMat arguments take the CPU path: no kernel launch, the CPU result.
TEST(OCL_Fallback, DisabledOpenCLRunsCpuPath)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), INVERSE_WARPING, 32);
    Mat view, disp;
    vs->synthesize(pair.left, pair.right, 0.5, view, disp);
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sq"), 32);
    Mat d0;
    est->compute(pair.left, pair.right, d0);

    cv::ocl::setUseOpenCL(false);
    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), uview, udisp, ud0;
    const int64_t before = launches();
    vs->synthesize(uL, uR, 0.5, uview, udisp);
    est->compute(uL, uR, ud0);
    const int64_t after = launches();
    cv::ocl::setUseOpenCL(true);
    EXPECT_EQ(after, before) << "kernels ran although OpenCL was disabled";
    EXPECT_EQ(maxAbsDiff(uview.getMat(ACCESS_READ), view), 0.0);
    EXPECT_EQ(maxAbsDiff(udisp.getMat(ACCESS_READ), disp), 0.0);
    EXPECT_EQ(maxAbsDiff(ud0.getMat(ACCESS_READ), d0), 0.0);
}

// numDisparities = 0 on UMat: the range estimate (CPU, on the mapped input) is reported in
// the stage times of the device chain, and the chain still runs on the device.
TEST(OCL_Synthesis, EstimatedRangeIsTimed)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sq"), INVERSE_WARPING, 0);
    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), uview;
    const int64_t before = launches();
    vs->synthesize(uL, uR, 0.5, uview);
    EXPECT_GT(launches(), before);
    const StageTimes t = vs->getLastStageTimes();
    EXPECT_GT(vs->getLastNumDisparities(), 0);
    EXPECT_GT(t.rangeEstimation, 0.0);
    EXPECT_GE(t.total, t.rangeEstimation + t.cost + t.aggregation);
}

// Programs are built once per option set: a second run of the same chain must not pay the
// build again (a rebuild costs hundreds of ms on PoCL; the chain itself a few ms here).
TEST(OCL_Fallback, NoRebuildPerCall)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sh"), FORWARD_WARPING, 16);
    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), uview;
    vs->synthesize(uL, uR, 0.5, uview); // warm-up: builds (or loads from the cache)
    double best = 1e9;
    for (int i = 0; i < 3; i++)
    {
        const int64 t = getTickCount();
        vs->synthesize(uL, uR, 0.5, uview);
        cv::ocl::finish();
        best = std::min(best, (getTickCount() - t) * 1000.0 / getTickFrequency());
    }
    EXPECT_LT(best, 150.0) << "ms per call: looks like a per-call program build";
}

// ---------------------------------------------------------------------------------------------
// UMat arguments (the OpenCL path when it is active, see test/ocl) are validated the same way,
// before any kernel runs.
TEST(Validation_UMat, sameChecksAsMat)
{
    const Size sz(32, 24);
    UMat l = randomImage(sz, CV_8UC3, 1).getUMat(ACCESS_READ), r = randomImage(sz, CV_8UC3, 2).getUMat(ACCESS_READ);
    Mat nanImg = randomImage(sz, CV_32FC3, 3);
    nanImg.at<Vec3f>(4, 4)[1] = (float)kNaN;
    UMat nanU = nanImg.getUMat(ACCESS_READ), rf = randomImage(sz, CV_32FC3, 4).getUMat(ACCESS_READ);
    UMat small = randomImage(Size(31, 24), CV_8UC3, 5).getUMat(ACCESS_READ);
    UMat view, disp, holes, cost;
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(SquareWindowAggregator::create(5), INVERSE_WARPING, 8);
    EXPECT_CV_ERROR(vs->synthesize(l, small, 0.5, view, disp, holes), "must have the same size");
    EXPECT_CV_ERROR(vs->synthesize(nanU, rf, 0.5, view, disp, holes), "left holds NaN or Inf");
    EXPECT_CV_ERROR(vs->synthesize(l, r, kNaN, view, disp, holes), "s = ", "is outside [0, 1]");
    vs->setNumDisparities(32);
    EXPECT_CV_ERROR(vs->synthesize(l, r, 0.5, view), "numDisparities = 32", "1..width-1 = 31");
    Ptr<DisparityEstimator> est = DisparityEstimator::create(SquareWindowAggregator::create(5), 8);
    EXPECT_CV_ERROR(est->compute(l, UMat(), disp), "right is empty");
    EXPECT_CV_ERROR(est->compute(l, r, disp, 1.5), "s = ", "is outside [0, 1]");
    est->setAggregator(createCostAggregator("tr"));
    EXPECT_CV_ERROR(est->compute(l, r, disp), "windowSize = 33", "larger than the image");
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create();
    EXPECT_CV_ERROR(tad->compute(l, r, 32, 0.0, cost), "disparity = 32", "0..width-1 = 31");
    EXPECT_CV_ERROR(tad->compute(nanU, rf, 1, 0.0, cost), "left holds NaN or Inf");
    Mat D(sz, CV_32F, Scalar(40));
    EXPECT_CV_ERROR(ForwardWarper::create()->warp(l, r, D.getUMat(ACCESS_READ), 0.5, view, holes),
                    "beyond the disparity range 0..32");
    EXPECT_CV_ERROR(InverseWarper::create()->warp(l, r, D.getUMat(ACCESS_READ), 0.5, view, holes),
                    "beyond the disparity range 0..32");
}

} // namespace
} // namespace stereoview_test
