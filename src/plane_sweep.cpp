// This file is part of the stereoview module.
// The plane sweep of the front end (paper Fig. 2, left half): cost -> aggregation -> WTA,
// plane by plane with a running minimum (the cost volume is never held), then the median; on
// the CPU (bands of rows in parallel_for_) and on the device (eight planes per float8).
#include "plane_sweep.hpp"
#include "aggregation.hpp"
#include "disparity_selection.hpp"

#include <atomic>

#include "plane_sweep_fused.simd.hpp"
#include "plane_sweep_fused.simd_declarations.hpp" // CV_CPU_DISPATCH_MODES_ALL: OpenCV's, or CMakeLists.txt's

namespace cv {
namespace stereoview {
namespace detail {

// ---- OpenCL host code ----------------------------------------------------------------------

namespace {

//! The sweep's device planes, per thread (see deviceScratch()).
struct SweepDeviceBuffers
{
    UMat cost, agg, best, raw;
    UMat below, above, prev;   // sub-pixel state
    UMat dLeft, dRight, dCost; // the derivative term: luma derivatives, one packed TAD' plane
};

} // namespace

//! The 3x3 median (or a copy) of the raw winners into `disparity`, timed as refinement.
static bool refineDevice(const UMat& raw, bool median, UMat& disparity, FrontEndTimes* times)
{
    const int64 t = getTickCount();
    if (median)
    {
        if (!deviceMedian3x3(raw, disparity))
            return false;
    }
    else
        raw.copyTo(disparity);
    finishIf(times);
    if (times)
        times->refinement += (getTickCount() - t) * 1000.0 / getTickFrequency();
    return true;
}

bool frontEndDevice(const DeviceImages& im, InputArray guideArg, double s, int S, const CostSettings& costSettings,
                    CostAggregator& aggregator, bool median, bool subpixel, UMat& disparity, FrontEndTimes* times,
                    Ptr<DeviceAggregationPass>* framePass, int guide)
{
    const double tick = 1000.0 / getTickFrequency();
    int64 t = getTickCount();
    const Size size = im.left.size();
    const int cn = im.left.channels();
    SweepDeviceBuffers& buf = deviceScratch<SweepDeviceBuffers>();
    if (const VolumeAggregation* volume = volumeAggregation(&aggregator))
    {
        // sgm: cost, paths and WTA on its device volume (all timed as aggregation, as on the
        // CPU); its guide, the left view's 8-bit luma, is made on the host as the CPU path's.
        if (aggregator.usesGuideImage())
            aggregator.setGuideImage(guideArg);
        buf.raw.create(size, CV_32F);
        if (!volume->estimateWinnersDevice(im, s, S, costSettings.truncation, subpixel, buf.raw))
            return false;
        finishIf(times);
        if (times)
            times->aggregation += (getTickCount() - t) * tick;
        return refineDevice(buf.raw, median, disparity, times);
    }
    const DeviceAggregation* device = deviceAggregation(&aggregator);
    if (!device)
        return false; // an aggregator from outside the module: the CPU sweep
    // Eight disparity planes per float8 (the paper packed four into an RGBA texel). Measured on
    // PoCL: 8 lanes per work-item fill AVX registers (see doc/opencl.md).
    const int P = kPack;
    Ptr<DeviceAggregationPass> dev = framePass ? *framePass : Ptr<DeviceAggregationPass>();
    if (!dev)
    {
        // Per-image guide data, once per frame from I0: BO keeps its CPU boundary map (uploaded
        // once); AW weights are computed on the device from the guide pixels.
        if (aggregator.usesGuideImage() && device->guideOnHost())
            aggregator.setGuideImage(guideArg);
        dev = device->makeDevicePass(size, P, guide == GUIDE_FROM_RIGHT ? im.rightPix : im.leftPix, cn);
        if (!dev)
            return false;
        if (framePass)
            *framePass = dev; // the next view of this frame reuses it
    }
    finishIf(times);
    if (times)
        times->aggregation += (getTickCount() - t) * tick;

    CostLattice lattice;
    const bool useLattice = lattice.init(im.leftPix, im.rightPix, cn, s, P);
    const bool derivative = costSettings.derivativeWeight > 0.f;
    if (derivative &&
        !(lumaDerivativeDevice(im.leftPix, cn, buf.dLeft) && lumaDerivativeDevice(im.rightPix, cn, buf.dRight)))
        return false;
    UMat &cost = buf.cost, &agg = buf.agg, &best = buf.best, &raw = buf.raw;
    best.create(size, CV_32F);
    raw.create(size, CV_32F);
    if (subpixel)
    {
        buf.below.create(size, CV_32F);
        buf.above.create(size, CV_32F);
        buf.prev.create(size, CV_32F);
    }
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
        if (!tadCostPacked(im.leftPix, im.rightPix, cn, d0, P, s, costSettings.truncation,
                           useLattice ? &lattice : nullptr, cost))
            return false;
        if (derivative && !derivativeCostPacked(buf.dLeft, buf.dRight, d0, P, s, costSettings.derivativeWeight,
                                                costSettings.derivativeTruncation, buf.dCost, cost))
            return false;
        finishIf(timed);
        int64 b = getTickCount();
        const WtaTarget wta = { &best, &raw, d0, std::min(P, S - d0), g == 0, subpixel ? &buf.below : nullptr,
                                &buf.above, &buf.prev };
        // Last aggregation pass fused with the WTA update; BO with k = 0 takes the separate one.
        int64 c = b;
        if (!dev->run(cost, agg, &wta))
        {
            if (!dev->run(cost, agg, nullptr))
                return false;
            finishIf(timed);
            c = getTickCount();
            if (!deviceWtaUpdate(agg, P, wta))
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
    if (subpixel)
    {
        t = getTickCount();
        if (!deviceSubpixelFit(best, buf.below, buf.above, raw))
            return false;
        finishIf(times);
        if (times)
            times->refinement += (getTickCount() - t) * tick;
    }
    return refineDevice(raw, median, disparity, times);
}

bool ocl_estimateFrontEnd(InputArray left, InputArray right, double s, int S, const CostSettings& cost,
                          CostAggregator& aggregator, bool median, bool subpixel, OutputArray _disparity,
                          FrontEndTimes* times)
{
    if (times)
        *times = FrontEndTimes();
    DeviceImages im;
    if (!im.init(left, right))
        return false;
    _disparity.create(left.size(), CV_32FC1);
    UMat disparity = _disparity.getUMat();
    return frontEndDevice(im, left, s, S, cost, aggregator, median, subpixel, disparity, times);
}

// ---- CPU ------------------------------------------------------------------------------------

// ---- the fused box sweep (SQ): src/plane_sweep_fused.simd.hpp ------------------------------

//! The widest compiled variant of fusedBoxSweep this CPU runs (see plane_sweep_fused.simd.hpp).
static bool fusedBoxSweepDispatch(int R, const Mat& left, const Mat& right, int pad, double s, int S,
                                  const CostSettings& cost, bool subpixel, Mat& disparity)
{
    CV_CPU_DISPATCH(fusedBoxSweep, (R, left, right, pad, s, S, cost, subpixel, disparity), CV_CPU_DISPATCH_MODES_ALL);
}

// ---- the band chain ---------------------------------------------------------------------------

//! Upper bound of BandAggregation::planesPerPass() honoured by the sweep.
const int kMaxPlanesPerPass = 8;

namespace {

//! The sub-pixel state of a band's running minimum (see wtaUpdateRowSubpixel()).
struct SubpixelState
{
    Mat below, above, prev;
    void reset(int rows, int cols)
    {
        below.create(rows, cols, CV_32F);
        above.create(rows, cols, CV_32F);
        prev.create(rows, cols, CV_32F);
        below.setTo(INFINITY);
        above.setTo(INFINITY);
        prev.setTo(INFINITY);
    }
    void update(const float* cost, int y, float d, float* best, float* disp, int W)
    {
        wtaUpdateRowSubpixel(cost, d, best, disp, below.ptr<float>(y), above.ptr<float>(y), prev.ptr<float>(y), W);
    }
    void fit(const Mat& best, Mat& disp) const
    {
        for (int y = 0; y < disp.rows; y++)
            subpixelFitRow(disp.ptr<float>(y), best.ptr<float>(y), below.ptr<float>(y), above.ptr<float>(y),
                           disp.cols);
    }
};

} // namespace

void sweepDisparities(const Mat& leftImage, const Mat& rightImage, ImagePlanes& left, ImagePlanes& right, double s,
                      int S, const CostSettings& costSettings, const CostAggregator& aggregator, bool subpixel,
                      Mat& disparity, FrontEndTimes* times)
{
    CV_INSTRUMENT_REGION();
    const int H = leftImage.rows, W = leftImage.cols;
    // Padded by S + 1 replicated columns: every cost row (offsets up to S - 1 pixels, and the
    // interpolation partner) is one vector loop, no clamped border part (tadCostRow).
    const int pad = S + 1;
    // The float planes of the whole pair, for the paths that read them whole.
    auto wholePlanes = [&]() {
        toPlanes(leftImage, left, pad);
        toPlanes(rightImage, right, pad);
    };
    disparity.create(H, W, CV_32F);
    const BandAggregation* band = bandAggregation(&aggregator);
    const int truncation = costSettings.truncation;
    const bool derivative = costSettings.derivativeWeight > 0.f;
    const float dw = costSettings.derivativeWeight;
    const int dt = costSettings.derivativeTruncation;
    const double tick = 1000.0 / getTickFrequency();
    if (const VolumeAggregation* volume = volumeAggregation(&aggregator))
    {
        // The whole range at once (SGM), cost included: reported as aggregation time.
        const int64 tv = getTickCount();
        volume->estimateWinners(leftImage, rightImage, pad, s, S, truncation, subpixel, disparity);
        if (times)
            times->aggregation += (getTickCount() - tv) * tick;
        return;
    }

    if (!band)
    {
        // An aggregator from outside the module: whole planes through its public aggregate().
        wholePlanes();
        Mat cost(H, W, CV_32F), agg, best(H, W, CV_32F, Scalar(FLT_MAX));
        SubpixelState sub;
        if (subpixel)
            sub.reset(H, W);
        disparity.setTo(0);
        ImagePlanes dl, dr;
        if (derivative)
        {
            lumaDerivativeRows(left, 0, H, dl);
            lumaDerivativeRows(right, 0, H, dr);
        }
        for (int d = 0; d < S; d++)
        {
            for (int y = 0; y < H; y++)
            {
                tadCostRow(left, right, y, d, s, truncation, cost.ptr<float>(y));
                if (derivative)
                    derivativeCostRow(dl, dr, y, d, s, dw, dt, cost.ptr<float>(y));
            }
            aggregator.aggregate(cost, agg);
            if (!subpixel)
            {
                selectWinnerTakesAll(agg, d, best, disparity);
                continue;
            }
            if (agg.type() != CV_32FC1 || agg.size() != cost.size() || !checkRange(agg, true, nullptr, -FLT_MAX, FLT_MAX))
                CV_Error(Error::StsBadArg, "stereoview: the aggregator returned no finite CV_32FC1 plane of the cost's size");
            for (int y = 0; y < H; y++)
                sub.update(agg.ptr<float>(y), y, (float)d, best.ptr<float>(y), disparity.ptr<float>(y), W);
        }
        if (subpixel)
            sub.fit(best, disparity);
        return;
    }

    band->checkReady(Size(W, H));
    {
        // A box aggregator (SQ): cost (with the derivative term when set), box sums and WTA in
        // one fused sweep, at any s.
        const int64 tf = getTickCount();
        const int boxR = band->boxRadius();
        if (boxR >= 0 && fusedBoxSweepDispatch(boxR, leftImage, rightImage, pad, s, S, costSettings, subpixel, disparity))
        {
            if (times) // one fused pass: cost, aggregation and selection cannot be told apart
                times->aggregation += (getTickCount() - tf) * tick;
            return;
        }
    }
    const int R = band->supportRadius(), bh = band->bandRows(H);
    const int nbands = (H + bh - 1) / bh;
    std::atomic<int64> tCost(0), tAgg(0), tSel(0);
    const int64 t0 = getTickCount();
    // Planes aggregated per call (a fixed count, so the memory does not grow with S).
    const int P = std::max(1, std::min(band->planesPerPass(), kMaxPlanesPerPass));
    // Planes whose cost rows are made together, row by row, then aggregated P at a time: a
    // band's image rows, read once per plane, stay in the cache for the next planes of the
    // group. At 1920 columns those rows of both images are megabytes, more than L2, and were
    // streamed from memory again for every plane. The group's cost planes must still fit half
    // of a 1 MiB L2 for the aggregator to read them from there, unless one plane alone does not
    // (then the largest group wins). Measured in perf/profile_notes.md (2026-12-19).
    int G = P;
    if (P == 1)
    {
        const size_t planeBytes = (size_t)(bh + 2 * R) * W * sizeof(float), budget = (size_t)512 << 10;
        G = planeBytes > budget ? kMaxPlanesPerPass : std::max(1, std::min(kMaxPlanesPerPass, (int)(budget / planeBytes)));
    }
    parallel_for_(Range(0, nbands), [&](const Range& r) {
        // per worker thread, reused across calls (sized for the largest band, viewed per band)
        thread_local BandScratch scratch;
        thread_local Mat costAll[kMaxPlanesPerPass], aggAll[kMaxPlanesPerPass], bestAll;
        thread_local SubpixelState sub;
        thread_local ImagePlanes dl, dr; // the band's derivative rows (derivative term only)
        // The band's rows of both images as float planes (row c0 at 0): per band, not the whole
        // pair (1920x1080 colour, S = 128: 54 MiB for the whole pair, 5 MiB for a band of 100 rows).
        thread_local ImagePlanes bl, br;
        const int maxRows = bh + 2 * R;
        for (int p = 0; p < G; p++)
            if (costAll[p].rows < maxRows || costAll[p].cols != W)
                costAll[p].create(maxRows, W, CV_32F);
        for (int p = 0; p < P; p++)
            if (aggAll[p].rows < bh || aggAll[p].cols != W)
                aggAll[p].create(bh, W, CV_32F);
        if (bestAll.rows < bh || bestAll.cols != W)
            bestAll.create(bh, W, CV_32F);
        Mat costBuf[kMaxPlanesPerPass], aggBuf[kMaxPlanesPerPass], bestCost;
        int64 cCost = 0, cAgg = 0, cSel = 0;
        for (int b = r.start; b < r.end; b++)
        {
            const int y0 = b * bh, y1 = std::min(H, y0 + bh);
            const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
            for (int p = 0; p < G; p++)
                costBuf[p] = costAll[p].rowRange(0, c1 - c0);
            for (int p = 0; p < P; p++)
                aggBuf[p] = aggAll[p].rowRange(0, y1 - y0);
            bestCost = bestAll.rowRange(0, y1 - y0);
            bestCost.setTo(FLT_MAX);
            Mat bestDisp = disparity.rowRange(y0, y1);
            bestDisp.setTo(0);
            if (subpixel)
                sub.reset(y1 - y0, W);
            {
                const int64 a = getTickCount();
                pairRowPlanes(leftImage, rightImage, c0, c1, pad, derivative, bl, br, dl, dr);
                cCost += getTickCount() - a;
            }
            for (int g0 = 0; g0 < S; g0 += G)
            {
                const int ng = std::min(G, S - g0);
                const int64 a = getTickCount();
                for (int y = c0; y < c1; y++)
                    for (int p = 0; p < ng; p++)
                    {
                        float* c = costBuf[p].ptr<float>(y - c0);
                        tadCostRow(bl, br, y - c0, g0 + p, s, truncation, c);
                        if (derivative)
                            derivativeCostRow(dl, dr, y - c0, g0 + p, s, dw, dt, c);
                    }
                cCost += getTickCount() - a;
                for (int q0 = 0; q0 < ng; q0 += P)
                {
                    const int d0 = g0 + q0, np = std::min(P, ng - q0);
                    const int64 bt = getTickCount();
                    if (np == 1)
                        band->aggregateBand(costBuf[q0], c0, y0, y1, aggBuf[0], scratch);
                    else
                        band->aggregateBands(costBuf + q0, np, c0, y0, y1, aggBuf, scratch);
                    const int64 c = getTickCount();
                    // Planes in increasing d, as the plain chain: the same ties.
                    for (int p = 0; p < np; p++)
                        for (int y = 0; y < y1 - y0; y++)
                        {
                            if (subpixel)
                                sub.update(aggBuf[p].ptr<float>(y), y, (float)(d0 + p), bestCost.ptr<float>(y),
                                           bestDisp.ptr<float>(y), W);
                            else
                                wtaUpdateRow(aggBuf[p].ptr<float>(y), (float)(d0 + p), bestCost.ptr<float>(y),
                                             bestDisp.ptr<float>(y), W);
                        }
                    cAgg += c - bt;
                    cSel += getTickCount() - c;
                }
            }
            if (subpixel)
            {
                const int64 f = getTickCount();
                sub.fit(bestCost, bestDisp);
                cSel += getTickCount() - f;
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

void estimateFrontEnd(InputArray left, InputArray right, double s, int S, const CostSettings& cost,
                      CostAggregator& aggregator, bool median, bool subpixel, Mat& disparity, FrontEndTimes* times,
                      int guide)
{
    const double tick = 1000.0 / getTickFrequency();
    if (times)
        *times = FrontEndTimes();
    int64 t = getTickCount();
    // Per-image data of guided aggregators (AW weights, BO boundary map): once per frame, from I0
    // (from I1 for the right view's disparity: the sweep at s = 1 is on I1's lattice).
    if (aggregator.usesGuideImage() && guide != GUIDE_ALREADY_SET)
        aggregator.setGuideImage(guide == GUIDE_FROM_RIGHT ? right : left);
    if (times)
        times->aggregation = (getTickCount() - t) * tick;
    // Float planes (of the paths that read the whole pair) and the raw map are kept per thread
    // between calls: re-allocating ~10 MiB per frame cost ~3 ms of page faults at Teddy size on
    // this VM.
    thread_local ImagePlanes L, R;
    thread_local Mat raw;
    sweepDisparities(left.getMat(), right.getMat(), L, R, s, S, cost, aggregator, subpixel, median ? raw : disparity,
                     times);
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
