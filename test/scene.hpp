// Synthetic stereo scenes with exact ground truth, rendered in the tests (and benchmarks).
//
// A scene is a set of textured planar layers; each layer is defined in left-image
// coordinates x0 with disparity d(x0) = d + slope * (x0 - region.x) (slope = 0:
// fronto-parallel). The view at s shows, at pixel xs, the layer point x0 with
// xs = x0 - s*d(x0) that has the largest disparity (the front-most). Textures are linear
// between integer x0, so linear resampling of the inputs reproduces any view exactly where
// disparities are integers. Occlusions are real: layers hide each other differently in
// each view.
#ifndef STEREOVIEW_TEST_SCENE_HPP
#define STEREOVIEW_TEST_SCENE_HPP

#include <opencv2/core.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

namespace stereoview_test {

struct Layer
{
    cv::Rect2d region;  // in left-image coordinates; an empty region covers the whole plane
    double disparity;   // at region.x
    double slope;       // disparity change per left-image pixel
    uint32_t seed;      // texture
};

struct Scene
{
    cv::Size size;
    std::vector<Layer> layers;
    int channels = 3;

    //! Largest disparity in the image (+1 = the number of disparities that covers it).
    double maxDisparity() const
    {
        double m = 0;
        for (const Layer& l : layers)
        {
            const double w = l.region.width > 0 ? l.region.width : size.width;
            m = std::max(m, std::max(l.disparity, l.disparity + l.slope * w));
        }
        return m;
    }

    static uint32_t hash(uint32_t a, uint32_t b, uint32_t c)
    {
        uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ (c + 0x165667B1u) * 0xC2B2AE3Du;
        h ^= h >> 15; h *= 0x2C1B3C6Du; h ^= h >> 12; h *= 0x297A2D39u; h ^= h >> 15;
        return h;
    }
    //! Texture value at an integer lattice point: noise plus a mid-frequency pattern.
    static double lattice(const Layer& l, int i, int y, int c)
    {
        const double noise = (hash(l.seed + 31u * (uint32_t)c, (uint32_t)i, (uint32_t)y) & 0xFFFF) / 65535.0;
        // smooth value noise on an 8-px lattice: mid-frequency structure that is not periodic
        // (a periodic pattern would make coarse matching ambiguous, unlike real scenes)
        const int gi = (int)std::floor(i / 8.0), gy = (int)std::floor(y / 8.0);
        const double fi = i / 8.0 - gi, fy = y / 8.0 - gy;
        auto node = [&](int a, int b) {
            return (hash(l.seed * 7u + 101u * (uint32_t)c, (uint32_t)a, (uint32_t)b) & 0xFFFF) / 65535.0;
        };
        const double pattern = (1 - fy) * ((1 - fi) * node(gi, gy) + fi * node(gi + 1, gy)) +
                               fy * ((1 - fi) * node(gi, gy + 1) + fi * node(gi + 1, gy + 1));
        return 20.0 + 215.0 * (0.55 * noise + 0.45 * pattern);
    }
    static double texture(const Layer& l, double x0, int y, int c)
    {
        const double f = std::floor(x0);
        const double a = lattice(l, (int)f, y, c), b = lattice(l, (int)f + 1, y, c);
        return a + (x0 - f) * (b - a);
    }
    static double layerDisparity(const Layer& l, double x0) { return l.disparity + l.slope * (x0 - l.region.x); }

    /** Renders the view at s: `image` CV_8UC(channels) (rounded), `disparity` CV_32F: the
    disparity of the visible point, on the view's lattice. */
    void render(double s, cv::Mat& image, cv::Mat& disparity) const
    {
        image.create(size, CV_8UC(channels));
        disparity.create(size, CV_32F);
        for (int y = 0; y < size.height; y++)
            for (int xs = 0; xs < size.width; xs++)
            {
                const Layer* best = nullptr;
                double bestD = -1, bestX0 = 0;
                for (const Layer& l : layers)
                {
                    // xs = x0 - s*(d + slope*(x0 - rx))  =>  x0 = (xs + s*(d - slope*rx)) / (1 - s*slope)
                    const double x0 = (xs + s * (l.disparity - l.slope * l.region.x)) / (1.0 - s * l.slope);
                    const bool whole = l.region.width <= 0;
                    if (!whole && !(x0 >= l.region.x && x0 < l.region.x + l.region.width && y >= l.region.y &&
                                    y < l.region.y + l.region.height))
                        continue;
                    const double d = layerDisparity(l, x0);
                    if (d > bestD)
                    {
                        bestD = d;
                        best = &l;
                        bestX0 = x0;
                    }
                }
                disparity.at<float>(y, xs) = best ? (float)bestD : -1.f;
                for (int c = 0; c < channels; c++)
                    image.ptr<uchar>(y)[xs * channels + c] =
                        best ? cv::saturate_cast<uchar>(texture(*best, bestX0, y, c)) : 0;
            }
    }

