// Warping, what the forward and the inverse warper share: the factory checks and the input checks
// of Warper::warp() on both. The per-warper tests are in test_forward_warping.cpp and
// test_inverse_warping.cpp, the UMat ones in ocl/test_warping.cpp.
#include "test_validation_common.hpp"

// Input validation (Validation_*, helpers in test_validation_common.hpp).
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_Warping, factories)
{
    for (int src : { -1, 2, 100 })
    {
        EXPECT_CV_ERROR(ForwardWarper::create(src), "source = ", "FROM_LEFT", "FROM_RIGHT");
        EXPECT_CV_ERROR(ForwardWarper::create()->setSource(src), "source = ", "FROM_LEFT", "FROM_RIGHT");
    }
    for (double l : { -1.0, kNaN, kInf })
    {
        EXPECT_CV_ERROR(InverseWarper::create(l), "colorThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(InverseWarper::create()->setColorThreshold(l), "colorThreshold = ", "finite and >= 0");
    }
}

TEST(Validation_Warping, warp)
{
    const Size sz(32, 24);
    std::vector<Ptr<Warper>> warpers = { ForwardWarper::create(ForwardWarper::FROM_LEFT),
                                         ForwardWarper::create(ForwardWarper::FROM_RIGHT), InverseWarper::create() };
    Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2);
    Mat D(sz, CV_32F, Scalar(4)), view, holes, vd;
    for (const Ptr<Warper>& w : warpers)
    {
        SCOPED_TRACE(w->getDefaultName());
        checkPairRejected([&](const Mat& a, const Mat& b) { w->warp(a, b, D, 0.5, view, holes, vd); }, "warp");
        checkPositionRejected([&](double s) { w->warp(l, r, D, s, view, holes, vd); }, "warp");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(), 0.5, view, holes), "disparity", "is empty");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(Size(31, 24), CV_32F, Scalar(1)), 0.5, view, holes), "disparity",
                        "is 31x24 but the images are 32x24");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(Size(32, 23), CV_16S, Scalar(16)), 0.5, view, holes), "disparity",
                        "is 32x23 but the images are 32x24");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(sz, CV_8U, Scalar(1)), 0.5, view, holes), "disparity",
                        "accepted: CV_32FC1 (pixels) or CV_16SC1");
        EXPECT_CV_ERROR(w->warp(l, r, Mat(sz, CV_32FC2, Scalar(1)), 0.5, view, holes), "disparity",
                        "accepted: CV_32FC1 (pixels) or CV_16SC1");
        for (float bad : { -2.f, -1.5f, -0.25f, (float)kNaN, (float)kInf, -(float)kInf })
        {
            SCOPED_TRACE(bad);
            Mat d = D.clone();
            d.at<float>(7, 9) = bad;
            EXPECT_CV_ERROR(w->warp(l, r, d, 0.5, view, holes), "(9, 7)", "finite and >= 0");
        }
        for (float beyond : { 32.f, 33.f, 1e6f, FLT_MAX })
        {
            SCOPED_TRACE(beyond);
            Mat d = D.clone();
            d.at<float>(0, 0) = beyond;
            EXPECT_CV_ERROR(w->warp(l, r, d, 0.5, view, holes), "disparity", "beyond the disparity range 0..32");
        }
        Mat d16(sz, CV_16S, Scalar(32 * 16)); // 32 px: beyond too
        EXPECT_CV_ERROR(w->warp(l, r, d16, 0.5, view, holes), "beyond the disparity range 0..32");
        Mat okd = D.clone();
        okd.at<float>(1, 1) = INVALID_DISPARITY;
        okd.at<float>(2, 2) = 31.9f;
        EXPECT_NO_THROW(w->warp(l, r, okd, 0.5, view, holes, vd));
    }
}

} // namespace
} // namespace stereoview_test
