// This file is part of the stereoview module.
// Internal helpers shared by the stages; nothing here is public API.
#ifndef OPENCV_STEREOVIEW_PRECOMP_HPP
#define OPENCV_STEREOVIEW_PRECOMP_HPP

// Outside OpenCV's build its headers include only <emmintrin.h> (SSE2); the instruction sets
// of the variant being compiled (CMakeLists.txt's CV_<feature> macros) need the rest.
#if !defined(__OPENCV_BUILD) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#endif
#include "opencv2/stereoview.hpp"
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/ocl.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

// OpenCV's trace macro lives in its private headers (absent from Debian's packages).
#ifndef CV_INSTRUMENT_REGION
#define CV_INSTRUMENT_REGION()
#endif
// CPU dispatch (src/<name>.simd.hpp). OpenCV's build defines these in cv_cpu_dispatch.h; the
// standalone build spells out the same ones: the namespace of the variant being compiled
// (cpu_baseline, or opt_<mode> in a generated <name>.<mode>.cpp) and CV_CPU_DISPATCH, which
// cv_cpu_helper.h expands from the CV_CPU_(DISPATCH_)COMPILE_<feature> macros of CMakeLists.txt.
#ifndef __OPENCV_BUILD
#ifdef CV_CPU_DISPATCH_MODE
#define CV_CPU_OPTIMIZATION_NAMESPACE __CV_CAT(opt_, CV_CPU_DISPATCH_MODE)
#define CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN namespace __CV_CAT(opt_, CV_CPU_DISPATCH_MODE) {
#define CV_CPU_OPTIMIZATION_NAMESPACE_END }
#else
#define CV_CPU_OPTIMIZATION_NAMESPACE cpu_baseline
#define CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN namespace cpu_baseline {
#define CV_CPU_OPTIMIZATION_NAMESPACE_END }
#define CV_CPU_BASELINE_MODE 1
#endif
#ifndef CV_ENABLE_INTRINSICS
#define CV_ENABLE_INTRINSICS 1
#endif
#include <opencv2/core/cv_cpu_helper.h>
#define __CV_CPU_DISPATCH_CHAIN_END(fn, args, mode, ...) /* done */
#define __CV_CPU_DISPATCH(fn, args, mode, ...) __CV_EXPAND(__CV_CPU_DISPATCH_CHAIN_##mode(fn, args, __VA_ARGS__))
#define __CV_CPU_DISPATCH_EXPAND(fn, args, ...) __CV_EXPAND(__CV_CPU_DISPATCH(fn, args, __VA_ARGS__))
#define CV_CPU_DISPATCH(fn, args, ...) __CV_CPU_DISPATCH_EXPAND(fn, args, __VA_ARGS__, END)
#endif

/* Accessors of one parameter, as OpenCV's own CV_IMPL_PROPERTY (core/private.hpp) writes them.
The _CHECKED form first evaluates `check`, an expression in `value` (the new value), so the constructor, the setter and read()
(which goes through the setter, see readParam) reject the same values with the same message. */
#define STEREOVIEW_IMPL_PROPERTY(type, Name, member) \
    type get##Name() const CV_OVERRIDE { return member; } \
    void set##Name(type value) CV_OVERRIDE { member = value; }
#define STEREOVIEW_IMPL_PROPERTY_CHECKED(type, Name, member, check) \
    type get##Name() const CV_OVERRIDE { return member; } \
    void set##Name(type value) CV_OVERRIDE { check; member = value; }

