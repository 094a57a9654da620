// ViewSynthesizer::synthesizeViews on the device (UMat inputs, std::vector<UMat> views):
// every view against the CPU synthesizeViews on Mat, forward mode runs the front end once,
// setUseOpenCL(false) falls back to the bit-exact CPU result, std::vector<Mat> views with
// UMat inputs, and a view aliasing an input.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct ViewsCase
{
    const char* aggregator;
    int mode;
};
inline void PrintTo(const ViewsCase& c, std::ostream* os)
{
    *os << c.aggregator << (c.mode == cv::stereoview::FORWARD_WARPING ? "_forward" : "_inverse");
}

const std::vector<double> kPositions = { 0.0, 0.25, 0.5, 1.0 };

class OCL_SynthesizeViews : public ::testing::TestWithParam<ViewsCase> {};

// Tolerance as OCL_Synthesis.UMatMatchesMat: < 1 % of the pixels differ by more than one grey
// level (disparities differ only at float-rounding cost ties).
TEST_P(OCL_SynthesizeViews, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const ViewsCase p = GetParam();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(p.aggregator), p.mode, 32);
    std::vector<Mat> ref;
    vs->synthesizeViews(pair.left, pair.right, kPositions, ref);
    ASSERT_EQ(ref.size(), kPositions.size());

    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ);
    std::vector<UMat> views;
    const int64_t before = launches();
    vs->synthesizeViews(uL, uR, kPositions, views);
    const int64_t many = launches() - before;
    EXPECT_GT(many, 8 * 3 + 2) << "the chain did not run on the device";
    ASSERT_EQ(views.size(), kPositions.size());
    for (size_t i = 0; i < views.size(); i++)
    {
        ASSERT_EQ(views[i].type(), ref[i].type()) << "s=" << kPositions[i];
        ASSERT_EQ(views[i].size(), ref[i].size()) << "s=" << kPositions[i];
        const double f = differingFraction(views[i].getMat(ACCESS_READ), ref[i], 1.0);
        EXPECT_LT(f, 0.01) << "s=" << kPositions[i];
        std::cout << "[ views ] " << p.aggregator << (p.mode == FORWARD_WARPING ? " forward" : " inverse")
                  << " s=" << kPositions[i] << ": differing fraction (> 1) " << f << std::endl;
    }
    const StageTimes t = vs->getLastStageTimes();
    EXPECT_GT(t.total, 0.0);
    EXPECT_GT(t.warping, 0.0);
    EXPECT_GT(t.holeHandling, 0.0);
    EXPECT_GE(t.total + 1e-9, t.cost + t.aggregation + t.selection + t.refinement + t.warping + t.holeHandling);

    // One synthesize() on the device for scale: forward mode runs the front end once for all
    // views (4 views cost one front end + 4 warps), inverse mode once per view.
    UMat one;
    int64_t b = launches();
    vs->synthesize(uL, uR, 0.5, one);
    const int64_t single = launches() - b;
    std::vector<UMat> oneView;
    b = launches();
    vs->synthesizeViews(uL, uR, { 0.5 }, oneView);
    const int64_t singleViews = launches() - b;
    // The front end alone (image upload + sweep + median, D0 at s = 0) on the device.
    Ptr<DisparityEstimator> est =
        DisparityEstimator::create(vs->getAggregator(), 32, vs->getTruncation(), vs->getMedianFilter());
    UMat ud;
    b = launches();
    est->compute(uL, uR, ud, 0.0);
    const int64_t frontEnd = launches() - b;
    std::cout << "[ views ] launches: synthesize() " << single << ", synthesizeViews 1 view " << singleViews
              << ", 4 views " << many << "; front end alone " << frontEnd << std::endl;
    EXPECT_EQ(singleViews, single);
    ASSERT_GT(frontEnd, 0);
    if (p.mode == FORWARD_WARPING)
    {
        // One front end, then warping + hole handling per view; the views at s = 0 and 1 (the
        // cameras) skip the boundary smoothing kernel that the one at s = 0.5 runs.
        ASSERT_TRUE(vs->getBoundarySmoothing());
        const int64_t perView = single - frontEnd;
        EXPECT_GT(perView, 0);
        EXPECT_EQ(many, frontEnd + 4 * perView - 2) << "the front end did not run exactly once";
        EXPECT_LT(many, 2 * single);
    }
    else
        EXPECT_GT(many, 3 * single) << "inverse mode: one front end per view";
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_SynthesizeViews,
                        ::testing::Values(ViewsCase{ "sq", FORWARD_WARPING }, ViewsCase{ "sq", INVERSE_WARPING },
                                          ViewsCase{ "tr", FORWARD_WARPING }, ViewsCase{ "tr", INVERSE_WARPING },
                                          ViewsCase{ "aw", FORWARD_WARPING }, ViewsCase{ "aw", INVERSE_WARPING }));

// setUseOpenCL(false): UMat inputs and views take the CPU path: bit-exact, no kernel launch.
TEST(OCL_SynthesizeViewsFallback, DisabledOpenCLRunsCpuPath)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
    {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("tr"), mode, 32);
        std::vector<Mat> ref;
        vs->synthesizeViews(pair.left, pair.right, kPositions, ref);
        UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ);
        std::vector<UMat> views;
        cv::ocl::setUseOpenCL(false);
        const int64_t before = launches();
        vs->synthesizeViews(uL, uR, kPositions, views);
        const int64_t after = launches();
        cv::ocl::setUseOpenCL(true);
        EXPECT_EQ(after, before) << "kernels ran although OpenCL was disabled";
        ASSERT_EQ(views.size(), ref.size());
        for (size_t i = 0; i < ref.size(); i++)
            EXPECT_EQ(maxAbsDiff(views[i].getMat(ACCESS_READ), ref[i]), 0.0) << mode << " s=" << kPositions[i];
    }
}

// std::vector<Mat> views with UMat inputs: the CPU path (also for AW, whose UMat guide makes
// its CPU weights from the device copy), bit-exact.
TEST(OCL_SynthesizeViewsFallback, MatViewsFromUMatInputs)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    for (const char* name : { "sq", "aw" })
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        {
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(name), mode, 32);
            std::vector<Mat> ref, views;
            vs->synthesizeViews(pair.left, pair.right, kPositions, ref);
            UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ);
            vs->synthesizeViews(uL, uR, kPositions, views);
            ASSERT_EQ(views.size(), ref.size());
            for (size_t i = 0; i < ref.size(); i++)
                EXPECT_EQ(maxAbsDiff(views[i], ref[i]), 0.0) << name << " " << mode << " s=" << kPositions[i];
        }
}

// A view that aliases an input: the device path declines before writing anything, the CPU
// path computes every view before it copies them out.
TEST(OCL_SynthesizeViewsFallback, ViewAliasingInput)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sq"), FORWARD_WARPING, 32);
    std::vector<Mat> ref;
    vs->synthesizeViews(pair.left, pair.right, { 0.5, 0.75 }, ref);
    UMat uL, uR = pair.right.getUMat(ACCESS_READ);
    pair.left.copyTo(uL);
    std::vector<UMat> views = { UMat(), uL };
    vs->synthesizeViews(uL, uR, { 0.5, 0.75 }, views);
    ASSERT_EQ(views.size(), 2u);
    EXPECT_EQ(views[1].u, uL.u);
    EXPECT_EQ(maxAbsDiff(views[0].getMat(ACCESS_READ), ref[0]), 0.0);
    EXPECT_EQ(maxAbsDiff(views[1].getMat(ACCESS_READ), ref[1]), 0.0);
}

} // namespace
} // namespace stereoview_test
