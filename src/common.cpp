// This file is part of the stereoview module.
// Input validation and conversions shared by every stage.
#include "precomp.hpp"
#include "ocl_runtime.hpp"
#include "cpu_path.simd.hpp"
#include "cpu_path.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {

const char* cpuPath()
{
    CV_CPU_DISPATCH(cpuPathName, (), CV_CPU_DISPATCH_MODES_ALL);
}

#define STEREOVIEW_STR_(...) #__VA_ARGS__
#define STEREOVIEW_STR(...) STEREOVIEW_STR_(__VA_ARGS__)
const char* cpuPathsCompiled()
{
    return STEREOVIEW_STR(CV_CPU_DISPATCH_MODES_ALL);
}
#undef STEREOVIEW_STR
#undef STEREOVIEW_STR_

void checkImage(InputArray image, const char* name)
{
    CV_Assert(name);
    if (image.empty())
        CV_Error_(Error::StsBadArg, ("stereoview: %s is empty", name));
    const int type = image.type(), depth = CV_MAT_DEPTH(type), cn = CV_MAT_CN(type);
    if (!((depth == CV_8U || depth == CV_32F) && (cn == 1 || cn == 3)))
        CV_Error_(Error::StsUnsupportedFormat,
                  ("stereoview: %s has type %s; accepted: CV_8UC1, CV_8UC3 (BGR), CV_32FC1, CV_32FC3 (0..255)",
                   name, typeToString(type).c_str()));
    if (image.dims() > 2)
        CV_Error_(Error::StsBadArg, ("stereoview: %s must be a 2-D image", name));
    if (depth == CV_32F)
    {
        Mat m = image.getMat();
        if (!checkRange(m, true, nullptr, -FLT_MAX, FLT_MAX))
            CV_Error_(Error::StsBadArg, ("stereoview: %s holds NaN or Inf pixels; float images must be finite (0..255)", name));
    }
}

void checkImagePair(InputArray left, InputArray right, const char* leftName, const char* rightName)
{
    checkImage(left, leftName);
    checkImage(right, rightName);
    if (left.size() != right.size())
        CV_Error_(Error::StsUnmatchedSizes, ("stereoview: %s (%dx%d) and %s (%dx%d) must have the same size", leftName,
                                             left.cols(), left.rows(), rightName, right.cols(), right.rows()));
    if (left.type() != right.type())
        CV_Error_(Error::StsUnmatchedFormats, ("stereoview: %s (%s) and %s (%s) must have the same type", leftName,
                                               typeToString(left.type()).c_str(), rightName,
                                               typeToString(right.type()).c_str()));
}

void checkViewPosition(double s, const char* name)
{
    if (!(s >= 0.0 && s <= 1.0)) // also rejects NaN
        CV_Error_(Error::StsOutOfRange, ("stereoview: %s = %g is outside [0, 1] (0 = left view, 1 = right view)", name, s));
}

void checkDerivativeWeight(double w, const char* owner)
{
    if (!(w >= 0.0 && w <= 1.0)) // also rejects NaN
        CV_Error_(Error::StsOutOfRange,
                  ("stereoview: %sderivativeWeight = %g must be in [0, 1] (0: the TAD alone)", owner, w));
}

void checkDerivativeTruncation(int t, const char* owner)
{
    if (t < 1 || t > 255)
        CV_Error_(Error::StsOutOfRange,
                  ("stereoview: %sderivativeTruncation = %d must be in [1, 255] grey levels", owner, t));
}

void checkTruncation(int truncation)
{
    if (truncation < 1 || truncation > 255)
        CV_Error_(Error::StsOutOfRange, ("stereoview: truncation = %d is outside 1..255", truncation));
}

void checkStoredName(const FileNode& fn, const Algorithm& expected)
{
    const String name = (String)fn["name"], want = expected.getDefaultName();
    if (name != want)
        CV_Error_(Error::StsBadArg, ("stereoview: the FileNode holds '%s', expected '%s'", name.c_str(), want.c_str()));
}

void checkFiniteParameter(double v, const char* name, bool positive, const char* hint)
{
    if (!(positive ? v > 0.0 : v >= 0.0) || !(v < DBL_MAX)) // also rejects NaN and +inf
        CV_Error_(Error::StsOutOfRange, ("stereoview: %s = %g must be finite and %s (%s)", name, v,
                                         positive ? "> 0" : ">= 0", hint));
}

