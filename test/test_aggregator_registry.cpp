// The registry of the module's aggregators: names, factory, and the one FileStorage format in
// which DisparityEstimator and ViewSynthesizer save the aggregator they hold.
#include "test_common.hpp"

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
    const std::vector<String> expected = { "sq", "sh", "bo", "tr", "aw" };
    EXPECT_EQ(names, expected); // the paper's order
    for (const String& n : names)
    {
        Ptr<CostAggregator> a = createCostAggregator(n);
        ASSERT_FALSE(a.empty()) << n;
        EXPECT_EQ(a->getShortName(), n);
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
    Ptr<ViewSynthesizer> back = ViewSynthesizer::create();
    stereoview_test::readBack(*vs, *back);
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
        EXPECT_NE(e.err.find("sq, sh, bo, tr, aw"), std::string::npos) << e.err;
    }
    EXPECT_EQ(est->getAggregator()->getShortName(), "tr"); // unchanged
}

} // namespace
