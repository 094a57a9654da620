// Semi-global aggregation (sgm): path sums against a brute-force reference, an untextured
// plane that the square window cannot resolve, the UMat fallback, parameter checks,
// determinism across thread counts and persistence.
#include "test_common.hpp"
#include "aggregation_semiglobal.hpp" // detail::semiGlobalAggregate: drive the paths directly

#include <opencv2/core/utility.hpp>
#include <atomic>
#include <functional>

namespace {
using namespace cv;
using namespace cv::stereoview;
namespace sd = cv::stereoview::detail;

//! A given 8-bit volume (H x W*S, d fastest) as cost source, in blocks of `rows` rows.
class VolumeSource : public sd::SgmCostSource
{
public:
    VolumeSource(const Mat& cost, int S, int rows) : cost_(cost), S_(S), rows_(rows) {}
    int blockRows() const override { return rows_; }
    void computeBlock(int k, int, Mat& buffer) const override
    {
        const int Sp = sd::sgmPaddedRange(S_), W = cost_.cols / S_;
        for (int y = k * rows_; y < std::min(cost_.rows, (k + 1) * rows_); y++)
            for (int x = 0; x < W; x++)
                for (int d = 0; d < S_; d++)
                    buffer.ptr<uchar>(y - k * rows_)[x * Sp + d] = cost_.ptr<uchar>(y)[x * S_ + d];
    }

private:
    Mat cost_;
    int S_, rows_;
};

//! Brute force: every path on its own, plain recursion in int, summed.
std::vector<int> referenceSum(const Mat& cost, const Mat& guide, const sd::SgmParams& p)
{
    const int H = guide.rows, W = guide.cols, S = p.S;
    std::vector<int> sum((size_t)H * W * S, 0);
    const int dirs8[8][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 }, { 1, 1 }, { -1, 1 }, { 1, -1 }, { -1, -1 } };
    for (int r = 0; r < p.numPaths; r++)
    {
        const int dx = dirs8[r][0], dy = dirs8[r][1];
        std::vector<int> L((size_t)H * W * S, 0);
        auto C = [&](int x, int y, int d) { return (int)cost.ptr<uchar>(y)[x * S + d]; };
        // an order in which p - r comes before p: rows along dy, columns along dx
        for (int yi = 0; yi < H; yi++)
            for (int xi = 0; xi < W; xi++)
            {
                const int y = dy >= 0 ? yi : H - 1 - yi, x = dx >= 0 ? xi : W - 1 - xi;
                const int px = x - dx, py = y - dy;
                int* l = &L[((size_t)y * W + x) * S];
                if (px < 0 || px >= W || py < 0 || py >= H)
                {
                    for (int d = 0; d < S; d++)
                        l[d] = C(x, y, d);
                    continue;
                }
                const int* q = &L[((size_t)py * W + px) * S];
                const int mq = *std::min_element(q, q + S);
                const int g = std::abs((int)guide.at<uchar>(y, x) - (int)guide.at<uchar>(py, px));
                int P2 = p.P2;
                if (p.gradientScale > 0)
                    P2 = std::max(p.P1, (int)std::floor(p.P2 / (1.0 + g / p.gradientScale)));
                for (int d = 0; d < S; d++)
                {
                    int m = std::min(q[d], mq + P2);
                    if (d > 0)
                        m = std::min(m, q[d - 1] + p.P1);
                    if (d + 1 < S)
                        m = std::min(m, q[d + 1] + p.P1);
                    l[d] = C(x, y, d) + m - mq;
                }
            }
        for (size_t i = 0; i < sum.size(); i++)
            sum[i] += L[i];
    }
    return sum;
}

