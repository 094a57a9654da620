// This file is part of the stereoview module.
// Shiftable windows (SH, paper 3.3.2, eqs. 9-10): the square-window average (SQ) followed by a
// separable min filter of radius t, i.e. the best of all windows whose centre lies within t.
#include "aggregation.hpp"

namespace cv {
namespace stereoview {
namespace detail {

void minRow(const float* in, float* out, int W, int R)
{
    // Border parts (and narrow rows): min over the in-image part of the window, scalar.
    auto clippedMin = [&](int x) {
        const int a = std::max(0, x - R), b = std::min(W - 1, x + R);
        float m = in[a];
        for (int k = a + 1; k <= b; k++)
            m = std::min(m, in[k]);
        return m;
    };
    const int xb = std::min(W, R), xe = std::max(xb, W - R);
    for (int x = 0; x < xb; x++)
        out[x] = clippedMin(x);
    int x = xb;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= xe - VL; x += VL)
    {
        const float* p = in + x - R;
        v_float32 m = vx_load(p);
        for (int k = 1; k <= 2 * R; k++)
            m = v_min(m, vx_load(p + k));
        v_store(out + x, m);
    }
#endif
    for (; x < xe; x++)
    {
        float m = in[x - R];
        for (int k = -R + 1; k <= R; k++)
            m = std::min(m, in[x + k]);
        out[x] = m;
    }
    for (x = std::max(x, xe); x < W; x++)
        out[x] = clippedMin(x);
}

namespace {

//! Element-wise out = min(out, in) over W floats.
inline void minInPlace(float* out, const float* in, int W)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= W - VL; x += VL)
        v_store(out + x, v_min(vx_load(out + x), vx_load(in + x)));
#endif
    for (; x < W; x++)
        out[x] = std::min(out[x], in[x]);
}

class ShiftableWindowAggregatorImpl CV_FINAL : public AggregatorBase<ShiftableWindowAggregator>
{
public:
    ShiftableWindowAggregatorImpl(int windowSize, int shiftRadius) : AggregatorBase(windowSize)
    {
        setShiftRadius(shiftRadius);
    }

    int getShiftRadius() const CV_OVERRIDE { return shiftRadius_; }
    void setShiftRadius(int shiftRadius) CV_OVERRIDE
    {
        if (shiftRadius < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: shiftRadius = %d must be >= 0", shiftRadius));
        shiftRadius_ = shiftRadius;
    }

    int supportRadius() const CV_OVERRIDE { return radius() + shiftRadius_; }

    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE
    {
        const int W = cost.cols, t = shiftRadius_;
        // Box rows needed: [y0 - t, y1 + t) clipped to the image. The cost rows cover the image
        // rows [costRow0, costRow0 + cost.rows), which is that range widened by R and clipped
        // to the image, so clipping to the cost rows is clipping to the image.
        const int b0 = std::max(costRow0, y0 - t), b1 = std::min(costRow0 + cost.rows, y1 + t);
        // Scratch 0..2 belong to boxAggregateBand; headers are copied because a later get()
        // may grow the buffer vector.
        float* tmp = scratch.get(4, 1, W).ptr<float>();
        Mat box = scratch.get(3, b1 - b0, W);
        boxAggregateBand(cost, costRow0, b0, b1, radius(), box, scratch, 0);
        if (t == 0)
        {
            for (int y = y0; y < y1; y++)
            {
                const float* b = box.ptr<float>(y - b0);
                std::copy(b, b + W, out.ptr<float>(y - y0));
            }
            return;
        }
        // Eq. 9: horizontal min, in place row by row through one scratch row.
        for (int y = b0; y < b1; y++)
        {
            float* b = box.ptr<float>(y - b0);
            minRow(b, tmp, W, t);
            std::copy(tmp, tmp + W, b);
        }
        // Eq. 10: vertical min over the in-image rows of [y - t, y + t].
        for (int y = y0; y < y1; y++)
        {
            const int a = std::max(b0, y - t), b = std::min(b1 - 1, y + t);
            float* o = out.ptr<float>(y - y0);
            const float* r = box.ptr<float>(a - b0);
            std::copy(r, r + W, o);
            for (int yy = a + 1; yy <= b; yy++)
                minInPlace(o, box.ptr<float>(yy - b0), W);
        }
    }

    String getShortName() const CV_OVERRIDE { return "sh"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.ShiftableWindowAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE { fs << "shiftRadius" << shiftRadius_; }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        if (!fn["shiftRadius"].empty())
            setShiftRadius((int)fn["shiftRadius"]);
    }

private:
    int shiftRadius_ = 5;
};

} // namespace
} // namespace detail

Ptr<ShiftableWindowAggregator> ShiftableWindowAggregator::create(int windowSize, int shiftRadius)
{
    return makePtr<detail::ShiftableWindowAggregatorImpl>(windowSize, shiftRadius);
}

}} // namespace cv::stereoview
