// This file is part of the stereoview module.
// Unified hole handling (paper section 3.4.3), shared by the forward and inverse paths.
//
// Our reading of the points the paper leaves open:
// - Confident pixel: hole mask 0 and a valid disparity (>= 0). Pixels with an invalid disparity
//   are filled like holes even where the mask is 0 (they cannot be trusted either).
// - A run is a maximal horizontal sequence [a, b) of non-confident pixels on a row.
// - "Three depth values on each side": the three pixels a-1, a-2, a-3 (left) and b, b+1, b+2
//   (right) that are inside the image; the confident ones among them are averaged with
//   weights 3, 2, 1 (nearest first), renormalised (a-1 and b are confident by construction, so
//   a side exists iff the run does not touch the image border on that side). Looking at
//   exactly three pixels keeps the work per run O(1).
// - Gap test |dL - dR| > gapThreshold (d = 2): occlusion, background = min(dL, dR); colour
//   from the left image when dL is the background, from the right image otherwise.
// - No gap: four candidates (dL, left), (dL, right), (dR, left), (dR, right) are sampled per hole
//   pixel x; the one closest (g-weighted L1 over channels) to the reference colour wins (first
//   one on ties). Reference colour: the 3,2,1-weighted colour averages cL, cR of the view's
//   confident pixels on each side (the same pixels as the disparities), interpolated by the
//   position in the run: ref(x) = ((b - x) cL + (x - a + 1) cR) / (b - a + 1).
// - Runs in the centre that touch one image border have one side only: that side's disparity,
//   colour from the image on the side of the border they touch (left border -> left image, as
//   in the left band). A row without any confident pixel gets disparity 0.
// - Border bands: left band x < ceil((1-s) Bw), right band x >= W - ceil(s Bw) (the right band
//   is clipped so the bands do not overlap). Band holes take the disparity of the nearest
//   confident pixel towards the centre (the right end b of the run for the left band, the left
//   end a-1 for the right band; the other side if that one is missing), left band colour from
//   the left image, right band from the right image.
// - Bw: the paper sets it per scene by hand (20 / 50 at quarter size). Default here
//   (borderWidth < 0): ceil of the largest confident disparity of the view, the widest band a
//   disparity of the scene can leave unseen by one camera ((1-s) d on the left, s d on the
//   right). borderWidth >= 0 overrides it.
// - Colour lookups: left at x0 = x + s d, right at x1 = x - (1 - s) d, linear interpolation,
//   replicated border. At s = 0 (s = 1) the view is the left (right) camera, which sees every
//   pixel of it: all lookups go to that image (at x itself), so the end views are exact.
// Cost: one read-only scan of mask and disparity per row (validation, runs, Bw), then work
// only at hole pixels (O(1) each). FILL_FROM_VIEW_BACKGROUND (the public header) adds a
// confidence row per row with holes and a search of at most 8 R steps per hole pixel that no
// camera sees (R = max(16, ceil(dmax))).
#include "hole_handling.hpp"
#include "warping.hpp" // sampleLinear

#include <cstring>
#include "hole_handling.simd.hpp"
#include "hole_handling.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

// ---- the CPU scan of the rows: src/hole_handling.simd.hpp -----------------------------------

void HoleRowInfo::addRun(const HoleRun& r)
{
    runs.push_back(r);
}

namespace {
//! The widest compiled variant of scanHoleRows this CPU runs.
void scanHoleRows(const Mat& H, const Mat& D, const Mat& V, int y0, int y1, HoleRowInfo* info)
{
    CV_CPU_DISPATCH(scanHoleRows, (H, D, V, y0, y1, info), CV_CPU_DISPATCH_MODES_ALL);
}
//! The widest compiled variant of smoothBoundaryRows this CPU runs.
void smoothBoundaryRows(const Mat& D, Mat& V, float gap, int y0, int y1, const uchar* above, const uchar* below)
{
    CV_CPU_DISPATCH(smoothBoundaryRows, (D, V, gap, y0, y1, above, below), CV_CPU_DISPATCH_MODES_ALL);
}
} // namespace

