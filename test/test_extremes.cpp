// Numerical extremes: end positions of the view, extreme truncations, constant / black / white
// / saturated images, tiny images, extreme disparity ranges, long rows and columns against a
// double-precision reference, and large scenes where every hole-handling branch runs.
// Each test states its tolerance.
//
// Tiny images, stage by stage (what the library does; pinned by Extremes_Tiny.*):
//  * TruncatedAbsoluteDifference::compute: any size from 1x1, disparity 0..width-1.
//  * aggregators: any plane at least windowSize x windowSize (so 1x1, 1xN, Nx1 with
//    windowSize = 1); a plane smaller than the window throws "... larger than the image".
//  * DisparityEstimator / estimateDisparity / ViewSynthesizer / synthesize(): need
//    numDisparities in 1..width-1, hence width >= 2, and the aggregator window must fit:
//    1x1 and Nx1 (one column) throw a numDisparities error, 1xN (one row) works with
//    windowSize 1; numDisparities = 0 (estimate) needs width >= 3.
//  * selectWinnerTakesAll, refineDisparityMedian, convertDisparity, the warpers, HoleHandler and
//    the metrics: any size from 1x1.
#include "test_common.hpp"

#include <cmath>
#include <functional>

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

Mat randomImage(Size sz, int type, uint64 seed)
{
    Mat m(sz, type);
    RNG rng(seed);
    rng.fill(m, RNG::UNIFORM, Scalar::all(0), Scalar::all(256));
    return m;
}

//! Largest absolute difference of two arrays of the same type (L-inf norm).
double maxAbsDiff(InputArray a, InputArray b) { return norm(a, b, NORM_INF); }

bool allFinite(const Mat& m) { return checkRange(m, true, nullptr, -FLT_MAX, FLT_MAX); }

//! Every aggregator of the module, at a given (valid) window size.
std::vector<Ptr<CostAggregator>> aggregatorsOfSize(int w)
{
    return { SquareWindowAggregator::create(w), ShiftableWindowAggregator::create(w, std::max(0, w / 2 - 1)),
             BoundaryGuidedAggregator::create(((w - 1) / 4) * 4 + 1), TruncatedWindowsAggregator::create(w),
             AdaptiveWeightsAggregator::create(w) };
}
std::vector<Ptr<CostAggregator>> defaultAggregators()
{
    return { createCostAggregator("sq"), createCostAggregator("sh"), createCostAggregator("bo"),
             createCostAggregator("tr"), createCostAggregator("aw") };
}

//! Fraction of pixels whose largest channel difference exceeds `tol`, and the mean abs difference.
void compareImages(const Mat& a, const Mat& b, double tol, double& fractionOff, double& meanAbs)
{
    Mat d;
    absdiff(a.reshape(1), b.reshape(1), d);
    d.convertTo(d, CV_32F);
    Mat perPixel = d.reshape(a.channels());
    long off = 0;
    for (int y = 0; y < a.rows; y++)
        for (int x = 0; x < a.cols; x++)
        {
            float m = 0;
            for (int c = 0; c < a.channels(); c++)
                m = std::max(m, perPixel.ptr<float>(y)[x * a.channels() + c]);
            off += m > tol;
        }
    fractionOff = (double)off / a.total();
    meanAbs = mean(d)[0];
}

