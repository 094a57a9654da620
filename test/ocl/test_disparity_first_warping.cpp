// OpenCL disparity-first renderer (DisparityFirstWarper::warp with UMat, and the
// DISPARITY_FIRST_WARPING chain) against the CPU path, on the true D0, D1 of the synthetic
// scene and on estimated ones.
#include "ocl_test_common.hpp"
#include "warping.hpp" // detail::crossCheckDisparities(Device)

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

struct DfwCase
{
    int channels;
    int depth;
    double s;
    bool withD1;
    int interpolation;
    bool photometricHoles;
    double mixedPixelThreshold; // 6: the default (no member initialiser: an aggregate in C++11)
};
inline void PrintTo(const DfwCase& c, std::ostream* os)
{
    *os << c.channels << "ch_" << (c.depth == CV_8U ? "8U" : "32F") << "_s" << c.s << (c.withD1 ? "_D0D1" : "_D0")
        << (c.interpolation == INTER_CUBIC ? "_cubic" : "_linear") << (c.photometricHoles ? "_photometric" : "")
        << "_mixed" << c.mixedPixelThreshold;
}

class OCL_DisparityFirstWarping : public ::testing::TestWithParam<DfwCase> {};

// Tolerances: the projection and crack closing are the CPU's row code, so Ds is identical; the
// texture is the CPU's per-pixel arithmetic, which the CPU runs with SIMD (fma in the colour
// test): at most one grey level apart on all but 0.5 % of the pixels, holes identical but for
// 0.5 % (a colour test that sits on its threshold). Measured: printed per case.
TEST_P(OCL_DisparityFirstWarping, UMatMatchesMat)
{
    OCL_REQUIRE_DEVICE();
    const DfwCase p = GetParam();
    const Scene sc = layeredScene(p.channels, Size(192, 144));
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    I0.convertTo(I0, p.depth);
    I1.convertTo(I1, p.depth);
    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create(p.photometricHoles ? 40.0 : 80.0, 2.0, p.interpolation);
    w->setPhotometricHoles(p.photometricHoles);
    w->setMixedPixelThreshold(p.mixedPixelThreshold);
    Mat v, h, ds;
    w->warp(I0, I1, D0, p.withD1 ? D1 : Mat(), p.s, v, h, ds);
    if (p.mixedPixelThreshold > 0.0 && p.s > 0.0 && p.s < 1.0 && p.withD1)
    {
        // the scene's depth steps (8 to 22 px) have mixed pixels, and with D0, D1 dropping them
        // changes the view here (measured; with D0 alone the right map often renders the same
        // colours where they were): the device rule is compared against the CPU's
        Ptr<DisparityFirstWarper> off = DisparityFirstWarper::create(w->getColorThreshold(), 2.0, p.interpolation);
        off->setPhotometricHoles(p.photometricHoles);
        off->setMixedPixelThreshold(0.0);
        Mat v0, h0;
        off->warp(I0, I1, D0, p.withD1 ? D1 : Mat(), p.s, v0, h0);
        EXPECT_GT(differingFraction(h0, h) + differingFraction(v0, v, 0.0), 0.0) << "no mixed pixel dropped";
    }

    UMat uI0 = I0.getUMat(ACCESS_READ), uI1 = I1.getUMat(ACCESS_READ), uD0 = D0.getUMat(ACCESS_READ),
         uD1 = D1.getUMat(ACCESS_READ), uv, uh, uds;
    const int64_t before = launches();
    w->warp(uI0, uI1, uD0, p.withD1 ? uD1 : UMat(), p.s, uv, uh, uds);
    EXPECT_GT(launches() - before, 0) << "the renderer did not run on the device";
    ASSERT_EQ(uv.type(), v.type());
    const double fv = differingFraction(uv.getMat(ACCESS_READ), v, 1.0);
    const double fh = differingFraction(uh.getMat(ACCESS_READ), h);
    const double fd = differingFraction(uds.getMat(ACCESS_READ), ds);
    std::printf("view %.4f %% > 1 level, holes %.4f %%, Ds %.4f %% differ (holes %d)\n", 100 * fv, 100 * fh, 100 * fd,
                countNonZero(h));
    EXPECT_LT(fv, 0.005);
    EXPECT_LT(fh, 0.005);
    EXPECT_LT(fd, 0.005);
    if (p.s == 0.0 || p.s == 1.0) // the inputs back, exactly
    {
        EXPECT_EQ(maxAbsDiff(uv.getMat(ACCESS_READ), p.s == 0.0 ? I0 : I1), 0.0);
        EXPECT_EQ(countNonZero(uh.getMat(ACCESS_READ)), 0);
    }
}