// ---- OpenCL host code (kernels: src/opencl/hole_handling.cl) --------------------------------

namespace {
//! This stage's device buffers, per thread (see deviceScratch()).
struct HoleDeviceBuffers
{
    UMat rowMax, rowBad, borderWidth, disparityBefore, viewBeforeSmoothing;
};
} // namespace

bool handleHolesDevice(const UMat& left, const UMat& right, double s, UMat& view, const UMat& hole, UMat& vdisp,
                       int borderWidth, double gap, bool validate, int* lastBorderWidth, int fillMethod,
                       bool boundarySmoothing)
{
    const Size size = left.size();
    const int rows = size.height, cols = size.width;
    HoleDeviceBuffers& buf = deviceScratch<HoleDeviceBuffers>();
    UMat &rowMax = buf.rowMax, &rowBad = buf.rowBad, &bwOut = buf.borderWidth, &disp0 = buf.disparityBefore;
    rowMax.create(1, rows, CV_32F);
    rowBad.create(1, rows, CV_32S);
    bwOut.create(1, 1, CV_32S);
    const bool fp64 = deviceHasFp64();
    String opts = format("-D CN=%d -D T=%s", left.channels(), left.depth() == CV_8U ? "uchar -D T_UCHAR" : "float");
    if (fp64)
        opts += " -D USE_DOUBLE";
    Launch scan("hole_scan", ocl::stereoview::hole_handling_oclsrc, opts);
    if (!scan.args(KA::ReadOnlyNoSize(hole), KA::ReadOnlyNoSize(vdisp), KA::PtrWriteOnly(rowMax),
                   KA::PtrWriteOnly(rowBad), rows, cols)
             .run(rows, 0))
        return false;
    if (validate)
    {
        Mat bad = rowBad.getMat(ACCESS_READ);
        for (int y = 0; y < rows; y++)
            if (bad.at<int>(y) >= 0)
                return false; // the CPU path raises the error with the position
    }
    vdisp.copyTo(disp0); // confidence is decided on the disparities before the fill
    Launch fill("hole_fill", ocl::stereoview::hole_handling_oclsrc, opts);
    if (!fill.ok())
        return false;
#define HOLE_FILL_ARGS(sv)                                                                                           \
    fill.args(KA::ReadOnlyNoSize(left), KA::ReadOnlyNoSize(right), KA::ReadWriteNoSize(view), KA::ReadOnlyNoSize(hole), \
              KA::ReadOnlyNoSize(disp0), KA::ReadWriteNoSize(vdisp), KA::PtrReadOnly(rowMax), KA::PtrWriteOnly(bwOut),  \
              rows, cols, sv, (float)gap, borderWidth)
    if (fp64)
        HOLE_FILL_ARGS(s);
    else
        HOLE_FILL_ARGS((float)s);
#undef HOLE_FILL_ARGS
    if (!fill.run(rows, 0))
        return false;
    if (fillMethod == HoleHandler::FILL_FROM_VIEW_BACKGROUND && s > 0.0 && s < 1.0)
    {
        Launch fv("hole_fill_view", ocl::stereoview::hole_handling_oclsrc, opts);
        if (!fv.args(KA::ReadWriteNoSize(view), KA::ReadOnlyNoSize(hole), KA::ReadOnlyNoSize(disp0),
                     KA::ReadWriteNoSize(vdisp), KA::PtrReadOnly(rowMax), rows, cols, (float)gap)
                 .run(rows, 0))
            return false;
    }
    if (boundarySmoothing && s > 0.0 && s < 1.0)
    {
        UMat& src = buf.viewBeforeSmoothing;
        view.copyTo(src);
        Launch sm("hole_smooth_boundaries", ocl::stereoview::hole_handling_oclsrc, opts);
        if (!sm.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(vdisp), KA::ReadWriteNoSize(view), rows, cols,
                     (float)gap)
                 .run(cols, rows))
            return false;
    }
    if (lastBorderWidth)
        *lastBorderWidth = bwOut.getMat(ACCESS_READ).at<int>(0);
    return true;
}