// ---------------------------------------------------------------------------------------------
// s = 0 and s = 1 give back the input views.
// Forward warping at s = 0 splats every pixel onto itself: bit-exact. The other three cases go
// through hole handling; with a correct disparity every fill samples the input view itself, so
// the tolerance only covers disparity errors at object edges: at most 3 % of the pixels may
// differ by more than 2 grey levels, and the mean absolute difference must stay below 1.5
// (measured: forward s = 1: 1.5 % / 0.68; inverse: 0.35 % / 0.16).
TEST(Extremes_ViewPosition, endPositionsGiveTheInputViews)
{
    const Scene sc = frontoParallelScene(3, Size(160, 120), 4, 16);
    Mat L, R, dl, dr;
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
    for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        for (double s : { 0.0, 1.0 })
        {
            SCOPED_TRACE(cv::format("mode %d, s = %g", mode, s));
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(Ptr<CostAggregator>(), mode, 24);
            Mat view, disp, holes;
            vs->synthesize(L, R, s, view, disp, holes);
            const Mat& truth = s == 0.0 ? L : R;
            ASSERT_EQ(view.type(), truth.type());
            if (mode == FORWARD_WARPING && s == 0.0)
            {
                EXPECT_EQ(maxAbsDiff(view, truth), 0.0);
                EXPECT_EQ(countNonZero(holes), 0);
            }
            double off = 0, meanAbs = 0;
            compareImages(view, truth, 2.0, off, meanAbs);
            EXPECT_LE(off, 0.03);
            EXPECT_LE(meanAbs, 1.5);
            // synthesizeViews gives the same views.
            std::vector<Mat> views;
            vs->synthesizeViews(L, R, { s }, views);
            ASSERT_EQ(views.size(), 1u);
            EXPECT_EQ(maxAbsDiff(views[0], view), 0.0);
        }
}

// ---------------------------------------------------------------------------------------------
// Truncation 1 and 255 against the formula evaluated in double: |C - Cref| <= 1e-3 (0..255).
TEST(Extremes_Truncation, oneAnd255MatchTheFormula)
{
    const Size sz(40, 6);
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (int t : { 1, 255 })
            for (int d : { 0, 3, 39 })
            {
                SCOPED_TRACE(cv::format("%s t = %d d = %d", typeToString(type).c_str(), t, d));
                Mat l = randomImage(sz, type, 11), r = randomImage(sz, type, 12);
                // Equal pixels somewhere, to see the zero cost as well.
                l.row(2).copyTo(r.row(2));
                Mat cost;
                TruncatedAbsoluteDifference::create(t)->compute(l, r, d, 0.0, cost);
                ASSERT_EQ(cost.type(), CV_32FC1);
                const int cn = CV_MAT_CN(type);
                Mat lf, rf;
                l.convertTo(lf, CV_64F);
                r.convertTo(rf, CV_64F);
                const double g3[3] = { 0.114, 0.587, 0.299 }, g1[1] = { 1.0 };
                const double* g = cn == 1 ? g1 : g3;
                double maxErr = 0;
                for (int y = 0; y < sz.height; y++)
                    for (int x = 0; x < sz.width; x++)
                    {
                        const int xr = std::max(0, x - d);
                        double sum = 0;
                        for (int c = 0; c < cn; c++)
                            sum += g[c] * std::abs(lf.ptr<double>(y)[x * cn + c] - rf.ptr<double>(y)[xr * cn + c]);
                        const double ref = 255.0 / t * std::min(sum, (double)t);
                        maxErr = std::max(maxErr, std::abs(ref - cost.at<float>(y, x)));
                    }
                EXPECT_LE(maxErr, 1e-3);
                double mn, mx;
                minMaxLoc(cost, &mn, &mx);
                EXPECT_GE(mn, 0.0);
                EXPECT_LE(mx, 255.0);
            }
}

TEST(Extremes_Truncation, estimatorAtOneAnd255)
{
    const Scene sc = frontoParallelScene(3, Size(96, 72), 3, 10);
    Mat L, R, dl, dr;
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
    for (int t : { 1, 255 })
    {
        SCOPED_TRACE(t);
        Mat d;
        DisparityEstimator::create(SquareWindowAggregator::create(7), 16, t)->compute(L, R, d);
        ASSERT_TRUE(allFinite(d));
        double mn, mx;
        minMaxLoc(d, &mn, &mx);
        EXPECT_GE(mn, 0.0);
        EXPECT_LE(mx, 15.0);
        // Textured scene: even t = 1 (a census-like 0/255 cost) finds most disparities.
        EXPECT_LT(badRate(d, dl), 0.25);
    }
}

// ---------------------------------------------------------------------------------------------
// Constant, black, white and saturated images, every aggregator.

