// Helpers of the input-validation tests (Validation_*, in each stage's test file): each invalid
// input must raise cv::Exception whose message names the parameter and the accepted values
// (asserted on substrings of cv::Exception::err, the message without OpenCV's file/line
// decoration). Validation_Checker.failsWhenItShould (test_main.cpp) checks the checker.
//
// Accepted image types everywhere: CV_8UC1, CV_8UC3, CV_32FC1, CV_32FC3 (finite, 0..255).
#ifndef STEREOVIEW_TEST_VALIDATION_COMMON_HPP
#define STEREOVIEW_TEST_VALIDATION_COMMON_HPP

#include "test_common.hpp"

#include <cmath>
#include <exception>
#include <initializer_list>
#include <limits>

namespace stereoview_test {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/** Runs `f`: success when it throws cv::Exception whose message (Exception::err) holds every
needle; any other outcome is a failure that says what happened (`expr` names the call). */
template <class F>
::testing::AssertionResult cvErrorRaised(F&& f, std::initializer_list<const char*> needles, const char* expr)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        ::testing::AssertionResult r = ::testing::AssertionSuccess();
        for (const char* n : needles)
            if (e.err.find(n) == std::string::npos)
            {
                if (r)
                    r = ::testing::AssertionFailure() << expr << ": message \"" << e.err << "\"";
                r << " lacks \"" << n << "\"";
            }
        return r;
    }
    catch (const std::exception& e)
    {
        return ::testing::AssertionFailure() << expr << ": threw a non-cv exception: " << e.what();
    }
    return ::testing::AssertionFailure() << expr << ": did not throw";
}
//! A failure at the caller's line unless `stmt` throws cv::Exception naming every needle.
#define EXPECT_CV_ERROR(stmt, ...) \
    EXPECT_TRUE(::stereoview_test::cvErrorRaised([&]() { (void)(stmt); }, { __VA_ARGS__ }, #stmt))

const char* const kAcceptedTypes = "accepted: CV_8UC1, CV_8UC3";

// The shared image checks, applied to every stage that takes a stereo pair.

//! Calls `f(left, right)` with each invalid pair and checks the message.
template <class F>
void checkPairRejected(F f, const char* where)
{
    SCOPED_TRACE(where);
    const cv::Size sz(32, 24);
    cv::Mat a = randomImage(sz, CV_8UC3, 1), b = randomImage(sz, CV_8UC3, 2);
    EXPECT_CV_ERROR(f(cv::Mat(), b), "left is empty");
    EXPECT_CV_ERROR(f(a, cv::Mat()), "right is empty");
    EXPECT_CV_ERROR(f(a, randomImage(cv::Size(31, 24), CV_8UC3, 3)), "left (32x24) and right (31x24) must have the same size");
    EXPECT_CV_ERROR(f(a, randomImage(sz, CV_8UC1, 3)), "must have the same type");
    EXPECT_CV_ERROR(f(a, randomImage(sz, CV_32FC3, 3)), "must have the same type");
    // Unsupported depths and channel counts, on both sides.
    const int bad[] = { CV_8UC2, CV_8UC4, CV_16UC1, CV_16SC3, CV_32SC1, CV_64FC1, CV_64FC3, CV_32FC2, CV_32FC4, CV_8SC1 };
    for (int t : bad)
    {
        SCOPED_TRACE(cv::typeToString(t));
        cv::Mat u(sz, t, cv::Scalar::all(1));
        EXPECT_CV_ERROR(f(u, u), "left has type", kAcceptedTypes, "CV_32FC1, CV_32FC3");
        EXPECT_CV_ERROR(f(a, u), "right has type", kAcceptedTypes);
    }
    // Non-finite float pixels, grey and colour, left and right.
    for (int t : { CV_32FC1, CV_32FC3 })
    {
        cv::Mat l = randomImage(sz, t, 4), r = randomImage(sz, t, 5);
        cv::Mat ln = l.clone(), ri = r.clone();
        ln.ptr<float>(3)[7] = (float)kNaN;
        ri.ptr<float>(20)[2] = (float)kInf;
        EXPECT_CV_ERROR(f(ln, r), "left holds NaN or Inf", "finite");
        EXPECT_CV_ERROR(f(l, ri), "right holds NaN or Inf", "finite");
        cv::Mat rm = r.clone();
        rm.ptr<float>(0)[0] = -(float)kInf;
        EXPECT_CV_ERROR(f(l, rm), "right holds NaN or Inf");
    }
}

//! Calls `f(s)` with each invalid view position; `name` is the parameter the message must name.
template <class F>
void checkPositionRejected(F f, const char* where, const char* name = "s = ")
{
    SCOPED_TRACE(where);
    for (double s : { -0.001, 1.001, -1.0, 2.0, kNaN, kInf, -kInf })
        EXPECT_CV_ERROR(f(s), name, "is outside [0, 1]");
}

} // namespace stereoview_test
#endif