//! HoleHandler::handle() in place on UMat view / viewDisparity.
bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray _view, InputArray _holeMask,
                     InputOutputArray _viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth,
                     int fillMethod, bool boundarySmoothing)
{
    if (!_view.isUMat() || !_viewDisparity.isUMat())
        return false;
    UMat I0 = left.getUMat(), I1 = right.getUMat(), H = _holeMask.getUMat();
    UMat& V = _view.getUMatRef();
    UMat& D = _viewDisparity.getUMatRef();
    if (V.u == I0.u || V.u == I1.u)
        return false; // aliasing: the CPU path clones
    return handleHolesDevice(I0, I1, s, V, H, D, borderWidth, gapThreshold, true, lastBorderWidth, fillMethod,
                             boundarySmoothing);
}

} // namespace detail

namespace {

void checkGapThreshold(double v)
{
    detail::checkFiniteParameter(v, "gapThreshold", true, "pixels, paper: 2");
}

struct FillParams
{
    float s, gap;
    int W, cn, leftBand, rightBandStart;
    int srcBegin, srcEnd; // colour sources considered: 0 = left, 1 = right
    const float* g;
};

//! The decisions fillRow() takes once per run (the colour match is per pixel).
struct RunFill
{
    enum Mode { OCCLUSION, MATCH, ONE_SIDED } centreMode;
    float centreD = 0.f;
    bool centreLeft = true;
    float padLeftBand, padRightBand, len;