//! Guides that stress the weights: constant black/white, saturated colour checkerboards.
std::vector<Mat> extremeGuides(Size sz)
{
    std::vector<Mat> g;
    g.push_back(Mat(sz, CV_8UC3, Scalar::all(0)));
    g.push_back(Mat(sz, CV_8UC3, Scalar::all(255)));
    g.push_back(Mat(sz, CV_32FC1, Scalar::all(255)));
    Mat checker(sz, CV_8UC3), stripes(sz, CV_32FC3);
    for (int y = 0; y < sz.height; y++)
        for (int x = 0; x < sz.width; x++)
        {
            checker.at<Vec3b>(y, x) = (x + y) % 2 ? Vec3b(255, 0, 0) : Vec3b(0, 0, 255);
            stripes.at<Vec3f>(y, x) = x % 3 == 0 ? Vec3f(255, 255, 255) : (x % 3 == 1 ? Vec3f(0, 0, 0) : Vec3f(0, 255, 0));
        }
    g.push_back(checker);
    g.push_back(stripes);
    return g;
}

// A normalised aggregation of a constant plane c is c (tolerance 1e-3 on 0..255); of any plane
// it lies within [min, max] of the plane (tolerance 1e-3), never NaN: the normalisers (weight
// sums, in-image tap counts) are never zero, even where colour weights underflow.
TEST(Extremes_Aggregation, constantBlackWhiteSaturated)
{
    const Size sz(40, 36);
    for (const Mat& guide : extremeGuides(sz))
        for (const Ptr<CostAggregator>& a : defaultAggregators())
        {
            SCOPED_TRACE(a->getShortName() + " guide " + typeToString(guide.type()));
            a->setGuideImage(guide);
            for (float c : { 0.f, 1e-3f, 127.5f, 255.f })
            {
                Mat cost(sz, CV_32F, Scalar(c)), out;
                a->aggregate(cost, out);
                ASSERT_TRUE(allFinite(out));
                double mn, mx;
                minMaxLoc(out, &mn, &mx);
                EXPECT_NEAR(mn, c, 1e-3);
                EXPECT_NEAR(mx, c, 1e-3);
            }
            // 0/255 checkerboard cost and a random one.
            Mat cb(sz, CV_32F), rnd = randomImage(sz, CV_32FC1, 3) * (255.0 / 256.0);
            for (int y = 0; y < sz.height; y++)
                for (int x = 0; x < sz.width; x++)
                    cb.at<float>(y, x) = (x + y) % 2 ? 255.f : 0.f;
            for (const Mat& cost : { cb, rnd })
            {
                Mat out;
                a->aggregate(cost, out);
                ASSERT_TRUE(allFinite(out));
                double cmn, cmx, mn, mx;
                minMaxLoc(cost, &cmn, &cmx);
                minMaxLoc(out, &mn, &mx);
                EXPECT_GE(mn, cmn - 1e-3);
                EXPECT_LE(mx, cmx + 1e-3);
            }
        }
}

// Identical constant pairs (black, white, grey, saturated colour; 8-bit and float): every cost is
// 0, so ties everywhere must give disparity 0 exactly (ties go to the smaller d), and the
// synthesized view is the constant itself (exact).
TEST(Extremes_Aggregation, constantPairsGiveDisparityZero)
{
    const Size sz(48, 40);
    const Scalar values[] = { Scalar::all(0), Scalar::all(255), Scalar::all(128), Scalar(255, 0, 0), Scalar(0, 255, 255) };
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (const Scalar& v : values)
            for (const Ptr<CostAggregator>& a : defaultAggregators())
            {
                SCOPED_TRACE(a->getShortName() + " " + typeToString(type));
                Mat img(sz, type, v), d;
                DisparityEstimator::create(a, 12)->compute(img, img, d);
                ASSERT_TRUE(allFinite(d));
                EXPECT_EQ(countNonZero(d), 0);
                for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
                {
                    Mat view;
                    ViewSynthesizer::create(a, mode, 12)->synthesize(img, img, 0.5, view);
                    ASSERT_EQ(view.type(), type);
                    EXPECT_EQ(maxAbsDiff(view, img), 0.0);
                }
            }
}