INSTANTIATE_TEST_CASE_P(OCL, OCL_DisparityFirstWarping,
                        ::testing::Values(DfwCase{ 3, CV_8U, 0.5, true, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_8U, 0.3, true, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_8U, 0.7, false, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_32F, 0.5, true, INTER_LINEAR, false, 6.0 },
                                          DfwCase{ 1, CV_8U, 0.25, true, INTER_LINEAR, false, 6.0 },
                                          DfwCase{ 1, CV_32F, 0.5, false, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_8U, 0.0, true, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_8U, 1.0, true, INTER_CUBIC, false, 6.0 },
                                          DfwCase{ 3, CV_8U, 1.0, false, INTER_LINEAR, false, 6.0 },
                                          // photometric holes (at the half-occlusions here)
                                          DfwCase{ 3, CV_8U, 0.5, true, INTER_CUBIC, true, 6.0 },
                                          DfwCase{ 1, CV_32F, 0.3, true, INTER_LINEAR, true, 6.0 },
                                          DfwCase{ 3, CV_8U, 0.6, false, INTER_CUBIC, true, 6.0 },
                                          // mixed pixels kept (setMixedPixelThreshold(0))
                                          DfwCase{ 3, CV_8U, 0.5, true, INTER_CUBIC, false, 0.0 },
                                          DfwCase{ 1, CV_32F, 0.3, false, INTER_LINEAR, true, 0.0 }));

//! The pixels of an image as the device holds them (to_pixels(): float4 B, G, R, 0, or float).
static UMat devicePixels(const Mat& I)
{
    Mat f, p;
    I.convertTo(f, CV_32F);
    if (f.channels() == 3)
        cvtColor(f, p, COLOR_BGR2BGRA);
    else
        p = f;
    return p.getUMat(ACCESS_READ).clone();
}

// The left-right check on the device (estimated maps have inconsistent pixels): the checked maps
// are the CPU's exactly (the same comparisons on the same floats, the same row fill, the same
// silhouette rule with the cameras' pixels).
TEST(OCL_DisparityFirstWarping, CrossCheckExact)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sq"), 32);
    Mat D0, D1;
    est->compute(pair.left, pair.right, D0, 0.0);
    est->compute(pair.right, pair.left, D1, 0.0); // a stand-in right map: many inconsistencies
    Mat c0 = D0.clone(), c1 = D1.clone(), b0 = D0.clone(), b1 = D1.clone();
    cv::stereoview::detail::crossCheckDisparities(c0, c1, 2.f, pair.left, pair.right);
    cv::stereoview::detail::crossCheckDisparities(b0, b1, 2.f, Mat(), Mat()); // the background throughout
    ASSERT_GT(norm(c0, D0, NORM_INF), 0.0) << "the check rejected nothing: the test shows nothing";
    ASSERT_GT(norm(c0, b0, NORM_INF) + norm(c1, b1, NORM_INF), 0.0) << "no silhouette: the test shows nothing";
    UMat u0, u1;
    ASSERT_TRUE(cv::stereoview::detail::crossCheckDisparitiesDevice(D0.getUMat(ACCESS_READ), D1.getUMat(ACCESS_READ),
                                                                    2.f, devicePixels(pair.left),
                                                                    devicePixels(pair.right), u0, u1));
    EXPECT_EQ(maxAbsDiff(u0.getMat(ACCESS_READ), c0), 0.0);
    EXPECT_EQ(maxAbsDiff(u1.getMat(ACCESS_READ), c1), 0.0);
}

