#include "test_validation_common.hpp"

#include <gtest/gtest-spi.h>
#include <stdexcept>

namespace stereoview_test {
namespace {

// The checker itself: a missing throw, a wrong message and a foreign exception all fail.
void throwsCvError() { CV_Error(cv::Error::StsBadArg, "stereoview: x = 1 is outside 2..3"); }
void throwsNothing() {}
void throwsStd() { throw std::runtime_error("not cv"); }
TEST(Validation_Checker, failsWhenItShould)
{
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsNothing(), "x"), "did not throw");
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsCvError(), "y = "), "lacks \"y = \"");
    EXPECT_NONFATAL_FAILURE(EXPECT_CV_ERROR(throwsStd(), "x"), "non-cv exception");
    EXPECT_CV_ERROR(throwsCvError(), "x = 1", "2..3");
}

} // namespace
} // namespace stereoview_test

int main(int argc, char** argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
