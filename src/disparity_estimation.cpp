// This file is part of the stereoview module.
// The stereo front end (paper Fig. 2, left half): cost -> aggregation -> WTA -> median,
// swept plane by plane with a running minimum; the cost volume is never held.
#include "disparity_estimation.hpp"
#include "disparity_selection.hpp"
#include "ocl_chain.hpp"

#include <atomic>

namespace cv {
namespace stereoview {
namespace detail {

// aggregation_square.cpp: the square-window sweep fused and vectorised over disparities
// (bit-identical to the chain below); false when it does not apply (other aggregator, s).
bool fusedSquareSweep(const CostAggregator& aggregator, const ImagePlanes& left, const ImagePlanes& right,
                      double s, int S, int truncation, Mat& disparity);

//! Upper bound of BandAggregation::planesPerPass() honoured by the sweep.
const int kMaxPlanesPerPass = 8;

void sweepDisparities(const ImagePlanes& left, const ImagePlanes& right, double s, int S, int truncation,
                      const CostAggregator& aggregator, Mat& disparity, FrontEndTimes* times)
{
    CV_INSTRUMENT_REGION();
    const int H = left.rows(), W = left.cols();
    disparity.create(H, W, CV_32F);
    const BandAggregation* band = bandAggregation(&aggregator);
    const double tick = 1000.0 / getTickFrequency();

    if (!band)
    {
        // An aggregator from outside the module: whole planes through its public aggregate().
        Mat cost(H, W, CV_32F), agg, best(H, W, CV_32F, Scalar(FLT_MAX));
        disparity.setTo(0);
        for (int d = 0; d < S; d++)
        {
            for (int y = 0; y < H; y++)
                tadCostRow(left, right, y, d, s, truncation, cost.ptr<float>(y));
            aggregator.aggregate(cost, agg);
            selectWinnerTakesAll(agg, d, best, disparity);
        }
        return;
    }

    band->checkReady(Size(W, H));
    {
        const int64 tf = getTickCount();
        if (fusedSquareSweep(aggregator, left, right, s, S, truncation, disparity))
        {
            if (times) // one fused pass: cost, aggregation and selection cannot be told apart
                times->aggregation += (getTickCount() - tf) * tick;
            return;
        }
    }
    const int R = band->supportRadius(), bh = bandHeight(H, R);
    const int nbands = (H + bh - 1) / bh;
    std::atomic<int64> tCost(0), tAgg(0), tSel(0);
    const int64 t0 = getTickCount();
    // Planes aggregated per call (a fixed count, so the memory does not grow with S).
    const int P = std::max(1, std::min(band->planesPerPass(), kMaxPlanesPerPass));
    parallel_for_(Range(0, nbands), [&](const Range& r) {
        // per worker thread, reused across calls (sized for the largest band, viewed per band)
        thread_local BandScratch scratch;
        thread_local Mat costAll[kMaxPlanesPerPass], aggAll[kMaxPlanesPerPass], bestAll;
        const int maxRows = bh + 2 * R;
        for (int p = 0; p < P; p++)
        {
            if (costAll[p].rows < maxRows || costAll[p].cols != W)
                costAll[p].create(maxRows, W, CV_32F);
            if (aggAll[p].rows < bh || aggAll[p].cols != W)
                aggAll[p].create(bh, W, CV_32F);
        }
        if (bestAll.rows < bh || bestAll.cols != W)
            bestAll.create(bh, W, CV_32F);
        Mat costBuf[kMaxPlanesPerPass], aggBuf[kMaxPlanesPerPass], bestCost;
        int64 cCost = 0, cAgg = 0, cSel = 0;
        for (int b = r.start; b < r.end; b++)
        {
            const int y0 = b * bh, y1 = std::min(H, y0 + bh);
            const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
            for (int p = 0; p < P; p++)
            {
                costBuf[p] = costAll[p].rowRange(0, c1 - c0);
                aggBuf[p] = aggAll[p].rowRange(0, y1 - y0);
            }
            bestCost = bestAll.rowRange(0, y1 - y0);
            bestCost.setTo(FLT_MAX);
            Mat bestDisp = disparity.rowRange(y0, y1);
            bestDisp.setTo(0);
            for (int d0 = 0; d0 < S; d0 += P)
            {
                const int np = std::min(P, S - d0);
                int64 a = getTickCount();
                for (int p = 0; p < np; p++)
                    for (int y = c0; y < c1; y++)
                        tadCostRow(left, right, y, d0 + p, s, truncation, costBuf[p].ptr<float>(y - c0));
                int64 bt = getTickCount();
                if (np == 1)
                    band->aggregateBand(costBuf[0], c0, y0, y1, aggBuf[0], scratch);
                else
                    band->aggregateBands(costBuf, np, c0, y0, y1, aggBuf, scratch);
                int64 c = getTickCount();
                // Planes in increasing d, as the plain chain: the same ties.
                for (int p = 0; p < np; p++)
                    for (int y = 0; y < y1 - y0; y++)
                        wtaUpdateRow(aggBuf[p].ptr<float>(y), (float)(d0 + p), bestCost.ptr<float>(y),
                                     bestDisp.ptr<float>(y), W);
                int64 e = getTickCount();
                cCost += bt - a;
                cAgg += c - bt;
                cSel += e - c;
            }
        }
        tCost += cCost;
        tAgg += cAgg;
        tSel += cSel;
    });
    if (times)
    {
        // Per-thread tick sums, scaled so that the three shares add up to the wall time.
        const double wall = (getTickCount() - t0) * tick;
        const double sum = (double)(tCost + tAgg + tSel);
        const double k = sum > 0 ? wall / sum : 0.0;
        times->cost = tCost * k;
        times->aggregation += tAgg * k;
        times->selection = tSel * k;
    }
}

void estimateFrontEnd(InputArray left, InputArray right, double s, int S, int truncation,
                      CostAggregator& aggregator, bool median, Mat& disparity, FrontEndTimes* times,
                      bool guideFromRight)
{
    const double tick = 1000.0 / getTickFrequency();
    if (times)
        *times = FrontEndTimes();
    int64 t = getTickCount();
    // Per-image data of guided aggregators (AW weights, BO boundary map): once per frame, from I0
    // (from I1 for the right view's disparity: the sweep at s = 1 is on I1's lattice).
    if (aggregator.usesGuideImage())
        aggregator.setGuideImage(guideFromRight ? right : left);
    if (times)
        times->aggregation = (getTickCount() - t) * tick;
    // Float planes and the raw map are kept per thread between calls: re-allocating ~10 MiB
    // per frame cost ~3 ms of page faults at Teddy size on this VM.
    thread_local ImagePlanes L, R;
    toPlanes(left, L);
    toPlanes(right, R);
    thread_local Mat raw;
    sweepDisparities(L, R, s, S, truncation, aggregator, median ? raw : disparity, times);
    if (median)
    {
        t = getTickCount();
        refineDisparityMedian(raw, disparity);
        if (times)
            times->refinement = (getTickCount() - t) * tick;
    }
}

namespace {

class DisparityEstimatorImpl CV_FINAL : public FrontEndParams<DisparityEstimator>
{
public:
    DisparityEstimatorImpl(const Ptr<CostAggregator>& aggregator, int numDisparities, int truncation, bool median)
        : FrontEndParams(aggregator, numDisparities, truncation, median)
    {
    }

