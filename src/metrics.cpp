// This file is part of the stereoview module.
// Evaluation measures of the paper's section 5: NRMSE (Baker et al.), PSNR, the nonocc mask
// of a view, disparity bad-pixel rate.
#include "precomp.hpp"

#include <limits>

namespace cv {
namespace stereoview {

namespace {

void checkComparedPair(InputArray synthesized, InputArray truth)
{
    detail::checkImagePair(synthesized, truth, "synthesized", "truth");
}

Mat checkMask(InputArray mask, Size size)
{
    if (mask.empty())
        return Mat();
    if (mask.type() != CV_8UC1 || mask.size() != size)
        CV_Error_(Error::StsBadArg, ("stereoview: mask must be empty or CV_8UC1 of size %dx%d (non-zero = evaluated), got %dx%d %s",
                                     size.width, size.height, mask.cols(), mask.rows(), typeToString(mask.type()).c_str()));
    return mask.getMat();
}

/* Disparity of the view at s seen from one input: a z-buffered splat (largest disparity wins)
   of the known (> 0) disparities, xs = x0 - round(s d) from the left, xs = x1 + round((1-s) d)
   from the right, round(v) = floor(v + 0.5). Unlike ForwardWarper, the one-pixel cracks that
   rounding opens inside a surface (neighbours whose disparities differ by <= 1 px, i.e. the
   same surface for the 1 px tolerance) are closed with the interpolated disparity, so that a
   slanted surface seen by both cameras is not counted as occluded. O(W) per row. */
void splatKnown(const float* D, int W, double k, bool fromLeft, float* out)
{
    for (int x = 0; x < W; x++)
        out[x] = 0.f;
    int prevXs = 0;
    float prevD = 0.f;
    bool prevValid = false;
    for (int x = 0; x < W; x++)
    {
        const float d = D[x];
        if (!(d > 0.f))
        {
            prevValid = false;
            continue;
        }
        const int dm = (int)std::floor(k * d + 0.5);
        const int xs = fromLeft ? x - dm : x + dm;
        if ((unsigned)xs < (unsigned)W && d > out[xs])
            out[xs] = d;
        if (prevValid && std::abs(d - prevD) <= 1.f && xs > prevXs + 1)
        {
            for (int xi = std::max(prevXs + 1, 0); xi < std::min(xs, W); xi++)
            {
                const float di = prevD + (d - prevD) * (float)(xi - prevXs) / (float)(xs - prevXs);
                if (di > out[xi])
                    out[xi] = di;
            }
        }
        prevValid = true;
        prevXs = xs;
        prevD = d;
    }
}

} // namespace

double computeNRMSE(InputArray synthesized, InputArray truth, InputArray _mask)
{
    checkComparedPair(synthesized, truth);
    const Size size = truth.size();
    Mat M = checkMask(_mask, size);
    Mat S, T;
    detail::toLuma(synthesized, S);
    detail::toLuma(truth, T);
    const int W = size.width, H = size.height;
    double sum = 0;
    long n = 0;
    for (int y = 0; y < H; y++)
    {
        const float* s = S.ptr<float>(y);
        const float* t = T.ptr<float>(y);
        // Central differences, one-sided at the border (0 along an axis of length 1).
        const float* tu = T.ptr<float>(std::max(y - 1, 0));
        const float* td = T.ptr<float>(std::min(y + 1, H - 1));
        const int yspan = std::min(y + 1, H - 1) - std::max(y - 1, 0);
        const uchar* m = M.empty() ? nullptr : M.ptr<uchar>(y);
        for (int x = 0; x < W; x++)
        {
            if (m && !m[x])
                continue;
            const int xl = std::max(x - 1, 0), xr = std::min(x + 1, W - 1);
            const double gx = xr > xl ? ((double)t[xr] - t[xl]) / (xr - xl) : 0.0;
            const double gy = yspan > 0 ? ((double)td[x] - tu[x]) / yspan : 0.0;
            const double e = (double)s[x] - t[x];
            sum += e * e / (gx * gx + gy * gy + 1.0);
            n++;
        }
    }
    return n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

double computePSNR(InputArray synthesized, InputArray truth, InputArray _mask)
{
    checkComparedPair(synthesized, truth);
    Mat M = checkMask(_mask, truth.size());
    Mat S, T;
    detail::toLuma(synthesized, S);
    detail::toLuma(truth, T);
    double sum = 0;
    long n = 0;
    for (int y = 0; y < S.rows; y++)
    {
        const float* s = S.ptr<float>(y);
        const float* t = T.ptr<float>(y);
        const uchar* m = M.empty() ? nullptr : M.ptr<uchar>(y);
        for (int x = 0; x < S.cols; x++)
        {
            if (m && !m[x])
                continue;
            const double e = (double)s[x] - t[x];
            sum += e * e;
            n++;
        }
    }
    if (!n)
        return std::numeric_limits<double>::quiet_NaN();
    if (sum == 0)
        return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / (sum / n));
}

void computeNonOccludedMask(InputArray leftDisparity, InputArray rightDisparity, double s, OutputArray _mask)
{
    detail::checkViewPosition(s);
    if (leftDisparity.empty())
        CV_Error(Error::StsBadArg, "stereoview: leftDisparity is empty");
    const Size size = leftDisparity.size();
    Mat D0, D1;
    detail::toDisparity32F(leftDisparity, D0, "leftDisparity", size, (float)size.width);
    detail::toDisparity32F(rightDisparity, D1, "rightDisparity", size, (float)size.width);
    _mask.create(size, CV_8UC1);
    Mat mask = _mask.getMat();
    const int W = size.width;
    parallel_for_(Range(0, size.height), [&](const Range& r) {
        std::vector<float> a(W), b(W);
        for (int y = r.start; y < r.end; y++)
        {
            splatKnown(D0.ptr<float>(y), W, s, true, a.data());
            splatKnown(D1.ptr<float>(y), W, 1.0 - s, false, b.data());
            uchar* m = mask.ptr<uchar>(y);
            for (int x = 0; x < W; x++)
                m[x] = (a[x] > 0.f && b[x] > 0.f && std::abs(a[x] - b[x]) <= 1.f) ? 255 : 0;
        }
    });
}

double computeBadPixelRate(InputArray disparity, InputArray truth, double threshold, InputArray _mask)
{
    if (!(threshold >= 0.0) || !(threshold < DBL_MAX))
        CV_Error_(Error::StsOutOfRange, ("stereoview: threshold = %g must be finite and >= 0 (pixels)", threshold));
    if (disparity.empty())
        CV_Error(Error::StsBadArg, "stereoview: disparity is empty");
    const Size size = disparity.size();
    Mat E, T;
    // Any finite value is scored (no upper bound: a metric must take any estimate).
    detail::toDisparity32F(disparity, E, "disparity", size);
    detail::toDisparity32F(truth, T, "truth", size);
    Mat M = checkMask(_mask, size);
    long bad = 0, n = 0;
    for (int y = 0; y < size.height; y++)
    {
        const float* e = E.ptr<float>(y);
        const float* t = T.ptr<float>(y);
        const uchar* m = M.empty() ? nullptr : M.ptr<uchar>(y);
        for (int x = 0; x < size.width; x++)
        {
            if (!(t[x] > 0.f) || (m && !m[x]))
                continue;
            n++;
            if (!(e[x] >= 0.f) || std::abs(e[x] - t[x]) > threshold)
                bad++;
        }
    }
    return n ? (double)bad / n : std::numeric_limits<double>::quiet_NaN();
}

}} // namespace cv::stereoview
