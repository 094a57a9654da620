// Cost aggregation, what all five aggregators share: the factory and setter checks, the input
// checks of aggregate(), constant / black / white / saturated planes and guides, window 1 on
// tiny planes, and long rows and columns against double-precision references.
// The per-aggregator tests are in test_aggregation_<name>.cpp, the UMat ones in ocl/test_aggregation.cpp.
#include "test_validation_common.hpp"
#include "aggregation.hpp" // detail::bandAggregation: drive bands directly

#include <functional>

// Input validation (Validation_*, helpers in test_validation_common.hpp) and numerical extremes
// (Extremes_*); each extremes test states its tolerance.
namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

// The aggregators at sizes that fit a 32x24 image.
std::vector<Ptr<CostAggregator>> smallAggregators()
{
    return { SquareWindowAggregator::create(5), ShiftableWindowAggregator::create(5, 2),
             BoundaryGuidedAggregator::create(5), TruncatedWindowsAggregator::create(9),
             AdaptiveWeightsAggregator::create(9) };
}

TEST(Validation_Aggregation, factoriesAndSetters)
{
    for (int w : { 0, -1, -11, 2, 10, 32 })
    {
        SCOPED_TRACE(w);
        EXPECT_CV_ERROR(SquareWindowAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(ShiftableWindowAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(w), "windowSize = ");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(w), "windowSize = ", "odd and >= 1");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(w), "windowSize = ", "odd and >= 1");
        for (const Ptr<CostAggregator>& a : smallAggregators())
        {
            const int before = a->getWindowSize();
            EXPECT_CV_ERROR(a->setWindowSize(w), "windowSize = ");
            EXPECT_EQ(a->getWindowSize(), before) << a->getShortName();
        }
    }
    // BO: 4k+1 only.
    for (int w : { 3, 7, 19, 23 })
    {
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(w), "windowSize = ", "4k+1");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setWindowSize(w), "windowSize = ", "4k+1");
    }
    EXPECT_CV_ERROR(ShiftableWindowAggregator::create(11, -1), "shiftRadius = -1", ">= 0");
    EXPECT_CV_ERROR(ShiftableWindowAggregator::create()->setShiftRadius(-3), "shiftRadius = -3", ">= 0");

    for (double v : { -1.0, kNaN, kInf, -kInf })
    {
        SCOPED_TRACE(v);
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(21, v), "edgeThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setEdgeThreshold(v), "edgeThreshold = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, 0.5, v), "quadrantPenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, 0.5, 0.04, v), "rectanglePenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setQuadrantPenalty(v), "quadrantPenalty = ", "finite and >= 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setRectanglePenalty(v), "rectanglePenalty = ", "finite and >= 0");
    }
    for (double v : { 0.0, -1.0, kNaN, kInf })
    {
        SCOPED_TRACE(v);
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create(33, v), "falloff = ", "finite and > 0");
        EXPECT_CV_ERROR(TruncatedWindowsAggregator::create()->setFalloff(v), "falloff = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(33, v), "gammaColor = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create(33, 17.6, v), "gammaProximity = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create()->setGammaColor(v), "gammaColor = ", "finite and > 0");
        EXPECT_CV_ERROR(AdaptiveWeightsAggregator::create()->setGammaProximity(v), "gammaProximity = ", "finite and > 0");
    }
    EXPECT_CV_ERROR(BoundaryGuidedAggregator::create(21, 8.0, -1), "smoothingIterations = -1", ">= 0");
    EXPECT_CV_ERROR(BoundaryGuidedAggregator::create()->setSmoothingIterations(-2), "smoothingIterations = -2", ">= 0");

    EXPECT_CV_ERROR(createCostAggregator("box"), "aggregator 'box' is unknown", "accepted: sq, sh, bo, tr, aw");
    EXPECT_CV_ERROR(createCostAggregator(""), "is unknown", "accepted: sq, sh, bo, tr, aw");
}