    void compute(InputArray left, InputArray right, OutputArray _disparity, double s) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImagePair(left, right);
        checkViewPosition(s);
        checkNumDisparities(numDisparities_, left.cols());
        const int S = numDisparities_ > 0 ? numDisparities_ : estimateDisparityRange(left, right);
        checkWindowSize(aggregator_->getWindowSize(), "aggregator windowSize", left.size());
        lastNumDisparities_ = S;
        CV_OCL_RUN(_disparity.isUMat(), ocl_estimateFrontEnd(left, right, s, S, truncation_, *aggregator_, median_, _disparity))
        Mat disparity;
        estimateFrontEnd(left, right, s, S, truncation_, *aggregator_, median_, disparity, nullptr);
        disparity.copyTo(_disparity);
    }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "numDisparities" << numDisparities_ << "truncation" << truncation_
           << "medianFilter" << (int)median_ << "aggregator" << "{";
        aggregator_->write(fs);
        fs << "}";
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        CV_Assert((String)fn["name"] == getDefaultName());
        setNumDisparities((int)fn["numDisparities"]);
        setTruncation((int)fn["truncation"]);
        median_ = (int)fn["medianFilter"] != 0;
        const FileNode an = fn["aggregator"];
        if (!an.empty())
        {
            static const char* names[][2] = { { "StereoView.SquareWindowAggregator", "sq" },
                                              { "StereoView.ShiftableWindowAggregator", "sh" },
                                              { "StereoView.BoundaryGuidedAggregator", "bo" },
                                              { "StereoView.TruncatedWindowsAggregator", "tr" },
                                              { "StereoView.AdaptiveWeightsAggregator", "aw" } };
            const String n = (String)an["name"];
            for (auto& e : names)
                if (n == e[0])
                {
                    Ptr<CostAggregator> a = createCostAggregator(e[1]);
                    a->read(an);
                    aggregator_ = a;
                }
        }
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.DisparityEstimator"; }

};

} // namespace
} // namespace detail

Ptr<DisparityEstimator> DisparityEstimator::create(const Ptr<CostAggregator>& aggregator, int numDisparities,
                                                   int truncation, bool medianFilter)
{
    return makePtr<detail::DisparityEstimatorImpl>(aggregator, numDisparities, truncation, medianFilter);
}

void estimateDisparity(InputArray left, InputArray right, OutputArray disparity, const String& aggregator,
                       int numDisparities, double s)
{
    DisparityEstimator::create(createCostAggregator(aggregator), numDisparities)->compute(left, right, disparity, s);
}

void convertDisparity(InputArray disparity, OutputArray disparity32F)
{
    Mat out;
    detail::toDisparity32F(disparity, out, "disparity", Size());
    out.copyTo(disparity32F);
}

}} // namespace cv::stereoview