TEST(SemiGlobal, PathSumsMatchBruteForce)
{
    RNG rng(12);
    struct Case { Size size; int S, paths, P1, P2; double gamma; int blockRows, maxCost; };
    const Case cases[] = {
        { Size(13, 9), 1, 8, 3, 20, 0.0, 4, 255 },     // S = 1: only the P2-free terms
        { Size(13, 9), 1, 4, 3, 20, 0.0, 16, 255 },
        { Size(11, 7), 5, 8, 4, 30, 0.0, 3, 40 },      // small costs: many ties
        { Size(11, 7), 5, 4, 4, 30, 0.0, 3, 40 },
        { Size(17, 10), 16, 8, 10, 60, 4.0, 4, 255 },  // exactly one vector of lanes, adaptive P2
        { Size(17, 10), 17, 8, 0, 0, 0.0, 5, 255 },    // P1 = P2 = 0; two vectors, one lane used
        { Size(9, 12), 33, 4, 7, 200, 1.0, 16, 255 },
        { Size(1, 6), 4, 8, 5, 50, 2.0, 2, 255 },      // one column: every diagonal starts at once
        { Size(7, 1), 4, 8, 5, 50, 2.0, 2, 255 },      // one row
        { Size(10, 8), 20, 8, 100, 7936, 0.0, 3, 255 } // largest P2: the 16-bit sum must not saturate
    };
    for (const Case& c : cases)
    {
        const int H = c.size.height, W = c.size.width, S = c.S;
        Mat cost(H, W * S, CV_8U), guide(c.size, CV_8U);
        rng.fill(cost, RNG::UNIFORM, 0, c.maxCost + 1);
        rng.fill(guide, RNG::UNIFORM, 0, 256);
        if (c.P2 == 7936)
            cost.setTo(255); // the bound: every L_r = 255 + P2 at worst
        sd::SgmParams p;
        p.S = S;
        p.numPaths = c.paths;
        p.P1 = c.P1;
        p.P2 = c.P2;
        p.gradientScale = c.gamma;
        VolumeSource src(cost, S, c.blockRows);
        Mat volume, disp;
        sd::semiGlobalAggregate(src, guide, p, volume, disp);
        const std::vector<int> ref = referenceSum(cost, guide, p);
        const int Sp = sd::sgmPaddedRange(S);
        int mismatches = 0, dispMismatches = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
            {
                const int* r = &ref[((size_t)y * W + x) * S];
                int best = 0;
                for (int d = 0; d < S; d++)
                {
                    mismatches += volume.ptr<ushort>(y)[x * Sp + d] != r[d];
                    if (r[d] < r[best])
                        best = d;
                }
                dispMismatches += disp.at<float>(y, x) != (float)best;
            }
        EXPECT_EQ(mismatches, 0) << c.size << " S=" << S << " paths=" << c.paths;
        EXPECT_EQ(dispMismatches, 0) << c.size << " S=" << S << " paths=" << c.paths;
    }
}

/** A textured background at disparity 3 and a fronto-parallel plane at disparity 14 whose
interior is one flat colour; only a 6-px textured frame tells its disparity. */
void untexturedScene(Mat& left, Mat& right, Rect& interior)
{
    const Size size(170, 110);
    const Rect plane(30, 15, 110, 80); // left-image coordinates
    interior = Rect(plane.x + 6, plane.y + 6, plane.width - 12, plane.height - 12);
    auto tex = [](uint32_t seed, int x, int y, int c) {
        const uint32_t h = stereoview_test::Scene::hash(seed + 17u * (uint32_t)c, (uint32_t)(x + 1000), (uint32_t)y);
        return (uchar)(30 + (h & 0xFF) * 190 / 255);
    };
    auto leftAt = [&](int xl, int y, int c) -> uchar {
        if (plane.contains(Point(xl, y)))
            return interior.contains(Point(xl, y)) ? (uchar)(c == 0 ? 90 : c == 1 ? 140 : 170) : tex(7, xl, y, c);
        return tex(3, xl + 0, y, c); // background texture in left coordinates
    };
    left.create(size, CV_8UC3);
    right.create(size, CV_8UC3);
    for (int y = 0; y < size.height; y++)
        for (int x = 0; x < size.width; x++)
            for (int c = 0; c < 3; c++)
            {
                left.ptr<uchar>(y)[3 * x + c] = leftAt(x, y, c);
                // right pixel x shows the plane point xl = x + 14 if it is on the plane, else
                // the background point xl = x + 3
                const bool onPlane = plane.contains(Point(x + 14, y));
                right.ptr<uchar>(y)[3 * x + c] = onPlane ? leftAt(x + 14, y, c) : tex(3, x + 3, y, c);
            }
}

double interiorBadRate(const Mat& d, const Rect& interior, float truth)
{
    int bad = 0;
    for (int y = interior.y; y < interior.y + interior.height; y++)
        for (int x = interior.x; x < interior.x + interior.width; x++)
            bad += std::abs(d.at<float>(y, x) - truth) > 1.f;
    return (double)bad / interior.area();
}

