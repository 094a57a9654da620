// Evaluation measures: NRMSE (Baker et al.), PSNR, nonocc mask, bad-pixel rate.
#include "test_validation_common.hpp"

#include <limits>

using namespace cv;
using namespace cv::stereoview;
using stereoview_test::Scene;

TEST(Metrics, IdenticalImages)
{
    const Scene sc = stereoview_test::layeredScene();
    Mat I, D;
    sc.render(0.5, I, D);
    EXPECT_EQ(computeNRMSE(I, I), 0.0);
    EXPECT_TRUE(std::isinf(computePSNR(I, I)));
    EXPECT_GT(computePSNR(I, I), 0.0);
}

TEST(Metrics, ConstantOffsetOnFlatImage)
{
    for (int k : { 1, 5, 17 })
    {
        Mat truth(20, 30, CV_8UC1, Scalar(100)), synth(20, 30, CV_8UC1, Scalar(100 + k));
        EXPECT_NEAR(computeNRMSE(synth, truth), (double)k, 1e-9);
        EXPECT_NEAR(computePSNR(synth, truth), 10 * std::log10(255.0 * 255.0 / (k * k)), 1e-9);
        // colour: luma of (k, k, k) is k (weights sum to 1)
        Mat t3(20, 30, CV_8UC3, Scalar(100, 100, 100)), s3(20, 30, CV_8UC3, Scalar(100 + k, 100 + k, 100 + k));
        EXPECT_NEAR(computeNRMSE(s3, t3), (double)k, 1e-4);
        Mat tf, sf;
        t3.convertTo(tf, CV_32F);
        s3.convertTo(sf, CV_32F);
        EXPECT_NEAR(computeNRMSE(sf, tf), (double)k, 1e-4);
    }
}

// Hand computation: T(x, y) = 10 x + 4 y^2 on 3x3. Central differences inside, one-sided at the
// border: gx = 10 everywhere; gy = 4 (y = 0), 8 (y = 1), 12 (y = 2).
// Errors: +3 at (0, 2): 9 / (100 + 144 + 1); -2 at (1, 1): 4 / (100 + 64 + 1).
TEST(Metrics, HandComputedNRMSEWithGradients)
{
    Mat truth(3, 3, CV_8UC1), synth;
    for (int y = 0; y < 3; y++)
        for (int x = 0; x < 3; x++)
            truth.at<uchar>(y, x) = (uchar)(10 * x + 4 * y * y);
    synth = truth.clone();
    synth.at<uchar>(2, 0) += 3;
    synth.at<uchar>(1, 1) -= 2;
    const double a = 9.0 / 245, b = 4.0 / 165;
    EXPECT_NEAR(computeNRMSE(synth, truth), std::sqrt((a + b) / 9), 1e-9);
    // the gradient is the truth's: swapping the arguments changes the result
    EXPECT_GT(std::abs(computeNRMSE(truth, synth) - computeNRMSE(synth, truth)), 1e-6);
    // masks: only (0, 2); only the error-free pixels; (0, 2) + (1, 1) + one clean pixel
    Mat m(3, 3, CV_8U, Scalar(0));
    m.at<uchar>(2, 0) = 1;
    EXPECT_NEAR(computeNRMSE(synth, truth, m), std::sqrt(a), 1e-9);
    m.at<uchar>(1, 1) = 255;
    m.at<uchar>(0, 0) = 7;
    EXPECT_NEAR(computeNRMSE(synth, truth, m), std::sqrt((a + b) / 3), 1e-9);
    Mat clean(3, 3, CV_8U, Scalar(255));
    clean.at<uchar>(2, 0) = 0;
    clean.at<uchar>(1, 1) = 0;
    EXPECT_EQ(computeNRMSE(synth, truth, clean), 0.0);
    EXPECT_TRUE(std::isinf(computePSNR(synth, truth, clean)));
    // PSNR: MSE = (9 + 4) / 9
    EXPECT_NEAR(computePSNR(synth, truth), 10 * std::log10(255.0 * 255.0 * 9 / 13), 1e-9);
    // nothing selected: NaN
    EXPECT_TRUE(std::isnan(computeNRMSE(synth, truth, Mat(3, 3, CV_8U, Scalar(0)))));
    EXPECT_TRUE(std::isnan(computePSNR(synth, truth, Mat(3, 3, CV_8U, Scalar(0)))));
    // a single row / column: no gradient along the axis of length 1
    Mat r1 = (Mat_<uchar>(1, 3) << 0, 10, 30), r1s = (Mat_<uchar>(1, 3) << 0, 13, 30);
    EXPECT_NEAR(computeNRMSE(r1s, r1), std::sqrt(9.0 / (225 + 1) / 3), 1e-9);
}

