// Definitions every stereoview program shares. OpenCV's cl2cpp embeds each .cl file as its own
// source and OpenCL C has no #include of embedded text, so the host puts this file in front
// of every kernel file it builds (programSource() in ocl_runtime.cpp), and disparity_selection.cl
// as well for a last aggregation pass fused with the WTA (-D FUSE_WTA).
//
// Build options read here: -D CN=1|3 (pixel channels), -D T=<type> (plane element type),
// -D USE_DOUBLE (the device has fp64), -D FUSE_WTA.

// fmin/fmax are library calls that PoCL does not vectorise (10x slower on the median); the
// select() form is vectorised and equal for the finite values handled here.
#define MINV(a, b) select((a), (b), (b) < (a))
#define MAXV(a, b) select((a), (b), (b) > (a))

// Luma weights of eq. 6 in B, G, R order (kLumaB, kLumaG, kLumaR of the CPU path).
#define LUMA_B 0.114f
#define LUMA_G 0.587f
#define LUMA_R 0.299f

// Round half to even and saturate, like saturate_cast<uchar>(float) (cvRound), written out
// because PoCL's convert_uchar_sat_rte and rint are scalar library calls: once clamped to
// [0, 255], v + 1.5 * 2^23 is rounded to an integer, half to even, by the float addition
// itself, and that integer is the low byte of the sum's bits (1.5x faster inverse_warp on
// PoCL).
#define TO_UCHAR(v) ((uchar)as_int(select(select((v), 0.f, (v) < 0.f), 255.f, (v) > 255.f) + 12582912.f))

// Positions and band widths in double like the CPU path where the device has fp64.
#ifdef USE_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#define REAL double
#else
#define REAL float
#endif

#ifdef CN
// Images as to_pixels() (matching_cost.cl) writes them: float, or float4 B, G, R, 0.
#if CN == 3
#define PIX float4
#else
#define PIX float
#endif

// The weights g of g . |a - b| for kernels that loop over the CN channels of separate samples:
// const float g[CN] = CHANNEL_WEIGHTS; (the CPU path's luma[] or gray[]).
#if CN == 3
#define CHANNEL_WEIGHTS { LUMA_B, LUMA_G, LUMA_R }
#else
#define CHANNEL_WEIGHTS { 1.f }
#endif

// g . |a - b| (eq. 6), accumulated like the CPU path: B, then G, then R.
inline float lumaAbsDiff(PIX a, PIX b)
{
#if CN == 3
    const float4 d = fabs(a - b);
    float s = LUMA_B * d.x;
    s = fma(LUMA_G, d.y, s);
    s = fma(LUMA_R, d.z, s);
    return s;
#else
    return fabs(a - b);
#endif
}
#endif

#ifdef T
// Row y of a plane of T given as (pointer, step, offset), as cv::ocl::KernelArg passes it.
#define ROW(base, step, off, y) ((__global T*)((base) + (off) + (y) * (step)))

// The last pass of an aggregator: with -D FUSE_WTA its result goes straight into the WTA's
// running minimum (wta_store() of disparity_selection.cl), otherwise into the plane dst.
// Kernels end their parameter list with LAST_PASS_ARGS and store with LAST_PASS_STORE.
#ifdef FUSE_WTA
#define LAST_PASS_ARGS WTA_ARGS
#define LAST_PASS_STORE(v, x, y) WTA_STORE(v, x, y)
#else
#define LAST_PASS_ARGS
#define LAST_PASS_STORE(v, x, y) (ROW(dst, dst_step, dst_offset, y)[x] = (v))
#endif
#endif