TEST(SemiGlobal, RecoversUntexturedPlaneWhereSquareFails)
{
    Mat left, right;
    Rect interior;
    untexturedScene(left, right, interior);
    auto bad = [&](const Ptr<CostAggregator>& a) {
        Mat d;
        DisparityEstimator::create(a, 24)->compute(left, right, d, 0.0);
        return interiorBadRate(d, interior, 14.f);
    };
    const double bsq = bad(createCostAggregator("sq"));
    const double bsgm = bad(createCostAggregator("sgm"));              // defaults: 8 paths, P2 adapted
    const double bsgm4 = bad(SemiGlobalAggregator::create(4));
    const double bsmall = bad(SemiGlobalAggregator::create(8, 16, 128, 0.0, 1)); // small constant P2
    const double bconst = bad(SemiGlobalAggregator::create(8, 64, 2048, 0.0, 5)); // large constant P2
    std::cout << "untextured interior bad > 1 px: sq " << bsq << ", sgm " << bsgm << ", sgm 4 paths " << bsgm4
              << ", sgm P2 = 128 constant " << bsmall << ", sgm P2 = 2048 constant " << bconst << std::endl;
    // Measured: sq 0.69, sgm 0.00, 4 paths 0.00, P2 = 128 constant 0.00, P2 = 2048 constant 0.87
    // (margins: sq > 0.5, sgm < 0.05). Without the adaptation the large P2 keeps the background
    // disparity across the plane's 6-px textured frame: the gradient at its outline is what lets
    // the default settings jump there.
    EXPECT_GT(bsq, 0.5);
    EXPECT_LT(bsgm, 0.05);
    EXPECT_LT(bsgm4, 0.05);
    EXPECT_LT(bsmall, 0.05);
    EXPECT_GT(bconst, 0.5);
}

Mat smallPairDisparity(const Ptr<DisparityEstimator>& est, double s, Mat* leftOut = nullptr, Mat* rightOut = nullptr)
{
    Mat left, right, d;
    Rect interior;
    untexturedScene(left, right, interior);
    est->compute(left, right, d, s);
    if (leftOut)
        *leftOut = left;
    if (rightOut)
        *rightOut = right;
    return d;
}

// Sub-pixel winners from the summed path costs: within half a pixel of the integer winner, and
// closer to the truth on a slanted plane.
TEST(SemiGlobal, SubpixelRefinesTheIntegerWinner)
{
    stereoview_test::Scene sc = stereoview_test::layeredScene(3);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    Mat background = (truth < 11.f) & sc.leftVisibleInRight();
    erode(background, background, Mat(), Point(-1, -1), 6);
    Mat d[2];
    double err[2];
    for (int sub = 0; sub < 2; sub++)
    {
        Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sgm"), 32, 32, false);
        est->setSubpixelRefinement(sub != 0);
        est->compute(L, R, d[sub], 0.0);
        Mat e;
        absdiff(d[sub], truth, e);
        err[sub] = mean(e, background)[0];
    }
    double mx = 0;
    minMaxLoc(abs(d[1] - d[0]), nullptr, &mx);
    EXPECT_LE(mx, 0.5);
    std::printf("sgm slanted plane mean |d - truth|: integer %.3f, sub-pixel %.3f\n", err[0], err[1]);
    // measured integer 0.272, sub-pixel 0.189 (ratio 0.69); the fit must keep a 20 % gain
    EXPECT_LT(err[1], 0.8 * err[0]);
}

TEST(SemiGlobal, UMatFallsBackToTheCpuResult)
{
    Ptr<DisparityEstimator> est = DisparityEstimator::create(createCostAggregator("sgm"), 24);
    Mat left, right;
    const Mat ref = smallPairDisparity(est, 0.5, &left, &right);
    UMat ul = left.getUMat(ACCESS_READ), ur = right.getUMat(ACCESS_READ), ud;
    est->compute(ul, ur, ud, 0.5);
    EXPECT_EQ(norm(ref, ud.getMat(ACCESS_READ), NORM_INF), 0.0);

    // the whole chain: the UMat view equals the Mat view
    Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("sgm"), INVERSE_WARPING, 24);
    Mat view;
    vs->synthesize(left, right, 0.5, view);
    UMat uview;
    vs->synthesize(ul, ur, 0.5, uview);
    EXPECT_EQ(norm(view, uview.getMat(ACCESS_READ), NORM_INF), 0.0);
}

void expectError(const std::function<void()>& f, const std::vector<std::string>& parts)
{
    try
    {
        f();
        ADD_FAILURE() << "no cv::Exception";
    }
    catch (const cv::Exception& e)
    {
        for (const std::string& p : parts)
            EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << p << "' not in: " << e.what();
    }
}

