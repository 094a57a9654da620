// OpenCL path of selectWinnerTakesAll() and refineDisparityMedian(): UMat against Mat.
#include "ocl_test_common.hpp"
#include <cfloat>

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

// Exact: a comparison and a copy per pixel; ties (equal costs, generated on purpose by the
// quantised planes) keep the smaller disparity on both paths.
TEST(OCL_DisparitySelection, WinnerTakesAllExact)
{
    OCL_REQUIRE_DEVICE();
    const Size size(97, 61);
    Mat best(size, CV_32F, Scalar(FLT_MAX)), disp(size, CV_32F, Scalar(0));
    UMat ubest, udisp;
    best.copyTo(ubest);
    disp.copyTo(udisp);
    RNG rng(7);
    const int64_t before = launches();
    for (int d = 0; d < 12; d++)
    {
        Mat cost(size, CV_32F);
        rng.fill(cost, RNG::UNIFORM, 0, 8);
        cost.convertTo(cost, CV_32S);
        cost.convertTo(cost, CV_32F); // integers 0..7: many exact ties
        selectWinnerTakesAll(cost, d, best, disp);
        selectWinnerTakesAll(cost.getUMat(ACCESS_READ), d, ubest, udisp);
    }
    EXPECT_GE(launches() - before, 12);
    EXPECT_EQ(maxAbsDiff(ubest.getMat(ACCESS_READ), best), 0.0);
    EXPECT_EQ(maxAbsDiff(udisp.getMat(ACCESS_READ), disp), 0.0);
}

// Exact: the median of nine floats, border replicated like cv::medianBlur.
TEST(OCL_DisparityRefinement, MedianExact)
{
    OCL_REQUIRE_DEVICE();
    Mat d(73, 101, CV_32F);
    RNG(3).fill(d, RNG::UNIFORM, 0, 40);
    Mat ref;
    refineDisparityMedian(d, ref);
    UMat out;
    const int64_t before = launches();
    refineDisparityMedian(d.getUMat(ACCESS_READ), out);
    EXPECT_GT(launches(), before);
    EXPECT_EQ(maxAbsDiff(out.getMat(ACCESS_READ), ref), 0.0);
}

} // namespace
} // namespace stereoview_test
