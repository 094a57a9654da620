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
                                          FrontCase{ "sq", 0.7, 3, false },
                                          // semi-global: its own volume kernels (sgm_*)
                                          FrontCase{ "sgm", 0.0, 3, true }, FrontCase{ "sgm", 0.5, 3, true },
                                          FrontCase{ "sgm", 0.3, 1, false }, FrontCase{ "sgm", 1.0, 3, true }));

// The front end's derivative term on the device (luma_derivative, tad_cost_x4 on the derivative,
// blend_cost per group of planes) against the CPU band sweep, every paper aggregator, on and off
// the sample lattice: the same tolerance as UMatMatchesMat (ties under float rounding).
TEST(OCL_Disparity, DerivativeTermMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    double worst = 0;
    for (const char* name : { "sq", "sh", "bo", "tr", "aw" })
        for (double s : { 0.0, 0.5, 0.3 })
        {
            Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(name), 32, 32, true);
            est->setDerivativeWeight(0.5);
            Mat ref, tadOnly;
            est->compute(pair.left, pair.right, ref, s);
            UMat ud;
            const int64_t before = launches();
            est->compute(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), ud, s);
            // two derivative images, then per group of eight planes: TAD, TAD', blend, aggregation
            EXPECT_GE(launches() - before, 2 + 4 * 4) << name;
            const double frac = differingFraction(ud.getMat(ACCESS_READ), ref);
            worst = std::max(worst, frac);
            EXPECT_LT(frac, 0.005) << name << " s=" << s;
            est->setDerivativeWeight(0.0);
            est->compute(pair.left, pair.right, tadOnly, s);
            EXPECT_GT(differingFraction(tadOnly, ref), 0.0) << name << " s=" << s;
        }
    std::printf("derivative term UMat vs Mat: at most %.3f %% of the disparities differ\n", 100 * worst);
}

// Sub-pixel refinement on the device (wta_store with -D SUBPIXEL, subpixel_fit) against the CPU:
// where the integer winner agrees, the sub-pixel values agree to float rounding of the
// aggregated costs (different summation order); the winners differ only on ties, as above.
TEST(OCL_Disparity, SubpixelMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    double worst = 0, worstSgm = 0;
    for (const String& name : getCostAggregatorNames())
        for (double s : { 0.0, 0.5, 0.3 })
            for (int S : { 32, 13 })
            {
                Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(name), S, 32, false);
                est->setSubpixelRefinement(true);
                Mat ref;
                est->compute(pair.left, pair.right, ref, s);
                UMat ud;
                const int64_t before = launches();
                est->compute(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), ud, s);
                EXPECT_GT(launches() - before, 0);
                const Mat d = ud.getMat(ACCESS_READ);
                Mat rounded = abs(d - ref) < 0.51; // the same integer winner
                EXPECT_LT(1.0 - countNonZero(rounded) / (double)d.total(), 0.005) << name << " s=" << s << " S=" << S;
                Mat diff = abs(d - ref);
                diff.setTo(0, ~rounded);
                double mx = 0;
                minMaxLoc(diff, nullptr, &mx);
                // measured worst 1.4e-4 for the paper's five (float rounding of the aggregated costs);
                // sgm: 0 on PoCL (its 8-bit costs come from the same sums in the same order: the
                // CPU's cost window adds its taps as box_vertical and box_horizontal do; before
                // that, a cost rounded across a half moved the path sums by whole units, 1.27e-2)
                const bool sgm = name == "sgm";
                (sgm ? worstSgm : worst) = std::max(sgm ? worstSgm : worst, mx);
                EXPECT_LT(mx, 2e-3) << name << " s=" << s << " S=" << S;
                // and the values are sub-pixel: most winners have a fractional part on the device too
                int fractional = 0;
                for (int y = 0; y < d.rows; y++)
                    for (int x = 0; x < d.cols; x++)
                        fractional += d.at<float>(y, x) != std::floor(d.at<float>(y, x));
                EXPECT_GT(fractional, (int)d.total() / 2) << name << " s=" << s << " S=" << S;
            }
    std::printf("sub-pixel UMat vs Mat, same winner: max |difference| %.2e (sgm %.2e)\n", worst, worstSgm);
}

// The semi-global paths on the device (sgm_path: one work-item per line, 16 lanes per vector)
// against the CPU's, for 4 and 8 paths, constant and adapted P2, a window of 1 and 5, the TAD
// alone and blended with the derivative TAD (luma_derivative, blend_cost), on the left
// lattice (s = 0: whole-pixel samples, so both paths round the same cost values to 8 bits
// except where a float ulp crosses a half) and off it. Measured on PoCL: identical in every case
// (printed); bound 0.1 %, for devices whose cost rounds a few values across a half.
TEST(OCL_SemiGlobal, PathsMatchCpu)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    double worst = 0;
    for (int paths : { 4, 8 })
        for (double gamma : { 0.0, 64.0 })
            for (int window : { 1, 5 })
                for (double w : { 0.0, 0.5 })
                    for (double s : { 0.0, 0.5 })
                    {
                        Ptr<DisparityEstimator> est = DisparityEstimator::create(
                            SemiGlobalAggregator::create(paths, 16, 1024, gamma, window, w, 3), 27, 32, false);
                        Mat ref;
                        est->compute(pair.left, pair.right, ref, s);
                        UMat ud;
                        const int64_t before = launches();
                        est->compute(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), ud, s);
                        // cost: 4 groups of 8 planes (TAD, box pair, store; with the derivative two
                        // derivative images, then TAD' and the blend per group), then one launch per
                        // path and the WTA
                        EXPECT_GE(launches() - before, 4 * 2 + paths + 1 + (w > 0 ? 2 + 4 * 2 : 0));
                        const double frac = differingFraction(ud.getMat(ACCESS_READ), ref);
                        worst = std::max(worst, frac);
                        EXPECT_LT(frac, 0.001) << paths << " paths, gamma " << gamma << ", window " << window
                                               << ", w " << w << ", s=" << s;
                    }
    std::printf("sgm UMat vs Mat: at most %.3f %% of the disparities differ\n", 100 * worst);
}

// Numbers of disparities not a multiple of the packing (8 lanes): the spare lanes must not
// win, on and off the sample lattice.
TEST(OCL_Disparity, RangeNotMultipleOfPacking)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    for (const char* name : { "sq", "sgm" })
    for (int S : { 1, 5, 13, 27 })
        for (double s : { 0.0, 0.5, 0.4 })
    {
        Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator(name), S);
        Mat ref;
        est->compute(pair.left, pair.right, ref, s);
        UMat ud;
        est->compute(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), ud, s);
        const Mat d = ud.getMat(ACCESS_READ);
        double mx = 0;
        minMaxLoc(d, nullptr, &mx);
        EXPECT_LE(mx, S - 1);
        EXPECT_LT(differingFraction(d, ref), 0.005) << name << " S=" << S << " s=" << s;
    }
}

} // namespace
} // namespace stereoview_test