    RunFill(const FillParams& p, const detail::HoleRun& r)
    {
        if (r.hasL && r.hasR)
        {
            if (std::abs(r.dL - r.dR) > p.gap)
            {
                centreMode = OCCLUSION;
                centreLeft = r.dL < r.dR; // the left side is the background: occluded from the right
                centreD = std::min(r.dL, r.dR);
            }
            else
                centreMode = MATCH;
        }
        else
        {
            centreMode = ONE_SIDED;
            centreD = r.hasL ? r.dL : (r.hasR ? r.dR : 0.f);
            centreLeft = !r.hasL && (r.hasR || p.s <= 0.5f); // touches the left border: left image
        }
        padLeftBand = r.hasR ? r.nR : (r.hasL ? r.nL : 0.f);
        padRightBand = r.hasL ? r.nL : (r.hasR ? r.nR : 0.f);
        len = (float)(r.b - r.a + 1);
    }
};

//! The paper's fill of pixel x of run r (setup rf): colour V[x], disparity D[x].
template <typename T>
inline void fillPixel(const FillParams& p, const detail::HoleRun& r, const RunFill& rf, int x, const T* I0,
                      const T* I1, T* V, float* D)
{
    const int W = p.W, cn = p.cn;
    const float s = p.s, s1 = 1.f - p.s;
    float col[3];
    float d;
    bool fromLeft;
    const float xf = (float)x;
    if (x < p.leftBand)
    {
        d = rf.padLeftBand;
        fromLeft = true;
    }
    else if (x >= p.rightBandStart)
    {
        d = rf.padRightBand;
        fromLeft = false;
    }
    else if (rf.centreMode != RunFill::MATCH)
    {
        d = rf.centreD;
        fromLeft = rf.centreLeft;
    }
    else
    {
        const float wl = (float)(r.b - x) / rf.len, wr = (float)(x - r.a + 1) / rf.len;
        float ref[3];
        for (int c = 0; c < cn; c++)
            ref[c] = wl * r.cL[c] + wr * r.cR[c];
        const float cand[2] = { r.dL, r.dR };
        float best = FLT_MAX;
        d = r.dL;
        fromLeft = true;
        for (int k = 0; k < 2; k++)
            for (int src = p.srcBegin; src < p.srcEnd; src++)
            {
                const float dk = cand[k];
                if (src == 0)
                    detail::sampleLinear(I0, W, cn, xf + s * dk, col);
                else
                    detail::sampleLinear(I1, W, cn, xf - s1 * dk, col);
                float dist = 0.f;
                for (int c = 0; c < cn; c++)
                    dist += p.g[c] * std::abs(col[c] - ref[c]);
                if (dist < best)
                {
                    best = dist;
                    d = dk;
                    fromLeft = src == 0;
                }
            }
    }
    if (p.srcEnd - p.srcBegin == 1)
        fromLeft = p.srcBegin == 0; // s = 0 or 1: the view is one of the cameras
    if (fromLeft)
        detail::sampleLinear(I0, W, cn, xf + s * d, col);
    else
        detail::sampleLinear(I1, W, cn, xf - s1 * d, col);
    for (int c = 0; c < cn; c++)
        V[x * cn + c] = saturate_cast<T>(col[c]);
    D[x] = d;
}

/* The paper's fill of the runs of a row. `skip` (optional, a confidence row of
   FILL_FROM_VIEW_BACKGROUND): pixels coded `skipCode` there are left to the caller. */
template <typename T>
void fillRow(const FillParams& p, const std::vector<detail::HoleRun>& runs, const T* I0, const T* I1, T* V, float* D,
             const uchar* skip = 0, uchar skipCode = 0)
{
    for (const detail::HoleRun& r : runs)
    {
        const RunFill rf(p, r);
        for (int x = r.a; x < r.b; x++)
            if (!skip || skip[x] != skipCode)
                fillPixel(p, r, rf, x, I0, I1, V, D);
    }
}

/* FILL_FROM_VIEW_BACKGROUND on row y (fillRow has filled the other non-confident pixels):
   each non-confident pixel without a disparity looks along the 8 directions for the nearest
   confident pixel within R; the hits within `gap` of the smallest hit disparity (the
   background) give the colour and disparity, weighted 1 / distance; with no hit, fillPixel()
   (the paper's fill from the cameras) gives them. `conf` is the
   confidence before the fill; only confident pixels are read and only non-confident ones
   written, so rows run in parallel. The device form is hole_fill_view in
   src/opencl/hole_handling.cl (same order of operations). */
//! Codes of the confidence rows of FILL_FROM_VIEW_BACKGROUND.
enum ViewFillConfidence : uchar
{
    HOLE_WITH_DISPARITY = 0, //!< not confident, has a disparity (a rejected one): the cameras' fill stays
    CONFIDENT = 1,
    HOLE_UNSEEN = 2 //!< not confident, no disparity (nothing projected there): this fill
};

template <typename T>
void fillFromViewRow(const FillParams& p, const T* I0, const T* I1, const Mat& conf, Mat& V, Mat& D, int y, int R,
                     const std::vector<detail::HoleRun>& runs)
{
    const float gap = p.gap;
    static const int dx[8] = { 1, -1, 0, 0, 1, 1, -1, -1 }, dy[8] = { 0, 0, 1, -1, 1, -1, 1, -1 };
    const int W = V.cols, rows = V.rows, cn = V.channels();
    const uchar* c = conf.ptr<uchar>(y);
    T* Vy = V.ptr<T>(y);
    float* Dy = D.ptr<float>(y);
    // the non-confident pixels of the row are its runs
    for (const detail::HoleRun& run : runs)
    {
        const RunFill rf(p, run); // for the pixels nothing confident is in reach of
        for (int x = run.a; x < run.b; x++)
        {
            if (c[x] != HOLE_UNSEEN)
                continue;
            float hd[8], hw[8];
            const T* hc[8];
            int n = 0;
            float dmin = FLT_MAX;
            for (int k = 0; k < 8; k++)
            {
                int X = x, Y = y;
                // along the row the first confident pixel is the run's end (the run is maximal)
                const int t0 = k == 0 ? run.b - x : (k == 1 ? x - run.a + 1 : 1);
                X += dx[k] * (t0 - 1);
                for (int t = t0; t <= R; t++)
                {
                    X += dx[k];
                    Y += dy[k];
                    if ((unsigned)X >= (unsigned)W || (unsigned)Y >= (unsigned)rows)
                        break;
                    if (conf.ptr<uchar>(Y)[X] == CONFIDENT)
                    {
                        hd[n] = D.ptr<float>(Y)[X];
                        hw[n] = 1.f / (k < 4 ? (float)t : (float)t * 1.41421356f);
                        hc[n] = V.ptr<T>(Y) + X * cn;
                        dmin = std::min(dmin, hd[n]);
                        n++;
                        break;
                    }
                }
            }
            if (n == 0)
            {
                // nothing confident in reach: the paper's fill from the cameras
                fillPixel(p, run, rf, x, I0, I1, Vy, Dy);
                continue;
            }
            float acc[3] = { 0.f, 0.f, 0.f }, wsum = 0.f, dsum = 0.f;
            for (int i = 0; i < n; i++)
                if (hd[i] <= dmin + gap)
                {
                    for (int ch = 0; ch < cn; ch++)
                        acc[ch] += hw[i] * (float)hc[i][ch];
                    wsum += hw[i];
                    dsum += hw[i] * hd[i];
                }
            for (int ch = 0; ch < cn; ch++)
                Vy[x * cn + ch] = saturate_cast<T>(acc[ch] / wsum);
            Dy[x] = dsum / wsum;
        }
    }
}

//! The search limit R of FILL_FROM_VIEW_BACKGROUND: max(16, ceil(dmax)), at most the image's larger side.
inline int viewFillRadius(float maxConfident, int W, int rows)
{
    const int r = maxConfident > 16.f ? (int)std::ceil(maxConfident) : 16;
    return std::min(r, std::max(W, rows));
}

void checkFillMethod(int m)
{
    if (m != HoleHandler::FILL_FROM_CAMERAS && m != HoleHandler::FILL_FROM_VIEW_BACKGROUND)
        CV_Error_(Error::StsOutOfRange, ("stereoview: fillMethod = %d; accepted: HoleHandler::FILL_FROM_CAMERAS (0) or "
                                         "HoleHandler::FILL_FROM_VIEW_BACKGROUND (1)", m));
}

class HoleHandlerImpl CV_FINAL : public HoleHandler
{
public:
    HoleHandlerImpl(int borderWidth, double gapThreshold)
        : borderWidth_(borderWidth), gapThreshold_(gapThreshold), lastBorderWidth_(0)
    {
        checkGapThreshold(gapThreshold);
    }