void checkWindowSize(int windowSize, const char* name, Size imageSize)
{
    if (windowSize < 1 || windowSize % 2 == 0)
        CV_Error_(Error::StsOutOfRange, ("stereoview: %s = %d must be odd and >= 1", name, windowSize));
    if (!imageSize.empty() && (windowSize > imageSize.width || windowSize > imageSize.height))
        CV_Error_(Error::StsOutOfRange, ("stereoview: %s = %d is larger than the image (%dx%d)",
                                         name, windowSize, imageSize.width, imageSize.height));
}

void checkNumDisparities(int numDisparities, int width, bool allowZero)
{
    if (numDisparities == 0 && allowZero)
        return;
    if (numDisparities < 1 || numDisparities >= width)
        CV_Error_(Error::StsOutOfRange, ("stereoview: numDisparities = %d must be %sin 1..width-1 = %d",
                                         numDisparities, allowZero ? "0 (estimate) or " : "", width - 1));
}

void toPlanes(InputArray image, ImagePlanes& out, int pad)
{
    CV_Assert(pad >= 0);
    Mat m = image.getMat();
    const int cn = m.channels();
    // Per-thread scratch: a fresh 8 MiB of planes per call costs more in page faults (~2 us per
    // 4 KiB page on this VM) than the conversion itself; `out` keeps its storage when reused.
    // Each plane is the middle of a row-padded buffer; split / convertTo write into it in place
    // (same size and type: no reallocation). Split first, then convert plane by plane: no
    // W x H x 3 float temporary.
    out.pad = pad;
    out.storage.resize(cn);
    out.planes.resize(cn);
    for (int c = 0; c < cn; c++)
    {
        out.storage[c].create(m.rows, m.cols + 2 * pad, CV_32F);
        out.planes[c] = out.storage[c](Rect(pad, 0, m.cols, m.rows));
    }
    if (cn == 1)
        m.convertTo(out.planes[0], CV_32F);
    else if (m.depth() == CV_32F)
        split(m, out.planes);
    else
    {
        thread_local std::vector<Mat> bytes;
        split(m, bytes);
        for (int c = 0; c < cn; c++)
            bytes[c].convertTo(out.planes[c], CV_32F);
    }
    for (int c = 0; c < cn; c++) // written in place, not reallocated: the padding is readable
        CV_Assert(out.planes[c].data == out.storage[c].data + (size_t)pad * sizeof(float));
    if (pad == 0 || m.cols == 0)
        return;
    for (int c = 0; c < cn; c++)
        for (int y = 0; y < m.rows; y++)
        {
            float* row = out.planes[c].ptr<float>(y);
            std::fill(row - pad, row, row[0]);
            std::fill(row + m.cols, row + m.cols + pad, row[m.cols - 1]);
        }
}

void toLuma(InputArray image, Mat& luma)
{
    Mat m = image.getMat();
    if (m.channels() == 1)
    {
        m.convertTo(luma, CV_32F);
        return;
    }
    Mat f;
    m.convertTo(f, CV_32F);
    // B, G, R order: g = (0.299, 0.587, 0.114) on R, G, B
    transform(f, luma, Matx13f(kLumaB, kLumaG, kLumaR));
}

