// This file is part of the stereoview module.
// "Model only what the scene requires": the disparity range from a coarse pass.
#include "plane_sweep.hpp"

namespace cv {
namespace stereoview {

int estimateDisparityRange(InputArray left, InputArray right)
{
    CV_INSTRUMENT_REGION();
    detail::checkImagePair(left, right);
    const int W = left.cols();
    if (W < 3)
        CV_Error_(Error::StsBadArg, ("stereoview: cannot estimate a disparity range on an image %d pixels wide; it needs at least 3 columns", W));
    Mat l = left.getMat(), r = right.getMat();
    // Reduce by 4 (by 2 or not at all for small images): coarse pixels, cheap full-range search.
    int scale = 1;
    while (scale < 4 && l.cols >= 64 && l.rows >= 32)
    {
        pyrDown(l, l);
        pyrDown(r, r);
        scale *= 2;
    }
    const int Wc = l.cols;
    const int Sc = std::max(1, std::min(Wc - 1, Wc / 2));
    const int win = std::min(l.rows, l.cols) >= 5 ? 5 : 1; // 5x5 at coarse = 20x20 at full size
    Ptr<CostAggregator> sq = SquareWindowAggregator::create(win);
    detail::ImagePlanes L, R;
    detail::toPlanes(l, L);
    detail::toPlanes(r, R);
    Mat d0, d1;
    detail::sweepDisparities(L, R, 0.0, Sc, 32, *sq, false, d0, nullptr); // left lattice
    detail::sweepDisparities(L, R, 1.0, Sc, 32, *sq, false, d1, nullptr); // right lattice
    // Left-right consistent coarse disparities only: mismatches in occlusions and
    // textureless areas would otherwise inflate the range.
    std::vector<float> good;
    good.reserve((size_t)d0.total());
    for (int y = 0; y < d0.rows; y++)
    {
        const float* p0 = d0.ptr<float>(y);
        const float* p1 = d1.ptr<float>(y);
        for (int x = 0; x < Wc; x++)
        {
            const int d = (int)p0[x], xr = x - d;
            if (xr >= 0 && std::abs(p1[xr] - p0[x]) <= 1.f)
                good.push_back(p0[x]);
        }
    }
    float upper = 0.f; // the 99.5th percentile (99th missed Teddy's small nearest region by one)
    if (!good.empty())
    {
        const size_t k = (size_t)(0.995 * (double)(good.size() - 1));
        std::nth_element(good.begin(), good.begin() + k, good.end());
        upper = good[k];
    }
    // Scale back with a margin of two coarse pixels; at least 16 disparities.
    int S = (int)std::ceil((upper + 2.f) * scale) + 1;
    S = std::max(S, 16);
    return std::min(S, W - 1);
}

}} // namespace cv::stereoview
