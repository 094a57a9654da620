// Shared test helpers: Middlebury data location, loading, bad-pixel counting, random images,
// image comparisons and the aggregator sets the stage tests loop over.
#ifndef STEREOVIEW_TEST_COMMON_HPP
#define STEREOVIEW_TEST_COMMON_HPP

#include "test_precomp.hpp"
#include <opencv2/stereoview.hpp>
#include <opencv2/imgproc.hpp>
#include "scene.hpp"
#include "image_io.hpp"

#include <algorithm>
#include <cfloat>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace stereoview_test {

//! Middlebury directory: $STEREOVIEW_DATA, else ../shared/data/middlebury beside the checkout.
inline std::string middleburyDir()
{
    const char* env = std::getenv("STEREOVIEW_DATA");
    return env && *env ? std::string(env) : std::string(STEREOVIEW_DEFAULT_DATA);
}
inline bool fileExists(const std::string& p) { return std::ifstream(p).good(); }

//! Skips the current test when the Middlebury scenes are not there (a user's fresh machine).
#define SKIP_WITHOUT_MIDDLEBURY(file)                                                              \
    do {                                                                                           \
        if (!stereoview_test::fileExists(stereoview_test::middleburyDir() + "/" + (file)))         \
            STEREOVIEW_TEST_SKIP("Middlebury data not found in " + stereoview_test::middleburyDir() \
                                 + " (set STEREOVIEW_DATA)");                                      \
    } while (0)

//! Fraction of pixels with |d - truth| > 1 where mask != 0 (truth > 0 if no mask).
inline double badRate(const cv::Mat& d, const cv::Mat& truth, const cv::Mat& mask = cv::Mat(), double thr = 1.0)
{
    long bad = 0, n = 0;
    for (int y = 0; y < d.rows; y++)
        for (int x = 0; x < d.cols; x++)
        {
            const float t = truth.at<float>(y, x);
            if (mask.empty() ? !(t > 0) : !mask.at<uchar>(y, x))
                continue;
            n++;
            if (std::abs(d.at<float>(y, x) - t) > thr)
                bad++;
        }
    return n ? (double)bad / n : 0.0;
}

//! Per-pixel maximum over channels of |a - b| (same type as the inputs, one channel).
inline cv::Mat maxAbsDiffPerPixel(const cv::Mat& a, const cv::Mat& b)
{
    cv::Mat d;
    cv::absdiff(a, b, d);
    if (d.channels() > 1)
    {
        cv::Mat flat = d.reshape(1, d.rows * d.cols);
        cv::reduce(flat, flat, 1, cv::REDUCE_MAX);
        d = flat.reshape(1, a.rows);
    }
    return d;
}

//! write() of `from` into an in-memory FileStorage, then read() of that node into `to`.
inline void readBack(const cv::Algorithm& from, cv::Algorithm& to)
{
    cv::FileStorage out(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    from.write(out);
    cv::FileStorage in(out.releaseAndGetString(), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    to.read(in.root());
}

//! A default-made T (T::create()) that has read what `from` wrote.
template <class T>
inline cv::Ptr<T> roundTrip(const T& from)
{
    cv::Ptr<T> to = T::create();
    readBack(from, *to);
    return to;
}

//! Uniform random image of any type, values 0..255 (deterministic per seed).
inline cv::Mat randomImage(cv::Size sz, int type, uint64 seed)
{
    cv::Mat m(sz, type);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
    return m;
}
//! A CV_32FC1 cost plane in [0, 255].
inline cv::Mat randomCost(cv::Size sz, uint64 seed) { return randomImage(sz, CV_32FC1, seed) * (255.0 / 256.0); }
//! A CV_32FC1 cost plane, RNG::fill uniform in [0, 255) with float bounds (deterministic per seed).
inline cv::Mat uniformCost(cv::Size size, uint64 seed)
{
    cv::Mat c(size, CV_32F);
    cv::RNG rng(seed);
    rng.fill(c, cv::RNG::UNIFORM, 0.f, 255.f);
    return c;
}

//! Largest absolute difference of two arrays of the same type (L-inf norm).
inline double maxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

inline bool allFinite(const cv::Mat& m) { return cv::checkRange(m, true, nullptr, -FLT_MAX, FLT_MAX); }

//! Fraction of pixels whose largest channel difference exceeds `tol`, and the mean abs difference.
inline void compareImages(const cv::Mat& a, const cv::Mat& b, double tol, double& fractionOff, double& meanAbs)
{
    cv::Mat d;
    cv::absdiff(a.reshape(1), b.reshape(1), d);
    d.convertTo(d, CV_32F);
    cv::Mat perPixel = d.reshape(a.channels());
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
    meanAbs = cv::mean(d)[0];
}

/* Tiny images, stage by stage (what the library does; pinned by Extremes_Tiny.* in
   test_cost_aggregation.cpp, test_synthesis.cpp and test_metrics.cpp):
    * TruncatedAbsoluteDifference::compute: any size from 1x1, disparity 0..width-1.
    * aggregators: any plane at least windowSize x windowSize (so 1x1, 1xN, Nx1 with
      windowSize = 1); a plane smaller than the window throws "... larger than the image".
    * DisparityEstimator / estimateDisparity / ViewSynthesizer / synthesize(): need
      numDisparities in 1..width-1, hence width >= 2, and the aggregator window must fit:
      1x1 and Nx1 (one column) throw a numDisparities error, 1xN (one row) works with
      windowSize 1; numDisparities = 0 (estimate) needs width >= 3.
    * selectWinnerTakesAll, refineDisparityMedian, convertDisparity, the warpers, HoleHandler and
      the metrics: any size from 1x1. */

//! Every aggregator of the module, at a given (valid) window size.
inline std::vector<cv::Ptr<cv::stereoview::CostAggregator>> aggregatorsOfSize(int w)
{
    using namespace cv::stereoview;
    return { SquareWindowAggregator::create(w), ShiftableWindowAggregator::create(w, std::max(0, w / 2 - 1)),
             BoundaryGuidedAggregator::create(((w - 1) / 4) * 4 + 1), TruncatedWindowsAggregator::create(w),
             AdaptiveWeightsAggregator::create(w) };
}
//! The end-to-end check of one aggregator: disparity (S = 32, s = 0) of layeredScene() and its
//! bad-pixel rate (> 1 px) on the left pixels visible in the right view.
inline double layeredSceneBadRate(const cv::Ptr<cv::stereoview::CostAggregator>& agg)
{
    const Scene sc = layeredScene();
    cv::Mat left, right, dl, dr, disp;
    sc.renderEnds(left, dl, right, dr);
    cv::stereoview::DisparityEstimator::create(agg, 32)->compute(left, right, disp, 0.0);
    return badRate(disp, dl, sc.leftVisibleInRight());
}

//! Every aggregator of the module with the paper's defaults (createCostAggregator).
inline std::vector<cv::Ptr<cv::stereoview::CostAggregator>> defaultAggregators()
{
    using cv::stereoview::createCostAggregator;
    return { createCostAggregator("sq"), createCostAggregator("sh"), createCostAggregator("bo"),
             createCostAggregator("tr"), createCostAggregator("aw") };
}

} // namespace stereoview_test
#endif