TEST(Metrics, NRMSERejectsBadInputs)
{
    Mat a(4, 4, CV_8UC1, Scalar(1)), b(4, 4, CV_8UC3, Scalar(1)), c(5, 4, CV_8UC1, Scalar(1));
    EXPECT_THROW(computeNRMSE(a, b), cv::Exception);
    EXPECT_THROW(computeNRMSE(a, c), cv::Exception);
    EXPECT_THROW(computeNRMSE(Mat(), a), cv::Exception);
    EXPECT_THROW(computeNRMSE(a, a, Mat(3, 4, CV_8U, Scalar(1))), cv::Exception);
    EXPECT_THROW(computeNRMSE(a, a, Mat(4, 4, CV_32F, Scalar(1))), cv::Exception);
    EXPECT_THROW(computePSNR(a, c), cv::Exception);
    Mat f(4, 4, CV_32F, Scalar(1));
    f.at<float>(1, 1) = std::nanf("");
    EXPECT_THROW(computeNRMSE(f, f), cv::Exception);
}

TEST(Metrics, BadPixelRateHandMade)
{
    // truth 0 = unknown; estimate -1 = invalid (counts as bad)
    Mat truth = (Mat_<float>(2, 3) << 0, 5, 5, 10, 10, 3);
    Mat est = (Mat_<float>(2, 3) << 9, 5.5f, 7, INVALID_DISPARITY, 11, 3);
    // known: 5; bad: 7 vs 5 (2 > 1), invalid; 11 vs 10 (= 1) is not bad
    EXPECT_NEAR(computeBadPixelRate(est, truth), 2.0 / 5, 1e-12);
    EXPECT_NEAR(computeBadPixelRate(est, truth, 2.0), 1.0 / 5, 1e-12);
    EXPECT_NEAR(computeBadPixelRate(est, truth, 0.25), 4.0 / 5, 1e-12);
    Mat m = (Mat_<uchar>(2, 3) << 255, 255, 255, 0, 255, 255);
    EXPECT_NEAR(computeBadPixelRate(est, truth, 1.0, m), 1.0 / 4, 1e-12);
    // CV_16S x16 estimates (negative = invalid), as from StereoSGBM
    Mat e16 = (Mat_<short>(2, 3) << 144, 88, 112, -16, 176, 48);
    EXPECT_NEAR(computeBadPixelRate(e16, truth), 2.0 / 5, 1e-12);
    EXPECT_NEAR(stereoview_test::badRate(est, truth), 2.0 / 5, 1e-12); // agrees with the test helper
    EXPECT_TRUE(std::isnan(computeBadPixelRate(est, Mat(2, 3, CV_32F, Scalar(0)))));
    EXPECT_THROW(computeBadPixelRate(est, truth, -1), cv::Exception);
    EXPECT_THROW(computeBadPixelRate(est, truth, std::nan("")), cv::Exception);
    EXPECT_THROW(computeBadPixelRate(est, truth.t()), cv::Exception);
    EXPECT_THROW(computeBadPixelRate(est, truth, 1, Mat(2, 2, CV_8U, Scalar(1))), cv::Exception);
    Mat nanEst = est.clone();
    nanEst.at<float>(0, 1) = std::nanf("");
    EXPECT_THROW(computeBadPixelRate(nanEst, truth), cv::Exception);
}

