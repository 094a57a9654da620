// Helpers of the OpenCL accuracy tests: UMat results against Mat results on the same input.
#ifndef STEREOVIEW_TEST_OCL_COMMON_HPP
#define STEREOVIEW_TEST_OCL_COMMON_HPP

#include "test_common.hpp"
#include "ocl_runtime.hpp" // cv::stereoview::detail::oclKernelLaunches()
#include "warping.hpp"     // ocl_forwardWarp, ocl_inverseWarp
#include "hole_handling.hpp" // ocl_handleHoles
#include <opencv2/core/ocl.hpp>
#include <cstdlib>

namespace stereoview_test {

/* OpenCV ignores CPU OpenCL devices (PoCL) unless OPENCV_OPENCL_DEVICE selects them; CTest
   sets it, and this makes a direct run of the binary behave the same (an explicit setting
   wins). It must happen before OpenCV initialises OpenCL, hence at load time. */
static const int kSelectCpuDevice = [] {
    setenv("OPENCV_OPENCL_DEVICE", ":CPU:", 0);
    return 0;
}();

//! Skips only when there is no OpenCL platform at all; otherwise OpenCL must be in use.
#define OCL_REQUIRE_DEVICE()                                                                              \
    do {                                                                                                  \
        if (!cv::ocl::haveOpenCL())                                                                       \
            STEREOVIEW_TEST_SKIP("no OpenCL platform on this machine (install pocl-opencl-icd to run)");  \
        cv::ocl::setUseOpenCL(true);                                                                      \
        ASSERT_TRUE(cv::ocl::useOpenCL()) << "OpenCL is present but not used: no device selected "        \
                                             "(OPENCV_OPENCL_DEVICE=" << (std::getenv("OPENCV_OPENCL_DEVICE") ? std::getenv("OPENCV_OPENCL_DEVICE") : "") << ")"; \
    } while (0)

inline int64_t launches() { return cv::stereoview::detail::oclKernelLaunches(); }

//! Fraction of pixels where a and b (same size and type) differ by more than tol.
inline double differingFraction(const cv::Mat& a, const cv::Mat& b, double tol = 0.0)
{
    CV_Assert(a.size() == b.size() && a.type() == b.type());
    cv::Mat d;
    cv::absdiff(a.reshape(1), b.reshape(1), d);
    d = d.reshape(a.channels());
    if (a.channels() > 1)
    {
        std::vector<cv::Mat> ch;
        cv::split(d, ch);
        d = ch[0];
        for (size_t i = 1; i < ch.size(); i++)
            d = cv::max(d, ch[i]);
    }
    return (double)cv::countNonZero(d > tol) / (double)a.total();
}

//! The standard pair of the tests: layered scene, left (s = 0) and right (s = 1) views.
struct Pair
{
    cv::Mat left, right, trueLeftDisparity;
    explicit Pair(int channels = 3, cv::Size size = cv::Size(192, 144))
    {
        Scene sc = layeredScene(channels, size);
        cv::Mat dr;
        sc.renderEnds(left, trueLeftDisparity, right, dr);
    }
};

} // namespace stereoview_test
#endif