// ---------------------------------------------------------------------------------------------
// Tiny images (see the table in the header).
TEST(Extremes_Tiny, costAndAggregatorsWindowOne)
{
    for (Size sz : { Size(1, 1), Size(17, 1), Size(1, 17), Size(2, 1) })
    {
        SCOPED_TRACE(cv::format("%dx%d", sz.width, sz.height));
        Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2), cost;
        for (int d = 0; d < sz.width; d++)
        {
            TruncatedAbsoluteDifference::create()->compute(l, r, d, 0.5, cost);
            ASSERT_EQ(cost.size(), sz);
            ASSERT_TRUE(allFinite(cost));
        }
        // Window 1 is the identity for every aggregator (SH with a shift: the min over a
        // clipped neighbourhood, so not the identity unless the plane is a single pixel).
        std::vector<Ptr<CostAggregator>> aggs = aggregatorsOfSize(1);
        aggs.push_back(ShiftableWindowAggregator::create(1, 3));
        for (const Ptr<CostAggregator>& a : aggs)
        {
            SCOPED_TRACE(a->getShortName());
            a->setGuideImage(l);
            Mat out;
            a->aggregate(cost, out);
            ASSERT_EQ(out.size(), sz);
            ASSERT_TRUE(allFinite(out));
            if (a->getShortName() == "sh" && dynamic_cast<ShiftableWindowAggregator*>(a.get())->getShiftRadius() > 0)
            {
                Mat ref;
                erode(cost, ref, getStructuringElement(MORPH_RECT, Size(7, 7)), Point(-1, -1), 1, BORDER_REPLICATE);
                EXPECT_LE(maxAbsDiff(out, ref), 1e-4);
            }
            else
                EXPECT_LE(maxAbsDiff(out, cost), 1e-3);
        }
        // The paper's windows do not fit.
        for (const Ptr<CostAggregator>& a : defaultAggregators())
        {
            a->setGuideImage(l);
            Mat out;
            EXPECT_THROW(a->aggregate(cost, out), cv::Exception) << a->getShortName();
        }
    }
}

TEST(Extremes_Tiny, frontEndAndSynthesis)
{
    Ptr<CostAggregator> one = SquareWindowAggregator::create(1);
    // 1x1 and one column: no disparity range fits (numDisparities must be in 1..width-1).
    for (Size sz : { Size(1, 1), Size(1, 9) })
    {
        Mat l = randomImage(sz, CV_8UC3, 1), d, view;
        EXPECT_THROW(DisparityEstimator::create(one, 0)->compute(l, l, d), cv::Exception);
        EXPECT_THROW(DisparityEstimator::create(one, 1)->compute(l, l, d), cv::Exception);
        EXPECT_THROW(ViewSynthesizer::create(one, INVERSE_WARPING, 1)->synthesize(l, l, 0.5, view), cv::Exception);
        EXPECT_THROW(estimateDisparityRange(l, l), cv::Exception);
    }
    // One row (and two columns) work with windowSize 1.
    for (Size sz : { Size(2, 1), Size(23, 1), Size(3, 2) })
    {
        SCOPED_TRACE(cv::format("%dx%d", sz.width, sz.height));
        Mat l = randomImage(sz, CV_8UC3, 1), r = randomImage(sz, CV_8UC3, 2), d;
        for (int S : { 1, sz.width - 1 })
            for (const Ptr<CostAggregator>& a : aggregatorsOfSize(1))
            {
                DisparityEstimator::create(a, S)->compute(l, r, d, 0.5);
                ASSERT_EQ(d.size(), sz);
                ASSERT_TRUE(allFinite(d));
                for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
                {
                    Mat view, disp, holes;
                    ViewSynthesizer::create(a, mode, S)->synthesize(l, r, 0.3, view, disp, holes);
                    ASSERT_EQ(view.size(), sz);
                    ASSERT_EQ(view.type(), l.type());
                }
            }
        if (sz.width >= 3)
        {
            EXPECT_NO_THROW(estimateDisparityRange(l, r));
            Mat view;
            EXPECT_NO_THROW(ViewSynthesizer::create(one, FORWARD_WARPING, 0)->synthesize(l, r, 0.5, view));
        }
    }
}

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