TEST(Validation_Aggregation, aggregate)
{
    const Size sz(32, 24);
    Mat guide = randomImage(sz, CV_8UC3, 7), cost = randomCost(sz, 8), out;
    for (const Ptr<CostAggregator>& a : smallAggregators())
    {
        SCOPED_TRACE(a->getShortName());
        if (a->usesGuideImage())
        {
            // No guide yet.
            EXPECT_CV_ERROR(a->aggregate(cost, out), "no guide image", "setGuideImage()");
        }
        // setGuideImage: the image conventions.
        EXPECT_CV_ERROR(a->setGuideImage(Mat()), "guide image is empty");
        EXPECT_CV_ERROR(a->setGuideImage(Mat(sz, CV_16UC1, Scalar(1))), "guide image has type", kAcceptedTypes);
        EXPECT_CV_ERROR(a->setGuideImage(Mat(sz, CV_8UC4, Scalar(1))), "guide image has type", kAcceptedTypes);
        Mat nanGuide = randomImage(sz, CV_32FC3, 9);
        nanGuide.ptr<float>(5)[5] = (float)kNaN;
        EXPECT_CV_ERROR(a->setGuideImage(nanGuide), "guide image holds NaN or Inf");
        a->setGuideImage(guide);

        EXPECT_CV_ERROR(a->aggregate(Mat(), out), "cost is empty");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_8UC1, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_32FC3, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        EXPECT_CV_ERROR(a->aggregate(Mat(sz, CV_64FC1, Scalar(1)), out), "cost has type", "accepted: CV_32FC1");
        Mat nanCost = cost.clone(), infCost = cost.clone();
        nanCost.at<float>(3, 4) = (float)kNaN;
        infCost.at<float>(0, 31) = (float)kInf;
        EXPECT_CV_ERROR(a->aggregate(nanCost, out), "cost holds NaN or Inf");
        EXPECT_CV_ERROR(a->aggregate(infCost, out), "cost holds NaN or Inf");
        if (a->usesGuideImage())
        {
            EXPECT_CV_ERROR(a->aggregate(randomCost(Size(31, 24), 3), out), "guide image", "31x24");
            EXPECT_CV_ERROR(a->aggregate(randomCost(Size(32, 25), 3), out), "guide image", "32x25");
        }
        // Window larger than the plane (and the guide).
        Mat tiny = randomImage(Size(4, 24), CV_8UC3, 1);
        a->setGuideImage(tiny);
        EXPECT_CV_ERROR(a->aggregate(randomCost(tiny.size(), 2), out), "windowSize = ", "larger than the image");
        Mat flat = randomImage(Size(32, 3), CV_8UC3, 1);
        a->setGuideImage(flat);
        EXPECT_CV_ERROR(a->aggregate(randomCost(flat.size(), 2), out), "windowSize = ", "larger than the image");
        a->setGuideImage(guide);
        EXPECT_NO_THROW(a->aggregate(cost, out));
    }
}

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

// Tiny images (see the table in test_common.hpp).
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

// Long rows and columns: CostAggregator::aggregate on 4096x8 / 8x4096 (and 4096x40 / 40x4096 with
// the paper's 33 windows, where the box filter switches to running sums and TR runs its
// recursive filters over the full radius) against direct double-precision sums.
// Tolerance: 2e-3 absolute on costs in [0, 255] (about 1e-5 relative) everywhere (measured:
// at most 1.7e-4, AW with 33 taps).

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

} // namespace
} // namespace stereoview_test