// Unknown disparities on the device (setFillInvalid, default on): the filled map is the CPU's
// exactly (the same row fill), and the public warp() with invalid blocks in D0 and D1 agrees
// with the CPU path within UMatMatchesMat's tolerances.
TEST(OCL_DisparityFirstWarping, FillInvalidMatchesCpu)
{
    OCL_REQUIRE_DEVICE();
    const Scene sc = layeredScene(3, Size(192, 144));
    Mat I0, D0, I1, D1;
    sc.renderEnds(I0, D0, I1, D1);
    RNG rng(11);
    for (int i = 0; i < 30; i++) // blocks of unknown truth, some at the image borders
    {
        const int w = rng.uniform(1, 14), h = rng.uniform(1, 10);
        const Rect r(rng.uniform(-4, D0.cols - w + 4), rng.uniform(0, D0.rows - h), w, h);
        const Rect in = r & Rect(0, 0, D0.cols, D0.rows);
        (i % 2 ? D0 : D1)(in).setTo(INVALID_DISPARITY);
    }
    // unknown runs on the side of each depth step where the camera has no half-occlusions (D0:
    // right of a nearer surface, D1: left of it), which take the silhouette rule
    int edgeRuns = 0;
    for (int y = 20; y < D0.rows; y += 9)
        for (int x = 1; x + 4 < D0.cols; x++)
        {
            float* d0 = D0.ptr<float>(y);
            float* d1 = D1.ptr<float>(y);
            if (d0[x - 1] >= 0.f && d0[x] >= 0.f && d0[x - 1] - d0[x] > 3.f)
            {
                std::fill(d0 + x, d0 + x + 3, INVALID_DISPARITY);
                edgeRuns++;
            }
            if (d1[x + 3] >= 0.f && d1[x + 2] >= 0.f && d1[x + 3] - d1[x + 2] > 3.f)
                std::fill(d1 + x, d1 + x + 3, INVALID_DISPARITY);
        }
    ASSERT_GT(edgeRuns, 5) << "the scene has no depth steps";
    D0.row(7).setTo(INVALID_DISPARITY); // a row with nothing valid stays invalid
    const UMat pix0 = devicePixels(I0), pix1 = devicePixels(I1);
    Mat f0 = D0.clone();
    cv::stereoview::detail::fillInvalidDisparities(f0, I0, false, 0.f);
    ASSERT_EQ(countNonZero(f0 < 0), D0.cols) << "only row 7 stays invalid";
    UMat uf0;
    ASSERT_TRUE(cv::stereoview::detail::fillInvalidDisparitiesDevice(D0.getUMat(ACCESS_READ), pix0, false, 0.f, uf0));
    EXPECT_EQ(maxAbsDiff(uf0.getMat(ACCESS_READ), f0), 0.0);
    // runs on the occluding side of a depth edge: the silhouette by colour first, for each
    // camera its own side
    for (int right = 0; right < 2; right++)
    {
        const Mat& D = right ? D1 : D0;
        Mat f = D.clone(), plain = D.clone();
        cv::stereoview::detail::fillInvalidDisparities(f, right ? I1 : I0, right != 0, 2.f);
        cv::stereoview::detail::fillInvalidDisparities(plain, Mat(), right != 0, 2.f);
        EXPECT_GT(countNonZero(f != plain), 0) << "no run lay on an edge: the test shows nothing";
        UMat uf;
        ASSERT_TRUE(cv::stereoview::detail::fillInvalidDisparitiesDevice(D.getUMat(ACCESS_READ), right ? pix1 : pix0,
                                                                         right != 0, 2.f, uf));
        EXPECT_EQ(maxAbsDiff(uf.getMat(ACCESS_READ), f), 0.0) << "camera " << right;
    }

    Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create();
    Mat v, h, ds;
    w->warp(I0, I1, D0, D1, 0.5, v, h, ds);
    UMat uv, uh, uds;
    const int64_t before = launches();
    w->warp(I0.getUMat(ACCESS_READ), I1.getUMat(ACCESS_READ), D0.getUMat(ACCESS_READ), D1.getUMat(ACCESS_READ), 0.5, uv,
            uh, uds);
    EXPECT_GT(launches() - before, 0) << "the renderer did not run on the device";
    EXPECT_LT(differingFraction(uv.getMat(ACCESS_READ), v, 1.0), 0.005);
    EXPECT_LT(differingFraction(uh.getMat(ACCESS_READ), h), 0.005);
    EXPECT_LT(differingFraction(uds.getMat(ACCESS_READ), ds), 0.005);
}

