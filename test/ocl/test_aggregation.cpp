// OpenCL path of CostAggregator::aggregate() for every aggregator: UMat against Mat.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

class OCL_Aggregation : public ::testing::TestWithParam<const char*> {};

// Tolerance: summation order differs (direct window sums / recursions on the device, running
// sums on the CPU); relative 1e-4 of the cost range 0..255. Measured on PoCL 3.1: sq 1.4e-4,
// sh 9.2e-5, bo 0, tr 6.1e-5, aw 2.2e-3 (Mat guide, uploaded once for the device weights; both
// paths round the weights to 16 bits, and a weight where PoCL's exp and cv::exp differ by an ulp
// across a half rounds to the other neighbour).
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
    // AW with a Mat guide: the guide is uploaded once and its weights made on the device.
    agg->aggregate(ucost, uout);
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

// AW on the device from a UMat guide (weights kept in the aggregator's own device buffers):
// UMat aggregate() against the Mat aggregate() of a Mat guide; the same instance still
// aggregates Mat costs (its CPU weights are made from the device copy of the guide at the
// first CPU use: bit-exact); parameter changes and a new guide recompute the device weights;
// two instances with different guides and parameters do not share weights. Measured max abs
// difference on PoCL 3.1: 2.2e-3 / 1.6e-3 (window 33, two planes), 1.5e-4 (window 11), 9.2e-5
// (grey, window 9), cost 0..255: summation order, and PoCL's exp() against cv::exp, which moves
// a 16-bit weight to its other neighbour where they straddle a half; bound 0.0255 as the other
// aggregators (about 12x margin).
TEST(OCL_Aggregation, AdaptiveWeightsUMatGuide)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Mat cost, cost2;
    TruncatedAbsoluteDifference::create(32)->compute(pair.left, pair.right, 18, 0.0, cost);
    TruncatedAbsoluteDifference::create(32)->compute(pair.left, pair.right, 7, 0.5, cost2);
    Ptr<AdaptiveWeightsAggregator> cpu = AdaptiveWeightsAggregator::create();
    cpu->setGuideImage(pair.left);
    Mat ref, ref2;
    cpu->aggregate(cost, ref);
    cpu->aggregate(cost2, ref2);

    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    UMat uguide = pair.left.getUMat(ACCESS_READ), ucost = cost.getUMat(ACCESS_READ), uout;
    int64_t before = launches();
    agg->setGuideImage(uguide);
    agg->aggregate(ucost, uout);
    EXPECT_GE(launches() - before, 4) << "to_pixels, aw_weights, aw_horizontal, aw_vertical";
    ASSERT_EQ(uout.type(), CV_32FC1);
    const double d1 = maxAbsDiff(uout.getMat(ACCESS_READ), ref);
    EXPECT_LE(d1, 0.0255);
    // Second plane: the weights are reused (only the two passes run).
    before = launches();
    agg->aggregate(cost2.getUMat(ACCESS_READ), uout);
    EXPECT_EQ(launches() - before, 2);
    const double d2 = maxAbsDiff(uout.getMat(ACCESS_READ), ref2);
    EXPECT_LE(d2, 0.0255);
    // In place on the device.
    UMat inplace = cost2.getUMat(ACCESS_READ).clone();
    agg->aggregate(inplace, inplace);
    EXPECT_LE(maxAbsDiff(inplace.getMat(ACCESS_READ), ref2), 0.0255);

    // A Mat guide with the same pixels again keeps the device weights (only the two passes
    // run); new pixels make new ones.
    Ptr<AdaptiveWeightsAggregator> matGuided = AdaptiveWeightsAggregator::create();
    matGuided->setGuideImage(pair.left);
    matGuided->aggregate(ucost, uout);
    matGuided->setGuideImage(pair.left.clone());
    before = launches();
    matGuided->aggregate(ucost, uout);
    EXPECT_EQ(launches() - before, 2) << "aw_horizontal, aw_vertical";
    Mat shifted = pair.left.clone();
    shifted.ptr<uchar>(0)[0] ^= 1;
    matGuided->setGuideImage(shifted);
    before = launches();
    matGuided->aggregate(ucost, uout);
    EXPECT_GE(launches() - before, 3) << "the new guide's aw_weights, then the passes";

    // The CPU path of the same instance, from the device copy of the guide: bit-exact.
    Mat mout;
    before = launches();
    agg->aggregate(cost, mout);
    EXPECT_EQ(launches(), before);
    EXPECT_EQ(maxAbsDiff(mout, ref), 0.0);

    // A parameter change recomputes both kinds of weights.
    Ptr<AdaptiveWeightsAggregator> cpu11 = AdaptiveWeightsAggregator::create(11, 8.0, 5.0);
    cpu11->setGuideImage(pair.left);
    Mat ref11;
    cpu11->aggregate(cost, ref11);
    agg->setWindowSize(11);
    agg->setGammaColor(8.0);
    agg->setGammaProximity(5.0);
    agg->aggregate(ucost, uout);
    const double d3 = maxAbsDiff(uout.getMat(ACCESS_READ), ref11);
    EXPECT_LE(d3, 0.0255);
    agg->aggregate(cost, mout);
    EXPECT_EQ(maxAbsDiff(mout, ref11), 0.0);

    // Two instances, different guides (grey / colour) and windows, interleaved.
    Pair grey(1);
    Mat gcost;
    TruncatedAbsoluteDifference::create(32)->compute(grey.left, grey.right, 9, 0.0, gcost);
    Ptr<AdaptiveWeightsAggregator> cpuGrey = AdaptiveWeightsAggregator::create(9);
    cpuGrey->setGuideImage(grey.left);
    Mat gref;
    cpuGrey->aggregate(gcost, gref);
    Ptr<AdaptiveWeightsAggregator> other = AdaptiveWeightsAggregator::create(9);
    other->setGuideImage(grey.left.getUMat(ACCESS_READ));
    UMat gout, cout11;
    other->aggregate(gcost.getUMat(ACCESS_READ), gout);
    agg->aggregate(ucost, cout11);
    other->aggregate(gcost.getUMat(ACCESS_READ), gout);
    const double d4 = maxAbsDiff(gout.getMat(ACCESS_READ), gref);
    EXPECT_LE(d4, 0.0255);
    EXPECT_LE(maxAbsDiff(cout11.getMat(ACCESS_READ), ref11), 0.0255);
    std::cout << "[ AW UMat ] max abs diff vs CPU: window 33 " << d1 << ", " << d2 << "; window 11 " << d3
              << "; grey window 9 " << d4 << std::endl;

    // A new guide replaces the device weights; a wrong size raises the CPU path's error.
    agg->setGuideImage(grey.left.getUMat(ACCESS_READ));
    agg->setWindowSize(9);
    agg->setGammaColor(17.6);
    agg->setGammaProximity(40.0);
    agg->aggregate(gcost.getUMat(ACCESS_READ), gout);
    EXPECT_LE(maxAbsDiff(gout.getMat(ACCESS_READ), gref), 0.0255);
    UMat small(40, 50, CV_32FC1, Scalar(1));
    EXPECT_THROW(agg->aggregate(small, gout), cv::Exception);
    Ptr<AdaptiveWeightsAggregator> none = AdaptiveWeightsAggregator::create();
    EXPECT_THROW(none->aggregate(ucost, gout), cv::Exception);
}

// setUseOpenCL(false): a UMat guide and UMat costs take the CPU path, bit-exact, no launch.
TEST(OCL_Aggregation, AdaptiveWeightsDisabledOpenCL)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Mat cost;
    TruncatedAbsoluteDifference::create(32)->compute(pair.left, pair.right, 18, 0.0, cost);
    Ptr<AdaptiveWeightsAggregator> cpu = AdaptiveWeightsAggregator::create();
    cpu->setGuideImage(pair.left);
    Mat ref;
    cpu->aggregate(cost, ref);
    Ptr<AdaptiveWeightsAggregator> agg = AdaptiveWeightsAggregator::create();
    UMat uguide = pair.left.getUMat(ACCESS_READ), ucost = cost.getUMat(ACCESS_READ), uout;
    cv::ocl::setUseOpenCL(false);
    const int64_t before = launches();
    agg->setGuideImage(uguide);
    agg->aggregate(ucost, uout);
    const int64_t after = launches();
    cv::ocl::setUseOpenCL(true);
    EXPECT_EQ(after, before);
    EXPECT_EQ(maxAbsDiff(uout.getMat(ACCESS_READ), ref), 0.0);
}

} // namespace
} // namespace stereoview_test
