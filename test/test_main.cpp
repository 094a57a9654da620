#include "test_validation_common.hpp"

#include <stdexcept>

namespace stereoview_test {
namespace {

// The checker itself: a missing throw, a wrong message and a foreign exception all fail, and
// say so (checked on the assertion result, which both frameworks expose).
void throwsCvError() { CV_Error(cv::Error::StsBadArg, "stereoview: x = 1 is outside 2..3"); }
void throwsNothing() {}
void throwsStd() { throw std::runtime_error("not cv"); }
void expectFailureSaying(const ::testing::AssertionResult& r, const char* what)
{
    EXPECT_FALSE(r);
    EXPECT_NE(std::string(r.message()).find(what), std::string::npos) << r.message();
}
TEST(Validation_Checker, failsWhenItShould)
{
    expectFailureSaying(cvErrorRaised(throwsNothing, { "x" }, "throwsNothing()"), "did not throw");
    expectFailureSaying(cvErrorRaised(throwsCvError, { "y = " }, "throwsCvError()"), "lacks \"y = \"");
    expectFailureSaying(cvErrorRaised(throwsStd, { "x" }, "throwsStd()"), "non-cv exception");
    EXPECT_CV_ERROR(throwsCvError(), "x = 1", "2..3");
}

} // namespace
} // namespace stereoview_test

STEREOVIEW_TEST_MAIN()
