// This file is part of the stereoview module.
// Forward warping (paper section 3.4.1): single-pixel splat in occlusion-compatible order.
#include "warping.hpp"

#include <cstring>

namespace cv {
namespace stereoview {
namespace detail {

// ---- OpenCL host code (kernels: src/opencl/forward_warping.cl) ------------------------------

namespace {
//! This stage's device buffers, per thread (see deviceScratch()).
struct ForwardDeviceBuffers
{
    UMat from, viewDisparity;
};
} // namespace

bool forwardWarpDevice(const UMat& left, const UMat& right, const UMat& D, double s, int source, UMat& view, UMat& hole,
                       UMat& vdisp)
{
    const bool fromLeft = source == ForwardWarper::FROM_LEFT;
    const UMat& src = fromLeft ? left : right;
    const Size size = src.size();
    view.create(size, src.type());
    hole.create(size, CV_8UC1);
    vdisp.create(size, CV_32FC1);
    UMat& from = deviceScratch<ForwardDeviceBuffers>().from;
    from.create(size, CV_32SC1);
    const bool fp64 = deviceHasFp64();
    String opts = format("-D CN=%d -D SRC_T=%s -D FROM_LEFT=%d", src.channels(),
                         src.depth() == CV_8U ? "uchar" : "float", fromLeft ? 1 : 0);
    if (fp64)
        opts += " -D USE_DOUBLE";
    Launch l("forward_splat", ocl::stereoview::forward_warping_oclsrc, opts);
    const double k = fromLeft ? s : 1.0 - s;
    if (!l.ok())
        return false;
    if (fp64)
        l.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole),
               KA::WriteOnlyNoSize(vdisp), KA::WriteOnlyNoSize(from), size.height, size.width, k);
    else
        l.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(D), KA::WriteOnlyNoSize(view), KA::WriteOnlyNoSize(hole),
               KA::WriteOnlyNoSize(vdisp), KA::WriteOnlyNoSize(from), size.height, size.width, (float)k);
    return l.run(size.height, 0);
}

//! ForwardWarper::warp() on the device (`source`: ForwardWarper::Source).
bool ocl_forwardWarp(InputArray left, InputArray right, InputArray disparity, double s, int source,
                     OutputArray _view, OutputArray _holeMask, OutputArray _viewDisparity)
{
    UMat D = disparity.getUMat();
    if (!deviceDisparityLooksValid(D, left.cols()))
        return false; // the CPU path raises the proper error (or converts CV_16S)
    const UMat I0 = left.getUMat(), I1 = right.getUMat();
    const UMat& src = source == ForwardWarper::FROM_LEFT ? I0 : I1;
    _view.create(src.size(), src.type());
    _holeMask.create(src.size(), CV_8UC1);
    UMat view = _view.getUMat(), hole = _holeMask.getUMat();
    if (view.u == src.u || view.u == D.u)
        return false; // aliasing: the CPU path copies
    UMat vdisp;
    if (_viewDisparity.needed())
    {
        _viewDisparity.create(src.size(), CV_32FC1);
        vdisp = _viewDisparity.getUMat();
    }
    else
        vdisp = deviceScratch<ForwardDeviceBuffers>().viewDisparity;
    return forwardWarpDevice(I0, I1, D, s, source, view, hole, vdisp);
}

} // namespace detail