TEST(SemiGlobal, RejectsBadParameters)
{
    expectError([] { SemiGlobalAggregator::create(8, -1, 10); }, { "P1 = -1", ">= 0" });
    expectError([] { SemiGlobalAggregator::create(8, 20, 10); }, { "P2 = 10", ">= P1 = 20" });
    expectError([] { SemiGlobalAggregator::create(8, 20, 8000); }, { "P2 = 8000", "7936" });
    expectError([] { SemiGlobalAggregator::create(6); }, { "numPaths = 6", "4 or 8" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, -1.0); }, { "gradientScale = -1", ">= 0" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, std::nan("")); }, { "gradientScale", "finite" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 4); }, { "windowSize" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 3, -0.1); }, { "derivativeWeight = -0.1", "[0, 1]" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 3, 1.5); }, { "derivativeWeight = 1.5" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 3, std::nan("")); }, { "derivativeWeight = nan" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 3, 0.5, 0); }, { "derivativeTruncation = 0" });
    expectError([] { SemiGlobalAggregator::create(8, 16, 128, 0.0, 3, 0.5, 256); }, { "derivativeTruncation = 256" });
    Ptr<SemiGlobalAggregator> a = SemiGlobalAggregator::create();
    expectError([&] { a->setP1(a->getP2() + 1); }, { "P2 = 2048", ">= P1 = 2049" });
    expectError([&] { a->setNumPaths(16); }, { "numPaths = 16" });
    expectError([&] { a->setDerivativeWeight(2.0); }, { "derivativeWeight = 2" });
    expectError([&] { a->setDerivativeTruncation(-3); }, { "derivativeTruncation = -3" });
    expectError([&] { a->setCostMemoryLimit(-1.0); }, { "costMemoryLimit = -1" });
    expectError([&] { a->setCostMemoryLimit(std::nan("")); }, { "costMemoryLimit = nan" });
    EXPECT_EQ(a->getCostMemoryLimit(), 64.0);
    EXPECT_EQ(a->getP1(), 64); // unchanged after a rejected set
    EXPECT_EQ(a->getNumPaths(), 8);
    EXPECT_EQ(a->getDerivativeWeight(), 0.5);
    EXPECT_EQ(a->getDerivativeTruncation(), 3);
    Mat cost(10, 10, CV_32F, Scalar(1)), out;
    expectError([&] { a->aggregate(cost, out); }, { "sgm", "whole cost volume", "front end" });
    EXPECT_THROW(createCostAggregator("sgmx"), cv::Exception);
    // a guide of another size than the images
    Mat left, right;
    Rect interior;
    untexturedScene(left, right, interior);
    a->setGuideImage(Mat(20, 20, CV_8UC3, Scalar::all(0)));
    Ptr<DisparityEstimator> est = DisparityEstimator::create(a, 16);
    Mat d;
    est->compute(left, right, d, 0.0); // the front end sets the guide itself: fine
    EXPECT_EQ(d.size(), left.size());
}

TEST(SemiGlobal, DeterministicAcrossThreadCounts)
{
    const int saved = getNumThreads();
    std::vector<Mat> results;
    for (int threads : { 2, 1, 3 }) // 2 first: after 1, TBB may keep one worker
    {
        setNumThreads(threads);
        for (double s : { 0.0, 0.5 })
            results.push_back(smallPairDisparity(
                DisparityEstimator::create(SemiGlobalAggregator::create(8, 16, 128, 4.0, 3), 24), s));
    }
    setNumThreads(saved);
    for (size_t i = 2; i < results.size(); i++)
        EXPECT_EQ(norm(results[i], results[i % 2], NORM_INF), 0.0) << i;

    // On more than one thread the second pass over the cached cost splits its paths in two
    // groups (the diagonals sum into 16-row chunks): the same integers as one thread's single
    // sweep and as the passes without the cache. 4 and 8 paths, a height of 2 chunks + 5 rows.
    const Mat L = stereoview_test::randomImage(Size(45, 37), CV_8UC3, 21);
    Mat R;
    GaussianBlur(L, R, Size(3, 1), 0);
    for (int paths : { 8, 4 })
    {
        Mat ref;
        for (double limit : { 64.0, 0.0 })
            for (int threads : { 2, 1 })
            {
                setNumThreads(threads);
                Ptr<SemiGlobalAggregator> a = SemiGlobalAggregator::create(paths, 16, 128, 4.0, 3);
                a->setCostMemoryLimit(limit);
                Mat d;
                DisparityEstimator::create(a, 20, 32, false)->compute(L, R, d, 0.5);
                if (ref.empty())
                    ref = d;
                else
                    EXPECT_EQ(norm(d, ref, NORM_INF), 0.0) << paths << " paths, limit " << limit << ", " << threads
                                                           << " threads";
            }
        setNumThreads(saved);
    }
}