// ---------------------------------------------------------------------------------------------
// Disparity ranges of 1 and width - 1.
TEST(Extremes_Range, oneAndWidthMinusOne)
{
    const Scene sc = frontoParallelScene(3, Size(64, 48), 3, 9);
    Mat L, R, dl, dr;
    sc.render(0.0, L, dl);
    sc.render(1.0, R, dr);
    for (const Ptr<CostAggregator>& a : aggregatorsOfSize(9))
    {
        SCOPED_TRACE(a->getShortName());
        Mat d;
        DisparityEstimator::create(a, 1)->compute(L, R, d);
        EXPECT_EQ(countNonZero(d), 0); // only d = 0 searched
        for (double s : { 0.0, 0.5, 1.0 })
        {
            DisparityEstimator::create(a, 63)->compute(L, R, d, s);
            ASSERT_TRUE(allFinite(d));
            double mn, mx;
            minMaxLoc(d, &mn, &mx);
            EXPECT_GE(mn, 0.0);
            EXPECT_LE(mx, 62.0);
        }
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            for (int S : { 1, 63 })
            {
                Mat view;
                ViewSynthesizer::create(a, mode, S)->synthesize(L, R, 0.5, view);
                EXPECT_EQ(view.size(), L.size());
            }
    }
}

// ---------------------------------------------------------------------------------------------
// Long rows and columns: CostAggregator::aggregate on 4096x8 / 8x4096 (and 4096x40 / 40x4096 with
// the paper's 33 windows, where the box filter switches to running sums and TR runs its
// recursive filters over the full radius) against direct double-precision sums.
// Tolerance: 2e-3 absolute on costs in [0, 255] (about 1e-5 relative) everywhere (measured:
// at most 1.7e-4, AW with 33 taps).

typedef std::function<double(int, int)> Plane;

//! Clipped, renormalised 1-D weighted sum along x (dir = 0) or y (dir = 1) in double.
Mat weightedPass(const Mat& in, int dir, int r, const std::function<double(int, int, int)>& weight)
{
    Mat out(in.size(), CV_64F);
    for (int y = 0; y < in.rows; y++)
        for (int x = 0; x < in.cols; x++)
        {
            double s = 0, n = 0;
            for (int u = -r; u <= r; u++)
            {
                const int xx = dir == 0 ? x + u : x, yy = dir == 1 ? y + u : y;
                if (xx < 0 || yy < 0 || xx >= in.cols || yy >= in.rows)
                    continue;
                const double w = weight(x, y, u);
                s += w * in.at<double>(yy, xx);
                n += w;
            }
            out.at<double>(y, x) = s / n;
        }
    return out;
}

Mat referenceSquare(const Mat& c, int r)
{
    auto one = [](int, int, int) { return 1.0; };
    return weightedPass(weightedPass(c, 0, r, one), 1, r, one);
}

Mat referenceShiftable(const Mat& c, int r, int shift)
{
    Mat sq = referenceSquare(c, r), out(c.size(), CV_64F);
    for (int y = 0; y < c.rows; y++)
        for (int x = 0; x < c.cols; x++)
        {
            double m = DBL_MAX;
            for (int v = std::max(0, y - shift); v <= std::min(c.rows - 1, y + shift); v++)
                for (int u = std::max(0, x - shift); u <= std::min(c.cols - 1, x + shift); u++)
                    m = std::min(m, sq.at<double>(v, u));
            out.at<double>(y, x) = m;
        }
    return out;
}

Mat referenceBoundary(const Mat& c, int k, const Mat& boundary)
{
    const int W = c.cols, H = c.rows;
    auto edge = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H && boundary.at<uchar>(y, x) != 0; };
    // Kernel weights of tap u in -2..2: wl = (0,0,1,2,2), wr = (2,2,1,0,0), wf = (1,1,1,1,1).
    auto w = [&](bool before, bool after, int u) {
        if (before == after)
            return 1.0;
        const double wl[5] = { 0, 0, 1, 2, 2 }, wr[5] = { 2, 2, 1, 0, 0 };
        return before ? wl[u + 2] : wr[u + 2];
    };
    auto wh = [&](int x, int y, int u) { return w(edge(x - 1, y) || edge(x - 2, y), edge(x + 1, y) || edge(x + 2, y), u); };
    auto wv = [&](int x, int y, int u) { return w(edge(x, y - 1) || edge(x, y - 2), edge(x, y + 1) || edge(x, y + 2), u); };
    Mat a = c;
    for (int i = 0; i < k; i++)
        a = weightedPass(weightedPass(a, 0, 2, wh), 1, 2, wv);
    return a;
}

