// Shared test helpers: Middlebury data location, loading, bad-pixel counting.
#ifndef STEREOVIEW_TEST_COMMON_HPP
#define STEREOVIEW_TEST_COMMON_HPP

#include <gtest/gtest.h>
#include <opencv2/stereoview.hpp>
#include <opencv2/imgproc.hpp>
#include "scene.hpp"
#include "image_io.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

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
            GTEST_SKIP() << "Middlebury data not found in " << stereoview_test::middleburyDir()    \
                         << " (set STEREOVIEW_DATA)";                                              \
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

} // namespace stereoview_test
#endif
