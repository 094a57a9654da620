// OpenCL path of TruncatedAbsoluteDifference::compute(): UMat against Mat.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct CostCase
{
    int channels;
    int depth;
    double s;
    int d;
};
inline void PrintTo(const CostCase& c, std::ostream* os) { *os << c.channels << "ch_" << (c.depth == CV_8U ? "8U" : "32F") << "_s" << c.s << "_d" << c.d; }


class OCL_MatchingCost : public ::testing::TestWithParam<CostCase> {};

// Tolerance: the kernel contracts a*b+c into fma where the CPU SIMD code may round twice;
// costs are in 0..255, so 1e-3 is a few float ulps.
TEST_P(OCL_MatchingCost, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const CostCase p = GetParam();
    Pair pair(p.channels);
    Mat L, R;
    pair.left.convertTo(L, p.depth);
    pair.right.convertTo(R, p.depth);
    Ptr<TruncatedAbsoluteDifference> tad = TruncatedAbsoluteDifference::create(32);
    Mat ref;
    tad->compute(L, R, p.d, p.s, ref);
    UMat uL = L.getUMat(ACCESS_READ), uR = R.getUMat(ACCESS_READ), ucost;
    const int64_t before = launches();
    tad->compute(uL, uR, p.d, p.s, ucost);
    EXPECT_GT(launches(), before) << "the OpenCL kernel did not run";
    ASSERT_EQ(ucost.type(), CV_32FC1);
    EXPECT_LE(maxAbsDiff(ucost.getMat(ACCESS_READ), ref), 1e-3);
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_MatchingCost,
                        ::testing::Values(CostCase{ 3, CV_8U, 0.0, 0 }, CostCase{ 3, CV_8U, 0.0, 13 },
                                          CostCase{ 3, CV_8U, 0.5, 7 }, CostCase{ 3, CV_8U, 0.3, 20 },
                                          CostCase{ 1, CV_8U, 0.5, 9 }, CostCase{ 3, CV_32F, 0.5, 11 },
                                          CostCase{ 1, CV_32F, 1.0, 26 }));

} // namespace
} // namespace stereoview_test