//! VolumeSource that counts its computeBlock() calls.
class CountingSource : public VolumeSource
{
public:
    CountingSource(const Mat& cost, int S, int rows) : VolumeSource(cost, S, rows) {}
    void computeBlock(int k, int part, Mat& buffer) const override
    {
        calls++;
        VolumeSource::computeBlock(k, part, buffer);
    }
    mutable std::atomic<int> calls{ 0 };
};

/* The cost cache of the two passes (costMemoryLimit): with it, the source is asked for each
   block once instead of twice, and the sums and winners are those without it (the brute-force
   volumes of PathSumsMatchBruteForce, blocks of 3 and 16 rows); in the front end the
   disparities with the limit 0 (always computed twice) equal the default's (the volume fits). */
TEST(SemiGlobal, CostCacheGivesTheSameSumsWithHalfTheCostBlocks)
{
    RNG rng(21);
    for (int blockRows : { 3, 16 })
        for (int paths : { 4, 8 })
        {
            const Size size(19, 23);
            const int S = 21;
            Mat cost(size.height, size.width * S, CV_8U), guide(size, CV_8U);
            rng.fill(cost, RNG::UNIFORM, 0, 256);
            rng.fill(guide, RNG::UNIFORM, 0, 256);
            sd::SgmParams p;
            p.S = S;
            p.numPaths = paths;
            p.P1 = 8;
            p.P2 = 96;
            p.gradientScale = 4.0;
            CountingSource twice(cost, S, blockRows), once(cost, S, blockRows);
            Mat v1, d1, v2, d2, cache;
            sd::semiGlobalAggregate(twice, guide, p, v1, d1);
            sd::semiGlobalAggregate(once, guide, p, v2, d2, &cache);
            const int blocks = (size.height + blockRows - 1) / blockRows;
            EXPECT_EQ(twice.calls.load(), 2 * blocks);
            EXPECT_EQ(once.calls.load(), blocks);
            const int Sp = sd::sgmPaddedRange(S);
            int mismatches = 0;
            for (int y = 0; y < size.height; y++)
                for (int x = 0; x < size.width; x++)
                    for (int d = 0; d < S; d++)
                        mismatches += v1.ptr<ushort>(y)[x * Sp + d] != v2.ptr<ushort>(y)[x * Sp + d];
            EXPECT_EQ(mismatches, 0) << "block rows " << blockRows << ", " << paths << " paths";
            EXPECT_EQ(norm(d1, d2, NORM_INF), 0.0);
            const std::vector<int> ref = referenceSum(cost, guide, p);
            int wrong = 0;
            for (int y = 0; y < size.height; y++)
                for (int x = 0; x < size.width; x++)
                {
                    const int* r = &ref[((size_t)y * size.width + x) * S];
                    wrong += d2.at<float>(y, x) != (float)(std::min_element(r, r + S) - r); // the first minimum
                }
            EXPECT_EQ(wrong, 0);
        }
    for (bool subpixel : { false, true })
        for (double s : { 0.0, 0.5 })
        {
            Ptr<SemiGlobalAggregator> cached = SemiGlobalAggregator::create(), recomputed = SemiGlobalAggregator::create();
            EXPECT_EQ(cached->getCostMemoryLimit(), 64.0);
            recomputed->setCostMemoryLimit(0.0);
            Ptr<DisparityEstimator> a = DisparityEstimator::create(cached, 24), b = DisparityEstimator::create(recomputed, 24);
            a->setSubpixelRefinement(subpixel);
            b->setSubpixelRefinement(subpixel);
            EXPECT_EQ(norm(smallPairDisparity(a, s), smallPairDisparity(b, s), NORM_INF), 0.0)
                << "s = " << s << ", subpixel " << subpixel;
        }
}