TEST(Metrics, NonOccludedMaskMatchesTheScene)
{
    // Fronto-parallel, integer shifts: exact.
    for (double s : { 0.5, 0.25, 0.0, 1.0 })
    {
        SCOPED_TRACE(cv::format("s = %g", s));
        const Scene sc = stereoview_test::frontoParallelScene(3, Size(192, 144), 8, 20);
        Mat I, D0, D1;
        sc.renderEnds(I, D0, I, D1);
        Mat mask;
        computeNonOccludedMask(D0, D1, s, mask);
        ASSERT_EQ(mask.type(), CV_8UC1);
        EXPECT_EQ(countNonZero(mask != sc.visibleInBoth(s)), 0);
        // x16 fixed point gives the same
        Mat d016, d116, mask16;
        D0.convertTo(d016, CV_16S, 16);
        D1.convertTo(d116, CV_16S, 16);
        computeNonOccludedMask(d016, d116, s, mask16);
        EXPECT_EQ(countNonZero(mask16 != mask), 0);
    }
    // Slanted background: the rounding cracks of the splat are closed; slack of one pixel per row
    // of a box edge, where the rounded-position truth and the splat disagree about a sub-pixel
    // edge (measured: 58 pixels of 25077, the right box's trailing edge).
    const Scene sc = stereoview_test::layeredScene();
    Mat I, D0, D1, mask;
    sc.renderEnds(I, D0, I, D1);
    computeNonOccludedMask(D0, D1, 0.5, mask);
    const Mat truth = sc.visibleInBoth(0.5);
    const int diff = countNonZero(mask != truth);
    EXPECT_LE(diff, 65 + 58) << "of " << countNonZero(truth);
    // Middlebury: 0 = unknown, excluded
    Mat D0u = D0.clone();
    D0u(Rect(100, 10, 20, 10)).setTo(0);
    Mat masku;
    computeNonOccludedMask(D0u, D1, 0.0, masku);
    EXPECT_EQ(countNonZero(masku(Rect(100, 10, 20, 10))), 0);
    EXPECT_THROW(computeNonOccludedMask(D0, D1, 1.5, mask), cv::Exception);
    EXPECT_THROW(computeNonOccludedMask(D0, D1(Rect(0, 0, 100, 100)), 0.5, mask), cv::Exception);
    EXPECT_THROW(computeNonOccludedMask(Mat(), D1, 0.5, mask), cv::Exception);
    Mat bad = D0.clone();
    bad.at<float>(0, 0) = -3.f;
    EXPECT_THROW(computeNonOccludedMask(bad, D1, 0.5, mask), cv::Exception);
}

// ---------------------------------------------------------------------------------------------
// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

TEST(Validation_Metrics, imagesAndMasks)
{
    const Size sz(32, 24);
    Mat a = randomImage(sz, CV_8UC3, 1), b = randomImage(sz, CV_8UC3, 2);
    for (int k = 0; k < 2; k++)
    {
        auto metric = [k](InputArray x, InputArray y, InputArray m) {
            return k == 0 ? computeNRMSE(x, y, m) : computePSNR(x, y, m);
        };
        SCOPED_TRACE(k == 0 ? "NRMSE" : "PSNR");
        EXPECT_CV_ERROR(metric(Mat(), b, noArray()), "synthesized is empty");
        EXPECT_CV_ERROR(metric(a, Mat(), noArray()), "truth is empty");
        EXPECT_CV_ERROR(metric(a, randomImage(Size(32, 23), CV_8UC3, 1), noArray()),
                        "synthesized (32x24) and truth (32x23) must have the same size");
        EXPECT_CV_ERROR(metric(a, randomImage(sz, CV_8UC1, 1), noArray()), "must have the same type");
        EXPECT_CV_ERROR(metric(Mat(sz, CV_16UC3, Scalar(1)), Mat(sz, CV_16UC3, Scalar(1)), noArray()),
                        "synthesized has type", kAcceptedTypes);
        Mat f = randomImage(sz, CV_32FC1, 3), fn = f.clone();
        fn.at<float>(2, 2) = (float)kNaN;
        EXPECT_CV_ERROR(metric(fn, f, noArray()), "synthesized holds NaN or Inf");
        EXPECT_CV_ERROR(metric(f, fn, noArray()), "truth holds NaN or Inf");
        EXPECT_CV_ERROR(metric(a, b, Mat(Size(31, 24), CV_8U, Scalar(255))), "mask must be empty or CV_8UC1 of size 32x24");
        EXPECT_CV_ERROR(metric(a, b, Mat(sz, CV_32F, Scalar(1))), "mask must be empty or CV_8UC1 of size 32x24");
        EXPECT_NO_THROW(metric(a, b, Mat(sz, CV_8U, Scalar(255))));
    }
}

