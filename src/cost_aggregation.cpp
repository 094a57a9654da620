// This file is part of the stereoview module.
// Cost aggregation (paper 3.3): the factory by short name. The aggregators are in
// aggregation_square / _shiftable / _boundary / _truncated / _adaptive / _semiglobal .cpp.
#include "precomp.hpp"

namespace cv {
namespace stereoview {

Ptr<CostAggregator> createCostAggregator(const String& name)
{
    if (name == "sq" || name == "square") return SquareWindowAggregator::create();
    if (name == "sh" || name == "shiftable") return ShiftableWindowAggregator::create();
    if (name == "bo" || name == "boundary") return BoundaryGuidedAggregator::create();
    if (name == "tr" || name == "truncated") return TruncatedWindowsAggregator::create();
    if (name == "aw" || name == "adaptive") return AdaptiveWeightsAggregator::create();
    if (name == "sgm" || name == "semiglobal") return SemiGlobalAggregator::create();
    CV_Error_(Error::StsBadArg, ("stereoview: aggregator '%s' is unknown; accepted: sq, sh, bo, tr, aw, sgm", name.c_str()));
}

}} // namespace cv::stereoview
