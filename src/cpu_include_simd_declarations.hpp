// This file is part of the stereoview module.
// The declarations of one variant of a dispatched file, as OpenCV's private
// core/private/cv_cpu_include_simd_declarations.hpp (not installed by Debian) writes them:
// included by the generated <name>.simd_declarations.hpp of the standalone build once per
// variant, with CV_CPU_SIMD_FILENAME and CV_CPU_DISPATCH_MODE defined. The baseline's
// namespace macros are restored afterwards. No include guard.
#pragma push_macro("CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN")
#pragma push_macro("CV_CPU_OPTIMIZATION_NAMESPACE_END")
#undef CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN
#undef CV_CPU_OPTIMIZATION_NAMESPACE_END
#define CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#define CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN namespace __CV_CAT(opt_, CV_CPU_DISPATCH_MODE) {
#define CV_CPU_OPTIMIZATION_NAMESPACE_END }
#include CV_CPU_SIMD_FILENAME
#undef CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN
#undef CV_CPU_OPTIMIZATION_NAMESPACE_END
#undef CV_CPU_DISPATCH_MODE
#undef CV_CPU_OPTIMIZATION_DECLARATIONS_ONLY
#pragma pop_macro("CV_CPU_OPTIMIZATION_NAMESPACE_BEGIN")
#pragma pop_macro("CV_CPU_OPTIMIZATION_NAMESPACE_END")