TEST(SemiGlobal, PersistsAndIsFoundByName)
{
    Ptr<SemiGlobalAggregator> a = SemiGlobalAggregator::create(4, 9, 300, 2.5, 5, 0.25, 7);
    a->setCostMemoryLimit(3.5);
    auto b = stereoview_test::roundTrip(*a);
    EXPECT_EQ(b->getCostMemoryLimit(), 3.5);
    EXPECT_EQ(b->getNumPaths(), 4);
    EXPECT_EQ(b->getP1(), 9);
    EXPECT_EQ(b->getP2(), 300);
    EXPECT_EQ(b->getGradientScale(), 2.5);
    EXPECT_EQ(b->getWindowSize(), 5);
    EXPECT_EQ(b->getDerivativeWeight(), 0.25);
    EXPECT_EQ(b->getDerivativeTruncation(), 7);

    // a file written before the derivative cost existed: its aggregator had the TAD alone
    const String old = "%YAML:1.0\n---\nformat: 1\nname: \"StereoView.SemiGlobalAggregator\"\nwindowSize: 5\n"
                       "numPaths: 8\nP1: 64\nP2: 2048\ngradientScale: 64.\n";
    FileStorage fs(old, FileStorage::READ | FileStorage::MEMORY);
    Ptr<SemiGlobalAggregator> c = SemiGlobalAggregator::create();
    c->read(fs.root());
    EXPECT_EQ(c->getDerivativeWeight(), 0.0);
    EXPECT_EQ(c->getWindowSize(), 5);

    // inside the estimator and the synthesizer
    Ptr<DisparityEstimator> e = DisparityEstimator::create(a, 32), e2 = DisparityEstimator::create();
    stereoview_test::readBack(*e, *e2);
    ASSERT_EQ(e2->getAggregator()->getShortName(), "sgm");
    Ptr<SemiGlobalAggregator> ea = e2->getAggregator().dynamicCast<SemiGlobalAggregator>();
    ASSERT_FALSE(ea.empty());
    EXPECT_EQ(ea->getP2(), 300);
    Ptr<ViewSynthesizer> v = ViewSynthesizer::create(a, FORWARD_WARPING, 32), v2 = ViewSynthesizer::create();
    stereoview_test::readBack(*v, *v2);
    ASSERT_EQ(v2->getAggregator()->getShortName(), "sgm");
    Ptr<SemiGlobalAggregator> va = v2->getAggregator().dynamicCast<SemiGlobalAggregator>();
    ASSERT_FALSE(va.empty());
    EXPECT_EQ(va->getNumPaths(), 4);
    EXPECT_EQ(va->getWindowSize(), 5);
}

/** The 8-bit cost of the aggregator at (x, y, d), computed here in double from its definition
(cost_aggregation.hpp): (1 - w) TAD + w TAD', TAD' on the luma derivative (Y(x+1) - Y(x-1)) / 2
with clamped columns, both samples linearly interpolated with replicated borders. */
double referenceCostFloat(const Mat& L, const Mat& R, int y, int x, int d, double s, int t, double w, int td)
{
    const int W = L.cols;
    const double lw[3] = { 0.114, 0.587, 0.299 };
    auto px = [&](const Mat& im, int xx, int c) { return (double)im.at<Vec3b>(y, std::min(std::max(xx, 0), W - 1))[c]; };
    auto luma = [&](const Mat& im, int xx) { return lw[0] * px(im, xx, 0) + lw[1] * px(im, xx, 1) + lw[2] * px(im, xx, 2); };
    auto deriv = [&](const Mat& im, int xx) {
        xx = std::min(std::max(xx, 0), W - 1);
        return 0.5 * (luma(im, xx + 1) - luma(im, xx - 1));
    };
    auto sample = [&](const std::function<double(int)>& f, double pos) {
        const double fl = std::floor(pos + 1e-12);
        const double fr = pos - fl;
        const double a = f((int)fl);
        return fr < 1e-9 ? a : a + fr * (f((int)fl + 1) - a);
    };
    const double xl = x + s * d, xr = x - (1.0 - s) * d;
    double tad = 0;
    for (int c = 0; c < 3; c++)
        tad += lw[c] * std::abs(sample([&](int i) { return px(L, i, c); }, xl) - sample([&](int i) { return px(R, i, c); }, xr));
    tad = 255.0 / t * std::min(tad, (double)t);
    double tadD = std::abs(sample([&](int i) { return deriv(L, i); }, xl) - sample([&](int i) { return deriv(R, i); }, xr));
    tadD = 255.0 / td * std::min(tadD, (double)td);
    return (1 - w) * tad + w * tadD;
}

int referenceCost(const Mat& L, const Mat& R, int y, int x, int d, double s, int t, double w, int td)
{
    return std::min(255, (int)std::floor(referenceCostFloat(L, R, y, x, d, s, t, w, td) + 0.5));
}