    void handle(InputArray left, InputArray right, double s, InputOutputArray _view, InputArray _holeMask,
                InputOutputArray _viewDisparity) const CV_OVERRIDE
    {
        detail::checkImagePair(left, right);
        detail::checkViewPosition(s);
        const Size size = left.size();
        const int type = left.type();
        if (_view.empty())
            CV_Error(Error::StsBadArg, "stereoview: view is empty; pass the warped view to fill");
        if (_view.size() != size || _view.type() != type)
            CV_Error_(Error::StsUnmatchedFormats, ("stereoview: view is %dx%d %s; it must have the size and type of the inputs (%dx%d %s)",
                                                   _view.cols(), _view.rows(), typeToString(_view.type()).c_str(),
                                                   size.width, size.height, typeToString(type).c_str()));
        if (_holeMask.empty() || _holeMask.type() != CV_8UC1 || _holeMask.size() != size)
            CV_Error_(Error::StsBadArg, ("stereoview: holeMask must be CV_8UC1 of the image size %dx%d (non-zero = hole), got %dx%d %s",
                                         size.width, size.height, _holeMask.cols(), _holeMask.rows(),
                                         typeToString(_holeMask.type()).c_str()));
        if (_viewDisparity.empty() || _viewDisparity.type() != CV_32FC1 || _viewDisparity.size() != size)
            CV_Error_(Error::StsBadArg, ("stereoview: viewDisparity must be CV_32FC1 of the image size %dx%d (pixels, %g = invalid), got %dx%d %s",
                                         size.width, size.height, INVALID_DISPARITY, _viewDisparity.cols(),
                                         _viewDisparity.rows(), typeToString(_viewDisparity.type()).c_str()));
        CV_OCL_RUN(_view.isUMat() && _viewDisparity.isUMat(),
                   detail::ocl_handleHoles(left, right, s, _view, _holeMask, _viewDisparity, borderWidth_, gapThreshold_,
                                           &lastBorderWidth_, fillMethod_, boundarySmoothing_))
        if (_view.isUMat() || _viewDisparity.isUMat())
        {
            // CPU path: work on Mat copies and write them back.
            Mat v = _view.getMat().clone(), d = _viewDisparity.getMat().clone();
            handle(left, right, s, v, _holeMask, d);
            v.copyTo(_view);
            d.copyTo(_viewDisparity);
            return;
        }
        Mat I0 = left.getMat(), I1 = right.getMat(), V = _view.getMat(), H = _holeMask.getMat(),
            D = _viewDisparity.getMat();
        if (V.data == I0.data) I0 = I0.clone();
        if (V.data == I1.data) I1 = I1.clone();
        if (CV_MAT_DEPTH(type) == CV_8U)
            run<uchar>(I0, I1, V, H, D, s);
        else
            run<float>(I0, I1, V, H, D, s);
    }