namespace cv {
namespace stereoview {
namespace detail {

/** The variant of the dispatched files (src/<name>.simd.hpp) the stages run on this CPU now, e.g.
"AVX2 (256-bit universal intrinsics)": the best one compiled that cv::checkHardwareSupport
allows (OpenCV's OPENCV_CPU_DISABLE and cv::setUseOptimized(false) lower it). */
CV_EXPORTS const char* cpuPath();
//! The variants compiled, best first, as CV_CPU_DISPATCH tries them: e.g. "AVX512_SKX, AVX2, BASELINE".
CV_EXPORTS const char* cpuPathsCompiled();

/** Reads the optional entry `key` of `fn` through a setter: an absent key keeps the current value
(files of earlier versions), a present one is checked like a user's value. */
template <class Obj, class Base, typename V>
inline void readParam(const FileNode& fn, const char* key, Obj& obj, void (Base::*set)(V))
{
    const FileNode n = fn[key];
    if (n.empty())
        return;
    typename std::decay<V>::type value;
    n >> value;
    (obj.*set)(value);
}

//! inv[x] = 1 / the number of columns of [x - R, x + R] inside [0, W): the renormalisation of a
//! border-clipped window (box sums, the range estimate's window).
inline void clippedWindowCounts(int W, int R, float* inv)
{
    for (int x = 0; x < W; x++)
        inv[x] = 1.f / (float)(std::min(W - 1, x + R) - std::max(0, x - R) + 1);
}

//! Luma weights g of eq. 6, in OpenCV's B, G, R channel order.
static const float kLumaB = 0.114f, kLumaG = 0.587f, kLumaR = 0.299f;

/** Validates a stereo pair: non-empty, same size and type, depth CV_8U or CV_32F,
1 or 3 channels, finite float pixels. `what` names the pair in messages. */
void checkImagePair(InputArray left, InputArray right, const char* leftName = "left",
                    const char* rightName = "right");
//! Validates one image with the module's conventions; `name` appears in the message.
void checkImage(InputArray image, const char* name);
//! s must be finite and in [0, 1].
void checkViewPosition(double s, const char* name = "s");
//! t in 1..255.
void checkTruncation(int truncation);
/** The derivative term of a matching cost (SemiGlobalAggregator, StereoFrontEnd): weight in
[0, 1], truncation in 1..255 grey levels; `owner` prefixes the parameter in the message. */
void checkDerivativeWeight(double w, const char* owner);
void checkDerivativeTruncation(int t, const char* owner);
/** A finite parameter, >= 0 (or > 0 with `positive`); `hint` (unit, default) ends the message:
"stereoview: <name> = <v> must be finite and >= 0 (<hint>)". */
void checkFiniteParameter(double value, const char* name, bool positive, const char* hint);
//! Odd window size >= 1 that fits the image (when `imageSize` is non-empty).
void checkWindowSize(int windowSize, const char* name, Size imageSize = Size());
//! S: 0 (estimate) or 1..width-1.
void checkNumDisparities(int numDisparities, int width, bool allowZero = true);

/** Throws, naming both, unless the FileNode `fn` holds an algorithm of `expected`'s
getDefaultName() (its "name" entry): the check every read() starts with. */
void checkStoredName(const FileNode& fn, const Algorithm& expected);

/** An image as float planes (one per channel, values 0..255), the form every CPU stage
reads. Colour images keep B, G, R planes. */
struct ImagePlanes
{
    std::vector<Mat> planes; // CV_32FC1 each
    /** Columns readable on each side of every row of planes[c]: ptr<float>(y)[x] for x in
    [-pad, W + pad) holds the nearest pixel of the row (replicated borders), so that a cost row
    shifted by up to pad - 1 pixels needs no clamping. 0: the planes are the image alone. */
    int pad = 0;
    std::vector<Mat> storage; // the padded rows (toPlanes); planes[c] is the middle of storage[c]
    int rows() const { return planes.empty() ? 0 : planes[0].rows; }
    int cols() const { return planes.empty() ? 0 : planes[0].cols; }
    int channels() const { return (int)planes.size(); }
    Size size() const { return planes.empty() ? Size() : planes[0].size(); }
};
/** The image as float planes, with `pad` replicated columns on each side of every row (see
ImagePlanes::pad). `out` keeps its storage between calls. */
void toPlanes(InputArray image, ImagePlanes& out, int pad = 0);
//! Grey (luma) image as CV_32FC1, 0..255.
void toLuma(InputArray image, Mat& luma);

/** Converts a disparity map (CV_32FC1 pixels or CV_16SC1 x16) to CV_32FC1 pixels with
INVALID_DISPARITY for unknown. Throws for NaN/Inf, negative values other than
INVALID_DISPARITY, and values >= maxDisparity when maxDisparity > 0. */
void toDisparity32F(InputArray disparity, Mat& out, const char* name, Size expectedSize,
                    float maxDisparity = 0.f);
/** The checks of toDisparity32F without the copy: a CV_32FC1 map is checked and returned as
it is (a header of the caller's data: for readers only), a CV_16SC1 one converted into `buf`;
with `writable` always toDisparity32F() into `buf` (a copy the caller may change). */
Mat readDisparity32F(InputArray disparity, Mat& buf, const char* name, Size expectedSize, float maxDisparity = 0.f,
                     bool writable = false);

/** Device check of a user disparity map: CV_32FC1, finite, >= 0 or INVALID_DISPARITY, below
`width`. False sends the caller to the CPU path, which raises the error (or converts CV_16S). */
bool deviceDisparityLooksValid(const UMat& disparity, int width);

/** Sub-pixel refinement of a WTA winner (disparity refinement): the vertex offset, in (-0.5, 0.5],
of the parabola through (d-1, below), (d, best), (d+1, above); 0 where a neighbour is unknown
(INFINITY). Shared by the plane sweep's fit and the volume aggregators. */
inline float subpixelOffset(float below, float best, float above)
{
    const float denom = below - 2.f * best + above;
    // Unknown neighbours are INFINITY: denom is then not finite and the winner stays integer.
    return denom > 0.f && denom < FLT_MAX ? 0.5f * (below - above) / denom : 0.f;
}

} // namespace detail
}} // namespace cv::stereoview

#endif
