// Determinism: bit-identical results for repeated runs, for any cv::setNumThreads() value, and
// for separate ViewSynthesizer instances used from several threads at once.
#include "test_common.hpp"

#include <thread>

namespace stereoview_test {
namespace {

using namespace cv;
using namespace cv::stereoview;

//! Restores the OpenCV thread count at scope exit.
struct ThreadCountGuard
{
    int saved = getNumThreads();
    ~ThreadCountGuard() { setNumThreads(saved); }
};

bool bitEqual(const Mat& a, const Mat& b)
{
    if (a.size() != b.size() || a.type() != b.type())
        return false;
    const size_t rowBytes = a.cols * a.elemSize();
    for (int y = 0; y < a.rows; y++)
        if (std::memcmp(a.ptr(y), b.ptr(y), rowBytes) != 0)
            return false;
    return true;
}

struct Output
{
    Mat view, disparity, holes;
    bool operator==(const Output& o) const
    {
        return bitEqual(view, o.view) && bitEqual(disparity, o.disparity) && bitEqual(holes, o.holes);
    }
};

struct Pair
{
    Mat left, right;
};
Pair scenePair(Size size = Size(160, 120), int channels = 3)
{
    const Scene sc = layeredScene(channels, size);
    Pair p;
    Mat d;
    sc.renderEnds(p.left, d, p.right, d);
    return p;
}

Output run(ViewSynthesizer& vs, const Pair& p, double s)
{
    Output o;
    vs.synthesize(p.left, p.right, s, o.view, o.disparity, o.holes);
    return o;
}


// Repeated calls on one instance, and a fresh instance: the same bits.
TEST(Determinism_Repeat, sameInstanceAndFreshInstance)
{
    const Pair p = scenePair();
    for (const String& name : getCostAggregatorNames())
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        {
            SCOPED_TRACE(cv::format("%s mode %d", name.c_str(), mode));
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(name), mode, 32);
            const Output a = run(*vs, p, 0.5);
            const Output b = run(*vs, p, 0.5);
            EXPECT_TRUE(a == b);
            // A different view in between must not leave state behind.
            run(*vs, p, 0.2);
            EXPECT_TRUE(run(*vs, p, 0.5) == a);
            Ptr<ViewSynthesizer> fresh = ViewSynthesizer::create(createCostAggregator(name), mode, 32);
            EXPECT_TRUE(run(*fresh, p, 0.5) == a);
        }
}

// cv::setNumThreads(1), 2 and more: the same bits (the band layout of the plane sweep must not
// depend on the thread count, or float sums would round differently).
TEST(Determinism_Threads, oneVersusTwoAndMore)
{
    ThreadCountGuard guard;
    const Pair p = scenePair(Size(160, 240)); // tall enough for several bands per thread
    for (const String& name : getCostAggregatorNames())
        for (int mode : { FORWARD_WARPING, INVERSE_WARPING })
        {
            SCOPED_TRACE(cv::format("%s mode %d", name.c_str(), mode));
            setNumThreads(1);
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(name), mode, 32);
            const Output one = run(*vs, p, 0.5);
            for (int threads : { 2, 3, 8 })
            {
                SCOPED_TRACE(threads);
                setNumThreads(threads);
                EXPECT_TRUE(run(*vs, p, 0.5) == one);
            }
        }
}

TEST(Determinism_Threads, stagesOneVersusTwo)
{
    ThreadCountGuard guard;
    const Pair p = scenePair(Size(128, 300));
    RNG rng(5);
    Mat cost(p.left.size(), CV_32F);
    rng.fill(cost, RNG::UNIFORM, 0, 255);
    for (const String& name : getCostAggregatorNames())
    {
        SCOPED_TRACE(name);
        Ptr<CostAggregator> a = createCostAggregator(name);
        a->setGuideImage(p.left);
        Mat agg[2], disp[2], range[2];
        int S[2];
        // A volume aggregator (sgm) has no per-plane aggregate(): its planes are checked through
        // the estimator only (and in its own tests).
        bool perPlane = true;
        try
        {
            a->aggregate(cost, agg[0]);
        }
        catch (const cv::Exception& e)
        {
            ASSERT_EQ(e.code, cv::Error::StsNotImplemented) << e.what();
            perPlane = false;
        }
        for (int i = 0; i < 2; i++)
        {
            setNumThreads(i + 1);
            if (perPlane)
                a->aggregate(cost, agg[i]);
            DisparityEstimator::create(a, 32)->compute(p.left, p.right, disp[i], 0.3);
            S[i] = estimateDisparityRange(p.left, p.right);
        }
        if (perPlane)
        {
            EXPECT_TRUE(bitEqual(agg[0], agg[1]));
        }
        EXPECT_TRUE(bitEqual(disp[0], disp[1]));
        EXPECT_EQ(S[0], S[1]);
    }
}

// Two instances used from two std::threads at once give the serial results. Guided aggregators
// (their per-image data lives in the aggregator) are used on purpose: each instance has its own.
TEST(Determinism_Concurrency, twoInstancesTwoThreads)
{
    const Pair p = scenePair();
    const Pair q = scenePair(Size(160, 120), 1);
    struct Job
    {
        const char* aggregator;
        int mode;
        const Pair* pair;
        double s;
    };
    const Job jobs[2] = { { "aw", INVERSE_WARPING, &p, 0.5 }, { "bo", FORWARD_WARPING, &q, 0.25 } };
    const int repeats = 3;
    Output serial[2];
    for (int j = 0; j < 2; j++)
    {
        Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator(jobs[j].aggregator), jobs[j].mode, 32);
        serial[j] = run(*vs, *jobs[j].pair, jobs[j].s);
    }
    Output concurrent[2][repeats];
    std::thread threads[2];
    for (int j = 0; j < 2; j++)
        threads[j] = std::thread([&, j]() {
            Ptr<ViewSynthesizer> vs =
                ViewSynthesizer::create(createCostAggregator(jobs[j].aggregator), jobs[j].mode, 32);
            for (int k = 0; k < repeats; k++)
                concurrent[j][k] = run(*vs, *jobs[j].pair, jobs[j].s);
        });
    for (std::thread& t : threads)
        t.join();
    for (int j = 0; j < 2; j++)
        for (int k = 0; k < repeats; k++)
            EXPECT_TRUE(concurrent[j][k] == serial[j]) << "job " << j << " repeat " << k;

    // The same aggregator type and input in both threads (separate instances).
    Output same[2];
    for (int j = 0; j < 2; j++)
        threads[j] = std::thread([&, j]() {
            Ptr<ViewSynthesizer> vs = ViewSynthesizer::create(createCostAggregator("aw"), INVERSE_WARPING, 32);
            same[j] = run(*vs, p, 0.5);
        });
    for (std::thread& t : threads)
        t.join();
    EXPECT_TRUE(same[0] == serial[0]);
    EXPECT_TRUE(same[1] == serial[0]);
}

} // namespace
} // namespace stereoview_test
