// The test framework of opencv_test_stereoview, the one build difference of the test sources:
// inside OpenCV's tree (the ocv_define_module branch of CMakeLists.txt, __OPENCV_BUILD) the
// tests run on opencv_ts, OpenCV's GoogleTest fork (CV_TEST_MAIN, its --test_* options);
// standalone on plain GoogleTest. Both run the same TEST / TEST_P bodies.
#ifndef STEREOVIEW_TEST_PRECOMP_HPP
#define STEREOVIEW_TEST_PRECOMP_HPP

#ifdef __OPENCV_BUILD
// The tests live in namespace stereoview_test (with cv:: spelled out), not opencv_test.
#define CV_TEST_SKIP_NAMESPACE_CHECK
#include "opencv2/ts.hpp"

//! Skips the current test with a message (reported as skipped by opencv_ts).
#define STEREOVIEW_TEST_SKIP(message) throw ::cvtest::SkipTestException(std::string(message))
//! main(): OpenCV's, which also parses the --test_* and --perf_* options.
#define STEREOVIEW_TEST_MAIN() CV_TEST_MAIN("")
#else
#include <gtest/gtest.h>
#include <string>

#define STEREOVIEW_TEST_SKIP(message) GTEST_SKIP() << std::string(message)
#define STEREOVIEW_TEST_MAIN()                                                                     \
    int main(int argc, char** argv)                                                                \
    {                                                                                              \
        ::testing::InitGoogleTest(&argc, argv);                                                    \
        return RUN_ALL_TESTS();                                                                    \
    }
#endif

#endif