// Without D1, the colour test of the right camera's map made from D0
// (setRightConsistencyThreshold, default 15) on the device, on a scene without and one with a
// surface that only the right camera sees: the map the warper returns at s = 1
// is the CPU's but for a comparison that sits on the threshold (the CPU path may fuse the
// luma weights' multiply-adds), and on a box that only the right camera sees (the CPU test
// RightConsistencyFindsWhatOnlyTheRightCameraSees) the view's strip gets the box's disparity
// where the CPU's does.
TEST(OCL_DisparityFirstWarping, RightConsistencyMatchesCpu)
{
    OCL_REQUIRE_DEVICE();
    const Scene scenes[2] = { layeredScene(3, Size(192, 144)), boxBeyondTheLeftBorder() };
    for (int k = 0; k < 2; k++)
    {
        Mat I0, D0, I1, D1;
        scenes[k].renderEnds(I0, D0, I1, D1);
        const UMat uI0 = I0.getUMat(ACCESS_READ), uI1 = I1.getUMat(ACCESS_READ), uD0 = D0.getUMat(ACCESS_READ);
        Ptr<DisparityFirstWarper> w = DisparityFirstWarper::create(80.0, 2.0, INTER_LINEAR);
        for (double s : { 1.0, 0.5 })
        {
            Mat v, h, ds, v0, h0, ds0;
            w->setRightConsistencyThreshold(0.0);
            w->warp(I0, I1, D0, s, v0, h0, ds0);
            w->setRightConsistencyThreshold(15.0);
            w->warp(I0, I1, D0, s, v, h, ds);
            // the layered scene's inputs are exact and its surfaces all in D0: nothing to drop
            // there; the box's four wrongly projected columns are dropped
            if (k == 0)
                EXPECT_EQ(differingFraction(ds0, ds), 0.0) << "s " << s << ": a consistent pixel dropped";
            else
                EXPECT_GT(differingFraction(ds0, ds), 0.0) << "s " << s << ": the test dropped nothing";
            UMat uv, uh, uds;
            const int64_t before = launches();
            w->warp(uI0, uI1, uD0, s, uv, uh, uds);
            EXPECT_GT(launches() - before, 0) << "the renderer did not run on the device";
            const Mat dds = uds.getMat(ACCESS_READ);
            EXPECT_LT(differingFraction(dds, ds), 0.005) << "scene " << k << " s " << s;
            EXPECT_LT(differingFraction(uv.getMat(ACCESS_READ), v, 1.0), 0.005) << "scene " << k << " s " << s;
            if (k == 1 && s == 0.5)
            {
                const Rect strip(154, 0, 6, 48);
                EXPECT_EQ(countNonZero(dds(strip) == 12.f), countNonZero(ds(strip) == 12.f));
                EXPECT_GE(countNonZero(dds(strip) == 12.f), strip.area() * 7 / 10);
            }
        }
    }
}

// The whole chain in DISPARITY_FIRST_WARPING mode on UMat: D0 and D1 estimated on the device,
// checked once, every view rendered and hole-filled there. Tolerances as OCL_Synthesis.
TEST(OCL_DisparityFirstWarping, ChainMatchesCpu)
{
    OCL_REQUIRE_DEVICE();
    Pair pair(3);
    for (const char* a : { "sq", "aw", "sgm" })
    {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(a), DISPARITY_FIRST_WARPING, 32);
        const std::vector<double> positions = { 0.25, 0.5, 0.75 };
        std::vector<Mat> views;
        vs->synthesizeViews(pair.left, pair.right, positions, views);
        std::vector<UMat> uviews;
        const int64_t before = launches();
        vs->synthesizeViews(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), positions, uviews);
        EXPECT_GT(launches() - before, 10) << a << ": the chain did not run on the device";
        ASSERT_EQ(uviews.size(), views.size());
        for (size_t i = 0; i < views.size(); i++)
            EXPECT_LT(differingFraction(uviews[i].getMat(ACCESS_READ), views[i], 1.0), 0.01) << a << " view " << i;
        Mat v, d;
        vs->synthesize(pair.left, pair.right, 0.5, v, d);
        UMat uv, ud;
        vs->synthesize(pair.left.getUMat(ACCESS_READ), pair.right.getUMat(ACCESS_READ), 0.5, uv, ud);
        EXPECT_LT(differingFraction(uv.getMat(ACCESS_READ), v, 1.0), 0.01) << a;
        EXPECT_LT(differingFraction(ud.getMat(ACCESS_READ), d), 0.005) << a;
    }
}

} // namespace
} // namespace stereoview_test