namespace {

void checkSource(int source)
{
    if (source != ForwardWarper::FROM_LEFT && source != ForwardWarper::FROM_RIGHT)
        CV_Error_(Error::StsOutOfRange, ("stereoview: source = %d; accepted: ForwardWarper::FROM_LEFT (0, with D0) "
                                         "or ForwardWarper::FROM_RIGHT (1, with D1)", source));
}

/* The paper's kernel is a gather: view pixel x searches dm = 0 .. s*S-1 for the last dm with
   round(s * D0(x + dm)) == dm, i.e. O(W * s * S) per row. We scatter instead: each source
   pixel x0 goes to xs = x0 - round(s * D0(x0)) (round(v) = floor(v + 0.5)) and a z-buffer on
   the disparity keeps the largest one, O(W) per row. Both give the same view: the pixels that
   can land on xs are exactly the x0 = xs + dm with round(s * D0(x0)) = dm, distinct x0 have
   distinct dm, and a larger dm implies a larger disparity, so "the last dm" of the paper's
   loop is "the largest disparity" of the z-buffer (no ties are possible). The paper's search
   limit dm < s*S only drops disparities outside the search range; the splat takes every
   valid one. The right-view case is the mirror: xs = x1 + round((1 - s) * D1(x1)). */
//! dst pixel x = src pixel from[x] (n elements of P each), or zero where from[x] < 0.
template <typename P>
void copyPixels(const uchar* src, uchar* dst, const int* from, int W, int n)
{
    const P* s = (const P*)src;
    P* d = (P*)dst;
    for (int x = 0; x < W; x++)
    {
        const int x0 = from[x];
        for (int k = 0; k < n; k++)
            d[x * n + k] = x0 >= 0 ? s[x0 * n + k] : P(0);
    }
}

void warpRow(const uchar* src, const float* disp, int W, size_t esz, double s, bool fromLeft,
             float* zbuf, int* from, uchar* dst, uchar* hole, float* dispOut)
{
    for (int x = 0; x < W; x++)
    {
        zbuf[x] = INVALID_DISPARITY;
        from[x] = -1;
    }
    const double k = fromLeft ? s : 1.0 - s;
    for (int x = 0; x < W; x++)
    {
        const float d = disp[x];
        if (!(d >= 0.f))
            continue; // invalid: does not splat
        const int dm = (int)std::floor(k * d + 0.5);
        const int xs = fromLeft ? x - dm : x + dm;
        if ((unsigned)xs < (unsigned)W && d > zbuf[xs])
        {
            zbuf[xs] = d;
            from[xs] = x;
        }
    }
    for (int x = 0; x < W; x++)
        hole[x] = from[x] >= 0 ? 0 : 255;
    if (dispOut)
        std::memcpy(dispOut, zbuf, W * sizeof(float));
    // pixel copies, in 32-bit words where the pixel size allows (8UC1, 8UC3, 32FC1, 32FC3)
    if (esz % sizeof(float) == 0)
        copyPixels<uint32_t>(src, dst, from, W, (int)(esz / sizeof(uint32_t)));
    else
        copyPixels<uchar>(src, dst, from, W, (int)esz);
}

class ForwardWarperImpl CV_FINAL : public ForwardWarper
{
public:
    explicit ForwardWarperImpl(int source) : source_(source) { checkSource(source); }

    void warp(InputArray left, InputArray right, InputArray disparity, double s, OutputArray _view,
              OutputArray _holeMask, OutputArray _viewDisparity) const CV_OVERRIDE
    {
        detail::checkImagePair(left, right);
        detail::checkViewPosition(s);
        const bool fromLeft = source_ == FROM_LEFT;
        const Size size = left.size();
        // The device path checks a UMat disparity on the device (deviceDisparityLooksValid) and
        // leaves anything else, with a size mismatch, to the CPU path, which raises the error.
        CV_OCL_RUN(_view.isUMat() && disparity.size() == size,
                   detail::ocl_forwardWarp(left, right, disparity, s, source_, _view, _holeMask, _viewDisparity))
        // Values must be finite, >= 0 or INVALID_DISPARITY, and below the image width. The float
        // copy is kept per thread between calls (a fresh 0.7 MiB map per call costs page faults:
        // 3.5 ms against 0.57 ms per warp at Teddy size with fresh outputs as well); the lambda
        // below runs on other threads and must use the header D, not bufD.
        thread_local Mat bufD;
        detail::toDisparity32F(disparity, bufD, fromLeft ? "disparity (D0, left view)" : "disparity (D1, right view)",
                               size, (float)size.width);
        Mat D = bufD;
        Mat src = fromLeft ? left.getMat() : right.getMat();

        _view.create(size, src.type());
        _holeMask.create(size, CV_8UC1);
        Mat view = _view.getMat(), holeMask = _holeMask.getMat();
        Mat viewDisparity;
        if (_viewDisparity.needed())
        {
            _viewDisparity.create(size, CV_32FC1);
            viewDisparity = _viewDisparity.getMat();
        }
        if (view.data == src.data)
            src = src.clone(); // the output aliases the source: keep a copy to read from

        const int W = size.width;
        const size_t esz = src.elemSize();
        parallel_for_(Range(0, size.height), [&](const Range& r) {
            std::vector<float> zbuf(W);
            std::vector<int> from(W);
            for (int y = r.start; y < r.end; y++)
                warpRow(src.ptr<uchar>(y), D.ptr<float>(y), W, esz, s, fromLeft, zbuf.data(), from.data(),
                        view.ptr<uchar>(y), holeMask.ptr<uchar>(y),
                        viewDisparity.empty() ? nullptr : viewDisparity.ptr<float>(y));
        });
    }

    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, Source, source_, checkSource(value))

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "source" << source_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        detail::checkStoredName(fn, *this);
        detail::readParam(fn, "source", *this, &ForwardWarperImpl::setSource);
    }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.ForwardWarper"; }

private:
    int source_;
};

} // namespace

Ptr<ForwardWarper> ForwardWarper::create(int source)
{
    return makePtr<ForwardWarperImpl>(source);
}

}} // namespace cv::stereoview
