// This file is part of the stereoview module.
// What every stage's OpenCL host code shares, and nothing else: the CV_OCL_RUN dispatch
// macro, the program cache, the kernel launch helper, per-thread typed scratch buffers and the
// launch counter. Each stage keeps its own host code beside its CPU code (src/<stage>.cpp,
// `ocl_<stage>()` above the CPU function) and its kernels in src/opencl/<stage>.cl.
#ifndef OPENCV_STEREOVIEW_OCL_RUNTIME_HPP
#define OPENCV_STEREOVIEW_OCL_RUNTIME_HPP

#include "precomp.hpp"
#include "opencl_kernels_stereoview.hpp"

#include <initializer_list>

/* CV_OCL_RUN as in OpenCV's opencv2/core/opencl/ocl_defs.hpp (an OpenCV build has it; the
   installed copy of that header includes "cvconfig.h" by a path that does not resolve, so a
   standalone build defines it here): run `func` when OpenCL is in use and `condition` holds,
   return on success, fall through to the CPU code on false or on a cv::Exception. The
   condition comes first so that Mat-only callers never initialise OpenCL.
   The cv::ocl API exists in every OpenCV build (without OpenCL, useOpenCL() is false), so
   the device path is compiled unconditionally. */
#ifndef CV_OCL_RUN
#define CV_OCL_RUN(condition, func)                                                                \
    try                                                                                            \
    {                                                                                              \
        if ((condition) && cv::ocl::useOpenCL() && (func))                                         \
            return;                                                                                \
    }                                                                                              \
    catch (const cv::Exception&)                                                                   \
    {                                                                                              \
    }
#endif

namespace cv {
namespace stereoview {
namespace detail {

/** Number of OpenCL kernels this module has enqueued successfully since the process started
(all stages, all threads). Tests compare it before and after a call to prove the device path
ran. */
CV_EXPORTS int64 oclKernelLaunches();

/** Per-thread device buffers of one kind, kept across calls: a fresh buffer costs a
page-faulting first touch (on PoCL in our VM about 1 ms per 450x375 plane, more than most
kernels), so a stage's intermediates are not allocated per call once the sizes are stable.
`Buffers` is a struct of UMat owned by one stage (its type is the key: no two stages share one
by accident); never handed to the caller. */
template <class Buffers>
Buffers& deviceScratch()
{
    static thread_local Buffers buffers;
    return buffers;
}

/** Where a last aggregation pass fused with the WTA update (-D FUSE_WTA, LAST_PASS_ARGS /
LAST_PASS_STORE in the kernels, wta_store() of disparity_selection.cl) keeps the running
minimum: planes d0 .. d0+nvalid-1 of the packed cost, `first` for the sweep's first group. */
struct WtaTarget
{
    UMat* best;
    UMat* disp;
    int d0, nvalid;
    bool first;
    /** With -D SUBPIXEL (all three given, of best's size and type): the costs beside the
    running minimum and at the previous plane (wtaUpdateRowSubpixel()); nullptr: integer WTA. */
    UMat* below;
    UMat* above;
    UMat* prev;
};

/** One kernel launch: the program of `src` (an embedded file, `ocl::stereoview::<file>_oclsrc`
as OpenCV's cl2cpp or cmake/cl2cpp.cmake emits it; composed as common.cl [+ disparity_selection.cl
for a fused last pass] + `src`, built once per options and context), its arguments in order,
and a run over a 1-D or 2-D range with the module's work-group size. */
struct Launch
{
    ocl::Kernel k;
    int n = 0; // arguments set so far

    Launch(const char* name, const ocl::internal::ProgramEntry& src, const String& opts) : Launch(name, src, opts, nullptr) {}
    //! Final aggregation pass: fused with the WTA update when `wta` is given.
    Launch(const char* name, const ocl::internal::ProgramEntry& src, const String& opts, const WtaTarget* wta);

    bool ok() const { return !k.empty(); }
    //! Appends arguments after those already set.
    template <typename... A>
    Launch& args(const A&... a)
    {
        if (ok())
            (void)std::initializer_list<int>{ (n = k.set(n, a), 0)... };
        return *this;
    }
    //! The fused WTA arguments (LAST_PASS_ARGS) when `w` is given.
    Launch& wta(const WtaTarget* w);
    //! 2-D range cols x rows (or 1-D when rows == 0); counts the launch on success.
    bool run(int cols, int rows);
};

typedef ocl::KernelArg KA;

/** One (kernel, options) pass in -> out over a whole plane of in's type, or, with `wta`,
fused with the WTA update (out only gives the size arguments then). */
bool devicePlanePass(const char* name, const ocl::internal::ProgramEntry& src, const String& opts, const UMat& in, UMat& out,
                     const WtaTarget* wta = nullptr);

//! Disparity lanes per work-item in the front end's plane sweep (float8).
const int kPack = 8;

//! `-D T=floatN -D NPACK=N` of a kernel over packed planes (N = 1: plain float).
String typeOpt(int npack);

//! ocl::finish() when the caller times its stages.
inline void finishIf(bool timed)
{
    if (timed)
        ocl::finish();
}

//! True when the default device does double arithmetic (kernels built with -D USE_DOUBLE).
bool deviceHasFp64();

} // namespace detail
}} // namespace cv::stereoview
#endif