// ---- the registry of the module's aggregators: names, factory, and the one FileStorage format
// in which DisparityEstimator and ViewSynthesizer save the aggregator they hold.
namespace {
using namespace cv;
using namespace cv::stereoview;

//! The "aggregator" map of a saved algorithm, as YAML text of that node alone.
String storedAggregator(const Algorithm& holder, String& name, int& windowSize)
{
    FileStorage out(".yml", FileStorage::WRITE | FileStorage::MEMORY);
    holder.write(out);
    const String text = out.releaseAndGetString();
    FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
    const FileNode node = in["aggregator"];
    EXPECT_TRUE(node.isMap()) << text;
    name = (String)node["name"];
    windowSize = (int)node["windowSize"];
    return text;
}

TEST(AggregatorRegistry, NamesCreateTheirAggregators)
{
    const std::vector<String> names = getCostAggregatorNames();
    const std::vector<String> expected = { "sq", "sh", "bo", "tr", "aw", "sgm" };
    EXPECT_EQ(names, expected); // the paper's order
    for (const String& n : names)
    {
        Ptr<CostAggregator> a = createCostAggregator(n);
        ASSERT_FALSE(a.empty()) << n;
        EXPECT_EQ(a->getShortName(), n);
    }
}

// Any split into bands (as the plane sweep does) gives the whole-plane result, for every
// aggregator that streams bands (all but sgm), with its default parameters. Tolerance: a band
// recomputes the same sums in the same order from its first support row on; 1e-4 of costs in
// 0..255 leaves room for a contraction into fma.
TEST(AggregatorRegistry, AnyBandSplitGivesTheWholePlane)
{
    RNG rng(22);
    const Size sz(45, 97);
    Mat coarse(Size(9, 12), CV_8UC3), guide, cost(sz, CV_32F);
    rng.fill(coarse, RNG::UNIFORM, 0, 255);
    resize(coarse, guide, sz, 0, 0, INTER_NEAREST); // blocks: edges for bo, colour steps for aw
    rng.fill(cost, RNG::UNIFORM, 0.f, 255.f);
    int banded = 0;
    for (const String& name : getCostAggregatorNames())
    {
        Ptr<CostAggregator> agg = createCostAggregator(name);
        const cv::stereoview::detail::BandAggregation* band = cv::stereoview::detail::bandAggregation(agg.get());
        if (!band)
            continue; // sgm: it aggregates a volume, not bands of a plane
        banded++;
        if (agg->usesGuideImage())
            agg->setGuideImage(guide);
        Mat whole;
        agg->aggregate(cost, whole);
        const int H = cost.rows, R = band->supportRadius();
        cv::stereoview::detail::BandScratch scratch;
        for (int bh : { 1, 7, 16, 40, 97 })
            for (int y0 = 0; y0 < H; y0 += bh)
            {
                const int y1 = std::min(H, y0 + bh);
                const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
                Mat out(y1 - y0, cost.cols, CV_32F);
                band->aggregateBand(cost.rowRange(c0, c1), c0, y0, y1, out, scratch);
                EXPECT_LT(norm(out, whole.rowRange(y0, y1), NORM_INF), 1e-4)
                    << name << " bh=" << bh << " y0=" << y0;
            }
    }
    EXPECT_EQ(banded, 5); // the paper's five
}

// Each aggregator's identity: factory name, FileStorage name, guide use and the paper's window.
TEST(AggregatorRegistry, NamesGuidesAndDefaultWindows)
{
    struct E { const char* shortName; const char* longName; const char* defaultName; bool guided; int window; };
    const E table[] = { { "sq", "square", "StereoView.SquareWindowAggregator", false, 11 },
                        { "sh", "shiftable", "StereoView.ShiftableWindowAggregator", false, 11 },
                        { "bo", "boundary", "StereoView.BoundaryGuidedAggregator", true, 21 },
                        { "tr", "truncated", "StereoView.TruncatedWindowsAggregator", false, 33 },
                        { "aw", "adaptive", "StereoView.AdaptiveWeightsAggregator", true, 33 },
                        { "sgm", "semiglobal", "StereoView.SemiGlobalAggregator", true, 3 } };
    ASSERT_EQ(getCostAggregatorNames().size(), sizeof(table) / sizeof(table[0]));
    for (const E& e : table)
    {
        Ptr<CostAggregator> a = createCostAggregator(e.shortName);
        EXPECT_EQ(a->getShortName(), e.shortName);
        EXPECT_EQ(createCostAggregator(e.longName)->getShortName(), e.shortName);
        EXPECT_EQ(a->getDefaultName(), e.defaultName);
        EXPECT_EQ(a->usesGuideImage(), e.guided) << e.shortName;
        EXPECT_EQ(a->getWindowSize(), e.window) << e.shortName;
        // and it refuses the stored node of any other aggregator
        for (const E& other : table)
            if (&other != &e)
            {
                EXPECT_THROW(stereoview_test::readBack(*createCostAggregator(other.shortName), *a), cv::Exception)
                    << other.shortName << " into " << e.shortName;
            }
    }
}

TEST(AggregatorRegistry, OneFormatInEveryHolder)
{
    for (const String& n : getCostAggregatorNames())
    {
        Ptr<CostAggregator> a = createCostAggregator(n);
        a->setWindowSize(n == "bo" ? 13 : 7);
        Ptr<DisparityEstimator> est = DisparityEstimator::create(a, 16);
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(a, FORWARD_WARPING, 16);
        String nameE, nameV;
        int wE = 0, wV = 0;
        storedAggregator(*est, nameE, wE);
        storedAggregator(*vs, nameV, wV);
        // Both holders store the aggregator's own write(): its default name and parameters.
        EXPECT_EQ(nameE, a->getDefaultName()) << n;
        EXPECT_EQ(nameV, a->getDefaultName()) << n;
        EXPECT_EQ(wE, a->getWindowSize()) << n;
        EXPECT_EQ(wV, a->getWindowSize()) << n;

        // And read it back into a holder of another aggregator.
        Ptr<DisparityEstimator> est2 = DisparityEstimator::create(createCostAggregator(n == "sq" ? "tr" : "sq"));
        Ptr<ViewSynthesizer> vs2 = ViewSynthesizer::create(createCostAggregator(n == "sq" ? "tr" : "sq"));
        stereoview_test::readBack(*est, *est2);
        stereoview_test::readBack(*vs, *vs2);
        EXPECT_EQ(est2->getAggregator()->getShortName(), n);
        EXPECT_EQ(vs2->getAggregator()->getShortName(), n);
        EXPECT_EQ(est2->getAggregator()->getWindowSize(), a->getWindowSize()) << n;
        EXPECT_EQ(vs2->getAggregator()->getWindowSize(), a->getWindowSize()) << n;
    }
}

TEST(AggregatorRegistry, ParametersSurviveTheHolder)
{
    Ptr<AdaptiveWeightsAggregator> aw = AdaptiveWeightsAggregator::create(21, 9.5, 12.0);
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(aw);
    auto back = stereoview_test::roundTrip(*vs);
    Ptr<AdaptiveWeightsAggregator> got = back->getAggregator().dynamicCast<AdaptiveWeightsAggregator>();
    ASSERT_FALSE(got.empty());
    EXPECT_EQ(got->getWindowSize(), 21);
    EXPECT_EQ(got->getGammaColor(), 9.5);
    EXPECT_EQ(got->getGammaProximity(), 12.0);
}

TEST(AggregatorRegistry, UnknownStoredAggregatorIsRejected)
{
    const String yml = "%YAML:1.0\n---\nname: \"StereoView.DisparityEstimator\"\nnumDisparities: 16\ntruncation: 32\n"
                       "medianFilter: 1\naggregator:\n   name: \"StereoView.NoSuchAggregator\"\n   windowSize: 5\n";
    FileStorage in(yml, FileStorage::READ | FileStorage::MEMORY);
    Ptr<DisparityEstimator> est = DisparityEstimator::create();
    try
    {
        est->read(in.root());
        ADD_FAILURE() << "an unknown stored aggregator was accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("'StereoView.NoSuchAggregator' is unknown"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("sq, sh, bo, tr, aw, sgm"), std::string::npos) << e.err;
    }
    EXPECT_EQ(est->getAggregator()->getShortName(), "tr"); // unchanged
}

} // namespace