TEST(Validation_Metrics, disparities)
{
    const Size sz(32, 24);
    Mat d0(sz, CV_32F, Scalar(4)), d1(sz, CV_32F, Scalar(4)), mask;
    checkPositionRejected([&](double s) { computeNonOccludedMask(d0, d1, s, mask); }, "computeNonOccludedMask");
    EXPECT_CV_ERROR(computeNonOccludedMask(Mat(), d1, 0.5, mask), "leftDisparity is empty");
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, Mat(), 0.5, mask), "rightDisparity is empty");
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, Mat(Size(31, 24), CV_32F, Scalar(1)), 0.5, mask),
                    "rightDisparity is 31x24 but the images are 32x24");
    EXPECT_CV_ERROR(computeNonOccludedMask(Mat(sz, CV_8U, Scalar(1)), d1, 0.5, mask), "leftDisparity has type",
                    "accepted: CV_32FC1 (pixels) or CV_16SC1");
    Mat bad = d1.clone();
    bad.at<float>(1, 2) = (float)kNaN;
    EXPECT_CV_ERROR(computeNonOccludedMask(d0, bad, 0.5, mask), "rightDisparity(2, 1)", "finite and >= 0");

    for (double t : { -1.0, kNaN, kInf })
        EXPECT_CV_ERROR(computeBadPixelRate(d0, d1, t), "threshold = ", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(Mat(), d1), "disparity is empty");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, Mat()), "truth is empty");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, Mat(Size(32, 25), CV_32F, Scalar(1))), "truth is 32x25 but the images are 32x24");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, bad), "truth(2, 1)", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(bad, d0), "disparity(2, 1)", "finite and >= 0");
    EXPECT_CV_ERROR(computeBadPixelRate(d0, d1, 1.0, Mat(Size(32, 23), CV_8U, Scalar(1))),
                    "mask must be empty or CV_8UC1 of size 32x24");
    EXPECT_NEAR(computeBadPixelRate(d0, d1), 0.0, 0.0);
}

// Tiny images (see the table in test_common.hpp).
TEST(Extremes_Tiny, backEndAndMetrics)
{
    for (Size sz : { Size(1, 1), Size(1, 7), Size(7, 1) })
        for (int type : { CV_8UC1, CV_32FC3 })
        {
            SCOPED_TRACE(cv::format("%dx%d %s", sz.width, sz.height, typeToString(type).c_str()));
            Mat l = randomImage(sz, type, 1), r = randomImage(sz, type, 2);
            Mat D(sz, CV_32F, Scalar(0)), view, holes, vd;
            ForwardWarper::create()->warp(l, r, D, 0.5, view, holes, vd);
            EXPECT_EQ(maxAbsDiff(view, l), 0.0);
            EXPECT_EQ(countNonZero(holes), 0);
            InverseWarper::create()->warp(l, r, D, 0.5, view, holes, vd);
            ASSERT_EQ(view.size(), sz);
            // Everything a hole: the handler still fills (disparity 0 on rows without a confident pixel).
            Mat mask(sz, CV_8U, Scalar(255)), v = view.clone(), dd(sz, CV_32F, Scalar(INVALID_DISPARITY));
            HoleHandler::create()->handle(l, r, 0.5, v, mask, dd);
            EXPECT_EQ(countNonZero(dd), 0);
            Mat vf;
            v.convertTo(vf, CV_32F);
            EXPECT_TRUE(allFinite(vf));
            EXPECT_EQ(computeNRMSE(l, l), 0.0);
            EXPECT_TRUE(std::isinf(computePSNR(l, l)));
            Mat d1;
            refineDisparityMedian(D, d1);
            EXPECT_EQ(countNonZero(d1), 0);
            Mat nonocc;
            computeNonOccludedMask(D, D, 0.5, nonocc);
            EXPECT_EQ(nonocc.size(), sz);
        }
}

} // namespace
} // namespace stereoview_test
