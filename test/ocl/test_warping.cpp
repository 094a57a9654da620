// OpenCL forward and inverse warping (with hole detection) against the CPU warpers, on the
// true disparities of the synthetic scene. The device stage functions are called directly:
// the one-line hooks in forward_warping.cpp / inverse_warping.cpp route UMat calls to them.
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct WarpCase
{
    int channels;
    int depth;
    double s;
};
inline void PrintTo(const WarpCase& c, std::ostream* os) { *os << c.channels << "ch_" << (c.depth == CV_8U ? "8U" : "32F") << "_s" << c.s; }


class OCL_Warping : public ::testing::TestWithParam<WarpCase> {};

// Forward: exact (integer splat positions from the same double arithmetic, copies of pixels).
TEST_P(OCL_Warping, ForwardExact)
{
    OCL_REQUIRE_DEVICE();
    const WarpCase p = GetParam();
    Pair pair(p.channels);
    Mat L, R, D;
    pair.left.convertTo(L, p.depth);
    pair.right.convertTo(R, p.depth);
    D = pair.trueLeftDisparity.clone();
    D(Rect(10, 10, 5, 5)).setTo(INVALID_DISPARITY); // invalid pixels do not splat
    for (int source : { ForwardWarper::FROM_LEFT, ForwardWarper::FROM_RIGHT })
    {
        Ptr<ForwardWarper> fw = ForwardWarper::create(source);
        Mat v, h, vd;
        fw->warp(L, R, D, p.s, v, h, vd);
        UMat uv, uh, uvd;
        const int64_t before = launches();
        ASSERT_TRUE(cv::stereoview::detail::ocl_forwardWarp(L.getUMat(ACCESS_READ), R.getUMat(ACCESS_READ), D.getUMat(ACCESS_READ), p.s,
                                            source, uv, uh, uvd));
        EXPECT_GT(launches(), before);
        EXPECT_EQ(maxAbsDiff(uv.getMat(ACCESS_READ), v), 0.0);
        EXPECT_EQ(maxAbsDiff(uh.getMat(ACCESS_READ), h), 0.0);
        EXPECT_EQ(maxAbsDiff(uvd.getMat(ACCESS_READ), vd), 0.0);
    }
}

// Inverse: view within 1 grey level (float rounding before the rounding to 8 bits; 1e-3 for
// float images); the hole test compares a float with l, so at most 0.5 % of the mask differs.
TEST_P(OCL_Warping, InverseWithHoleDetection)
{
    OCL_REQUIRE_DEVICE();
    const WarpCase p = GetParam();
    Scene sc = layeredScene(p.channels);
    Mat l8, r8, Ds, dl, dr;
    sc.renderEnds(l8, dl, r8, dr);
    Mat tmp;
    sc.render(p.s, tmp, Ds);
    Mat L, R;
    l8.convertTo(L, p.depth);
    r8.convertTo(R, p.depth);
    Ds(Rect(40, 20, 6, 3)).setTo(INVALID_DISPARITY);
    Ptr<InverseWarper> iw = InverseWarper::create(20.0);
    Mat v, h, vd;
    iw->warp(L, R, Ds, p.s, v, h, vd);
    UMat uv, uh, uvd;
    const int64_t before = launches();
    ASSERT_TRUE(cv::stereoview::detail::ocl_inverseWarp(L.getUMat(ACCESS_READ), R.getUMat(ACCESS_READ), Ds.getUMat(ACCESS_READ), p.s,
                                        20.0, uv, uh, uvd));
    EXPECT_GT(launches(), before);
    EXPECT_LE(maxAbsDiff(uv.getMat(ACCESS_READ), v), p.depth == CV_8U ? 1.0 : 1e-3);
    EXPECT_LT(differingFraction(uh.getMat(ACCESS_READ), h), 0.005);
    EXPECT_EQ(maxAbsDiff(uvd.getMat(ACCESS_READ), vd), 0.0);
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_Warping,
                        ::testing::Values(WarpCase{ 3, CV_8U, 0.5 }, WarpCase{ 3, CV_8U, 0.3 }, WarpCase{ 1, CV_8U, 0.7 },
                                          WarpCase{ 3, CV_32F, 0.5 }, WarpCase{ 1, CV_32F, 1.0 }));

// Invalid user input falls back to the CPU path, which raises its error.
TEST(OCL_Warping, BadDisparityFallsBackToCpuError)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Mat D = pair.trueLeftDisparity.clone();
    D.at<float>(3, 3) = -0.5f;
    UMat uv, uh;
    EXPECT_FALSE(cv::stereoview::detail::ocl_forwardWarp(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ),
                                         D.getUMat(ACCESS_READ), 0.5, ForwardWarper::FROM_LEFT, uv, uh, noArray()));
    EXPECT_THROW(ForwardWarper::create()->warp(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ),
                                               D.getUMat(ACCESS_READ), 0.5, uv, uh),
                 cv::Exception);
}

} // namespace
} // namespace stereoview_test

namespace stereoview_test {
namespace {
// The public entry points route UMat calls to the kernels (CV_OCL_RUN hooks) and give the
// CPU result; with OpenCL switched off the same calls run the CPU code.
TEST(OCL_Warping, PublicEntryPointsDispatchToKernels)
{
    using namespace cv;
    using namespace cv::stereoview;
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    const Mat& D = pair.trueLeftDisparity;
    Mat v, h, vd, iv, ih, ivd;
    ForwardWarper::create()->warp(pair.left, pair.right, D, 0.5, v, h, vd);
    Mat dv = vd.clone(), fv = v.clone();
    HoleHandler::create()->handle(pair.left, pair.right, 0.5, fv, h, dv);
    InverseWarper::create()->warp(pair.left, pair.right, D, 0.3, iv, ih, ivd);

    UMat uL = pair.left.getUMat(ACCESS_READ), uR = pair.right.getUMat(ACCESS_READ), uD = D.getUMat(ACCESS_READ);
    UMat uv, uh, uvd, uiv, uih, uivd;
    int64_t before = launches();
    ForwardWarper::create()->warp(uL, uR, uD, 0.5, uv, uh, uvd);
    EXPECT_GT(launches(), before);
    EXPECT_EQ(maxAbsDiff(uv.getMat(ACCESS_READ), v), 0.0);
    EXPECT_EQ(maxAbsDiff(uh.getMat(ACCESS_READ), h), 0.0);
    before = launches();
    HoleHandler::create()->handle(uL, uR, 0.5, uv, uh, uvd);
    EXPECT_GT(launches(), before);
    EXPECT_LT(differingFraction(uv.getMat(ACCESS_READ), fv, 1.0), 0.005);
    before = launches();
    InverseWarper::create()->warp(uL, uR, uD, 0.3, uiv, uih, uivd);
    EXPECT_GT(launches(), before);
    EXPECT_LE(maxAbsDiff(uiv.getMat(ACCESS_READ), iv), 1.0);
    EXPECT_LT(differingFraction(uih.getMat(ACCESS_READ), ih), 0.005);

    ocl::setUseOpenCL(false);
    before = launches();
    UMat cv_, ch_, cvd_;
    ForwardWarper::create()->warp(uL, uR, uD, 0.5, cv_, ch_, cvd_);
    ocl::setUseOpenCL(true);
    EXPECT_EQ(launches(), before);
    EXPECT_EQ(maxAbsDiff(cv_.getMat(ACCESS_READ), v), 0.0);
}
} // namespace
} // namespace stereoview_test
