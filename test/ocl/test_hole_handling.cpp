// OpenCL hole handling against the CPU HoleHandler, on the holes of both warping paths.
// The device stage function is called directly (the one-line hook in hole_handling.cpp routes
// UMat calls to it).
#include "ocl_test_common.hpp"

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct HoleCase
{
    int channels;
    int depth;
    double s;
    bool forward;
    int borderWidth;
    int fillMethod; // HoleHandler::FillMethod
    bool smooth;    // HoleHandler::setBoundarySmoothing (false when not listed)
};
inline void PrintTo(const HoleCase& c, std::ostream* os) { *os << c.channels << "ch_" << (c.depth == CV_8U ? "8U" : "32F") << "_s" << c.s << (c.forward ? "_forward" : "_inverse") << "_bw" << c.borderWidth << (c.fillMethod ? "_view" : "_cameras") << (c.smooth ? "_smooth" : ""); }


class OCL_HoleHandling : public ::testing::TestWithParam<HoleCase> {};

// Tolerance: the fill is the CPU algorithm per row; the colour match compares float sums, so
// a near-tie may pick another candidate: at most 0.5 % of the pixels differ by more than one
// grey level, and the border width is identical.
TEST_P(OCL_HoleHandling, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const HoleCase p = GetParam();
    Pair pair(p.channels);
    Mat L, R;
    pair.left.convertTo(L, p.depth);
    pair.right.convertTo(R, p.depth);
    Mat v, h, vd;
    if (p.forward)
        ForwardWarper::create()->warp(L, R, pair.trueLeftDisparity, p.s, v, h, vd);
    else
    {
        Mat Ds = pair.trueLeftDisparity.clone(); // deliberately wrong for the view: many holes
        InverseWarper::create(20.0)->warp(L, R, Ds, p.s, v, h, vd);
    }
    ASSERT_GT(countNonZero(h), 0);
    Ptr<HoleHandler> hh = HoleHandler::create(p.borderWidth, 2.0);
    hh->setFillMethod(p.fillMethod);
    hh->setBoundarySmoothing(p.smooth);
    Mat cpuView = v.clone(), cd = vd.clone();
    hh->handle(L, R, p.s, cpuView, h, cd);
    UMat uv, ud;
    v.copyTo(uv);
    vd.copyTo(ud);
    int bw = -2;
    const int64_t before = launches();
    ASSERT_TRUE(cv::stereoview::detail::ocl_handleHoles(L.getUMat(ACCESS_READ), R.getUMat(ACCESS_READ), p.s, uv, h.getUMat(ACCESS_READ),
                                        ud, p.borderWidth, 2.0, &bw, p.fillMethod, p.smooth));
    EXPECT_GT(launches(), before);
    EXPECT_EQ(bw, hh->getLastBorderWidth());
    EXPECT_LT(differingFraction(uv.getMat(ACCESS_READ), cpuView, 1.0), 0.005);
    EXPECT_LT(differingFraction(ud.getMat(ACCESS_READ), cd, 1e-4), 0.005);
    if (p.smooth && p.s > 0.0 && p.s < 1.0)
    {
        // the smoothing had something to do: the view differs from the one without it
        hh->setBoundarySmoothing(false);
        Mat plain = v.clone(), pd = vd.clone();
        hh->handle(L, R, p.s, plain, h, pd);
        const double f = differingFraction(cpuView, plain, 0.5);
        std::cout << "[ holes ] smoothed pixels: " << f << std::endl;
        EXPECT_GT(f, 0.005);
    }
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_HoleHandling,
                        ::testing::Values(HoleCase{ 3, CV_8U, 0.5, true, -1, 0 }, HoleCase{ 3, CV_8U, 0.3, true, 12, 0 },
                                          HoleCase{ 1, CV_8U, 0.5, false, -1, 0 }, HoleCase{ 3, CV_32F, 0.5, false, -1, 0 },
                                          HoleCase{ 3, CV_8U, 0.8, false, 0, 0 },
                                          // s = 0 and 1: the view is a camera, every lookup
                                          // goes to that image (found by synthesizeViews tests)
                                          HoleCase{ 3, CV_8U, 0.0, false, -1, 0 }, HoleCase{ 3, CV_8U, 1.0, false, -1, 0 },
                                          HoleCase{ 1, CV_32F, 1.0, false, 8, 0 },
                                          // FILL_FROM_VIEW_BACKGROUND (hole_fill_view after hole_fill)
                                          HoleCase{ 3, CV_8U, 0.5, true, -1, 1 }, HoleCase{ 3, CV_8U, 0.3, false, -1, 1 },
                                          HoleCase{ 1, CV_32F, 0.5, false, -1, 1 }, HoleCase{ 3, CV_8U, 1.0, true, -1, 1 },
                                          // boundary smoothing after either fill (hole_smooth_boundaries)
                                          HoleCase{ 3, CV_8U, 0.5, true, -1, 1, true }, HoleCase{ 3, CV_8U, 0.3, false, -1, 0, true },
                                          HoleCase{ 1, CV_32F, 0.5, true, -1, 0, true }, HoleCase{ 3, CV_32F, 0.7, false, -1, 1, true },
                                          HoleCase{ 3, CV_8U, 1.0, true, -1, 1, true }));

} // namespace
} // namespace stereoview_test
