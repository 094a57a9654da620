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

//! o[x] = min(a[x], b[x]) for x in [0, n).
inline void minOf(float* o, const float* a, const float* b, int n)
{
    int x = 0;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    for (; x <= n - VL; x += VL)
        v_store(o + x, v_min(vx_load(a + x), vx_load(b + x)));
#endif
    for (; x < n; x++)
        o[x] = std::min(a[x], b[x]);
}

//! floor(log2(n)), n >= 1.
inline int floorLog2(int n)
{
    int j = 0;
    while ((2 << j) <= n)
        j++;
    return j;
}

/** Running min over [x - t, x + t] clipped to [0, n) by doubling (a sparse table): level j
holds the min of 2^j consecutive values, and a window of length len is the min of two
(overlapping) level-floor(log2 len) runs. The same set of values as the direct scan, so the
same result, with floor(log2(2t+1)) + 1 min operations per value instead of 2t. `lv[j]`
(j = 1..J) are rows of n floats; lv[0] is the input. */
void minRowDoubling(const float* in, float* out, int n, int t, float* const* lv)
{
    const int J = floorLog2(2 * t + 1);
    const float* prev = in;
    for (int j = 1; j <= J; j++)
    {
        const int h = 1 << (j - 1);
        if (n - h > 0)
            minOf(lv[j], prev, prev + h, n - h * 2 + 1 > 0 ? n - h * 2 + 1 : 0);
        prev = lv[j];
    }
    auto clipped = [&](int x) {
        const int a = std::max(0, x - t), b = std::min(n - 1, x + t), j = floorLog2(b - a + 1);
        const float* l = j == 0 ? in : lv[j];
        return std::min(l[a], l[b - (1 << j) + 1]);
    };
    const int P = 1 << J, xb = std::min(n, t), xe = std::max(xb, n - t);
    for (int x = 0; x < xb; x++)
        out[x] = clipped(x);
    // Interior: windows [x - t, x + t] = runs at x - t and x + t - P + 1 of level J.
    if (xe > xb)
        minOf(out + xb, lv[J] + xb - t, lv[J] + xb + t - P + 1, xe - xb);
    for (int x = xe; x < n; x++)
        out[x] = clipped(x);
}

// ---- OpenCL host code (kernels: src/opencl/aggregation_shiftable.cl) ------------------------

//! SQ's box passes, then the separable min (min_horizontal, min_vertical; the last fused with the WTA).
class ShiftableWindowDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    ShiftableWindowDevicePass(int R, int shift, int npack)
        : R_(R), shift_(shift), npack_(npack), optsMin_(typeOpt(npack) + format(" -D RT=%d", shift))
    {
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        if (shift_ == 0)
            return deviceBoxPass(cost, R_, npack_, out, wta);
        DeviceAggregationBuffers& buf = deviceScratch<DeviceAggregationBuffers>();
        return deviceBoxPass(cost, R_, npack_, buf.tmp2, nullptr) &&
               devicePlanePass("min_horizontal", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, buf.tmp2,
                               buf.tmp1) &&
               devicePlanePass("min_vertical", ocl::stereoview::aggregation_shiftable_oclsrc, optsMin_, buf.tmp1, out,
                               wta);
    }

private:
    int R_, shift_, npack_;
    String optsMin_;
};

// ---- the aggregator ---------------------------------------------------------------------

void checkShiftRadius(int shiftRadius)
{
    if (shiftRadius < 0)
        CV_Error_(Error::StsOutOfRange, ("stereoview: shiftRadius = %d must be >= 0", shiftRadius));
}

class ShiftableWindowAggregatorImpl CV_FINAL : public AggregatorBase<ShiftableWindowAggregator>
{
public:
    ShiftableWindowAggregatorImpl(int windowSize, int shiftRadius) : AggregatorBase(windowSize)
    {
        setShiftRadius(shiftRadius);
    }

    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, ShiftRadius, shiftRadius_, checkShiftRadius(value))

    int supportRadius() const CV_OVERRIDE { return radius() + shiftRadius_; }
    //! Without shift, SH is SQ: the same box floats (aggregateBand() copies the box rows).
    int boxRadius() const CV_OVERRIDE { return shiftRadius_ == 0 ? radius() : -1; }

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
        // Eq. 9: horizontal min, row by row (by doubling, levels in scratch rows; the output
        // goes back into the box row, whose values are only read by level 1).
        const int J = floorLog2(2 * t + 1), nr = b1 - b0;
        Mat lvH = scratch.get(5, J + 1, W);
        for (int j = 1; j <= J; j++)
            scratch.get(5 + j, nr, W);
        Mat lvV[32];
        for (int j = 1; j <= J; j++)
            lvV[j] = scratch.buffers[5 + j];
        float* lh[32];
        for (int j = 1; j <= J; j++)
            lh[j] = lvH.ptr<float>(j);
        for (int y = b0; y < b1; y++)
        {
            float* b = box.ptr<float>(y - b0);
            minRowDoubling(b, tmp, W, t, lh);
            std::copy(tmp, tmp + W, b);
        }
        // Eq. 10: vertical min over the in-image rows of [y - t, y + t], by doubling across
        // rows: level j row i = min of box rows i .. i + 2^j - 1.
        for (int j = 1; j <= J; j++)
        {
            const int h = 1 << (j - 1);
            for (int i = 0; i + 2 * h - 1 < nr; i++)
            {
                const float* pa = j == 1 ? box.ptr<float>(i) : lvV[j - 1].ptr<float>(i);
                const float* pb = j == 1 ? box.ptr<float>(i + h) : lvV[j - 1].ptr<float>(i + h);
                minOf(lvV[j].ptr<float>(i), pa, pb, W);
            }
        }
        for (int y = y0; y < y1; y++)
        {
            const int a = std::max(b0, y - t), b = std::min(b1 - 1, y + t), j = floorLog2(b - a + 1);
            const Mat& l = j == 0 ? box : lvV[j];
            minOf(out.ptr<float>(y - y0), l.ptr<float>(a - b0), l.ptr<float>(b - (1 << j) + 1 - b0), W);
        }
    }

    Ptr<DeviceAggregationPass> makeDevicePass(Size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        return makePtr<ShiftableWindowDevicePass>(radius(), shiftRadius_, npack);
    }
    String getShortName() const CV_OVERRIDE { return "sh"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.ShiftableWindowAggregator"; }

protected:
    void writeParams(FileStorage& fs) const CV_OVERRIDE { fs << "shiftRadius" << shiftRadius_; }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        readParam(fn, "shiftRadius", *this, &ShiftableWindowAggregatorImpl::setShiftRadius);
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
