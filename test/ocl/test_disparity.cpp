// OpenCL front end (DisparityEstimator::compute with UMat): packed plane sweep, every
// aggregator, forward (s = 0) and inverse (s = 0.5) lattices, against the CPU path.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct FrontCase
{
    const char* aggregator;
    double s;
    int channels;
    bool median;
};
inline void PrintTo(const FrontCase& c, std::ostream* os) { *os << c.aggregator << "_s" << c.s << "_" << c.channels << "ch" << (c.median ? "_median" : ""); }


class OCL_Disparity : public ::testing::TestWithParam<FrontCase> {};

// Tolerance: disparities are identical except where two planes' aggregated costs are equal
// up to float rounding (different summation order): at most 0.5 % of the pixels differ.
TEST_P(OCL_Disparity, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const FrontCase p = GetParam();
    Pair pair(p.channels);
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(p.aggregator), 32, 32, p.median);
    Mat ref;
    est->compute(pair.left, pair.right, ref, p.s);
    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), ud;
    const int64_t before = launches();
    est->compute(uL, uR, ud, p.s);
    const int64_t n = launches() - before;
    EXPECT_GE(n, 4 * 3) << "expected at least cost + aggregation + WTA per group of eight planes";
    ASSERT_EQ(ud.type(), CV_32FC1);
    const Mat d = ud.getMat(ACCESS_READ);
    const double frac = differingFraction(d, ref);
    EXPECT_LT(frac, 0.005) << p.aggregator << " s=" << p.s;
    EXPECT_EQ(est->getLastNumDisparities(), 32);
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_Disparity,
                        ::testing::Values(FrontCase{ "sq", 0.0, 3, true }, FrontCase{ "sq", 0.5, 3, true },
                                          FrontCase{ "sh", 0.0, 3, true }, FrontCase{ "sh", 0.5, 3, true },
                                          FrontCase{ "bo", 0.0, 3, true }, FrontCase{ "bo", 0.5, 3, true },
                                          FrontCase{ "tr", 0.0, 3, true }, FrontCase{ "tr", 0.5, 3, true },
                                          FrontCase{ "aw", 0.0, 3, true }, FrontCase{ "aw", 0.5, 3, true },
                                          FrontCase{ "sq", 0.3, 1, false }, FrontCase{ "tr", 0.5, 1, false },
                                          FrontCase{ "aw", 0.0, 1, true },
                                          // s = 1 (right lattice broadcast) and s off the lattice
                                          // in colour (tad_cost_x4)
                                          FrontCase{ "sq", 1.0, 3, true }, FrontCase{ "tr", 0.3, 3, true },
                                          FrontCase{ "sq", 0.7, 3, false }));

// Numbers of disparities not a multiple of the packing (8 lanes): the spare lanes must not
// win, on and off the sample lattice.
TEST(OCL_Disparity, RangeNotMultipleOfPacking)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    for (int S : { 1, 5, 13, 27 })
        for (double s : { 0.0, 0.5, 0.4 })
    {
        Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sq"), S);
        Mat ref;
        est->compute(pair.left, pair.right, ref, s);
        UMat ud;
        est->compute(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), ud, s);
        const Mat d = ud.getMat(ACCESS_READ);
        double mx = 0;
        minMaxLoc(d, nullptr, &mx);
        EXPECT_LE(mx, S - 1);
        EXPECT_LT(differingFraction(d, ref), 0.005) << "S=" << S << " s=" << s;
    }
}

} // namespace
} // namespace stereoview_test
