// This file is part of the stereoview module.
// The plane sweep of the front end (paper Fig. 2, left half): cost -> aggregation -> WTA,
// plane by plane with a running minimum (the cost volume is never held), then the median; on
// the CPU (bands of rows in parallel_for_) and on the device (eight planes per float8).
#include "plane_sweep.hpp"
#include "aggregation.hpp"
#include "disparity_selection.hpp"

#include <atomic>

namespace cv {
namespace stereoview {
namespace detail {

// ---- OpenCL host code ----------------------------------------------------------------------

namespace {

//! The sweep's device planes, per thread (see deviceScratch()).
struct SweepDeviceBuffers
{
    UMat cost, agg, best, raw;
};

} // namespace

bool frontEndDevice(const DeviceImages& im, InputArray leftArg, double s, int S, int truncation,
                    CostAggregator& aggregator, bool median, UMat& disparity, FrontEndTimes* times)
{
    const double tick = 1000.0 / getTickFrequency();
    int64 t = getTickCount();
    const Size size = im.left.size();
    const int cn = im.left.channels();
    const DeviceAggregation* device = deviceAggregation(&aggregator);
    if (!device)
        return false; // an aggregator from outside the module: the CPU sweep
    // Per-image guide data, once per frame from I0: BO keeps its CPU boundary map (uploaded
    // once); AW weights are computed on the device from the guide pixels.
    if (aggregator.usesGuideImage() && device->guideOnHost())
        aggregator.setGuideImage(leftArg);
    // Eight disparity planes per float8 (the paper packed four into an RGBA texel). Measured on
    // PoCL: 8 lanes per work-item fill AVX registers (see doc/opencl.md).
    const int P = kPack;
    Ptr<DeviceAggregationPass> dev = device->makeDevicePass(size, P, im.leftPix, cn);
    if (!dev)
        return false;
    finishIf(times);
    if (times)
        times->aggregation += (getTickCount() - t) * tick;

    CostLattice lattice;
    const bool useLattice = lattice.init(im.leftPix, im.rightPix, cn, s, P);
    SweepDeviceBuffers& buf = deviceScratch<SweepDeviceBuffers>();
    UMat &cost = buf.cost, &agg = buf.agg, &best = buf.best, &raw = buf.raw;
    best.create(size, CV_32F);
    raw.create(size, CV_32F);
    // One group of planes is timed stage by stage (synchronised); the others run
    // asynchronously and the sweep's wall time is split by the sampled shares.
    const int groups = (S + P - 1) / P, sampled = groups > 1 ? 1 : 0;
    double share[3] = { 1, 1, 1 };
    const int64 sweep0 = getTickCount();
    for (int g = 0; g < groups; g++)
    {
        const int d0 = P * g;
        const bool timed = times && g == sampled;
        finishIf(timed);
        int64 a = getTickCount();
        if (!tadCostPacked(im.leftPix, im.rightPix, cn, d0, P, s, truncation, useLattice ? &lattice : nullptr, cost))
            return false;
        finishIf(timed);
        int64 b = getTickCount();
        const WtaTarget wta = { &best, &raw, d0, std::min(P, S - d0), g == 0 };
        // Last aggregation pass fused with the WTA update; BO with k = 0 takes the separate one.
        int64 c = b;
        if (!dev->run(cost, agg, &wta))
        {
            if (!dev->run(cost, agg, nullptr))
                return false;
            finishIf(timed);
            c = getTickCount();
            if (!deviceWtaUpdate(agg, P, d0, wta.nvalid, wta.first, best, raw))
                return false;
        }
        finishIf(timed);
        int64 e = getTickCount();
        if (timed)
        {
            share[0] = (double)(b - a);
            share[1] = (double)((c == b ? e : c) - b);
            share[2] = c == b ? 0.0 : (double)(e - c);
        }
    }
    if (times)
    {
        ocl::finish();
        const double wall = (getTickCount() - sweep0) * tick;
        const double sum = share[0] + share[1] + share[2];
        times->cost += wall * share[0] / sum;
        times->aggregation += wall * share[1] / sum;
        times->selection += wall * share[2] / sum;
    }
    t = getTickCount();
    if (median)
    {
        if (!deviceMedian3x3(raw, disparity))
            return false;
    }
    else
        raw.copyTo(disparity);
    finishIf(times);
    if (times)
        times->refinement += (getTickCount() - t) * tick;
    return true;
}

bool ocl_estimateFrontEnd(InputArray left, InputArray right, double s, int S, int truncation,
                          CostAggregator& aggregator, bool median, OutputArray _disparity, FrontEndTimes* times)
{
    if (times)
        *times = FrontEndTimes();
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _disparity.create(left.size(), CV_32FC1);
    UMat disparity = _disparity.getUMat();
    return frontEndDevice(im, left, s, S, truncation, aggregator, median, disparity, times);
}

// ---- CPU ------------------------------------------------------------------------------------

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
        // The aggregator's own fused sweep where it has one (SQ at s = 0, 0.5, 1).
        const int64 tf = getTickCount();
        if (band->sweepFused(left, right, s, S, truncation, disparity))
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
                      CostAggregator& aggregator, bool median, Mat& disparity, FrontEndTimes* times)
{
    const double tick = 1000.0 / getTickFrequency();
    if (times)
        *times = FrontEndTimes();
    int64 t = getTickCount();
    // Per-image data of guided aggregators (AW weights, BO boundary map): once per frame, from I0.
    if (aggregator.usesGuideImage())
        aggregator.setGuideImage(left);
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

} // namespace detail
}} // namespace cv::stereoview
