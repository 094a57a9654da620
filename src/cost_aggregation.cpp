// This file is part of the stereoview module.
// Cost aggregation (paper 3.3), what the aggregators share: the registry of the module's
// aggregators (factory by name, persistence), whole-plane aggregation on the CPU and the
// device. The aggregators are in aggregation_square / _shiftable / _boundary / _truncated /
// _adaptive / _semiglobal .cpp.
#include "aggregation.hpp"

#include <cstring>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

Ptr<CostAggregator> makeSquare() { return SquareWindowAggregator::create(); }
Ptr<CostAggregator> makeShiftable() { return ShiftableWindowAggregator::create(); }
Ptr<CostAggregator> makeBoundary() { return BoundaryGuidedAggregator::create(); }
Ptr<CostAggregator> makeTruncated() { return TruncatedWindowsAggregator::create(); }
Ptr<CostAggregator> makeAdaptive() { return AdaptiveWeightsAggregator::create(); }
Ptr<CostAggregator> makeSemiGlobal() { return SemiGlobalAggregator::create(); }

struct AggregatorEntry
{
    const char* shortName; // getShortName()
    const char* longName;  // accepted by createCostAggregator() too
    Ptr<CostAggregator> (*create)(); // at the paper's defaults
};

/* The registry: the module's aggregators, in the paper's order. Adding an aggregator is one
   line here (and its own files); the factory, persistence and name list read only this. */
const AggregatorEntry kAggregators[] = {
    { "sq", "square", makeSquare },
    { "sh", "shiftable", makeShiftable },
    { "bo", "boundary", makeBoundary },
    { "tr", "truncated", makeTruncated },
    { "aw", "adaptive", makeAdaptive },
    { "sgm", "semiglobal", makeSemiGlobal }, // not in the paper: Hirschmueller's path aggregation
};

String acceptedNames()
{
    String list;
    for (const AggregatorEntry& e : kAggregators)
        list += (list.empty() ? "" : ", ") + String(e.shortName);
    return list;
}

} // namespace

int bandHeight(int rows, int radius)
{
    // Bands trade recomputed margin rows (2R per band) against parallelism and cache
    // footprint. The layout must not depend on getNumThreads(): running sums and recursive
    // filters restart at band starts, so another layout rounds differently, and results must
    // be bit-identical for any thread count (test_determinism.cpp).
    // Band count n ~ rows / (6R + 32), so that the margins cost at most ~1/3 of a band
    // (the old rows/64 layout recomputed 38 % (SQ) to 67 % (TR, AW) extra rows at Teddy
    // size: -10 % time for TR and AW, -6 % for SQ, measured single-threaded), at least 2
    // and at most 64, rounded down to an even count (to a multiple of 4 from 8 on) so that
    // 2 or 4 workers get equal shares.
    int n = rows / (6 * radius + 32);
    n = std::max(2, std::min(64, n));
    n = n >= 8 ? n / 4 * 4 : n / 2 * 2;
    int h = (rows + n - 1) / n;
    h = std::max(h, 2 * radius + 16);
    return std::max(1, std::min(h, rows));
}

int BandAggregation::bandRows(int rows) const
{
    return bandHeight(rows, supportRadius());
}

bool GuideKey::matchOrStore(const Mat& image)
{
    if (!last_.empty() && last_.size() == image.size() && last_.type() == image.type())
    {
        const size_t rowBytes = (size_t)image.cols * image.elemSize();
        bool same = true;
        for (int y = 0; y < image.rows && same; y++)
            same = std::memcmp(last_.ptr(y), image.ptr(y), rowBytes) == 0;
        if (same)
            return true;
    }
    image.copyTo(last_);
    return false;
}

void aggregatePlane(const BandAggregation& agg, InputArray _cost, OutputArray _aggregated)
{
    if (_cost.empty())
        CV_Error(Error::StsBadArg, "stereoview: cost is empty");
    if (_cost.type() != CV_32FC1)
        CV_Error_(Error::StsUnsupportedFormat, ("stereoview: cost has type %s; accepted: CV_32FC1",
                                                typeToString(_cost.type()).c_str()));
    Mat cost = _cost.getMat();
    if (!checkRange(cost, true, nullptr, -FLT_MAX, FLT_MAX))
        CV_Error(Error::StsBadArg, "stereoview: cost holds NaN or Inf values; accepted: finite costs (0..255)");
    agg.checkReady(cost.size());
    _aggregated.create(cost.size(), CV_32F);
    Mat aggregated = _aggregated.getMat();
    if (aggregated.data == cost.data)
        cost = cost.clone();
    const int H = cost.rows, R = agg.supportRadius(), bh = agg.bandRows(H);
    const int nbands = (H + bh - 1) / bh;
    parallel_for_(Range(0, nbands), [&](const Range& r) {
        BandScratch scratch;
        for (int b = r.start; b < r.end; b++)
        {
            const int y0 = b * bh, y1 = std::min(H, y0 + bh);
            const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
            Mat out = aggregated.rowRange(y0, y1);
            agg.aggregateBand(cost.rowRange(c0, c1), c0, y0, y1, out, scratch);
        }
    });
}

const BandAggregation* bandAggregation(const CostAggregator* aggregator)
{
    return dynamic_cast<const BandAggregation*>(aggregator);
}

const DeviceAggregation* deviceAggregation(const CostAggregator* aggregator)
{
    return dynamic_cast<const DeviceAggregation*>(aggregator);
}

bool ocl_aggregatePlane(const BandAggregation& band, const DeviceAggregation& device, InputArray _cost,
                        OutputArray _aggregated)
{
    if (_cost.type() != CV_32FC1 || _cost.empty())
        return false;
    band.checkReady(_cost.size()); // same errors as the CPU path
    Ptr<DeviceAggregationPass> pass = device.makeDevicePass(_cost.size(), 1, UMat(), 0);
    if (!pass)
        return false;
    UMat cost = _cost.getUMat();
    _aggregated.create(cost.size(), CV_32FC1);
    UMat out = _aggregated.getUMat(); // in place is fine: every pass reads the cost before out is written
    return pass->run(cost, out, nullptr);
}

void writeAggregator(FileStorage& fs, const String& key, const CostAggregator& aggregator)
{
    fs << key << "{";
    aggregator.write(fs);
    fs << "}";
}

Ptr<CostAggregator> readAggregator(const FileNode& node)
{
    const String name = (String)node["name"];
    for (const AggregatorEntry& e : kAggregators)
    {
        Ptr<CostAggregator> a = e.create();
        if (a->getDefaultName() == name)
        {
            a->read(node);
            return a;
        }
    }
    CV_Error_(Error::StsBadArg, ("stereoview: the stored aggregator '%s' is unknown; accepted: the module's "
                                 "aggregators (%s)", name.c_str(), acceptedNames().c_str()));
}

} // namespace detail

Ptr<CostAggregator> createCostAggregator(const String& name)
{
    for (const detail::AggregatorEntry& e : detail::kAggregators)
        if (name == e.shortName || name == e.longName)
            return e.create();
    CV_Error_(Error::StsBadArg, ("stereoview: aggregator '%s' is unknown; accepted: %s", name.c_str(),
                                 detail::acceptedNames().c_str()));
}

std::vector<String> getCostAggregatorNames()
{
    std::vector<String> names;
    for (const detail::AggregatorEntry& e : detail::kAggregators)
        names.push_back(e.shortName);
    return names;
}

}} // namespace cv::stereoview
