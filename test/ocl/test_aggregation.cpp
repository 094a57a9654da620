// OpenCL path of CostAggregator::aggregate() for every aggregator: UMat against Mat.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

class OCL_Aggregation : public ::testing::TestWithParam<const char*> {};

// Tolerance: summation order differs (direct window sums / recursions on the device, running
// sums on the CPU); relative 1e-4 of the cost range 0..255.
TEST_P(OCL_Aggregation, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const String name = GetParam();
    Pair pair(3);
    Mat cost;
    TruncatedAbsoluteDifference::create(32)->compute(pair.left, pair.right, 18, 0.0, cost);
    Ptr<CostAggregator> agg = createCostAggregator(name);
    if (agg->usesGuideImage())
        agg->setGuideImage(pair.left);
    Mat ref;
    agg->aggregate(cost, ref);
    UMat ucost = cost.getUMat(ACCESS_READ), uout;
    const int64_t before = launches();
    agg->aggregate(ucost, uout);
    if (name == "aw")
    {
        // AW keeps its guide in host memory; its public aggregate() stays on the CPU (the
        // device front end computes AW weights itself, see OCL_Disparity).
        EXPECT_EQ(launches(), before);
    }
    else
        EXPECT_GT(launches(), before) << "the OpenCL kernels did not run";
    ASSERT_EQ(uout.type(), CV_32FC1);
    EXPECT_LE(maxAbsDiff(uout.getMat(ACCESS_READ), ref), 0.0255);
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_Aggregation, ::testing::Values("sq", "sh", "bo", "tr", "aw"));

TEST(OCL_Aggregation, SmallWindowsAndGrey)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(1);
    Mat cost;
    TruncatedAbsoluteDifference::create(16)->compute(pair.left, pair.right, 5, 0.5, cost);
    std::vector<Ptr<CostAggregator>> aggs = { SquareWindowAggregator::create(3), ShiftableWindowAggregator::create(5, 0),
                                              ShiftableWindowAggregator::create(3, 2),
                                              TruncatedWindowsAggregator::create(9, 0.5, 0.04, 0.02, true),
                                              BoundaryGuidedAggregator::create(5) };
    for (auto& agg : aggs)
    {
        if (agg->usesGuideImage())
            agg->setGuideImage(pair.left);
        Mat ref;
        agg->aggregate(cost, ref);
        UMat uout;
        const int64_t before = launches();
        agg->aggregate(cost.getUMat(ACCESS_READ), uout);
        EXPECT_GT(launches(), before) << agg->getShortName();
        EXPECT_LE(maxAbsDiff(uout.getMat(ACCESS_READ), ref), 0.0255) << agg->getShortName();
    }
}

} // namespace
} // namespace stereoview_test
