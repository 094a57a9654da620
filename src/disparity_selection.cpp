// This file is part of the stereoview module.
// Disparity selection: winner-takes-all over a running minimum (paper 3.3, the depth-test trick).
#include "disparity_selection.hpp"
#include "disparity_selection.simd.hpp"
#include "disparity_selection.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void wtaUpdateRow(const float* cost, float d, float* bestCost, float* bestDisp, int W)
{
    CV_CPU_DISPATCH(wtaUpdateRow, (cost, d, bestCost, bestDisp, W), CV_CPU_DISPATCH_MODES_ALL);
}

void wtaUpdateRowSubpixel(const float* cost, float d, float* bestCost, float* bestDisp, float* costBelow,
                          float* costAbove, float* prevCost, int W)
{
    CV_CPU_DISPATCH(wtaUpdateRowSubpixel, (cost, d, bestCost, bestDisp, costBelow, costAbove, prevCost, W),
                    CV_CPU_DISPATCH_MODES_ALL);
}

void subpixelFitRow(float* disparity, const float* bestCost, const float* costBelow, const float* costAbove, int W)
{
    for (int x = 0; x < W; x++)
        disparity[x] += subpixelOffset(costBelow[x], bestCost[x], costAbove[x]);
}

// ---- OpenCL host code (kernels: src/opencl/disparity_selection.cl) -------------------------

bool deviceWtaUpdate(const UMat& cost, int npack, const WtaTarget& t)
{
    const String opts = format("-D NPACK=%d", npack) + (t.below ? " -D SUBPIXEL" : "");
    Launch l("wta_update", ocl::stereoview::disparity_selection_oclsrc, opts);
    l.args(KA::ReadOnlyNoSize(cost), KA::ReadWriteNoSize(*t.best), KA::ReadWrite(*t.disp), t.d0, t.nvalid,
           t.first ? 1 : 0);
    if (t.below)
        l.args(KA::PtrReadWrite(*t.below), KA::PtrReadWrite(*t.above), KA::PtrReadWrite(*t.prev));
    return l.run(cost.cols, cost.rows);
}

bool deviceSubpixelFit(const UMat& best, const UMat& below, const UMat& above, UMat& disp)
{
    Launch l("subpixel_fit", ocl::stereoview::disparity_selection_oclsrc, "-D NPACK=1");
    return l.args(KA::ReadOnlyNoSize(best), KA::ReadWrite(disp), KA::PtrReadOnly(below), KA::PtrReadOnly(above))
        .run(disp.cols, disp.rows);
}

//! selectWinnerTakesAll() on UMat: the running-minimum update in place.
static bool ocl_selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _best, InputOutputArray _disp)
{
    if (!_best.isUMat() || !_disp.isUMat())
        return false;
    UMat cost = _cost.getUMat(), best = _best.getUMat(), disp = _disp.getUMat();
    const WtaTarget target = { &best, &disp, disparity, 1, false, nullptr, nullptr, nullptr };
    return deviceWtaUpdate(cost, 1, target);
}

} // namespace detail

void selectWinnerTakesAll(InputArray _cost, int disparity, InputOutputArray _bestCost, InputOutputArray _bestDisparity)
{
    CV_INSTRUMENT_REGION();
    if (_cost.empty() || _cost.type() != CV_32FC1)
        CV_Error(Error::StsBadArg, "stereoview: cost must be a non-empty CV_32FC1 plane");
    // a NaN cost would never win and leave the pixel silently at an earlier disparity
    if (!checkRange(_cost, true, nullptr, -FLT_MAX, FLT_MAX))
        CV_Error(Error::StsBadArg, "stereoview: cost holds NaN or Inf; accepted: finite values");
    if (disparity < 0)
        CV_Error_(Error::StsOutOfRange, ("stereoview: disparity = %d must be >= 0", disparity));
    const Size sz = _cost.size();
    if (_bestCost.type() != CV_32FC1 || _bestCost.size() != sz)
        CV_Error(Error::StsUnmatchedSizes, "stereoview: bestCost must be CV_32FC1 of the cost's size");
    if (_bestDisparity.type() != CV_32FC1 || _bestDisparity.size() != sz)
        CV_Error(Error::StsUnmatchedSizes, "stereoview: bestDisparity must be CV_32FC1 of the cost's size");
    CV_OCL_RUN(_bestCost.isUMat() && _bestDisparity.isUMat(),
               detail::ocl_selectWinnerTakesAll(_cost, disparity, _bestCost, _bestDisparity))
    Mat cost = _cost.getMat(), best = _bestCost.getMat(), disp = _bestDisparity.getMat();
    for (int y = 0; y < sz.height; y++)
        detail::wtaUpdateRow(cost.ptr<float>(y), (float)disparity, best.ptr<float>(y), disp.ptr<float>(y), sz.width);
}

}} // namespace cv::stereoview