Mat referenceTruncated(const Mat& c, int r, double falloff, double pa, double pb)
{
    const double q = std::exp(-1.0 / (falloff * r));
    // One-sided sums: sign -1 = towards smaller coordinates (u in [-r, 0]), +1 = larger.
    auto side = [&](int sign) { return [=](int, int, int u) { return u * sign < 0 ? 0.0 : std::pow(q, std::abs(u)); }; };
    Mat hl = weightedPass(c, 0, r, side(-1)), hr = weightedPass(c, 0, r, side(+1));
    Mat UL = weightedPass(hl, 1, r, side(-1)), UR = weightedPass(hr, 1, r, side(-1));
    Mat BL = weightedPass(hl, 1, r, side(+1)), BR = weightedPass(hr, 1, r, side(+1));
    Mat out(c.size(), CV_64F);
    for (int y = 0; y < c.rows; y++)
        for (int x = 0; x < c.cols; x++)
        {
            const double ul = UL.at<double>(y, x), ur = UR.at<double>(y, x), bl = BL.at<double>(y, x),
                         br = BR.at<double>(y, x);
            const double L = (ul + bl) / 2, R = (ur + br) / 2, U = (ul + ur) / 2, B = (bl + br) / 2, F = (U + B) / 2;
            const double me = std::min(std::min(ul, ur), std::min(bl, br));
            const double mr = std::min(std::min(L, R), std::min(U, B));
            out.at<double>(y, x) = std::min(std::min(me + 255 * pa, mr + 255 * pb), F);
        }
    return out;
}

Mat referenceAdaptive(const Mat& c, int r, const Mat& guide, double gs, double gp)
{
    Mat g;
    guide.convertTo(g, CV_64FC3);
    auto dist = [&](int x0, int y0, int x1, int y1) {
        const Vec3d a = g.at<Vec3d>(y0, x0), b = g.at<Vec3d>(y1, x1);
        return std::sqrt((a - b).dot(a - b));
    };
    auto wh = [&](int x, int y, int u) { return std::exp(-dist(x, y, x + u, y) / gs) * std::exp(-std::abs(u) / gp); };
    auto wv = [&](int x, int y, int v) { return std::exp(-dist(x, y, x, y + v) / gs) * std::exp(-std::abs(v) / gp); };
    return weightedPass(weightedPass(c, 0, r, wh), 1, r, wv);
}

void checkLongPlane(Size sz, int window, uint64 seed)
{
    SCOPED_TRACE(cv::format("%dx%d window %d", sz.width, sz.height, window));
    Mat cost = randomImage(sz, CV_32FC1, seed) * (255.0 / 256.0), c64;
    cost.convertTo(c64, CV_64F);
    Mat guide = randomImage(sz, CV_8UC3, seed + 1);
    // Smooth, blocky guide: long stretches of equal colour and some edges, so that BO's kernels
    // and AW's colour weights both vary.
    resize(randomImage(Size(std::max(1, sz.width / 16), std::max(1, sz.height / 16)), CV_8UC3, seed + 2), guide, sz,
           0, 0, INTER_NEAREST);
    const int r = window / 2;
    const double tol = 2e-3;
    auto check = [&](const Ptr<CostAggregator>& a, const Mat& ref) {
        SCOPED_TRACE(a->getShortName());
        a->setGuideImage(guide);
        Mat out, o64;
        a->aggregate(cost, out);
        out.convertTo(o64, CV_64F);
        EXPECT_LE(maxAbsDiff(o64, ref), tol);
    };
    check(SquareWindowAggregator::create(window), referenceSquare(c64, r));
    const int shift = std::min(5, r);
    check(ShiftableWindowAggregator::create(window, shift), referenceShiftable(c64, r, shift));
    {
        const int bw = ((window - 1) / 4) * 4 + 1;
        Ptr<BoundaryGuidedAggregator> bo = BoundaryGuidedAggregator::create(bw);
        bo->setGuideImage(guide);
        Mat boundary;
        bo->getBoundaryMap(boundary);
        ASSERT_EQ(boundary.size(), sz);
        EXPECT_GT(countNonZero(boundary), 0); // the reference exercises the edge kernels too
        check(bo, referenceBoundary(c64, (bw - 1) / 4, boundary));
    }
    check(TruncatedWindowsAggregator::create(window), referenceTruncated(c64, r, 0.5, 0.04, 0.02));
    check(AdaptiveWeightsAggregator::create(window), referenceAdaptive(c64, r, guide, 17.6, 40.0));
}