    STEREOVIEW_IMPL_PROPERTY(int, BorderWidth, borderWidth_)
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, GapThreshold, gapThreshold_, checkGapThreshold(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, FillMethod, fillMethod_, checkFillMethod(value))
    STEREOVIEW_IMPL_PROPERTY(bool, BoundarySmoothing, boundarySmoothing_)
    int getLastBorderWidth() const CV_OVERRIDE { return lastBorderWidth_; }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "borderWidth" << borderWidth_ << "gapThreshold" << gapThreshold_
           << "fillMethod" << fillMethod_ << "boundarySmoothing" << boundarySmoothing_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        detail::checkStoredName(fn, *this);
        detail::readParam(fn, "borderWidth", *this, &HoleHandlerImpl::setBorderWidth);
        detail::readParam(fn, "gapThreshold", *this, &HoleHandlerImpl::setGapThreshold);
        detail::readParam(fn, "fillMethod", *this, &HoleHandlerImpl::setFillMethod);
        detail::readParam(fn, "boundarySmoothing", *this, &HoleHandlerImpl::setBoundarySmoothing);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.HoleHandler"; }

private:
    template <typename T>
    void run(const Mat& I0, const Mat& I1, Mat& V, const Mat& H, Mat& D, double s) const
    {
        const int rows = V.rows, W = V.cols, cn = V.channels();
        std::vector<detail::HoleRowInfo> info(rows);
        // FILL_FROM_VIEW_BACKGROUND (not at s = 0, 1) keeps the confidence of the rows,
        // kept per thread between calls, as the warpers' buffers (no allocation per view)
        const bool fromView = fillMethod_ == FILL_FROM_VIEW_BACKGROUND && s > 0.0 && s < 1.0;
        thread_local Mat confBuf;
        Mat conf;
        if (fromView)
        {
            confBuf.create(V.size(), CV_8UC1);
            conf = confBuf;
        }
        // Pass 1 (reads the inputs only): validation, runs with their side statistics, largest
        // disparity; the confidence rows of FILL_FROM_VIEW_BACKGROUND (the runs are the
        // non-confident pixels).
        parallel_for_(Range(0, rows), [&](const Range& r) {
            detail::scanHoleRows(H, D, V, r.start, r.end, info.data());
            if (fromView)
                for (int y = r.start; y < r.end; y++)
                {
                    const float* d = D.ptr<float>(y);
                    uchar* c = conf.ptr<uchar>(y);
                    std::memset(c, CONFIDENT, W);
                    for (const detail::HoleRun& run : info[y].runs)
                        for (int x = run.a; x < run.b; x++)
                            c[x] = d[x] < 0.f ? HOLE_UNSEEN : HOLE_WITH_DISPARITY;
                }
        });
        float maxD = -1.f;
        for (int y = 0; y < rows; y++)
        {
            if (info[y].badX >= 0)
                CV_Error_(Error::StsBadArg, ("stereoview: viewDisparity(%d, %d) = %g; disparities must be finite, >= 0 and "
                                             "below the width %d, or %g (invalid)", info[y].badX, y,
                                             D.at<float>(y, info[y].badX), W, INVALID_DISPARITY));
            maxD = std::max(maxD, info[y].maxConfident);
        }
        const int bw = borderWidth_ >= 0 ? borderWidth_ : (maxD > 0.f ? (int)std::ceil(maxD) : 0);
        lastBorderWidth_ = bw;

        FillParams p;
        p.s = (float)s;
        p.gap = (float)gapThreshold_;
        p.W = W;
        p.cn = cn;
        const double eps = 1e-9;
        p.leftBand = std::min(W, (int)std::ceil((1.0 - s) * bw - eps));
        const int rightBand = std::min(W - p.leftBand, (int)std::ceil(s * bw - eps));
        p.rightBandStart = W - rightBand;
        static const float gray[1] = { 1.f };
        static const float luma[3] = { detail::kLumaB, detail::kLumaG, detail::kLumaR };
        p.g = cn == 1 ? gray : luma;
        // At s = 0 (s = 1) the view is the left (right) camera, which sees all of it: every
        // lookup goes to that image, at x itself, whatever the inferred disparity.
        p.srcBegin = s == 1.0 ? 1 : 0;
        p.srcEnd = s == 0.0 ? 1 : 2;

        // Pass 2: fill only the runs (cost proportional to the number of holes). With
        // FILL_FROM_VIEW_BACKGROUND the pixels no camera sees take the view's background, the
        // paper's fill only where no confident pixel is in reach; both read confident pixels
        // only and write non-confident ones, so the rows run in parallel.
        const int R = fromView ? viewFillRadius(maxD, W, rows) : 0;
        parallel_for_(Range(0, rows), [&](const Range& r) {
            for (int y = r.start; y < r.end; y++)
            {
                if (info[y].runs.empty())
                    continue;
                const T *i0 = I0.ptr<T>(y), *i1 = I1.ptr<T>(y);
                if (fromView)
                {
                    fillRow<T>(p, info[y].runs, i0, i1, V.ptr<T>(y), D.ptr<float>(y), conf.ptr<uchar>(y), HOLE_UNSEEN);
                    fillFromViewRow<T>(p, i0, i1, conf, V, D, y, R, info[y].runs);
                }
                else
                    fillRow<T>(p, info[y].runs, i0, i1, V.ptr<T>(y), D.ptr<float>(y));
            }
        });
        if (boundarySmoothing_ && s > 0.0 && s < 1.0)
        {
            // Pass 3: depth boundaries of the filled view, in place, in stripes of rows that run
            // in parallel; the rows next to each stripe are copied first (their stripes change them).
            const int stripes = std::min(rows, 16);
            auto stripeStart = [&](int k) { return k * rows / stripes; };
            const size_t rowBytes = (size_t)W * V.elemSize();
            thread_local std::vector<uchar> edgeBuf;
            edgeBuf.resize(rowBytes * 2 * stripes);
            uchar* edges = edgeBuf.data(); // stripe k: the row above at 2k, the row below at 2k+1
            for (int k = 0; k < stripes; k++)
            {
                const int y0 = stripeStart(k), y1 = stripeStart(k + 1);
                if (y0 > 0)
                    std::memcpy(edges + rowBytes * 2 * k, V.ptr(y0 - 1), rowBytes);
                if (y1 < rows)
                    std::memcpy(edges + rowBytes * (2 * k + 1), V.ptr(y1), rowBytes);
            }
            parallel_for_(Range(0, stripes), [&](const Range& r) {
                for (int k = r.start; k < r.end; k++)
                    detail::smoothBoundaryRows(D, V, p.gap, stripeStart(k), stripeStart(k + 1), edges + rowBytes * 2 * k,
                                               edges + rowBytes * (2 * k + 1));
            }, stripes);
        }
    }

    int borderWidth_;
    double gapThreshold_;
    int fillMethod_ = FILL_FROM_CAMERAS;
    bool boundarySmoothing_ = false;
    mutable int lastBorderWidth_;
};

} // namespace

Ptr<HoleHandler> HoleHandler::create(int borderWidth, double gapThreshold)
{
    return makePtr<HoleHandlerImpl>(borderWidth, gapThreshold);
}

}} // namespace cv::stereoview