// The matching cost itself: with P1 = P2 = 0 every path cost is the pixel's cost
// (L_r(p, d) = C(p, d)), so the WTA of the estimator (no window, no median) is the per-pixel
// argmin of C. Checked against referenceCost() for the TAD alone, the derivative alone and the
// blend, on and off the sample lattice.
TEST(SemiGlobal, CostIsTheBlendOfTadAndDerivativeTad)
{
    const Mat L = stereoview_test::randomImage(Size(48, 10), CV_8UC3, 11);
    Mat R;
    GaussianBlur(L, R, Size(3, 1), 0); // not a shifted copy: every pixel has a cost profile of its own
    double worst = 1.0;
    for (double w : { 0.0, 1.0, 0.5 })
        for (double s : { 0.0, 0.3, 0.5 })
        {
            const int S = 9, t = 32, td = 5;
            Ptr<DisparityEstimator> est =
                DisparityEstimator::create(SemiGlobalAggregator::create(4, 0, 0, 0.0, 1, w, td), S, t, false);
            Mat d;
            est->compute(L, R, d, s);
            int same = 0, n = 0;
            for (int y = 0; y < L.rows; y++)
                for (int x = 0; x < L.cols; x++)
                {
                    int best = 0, bestCost = 1 << 30;
                    for (int k = 0; k < S; k++)
                    {
                        const int c = referenceCost(L, R, y, x, k, s, t, w, td);
                        if (c < bestCost)
                        {
                            bestCost = c;
                            best = k;
                        }
                    }
                    same += d.at<float>(y, x) == (float)best;
                    n++;
                }
            // float against double rounds a few costs across a half, which can move a tie:
            // measured 100 % equal in every case; bound 98 %
            EXPECT_GE(same, 0.98 * n) << "w=" << w << " s=" << s << ": " << same << " of " << n;
            worst = std::min(worst, same / (double)n);
        }
    std::printf("sgm WTA of the cost against the reference: at least %.2f %% equal\n", 100 * worst);
}

// The cost window: the mean of the cost over the window clipped to the image, rounded to 8 bits,
// then the paths. Reference: that volume from referenceCostFloat() through referenceSum() and
// its argmin. The penalties make neighbours' costs meet, so a wrong count of a clipped window
// (a border row or column) moves winners. Windows 3 to 7 take the direct sums
// (directWindowBand), 9 the running sums (boxAggregateBand); the narrow image keeps most pixels
// near a border.
TEST(SemiGlobal, WindowIsTheClippedMeanOfTheCost)
{
    const Mat L = stereoview_test::randomImage(Size(20, 14), CV_8UC3, 5);
    Mat R;
    GaussianBlur(L, R, Size(3, 1), 0);
    const int S = 7, t = 32, td = 5, H = L.rows, W = L.cols;
    const double w = 0.5;
    sd::SgmParams p;
    p.S = S;
    p.numPaths = 8;
    p.P1 = 12;
    p.P2 = 40;
    p.gradientScale = 0.0;
    const Mat guide(L.size(), CV_8UC1, Scalar(0)); // P2 constant: the guide is not read
    double worst = 1.0;
    for (int window : { 3, 5, 7, 9 })
        for (double s : { 0.0, 0.5 })
        {
            Ptr<DisparityEstimator> est = DisparityEstimator::create(
                SemiGlobalAggregator::create(p.numPaths, p.P1, p.P2, 0.0, window, w, td), S, t, false);
            Mat d;
            est->compute(L, R, d, s);
            std::vector<Mat> cost(S);
            for (int k = 0; k < S; k++)
            {
                cost[k].create(L.size(), CV_64F);
                for (int y = 0; y < H; y++)
                    for (int x = 0; x < W; x++)
                        cost[k].at<double>(y, x) = referenceCostFloat(L, R, y, x, k, s, t, w, td);
            }
            const int r = window / 2;
            Mat volume(H, W * S, CV_8UC1);
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++)
                {
                    const Rect win = Rect(x - r, y - r, window, window) & Rect(Point(), L.size());
                    for (int k = 0; k < S; k++)
                        volume.at<uchar>(y, x * S + k) =
                            (uchar)std::min(255, (int)std::floor(mean(cost[k](win))[0] + 0.5));
                }
            const std::vector<int> sum = referenceSum(volume, guide, p);
            int same = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++)
                {
                    const int* c = &sum[((size_t)y * W + x) * S];
                    same += d.at<float>(y, x) == (float)(std::min_element(c, c + S) - c);
                }
            // float against double could round a mean across a half: measured 100 % equal in every
            // case; bound 99.5 % (at most one of the 280 pixels; a count of 2R + 1 on the clipped rows
            // or columns gives 96-98 %)
            EXPECT_GE(same, 0.995 * H * W) << "window " << window << " s=" << s << ": " << same << " of " << H * W;
            worst = std::min(worst, same / (double)(H * W));
        }
    std::printf("sgm winners of the window cost against the reference: at least %.2f %% equal\n", 100 * worst);
}