TEST(Extremes_LongLines, rows4096) { checkLongPlane(Size(4096, 8), 7, 101); }
TEST(Extremes_LongLines, columns4096) { checkLongPlane(Size(8, 4096), 7, 102); }
TEST(Extremes_LongLines, rows4096Window33) { checkLongPlane(Size(4096, 40), 33, 103); }
TEST(Extremes_LongLines, columns4096Window33) { checkLongPlane(Size(40, 4096), 33, 104); }

// ---------------------------------------------------------------------------------------------
// A large scene, uniform background disparity 8 and a box at 40, s = 0.5. The holes handed to
// HoleHandler are exactly the view pixels not visible in both inputs plus runs inside the
// background and the box, so every branch runs: left border band (left image), right border
// band (right image), occlusion with the background on the left (left image) and on the right
// (right image), no-gap colour matching, runs from a border into the centre (one side only)
// and a row without a confident pixel. The true view is
// known; every fill samples a surface point that the chosen image shows, so the fill must be
// exact up to 8-bit rounding: |diff| <= 1 on every hole pixel of the branches above, and the
// inferred disparity must be the true one (background 8) within 0.5.
TEST(Extremes_HoleHandling, everyBranchOnALargeUniformScene)
{
    const int W = 512, Hh = 384;
    for (int channels : { 3, 1 })
    {
        SCOPED_TRACE(channels);
        const Scene sc = frontoParallelScene(channels, Size(W, Hh), 8, 40);
        const double s = 0.5;
        Mat L, R, V, dl, dr, dv;
        sc.render(0.0, L, dl);
        sc.render(1.0, R, dr);
        sc.render(s, V, dv);
        Mat mask(V.size(), CV_8U, Scalar(0));
        enum Branch { NONE, LEFT_ONLY, RIGHT_ONLY, MATCH_RUN, ONE_SIDED };
        Mat branch(V.size(), CV_8U, Scalar(NONE));
        for (int y = 0; y < Hh; y++)
            for (int x = 0; x < W; x++)
            {
                const float d = dv.at<float>(y, x);
                const int x0 = (int)std::lround(x + s * d), x1 = (int)std::lround(x - (1 - s) * d);
                const bool inL = x0 >= 0 && x0 < W && dl.at<float>(y, x0) == d;
                const bool inR = x1 >= 0 && x1 < W && dr.at<float>(y, x1) == d;
                ASSERT_TRUE(inL || inR);
                if (!(inL && inR))
                {
                    mask.at<uchar>(y, x) = 255;
                    branch.at<uchar>(y, x) = inL ? LEFT_ONLY : RIGHT_ONLY;
                }
            }
        // No-gap runs: 6 pixels inside the background (row 20) and inside the box (row Hh/2).
        for (int y : { 20, Hh / 2 })
        {
            const int x0 = y == 20 ? W / 2 : (int)(0.45 * W);
            mask(Rect(x0, y, 6, 1)).setTo(255);
            branch(Rect(x0, y, 6, 1)).setTo(MATCH_RUN);
        }
        // Runs from an image border into the centre (past the 20-px band): one side only.
        mask(Rect(0, 10, 30, 1)).setTo(255);
        branch(Rect(20, 10, 10, 1)).setTo(ONE_SIDED);
        mask(Rect(W - 30, 12, 30, 1)).setTo(255);
        branch(Rect(W - 30, 12, 10, 1)).setTo(ONE_SIDED);
        const int emptyRow = Hh - 3; // a row without any confident pixel
        mask.row(emptyRow).setTo(255);
        branch.row(emptyRow).setTo(NONE);

        Mat view = V.clone(), disp = dv.clone();
        view.setTo(Scalar::all(0), mask);
        disp.setTo(INVALID_DISPARITY, mask);
        Ptr<HoleHandler> hh = HoleHandler::create();
        hh->handle(L, R, s, view, mask, disp);
        EXPECT_EQ(hh->getLastBorderWidth(), 40);

        int counts[5] = { 0, 0, 0, 0, 0 }, bad[5] = { 0, 0, 0, 0, 0 }, badD = 0, leftBand = 0, rightBand = 0;
        for (int y = 0; y < Hh; y++)
            for (int x = 0; x < W; x++)
            {
                const int b = branch.at<uchar>(y, x);
                if (b == NONE)
                    continue;
                counts[b]++;
                leftBand += x < 20;
                rightBand += x >= W - 20;
                double m = 0;
                for (int c = 0; c < channels; c++)
                    m = std::max(m, std::abs((double)view.ptr<uchar>(y)[x * channels + c] - V.ptr<uchar>(y)[x * channels + c]));
                bad[b] += m > 1;
                badD += std::abs(disp.at<float>(y, x) - dv.at<float>(y, x)) > 0.5f;
            }
        EXPECT_GT(counts[LEFT_ONLY], 1000);
        EXPECT_GT(counts[RIGHT_ONLY], 1000);
        EXPECT_EQ(counts[MATCH_RUN], 12);
        EXPECT_EQ(counts[ONE_SIDED], 20);
        EXPECT_EQ(bad[ONE_SIDED], 0);
        EXPECT_GT(leftBand, 0);
        EXPECT_GT(rightBand, 0);
        EXPECT_EQ(bad[LEFT_ONLY], 0);
        EXPECT_EQ(bad[RIGHT_ONLY], 0);
        EXPECT_EQ(bad[MATCH_RUN], 0);
        EXPECT_EQ(badD, 0);
        // The empty row: disparity 0 everywhere, colours finite (8-bit anyway).
        EXPECT_EQ(countNonZero(disp.row(emptyRow)), 0);

        // End to end on the same scene with the true D0: forward splat + hole handling gives
        // the true view up to rounding: at most 0.5 % of the pixels off by more than 1.
        Mat fv, fh, fd;
        ForwardWarper::create()->warp(L, R, dl, s, fv, fh, fd);
        EXPECT_GT(countNonZero(fh), 0);
        hh->handle(L, R, s, fv, fh, fd);
        double off = 0, meanAbs = 0;
        compareImages(fv, V, 1.0, off, meanAbs);
        EXPECT_LE(off, 0.005);
    }
}

