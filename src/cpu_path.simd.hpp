// This file is part of the stereoview module.
// Which variant of the dispatched files (src/*.simd.hpp) runs: each variant names itself, and
// cpuPath() (common.cpp) dispatches like every stage does, so it reports the path the stages
// take under the same cv::checkHardwareSupport answers. No include guard (see
// cpu_include_simd_declarations.hpp).
#include "precomp.hpp"

namespace cv {
namespace stereoview {
namespace detail {
CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN

//! "<variant> (<bits>-bit universal intrinsics)", e.g. "AVX2 (256-bit universal intrinsics)".
const char* cpuPathName();

#ifndef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
const char* cpuPathName()
{
#if CV_SIMD && CV_SIMD_WIDTH == 64
#define STEREOVIEW_SIMD_BITS "512-bit"
#elif CV_SIMD && CV_SIMD_WIDTH == 32
#define STEREOVIEW_SIMD_BITS "256-bit"
#elif CV_SIMD && CV_SIMD_WIDTH == 16
#define STEREOVIEW_SIMD_BITS "128-bit"
#else
#define STEREOVIEW_SIMD_BITS "no"
#endif
#if defined(CV_CPU_DISPATCH_MODE)
    return CVAUX_STR(CV_CPU_DISPATCH_MODE) " (" STEREOVIEW_SIMD_BITS " universal intrinsics)";
#elif CV_AVX2
    return "baseline AVX2 (" STEREOVIEW_SIMD_BITS " universal intrinsics)";
#elif CV_SSE4_2
    return "baseline SSE4_2 (" STEREOVIEW_SIMD_BITS " universal intrinsics)";
#elif CV_NEON
    return "baseline NEON (" STEREOVIEW_SIMD_BITS " universal intrinsics)";
#else
    return "baseline (" STEREOVIEW_SIMD_BITS " universal intrinsics)";
#endif
#undef STEREOVIEW_SIMD_BITS
}
#endif // CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY

CV_CPU_OPTIMIZATION_NAMESPACE_END
} // namespace detail
}} // namespace cv::stereoview