// What the derivative term is for: a right image brighter by a constant (exposure, vignetting)
// leaves every TAD saturated at its truncation, while the derivative does not see the offset.
TEST(SemiGlobal, DerivativeCostHoldsUnderABrightnessOffset)
{
    stereoview_test::Scene sc = stereoview_test::layeredScene(3);
    Mat L, R, truth, dr;
    sc.renderEnds(L, truth, R, dr);
    Mat brighter = R + Scalar::all(40);
    Mat visible = sc.leftVisibleInRight();
    erode(visible, visible, Mat(), Point(-1, -1), 2);
    auto bad = [&](double w, const Mat& right) {
        Mat d;
        DisparityEstimator::create(SemiGlobalAggregator::create(8, 64, 2048, 64.0, 3, w, 3), 32)->compute(L, right, d, 0.0);
        Mat e = abs(d - truth) > 1.f;
        return countNonZero(e & visible) / (double)countNonZero(visible);
    };
    const double tadSame = bad(0.0, R), tadOffset = bad(0.0, brighter), derivOffset = bad(1.0, brighter),
                 blendOffset = bad(0.5, brighter), blendSame = bad(0.5, R);
    std::printf("sgm bad > 1 px, right image +40: TAD %.3f (%.3f without offset), derivative %.3f, default blend %.3f "
                "(%.3f without offset)\n",
                tadOffset, tadSame, derivOffset, blendOffset, blendSame);
    // measured: TAD 0.002 -> 0.860 with the offset, derivative alone 0.032, default blend 0.075
    // (0.004 without the offset); margins about 10x on the good side, 0.5 on the failing one
    EXPECT_LT(tadSame, 0.05);
    EXPECT_LT(blendOffset, 0.2);
    EXPECT_LT(blendSame, 0.05);
    EXPECT_GT(tadOffset, 0.5);
    EXPECT_LT(derivOffset, 0.05);
}

// Tiny and degenerate inputs: one-row and two-column images, S = 1 and S = width - 1, grey,
// float and constant images, every view position: no crash, disparities in 0..S-1.
TEST(SemiGlobal, ExtremeSizesAndInputs)
{
    RNG rng(3);
    for (Size sz : { Size(2, 1), Size(3, 7), Size(17, 1), Size(5, 40), Size(40, 3) })
        for (int S : { 1, sz.width - 1 })
            for (int type : { CV_8UC3, CV_8UC1, CV_32FC3 })
                for (double s : { 0.0, 0.5, 1.0 })
                {
                    Mat l(sz, type), r(sz, type), d;
                    rng.fill(l, RNG::UNIFORM, 0, 255);
                    rng.fill(r, RNG::UNIFORM, 0, 255);
                    for (int paths : { 4, 8 })
                    {
                        DisparityEstimator::create(SemiGlobalAggregator::create(paths, 10, 100, 8.0, 1), S)
                            ->compute(l, r, d, s);
                        ASSERT_EQ(d.size(), sz);
                        double lo, hi;
                        minMaxLoc(d, &lo, &hi);
                        EXPECT_GE(lo, 0.0) << sz << " S=" << S << " s=" << s;
                        EXPECT_LE(hi, S - 1.0) << sz << " S=" << S << " s=" << s;
                    }
                }
    // constant images: every cost 0, every sum 0, ties to d = 0
    Mat c(30, 40, CV_8UC3, Scalar(10, 200, 90)), d;
    DisparityEstimator::create(createCostAggregator("sgm"), 16)->compute(c, c, d, 0.5);
    EXPECT_EQ(countNonZero(d), 0);
    // a window larger than the image is refused with its name
    Mat small(2, 30, CV_8UC3, Scalar::all(0));
    expectError([&] { DisparityEstimator::create(createCostAggregator("sgm"), 8)->compute(small, small, d, 0.0); },
                { "windowSize = 3" });
}

} // namespace