// ---------------------------------------------------------------------------------------------
// Fuzzer findings (test/fuzz, scripts/fuzz.sh), kept as regression tests.

// fuzz_synthesize, seed nan_pixels_32f: 12x12 CV_32FC3, inverse warping, SQ 3x3, 3 disparities.
// UBSan flagged a misaligned 4-byte load in HoleHandler's SIMD scan of the hole mask (rows of
// 12 bytes: every other row starts off a 4-byte boundary). The load is OpenCV's own
// v_load_expand_q, unaligned by design on x86; the sanitizer builds now exclude
// -fsanitize=alignment (CMakeLists.txt, test/fuzz/CMakeLists.txt). Kept: odd row strides through
// the whole chain, all image types.
TEST(Extremes_Regression, fuzzUnalignedMaskRows)
{
    for (int type : { CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 })
        for (int W : { 12, 13, 47 })
        {
            SCOPED_TRACE(cv::format("%s W = %d", typeToString(type).c_str(), W));
            Mat l = randomImage(Size(W, 12), type, 1), r = randomImage(Size(W, 12), type, 2);
            for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
            {
                Mat view, disp, holes;
                ViewSynthesizer::create(SquareWindowAggregator::create(3), mode, 3)->synthesize(l, r, 0.5, view, disp,
                                                                                              holes);
                ASSERT_EQ(view.size(), l.size());
                Mat vf;
                view.convertTo(vf, CV_32F);
                EXPECT_TRUE(allFinite(vf));
                EXPECT_TRUE(allFinite(disp));
            }
        }
}

} // namespace
} // namespace stereoview_test
