// Middlebury: bad-pixel rates (> 1 px, nonocc and all) of the left disparity D0 for the five
// aggregators on Tsukuba, Venus, Teddy and Cones (paper Fig. 9), and of sgm on six scenes. Each test prints its rows of
// the table in doc/frontend.md; thresholds = measured value + 1.5 points (0.015).
#include "test_common.hpp"

namespace {
using namespace cv;
using namespace cv::stereoview;

struct FrontEndScene
{
    const char* name;
    const char* left;
    const char* right;
    const char* leftTruth;
    const char* rightTruth; // "" when the scene has none
    double scale;           // stored value per pixel of disparity
    int numDisparities;
    // measured bad nonocc / all per aggregator sq, sh, bo, tr, aw
    double nonocc[5], all[5];
};

// The Tsukuba pair is col3/col4 here: its truth is for col3 (one column step = value/16).
const FrontEndScene kScenes[] = {
    { "tsukuba", "tsukuba/scene1.row3.col3.ppm", "tsukuba/scene1.row3.col4.ppm", "tsukuba/truedisp.row3.col3.pgm", "", 16.0, 16,
      { 0.0705, 0.0725, 0.0678, 0.0478, 0.0357 }, { 0.0906, 0.0872, 0.0882, 0.0643, 0.0492 } },
    { "venus", "venus/view1.png", "venus/view5.png", "venus/disp1__.png", "venus/disp5__.png", 8.0, 24,
      { 0.0826, 0.0839, 0.0765, 0.0265, 0.0386 }, { 0.1059, 0.1037, 0.0989, 0.0436, 0.0533 } },
    { "teddy", "teddy/im2.png", "teddy/im6.png", "teddy/disp2.pgm", "teddy/disp6.pgm", 4.0, 60,
      { 0.1753, 0.1819, 0.1515, 0.1241, 0.1215 }, { 0.2522, 0.2502, 0.2268, 0.1934, 0.1914 } },
    { "cones", "cones/im2.png", "cones/im6.png", "cones/disp2.pgm", "cones/disp6.pgm", 4.0, 60,
      { 0.1020, 0.1609, 0.1153, 0.0759, 0.0567 }, { 0.1945, 0.2338, 0.2047, 0.1522, 0.1383 } },
};

/** Left pixels visible in the right view: with a right truth, left-right agreement within
1 px; without one, the z-buffer test of the left truth warped to the right (the pixel is
not overwritten by a larger disparity). Unknown truth (0) is excluded. */
Mat nonOccludedLeft(const Mat& dl, const Mat& dr)
{
    Mat mask(dl.size(), CV_8U, Scalar(0));
    for (int y = 0; y < dl.rows; y++)
    {
        std::vector<float> zbuf(dl.cols, -1.f);
        if (dr.empty())
            for (int x = 0; x < dl.cols; x++)
            {
                const int x1 = (int)std::lround(x - dl.at<float>(y, x));
                if (dl.at<float>(y, x) > 0 && x1 >= 0)
                    zbuf[x1] = std::max(zbuf[x1], dl.at<float>(y, x));
            }
        for (int x = 0; x < dl.cols; x++)
        {
            const float d = dl.at<float>(y, x);
            const int x1 = (int)std::lround(x - d);
            if (!(d > 0) || x1 < 0)
                continue;
            const bool visible = dr.empty() ? zbuf[x1] <= d + 0.5f : std::abs(dr.at<float>(y, x1) - d) <= 1.f;
            if (visible)
                mask.at<uchar>(y, x) = 255;
        }
    }
    return mask;
}

//! A scene's pair and left truth (files under middleburyDir(); rightTruth "" when it has none),
//! and the nonocc mask of nonOccludedLeft().
void loadPair(const char* left, const char* right, const char* leftTruth, const char* rightTruth, double scale,
              Mat& L, Mat& R, Mat& dl, Mat& nonocc)
{
    const std::string dir = stereoview_test::middleburyDir() + "/";
    L = stereoview_io::readImage(dir + left);
    R = stereoview_io::readImage(dir + right);
    dl = stereoview_io::readGray(dir + leftTruth) / scale;
    Mat dr;
    if (*rightTruth)
        dr = stereoview_io::readGray(dir + rightTruth) / scale;
    nonocc = nonOccludedLeft(dl, dr);
}

class MiddleburyFrontEnd : public ::testing::TestWithParam<int> {};

TEST_P(MiddleburyFrontEnd, BadPixelRates)
{
    const FrontEndScene& sc = kScenes[GetParam()];
    SKIP_WITHOUT_MIDDLEBURY(sc.left);
    Mat L, R, dl, nonocc;
    loadPair(sc.left, sc.right, sc.leftTruth, sc.rightTruth, sc.scale, L, R, dl, nonocc);
    const Mat all = dl > 0;
    const char* names[5] = { "sq", "sh", "bo", "tr", "aw" };
    double rate[5] = { 0, 0, 0, 0, 0 };
    for (int a = 0; a < 5; a++)
    {
        Mat d;
        DisparityEstimator::create(createCostAggregator(names[a]), sc.numDisparities, 32, true)->compute(L, R, d, 0.0);
        const double bn = stereoview_test::badRate(d, dl, nonocc), ba = stereoview_test::badRate(d, dl, all);
        rate[a] = bn;
        std::printf("| %s | %s | %.2f | %.2f |\n", sc.name, names[a], 100 * bn, 100 * ba);
        if (sc.nonocc[a] > 0)
        {
            EXPECT_LT(bn, sc.nonocc[a] + 0.015) << sc.name << " " << names[a];
            EXPECT_LT(ba, sc.all[a] + 0.015) << sc.name << " " << names[a];
        }
        else
            ADD_FAILURE() << "no measured threshold recorded for " << sc.name << " " << names[a];
    }
    // Paper Fig. 9: truncated windows and adaptive weights are the most accurate; both beat
    // the square window on every scene (measured margins 2.3..5.6 points).
    EXPECT_LT(rate[3], rate[0]) << sc.name;
    EXPECT_LT(rate[4], rate[0]) << sc.name;
}

INSTANTIATE_TEST_CASE_P(Scenes, MiddleburyFrontEnd, ::testing::Range(0, 4),
                        [](const ::testing::TestParamInfo<int>& i) { return std::string(kScenes[i.param].name); });

// The semi-global aggregator's D0 (default settings, median on) on the paper's four and three of
// the 2005 scenes (half size, 128 disparities; Laundry, whose truth is unfilled, Art and Reindeer:
// the dark, weakly textured ones). Thresholds: measured + 1.5 points. With the TAD alone
// (derivativeWeight = 0) the rates are 1.2 (Venus) to 16 (Reindeer) points higher (measured), and
// a derivative term that no longer reaches the cost fails the last check (rate < TAD alone's).
// OpenCV StereoSGBM's rates on these scenes (../shared/docs/peers.md, their nonocc mask): Venus
// 2.3, Teddy 13.4, Cones 6.3, Art 14.6, Laundry 23.0, Reindeer 11.4 %.
struct SgmScene
{
    const char* name;
    const char* left;
    const char* right;
    const char* leftTruth;
    const char* rightTruth;
    double scale;
    int numDisparities;
    double nonocc, tadAloneNonocc; // measured, default and derivativeWeight = 0
};

const SgmScene kSgmScenes[] = {
    { "venus", "venus/view1.png", "venus/view5.png", "venus/disp1__.png", "venus/disp5__.png", 8.0, 24, 0.0161, 0.0285 },
    { "teddy", "teddy/im2.png", "teddy/im6.png", "teddy/disp2.pgm", "teddy/disp6.pgm", 4.0, 60, 0.0810, 0.1178 },
    { "cones", "cones/im2.png", "cones/im6.png", "cones/disp2.pgm", "cones/disp6.pgm", 4.0, 60, 0.0467, 0.0600 },
    { "Art", "Art/view1.png", "Art/view5.png", "Art/disp1.png", "Art/disp5.png", 2.0, 128, 0.1216, 0.2622 },
    { "Laundry", "Laundry/view1.png", "Laundry/view5.png", "Laundry/disp1_.png", "Laundry/disp5_.png", 2.0, 128, 0.1778, 0.2640 },
    { "Reindeer", "Reindeer/view1.png", "Reindeer/view5.png", "Reindeer/disp1.png", "Reindeer/disp5.png", 2.0, 128, 0.0832, 0.2422 },
};

class MiddleburySemiGlobal : public ::testing::TestWithParam<int> {};

TEST_P(MiddleburySemiGlobal, DerivativeCostLowersTheBadPixels)
{
    const SgmScene& sc = kSgmScenes[GetParam()];
    SKIP_WITHOUT_MIDDLEBURY(sc.left);
    Mat L, R, dl, nonocc;
    loadPair(sc.left, sc.right, sc.leftTruth, sc.rightTruth, sc.scale, L, R, dl, nonocc);
    Ptr<SemiGlobalAggregator> sgm = SemiGlobalAggregator::create();
    Mat d;
    DisparityEstimator::create(sgm, sc.numDisparities, 32, true)->compute(L, R, d, 0.0);
    const double bn = stereoview_test::badRate(d, dl, nonocc);
    sgm->setDerivativeWeight(0.0);
    DisparityEstimator::create(sgm, sc.numDisparities, 32, true)->compute(L, R, d, 0.0);
    const double tad = stereoview_test::badRate(d, dl, nonocc);
    std::printf("| %s | sgm | %.2f | TAD alone %.2f |\n", sc.name, 100 * bn, 100 * tad);
    if (sc.nonocc > 0)
    {
        EXPECT_LT(bn, sc.nonocc + 0.015) << sc.name;
        EXPECT_GT(tad, sc.tadAloneNonocc - 0.015) << sc.name;
    }
    else
        ADD_FAILURE() << "no measured threshold recorded for " << sc.name;
    EXPECT_LT(bn, tad) << sc.name;
}

INSTANTIATE_TEST_CASE_P(Scenes, MiddleburySemiGlobal, ::testing::Range(0, 6),
                        [](const ::testing::TestParamInfo<int>& i) { return std::string(kSgmScenes[i.param].name); });

} // namespace