namespace {
//! The value check (and the range check) of a CV_32FC1 disparity map, one pass.
void checkDisparity32F(const Mat& d, const char* name, float maxDisparity)
{
    float maxVal = -FLT_MAX;
#if CV_SIMD
    const int VL = v_float32::nlanes;
    const v_float32 vzero = vx_setzero_f32(), vbig = vx_setall_f32(FLT_MAX), vinv = vx_setall_f32(INVALID_DISPARITY);
#endif
    for (int y = 0; y < d.rows; y++)
    {
        const float* p = d.ptr<float>(y);
        int x = 0;
#if CV_SIMD
        v_float32 vmax = vx_setall_f32(-FLT_MAX), vbad = vx_setzero_f32();
        for (; x <= d.cols - VL; x += VL)
        {
            const v_float32 v = vx_load(p + x);
            vbad = vbad | ~(((v >= vzero) & (v <= vbig)) | (v == vinv)); // NaN, +-inf, < 0 but -1
            vmax = v_max(vmax, v);
        }
        maxVal = std::max(maxVal, v_reduce_max(vmax));
        if (v_check_any(vbad))
            x = 0; // the scalar loop finds the pixel for the message
#endif
        for (; x < d.cols; x++)
        {
            const float v = p[x];
            if ((!(v >= 0.f) && v != INVALID_DISPARITY) || std::isinf(v))
                CV_Error_(Error::StsBadArg, ("stereoview: %s(%d, %d) = %g; disparities must be finite and >= 0, or %g (invalid)",
                                             name, x, y, v, INVALID_DISPARITY));
            maxVal = std::max(maxVal, v);
        }
    }
    if (maxDisparity > 0 && maxVal >= maxDisparity)
        CV_Error_(Error::StsOutOfRange, ("stereoview: %s holds %g, beyond the disparity range 0..%g", name,
                                         (double)maxVal, (double)maxDisparity));
}

void checkDisparityHeader(InputArray disparity, const char* name, Size expectedSize)
{
    if (disparity.empty())
        CV_Error_(Error::StsBadArg, ("stereoview: %s is empty", name));
    const int type = disparity.type();
    if (type != CV_32FC1 && type != CV_16SC1)
        CV_Error_(Error::StsUnsupportedFormat, ("stereoview: %s has type %s; accepted: CV_32FC1 (pixels) or CV_16SC1 (x16, StereoBM/SGBM)",
                                                name, typeToString(type).c_str()));
    if (!expectedSize.empty() && disparity.size() != expectedSize)
        CV_Error_(Error::StsUnmatchedSizes, ("stereoview: %s is %dx%d but the images are %dx%d", name,
                                             disparity.cols(), disparity.rows(), expectedSize.width, expectedSize.height));
}
} // namespace

void toDisparity32F(InputArray disparity, Mat& out, const char* name, Size expectedSize, float maxDisparity)
{
    checkDisparityHeader(disparity, name, expectedSize);
    Mat d = disparity.getMat();
    if (d.type() == CV_16SC1)
    {
        out.create(d.size(), CV_32F);
        for (int y = 0; y < d.rows; y++)
        {
            const short* src = d.ptr<short>(y);
            float* dst = out.ptr<float>(y);
            for (int x = 0; x < d.cols; x++)
                dst[x] = src[x] < 0 ? INVALID_DISPARITY : src[x] * (1.f / 16);
        }
        if (maxDisparity > 0)
        {
            double maxVal = 0;
            minMaxLoc(out, nullptr, &maxVal);
            if (maxVal >= maxDisparity)
                CV_Error_(Error::StsOutOfRange, ("stereoview: %s holds %g, beyond the disparity range 0..%g", name,
                                                 maxVal, (double)maxDisparity));
        }
        return;
    }
    d.copyTo(out);
    checkDisparity32F(out, name, maxDisparity);
}

Mat readDisparity32F(InputArray disparity, Mat& buf, const char* name, Size expectedSize, float maxDisparity,
                     bool writable)
{
    if (writable || disparity.type() != CV_32FC1)
    {
        toDisparity32F(disparity, buf, name, expectedSize, maxDisparity);
        return buf;
    }
    checkDisparityHeader(disparity, name, expectedSize);
    Mat d = disparity.getMat();
    checkDisparity32F(d, name, maxDisparity);
    return d;
}

namespace {
//! Masks of deviceDisparityLooksValid(), per thread (see deviceScratch()).
struct DisparityCheckBuffers
{
    UMat nan, neg, bad;
};
} // namespace

//! Device check of a user disparity map: CV_32FC1, finite, >= 0 or -1, below `width`.
bool deviceDisparityLooksValid(const UMat& D, int width)
{
    if (D.type() != CV_32FC1)
        return false;
    DisparityCheckBuffers& buf = deviceScratch<DisparityCheckBuffers>();
    UMat &nan = buf.nan, &neg = buf.neg, &bad = buf.bad;
    compare(D, D, nan, CMP_NE);
    compare(D, Scalar(0), neg, CMP_LT);
    compare(D, Scalar(INVALID_DISPARITY), bad, CMP_NE);
    bitwise_and(neg, bad, neg);
    compare(D, Scalar(width), bad, CMP_GE);
    bitwise_or(bad, neg, bad);
    bitwise_or(bad, nan, bad);
    return countNonZero(bad) == 0;
}

} // namespace detail
}} // namespace cv::stereoview