    //! The two inputs: the left view (s = 0) and the right view (s = 1), each with its disparity.
    void renderEnds(cv::Mat& left, cv::Mat& leftDisparity, cv::Mat& right, cv::Mat& rightDisparity) const
    {
        render(0.0, left, leftDisparity);
        render(1.0, right, rightDisparity);
    }

    /** 255 where the pixel of the view at s shows a scene point that the left (fromLeft) or
    right input also shows: same layer (disparity within 0.5) at the rounded input position. */
    cv::Mat visibleFromInput(double s, bool fromLeft) const
    {
        cv::Mat Is, Ds, Ii, Di;
        render(s, Is, Ds);
        render(fromLeft ? 0.0 : 1.0, Ii, Di);
        cv::Mat vis(size, CV_8U, cv::Scalar(0));
        for (int y = 0; y < size.height; y++)
            for (int x = 0; x < size.width; x++)
            {
                const float d = Ds.at<float>(y, x);
                if (d < 0)
                    continue;
                const double xi = fromLeft ? x + s * d : x - (1 - s) * d;
                const int r = (int)std::floor(xi + 0.5);
                if (r >= 0 && r < size.width && std::abs(Di.at<float>(y, r) - d) < 0.5f)
                    vis.at<uchar>(y, x) = 255;
            }
        return vis;
    }

    //! 255 where the view pixel at s shows a point that both inputs show.
    cv::Mat visibleInBoth(double s) const { return visibleFromInput(s, true) & visibleFromInput(s, false); }

    /** Left pixels visible in the right view too (mask 255): the right view at x0 - d shows
    the same layer point. */
    cv::Mat leftVisibleInRight() const
    {
        cv::Mat l, dl, r, dr;
        renderEnds(l, dl, r, dr);
        cv::Mat mask(size, CV_8U, cv::Scalar(0));
        for (int y = 0; y < size.height; y++)
            for (int x = 0; x < size.width; x++)
            {
                const float d = dl.at<float>(y, x);
                const int x1 = (int)std::lround(x - d);
                if (x1 >= 0 && x1 < size.width && std::abs(dr.at<float>(y, x1) - d) < 0.5f)
                    mask.at<uchar>(y, x) = 255;
            }
        return mask;
    }
};

/** The standard test scene: a slanted background plane (d 4..10) and two textured
fronto-parallel boxes at d = 18 and 26, 192x144, colour. True range: 0..26. */
inline Scene layeredScene(int channels = 3, cv::Size size = cv::Size(192, 144))
{
    Scene sc;
    sc.size = size;
    sc.channels = channels;
    const double W = size.width, H = size.height;
    sc.layers.push_back({ cv::Rect2d(0, 0, 0, 0), 4.0, 6.0 / W, 11u });
    sc.layers.push_back({ cv::Rect2d(0.22 * W, 0.2 * H, 0.3 * W, 0.45 * H), 18.0, 0.0, 23u });
    sc.layers.push_back({ cv::Rect2d(0.55 * W, 0.45 * H, 0.28 * W, 0.4 * H), 26.0, 0.0, 37u });
    return sc;
}

/** Fronto-parallel layers only, integer disparities (exact inverse warping at any s). */
inline Scene frontoParallelScene(int channels = 3, cv::Size size = cv::Size(192, 144), double bg = 6, double fg = 20)
{
    Scene sc;
    sc.size = size;
    sc.channels = channels;
    const double W = size.width, H = size.height;
    sc.layers.push_back({ cv::Rect2d(0, 0, 0, 0), bg, 0.0, 5u });
    sc.layers.push_back({ cv::Rect2d(0.3 * W, 0.25 * H, 0.35 * W, 0.5 * H), fg, 0.0, 17u });
    return sc;
}

/** A background (d = 4) and a box (d = 12) that lies beyond the left image's right border but
for its first 4 columns (left-image x0 in [156, 196) of a 160-px width): the right view's last
16 columns show the box, which the left image's disparity describes only at its edge. */
inline Scene boxBeyondTheLeftBorder()
{
    Scene sc;
    sc.size = cv::Size(160, 48);
    sc.layers.push_back({ cv::Rect2d(0, 0, 0, 0), 4.0, 0.0, 3u });
    sc.layers.push_back({ cv::Rect2d(156, 0, 40, 48), 12.0, 0.0, 11u });
    return sc;
}

} // namespace stereoview_test
#endif
