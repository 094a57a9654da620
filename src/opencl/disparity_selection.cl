// Disparity selection (winner-takes-all over a running minimum, the paper's depth-test trick)
// and refinement (3x3 median), as disparity_selection.cpp and disparity_refinement.cpp.
//
// Build options: -D NPACK=1|8 (disparity planes per cost pixel) for wta_update.

#if NPACK == 8
#define CT float8
#define LANES (int8)(0, 1, 2, 3, 4, 5, 6, 7)
#define VSTORE_CT vstore8
#else
#define CT float
#endif

#define ROWF(base, step, off, y) ((__global float*)((base) + (off) + (y) * (step)))

#ifdef SUBPIXEL
// -D SUBPIXEL: the costs of the planes beside each pixel's running minimum (below: d-1,
// above: d+1) and its cost at the previous plane, for subpixel_fit; as wtaUpdateRowSubpixel()
// in disparity_selection.cpp. INFINITY = unknown.
#define SUBPIXEL_PARAMS , __global uchar* below, __global uchar* above, __global uchar* prev
#define SUBPIXEL_PASS , below, above, prev
#else
#define SUBPIXEL_PARAMS
#define SUBPIXEL_PASS
#endif

// Lanes k < nvalid hold disparity d0 + k; a strictly smaller cost wins, so ties keep the
// smaller (earlier) disparity. first != 0 initialises the running minimum. Also the epilogue
// of the aggregators' last pass (-D FUSE_WTA: this file is prepended to theirs), which then
// never writes the aggregated plane. The sub-pixel planes share best's step and offset.
inline void wta_store(CT c, int x, int y, __global uchar* best, int best_step, int best_offset,
                      __global uchar* disp, int disp_step, int disp_offset, int d0, int nvalid, int first
                      SUBPIXEL_PARAMS)
{
    __global float* pb = ROWF(best, best_step, best_offset, y) + x;
    __global float* pd = ROWF(disp, disp_step, disp_offset, y) + x;
    float b = first ? FLT_MAX : *pb, d = first ? 0.f : *pd;
#if NPACK > 1
    // Branch-free (no divergent lanes on a GPU, a straight line for PoCL): lanes >= nvalid
    // never win; a strictly smaller value wins in the scan over the lanes, so the result is
    // the sequential scan's (the smaller disparity on ties).
    float v[NPACK];
    VSTORE_CT(select(c, (CT)(FLT_MAX), LANES >= nvalid), 0, v);
    float m = v[0], k = 0.f;
    #pragma unroll
    for (int j = 1; j < NPACK; j++)
    {
        const int w = v[j] < m;
        m = w ? v[j] : m;
        k = w ? (float)j : k;
    }
    const int win = m < b;
#ifdef SUBPIXEL
    // this group's first plane, the planes beside a winner among its lanes, its last plane
    const int kk = (int)k;
    const float firstPlane = v[0], lastPlane = nvalid == NPACK ? v[NPACK - 1] : INFINITY;
    const float beside = kk + 1 < nvalid ? v[min(kk + 1, NPACK - 1)] : INFINITY;
    const int inside = kk > 0;
    const float before = v[max(kk - 1, 0)];
#endif
    const float newBest = m, newDisp = (float)d0 + k;
#else
    const int win = c < b;
#ifdef SUBPIXEL
    const float firstPlane = c, lastPlane = c, beside = INFINITY, before = 0.f;
    const int inside = 0;
#endif
    const float newBest = c, newDisp = (float)d0;
#endif
#ifdef SUBPIXEL
    __global float* pl = ROWF(below, best_step, best_offset, y) + x;
    __global float* pa = ROWF(above, best_step, best_offset, y) + x;
    __global float* pp = ROWF(prev, best_step, best_offset, y) + x;
    const float pv = first ? INFINITY : *pp;
    const float ba = !first && d == (float)(d0 - 1) ? firstPlane : (first ? INFINITY : *pa); // the plane after the winner
    *pl = win ? (inside ? before : pv) : (first ? INFINITY : *pl);
    *pa = win ? beside : ba;
    *pp = lastPlane;
#endif
    b = win ? newBest : b;
    d = win ? newDisp : d;
    *pb = b;
    *pd = d;
}

#define WTA_ARGS , __global uchar* best, int best_step, int best_offset, \
                 __global uchar* disp, int disp_step, int disp_offset, int d0, int nvalid, int first SUBPIXEL_PARAMS
#define WTA_STORE(c, x, y) wta_store(c, x, y, best, best_step, best_offset, disp, disp_step, disp_offset, d0, nvalid, first SUBPIXEL_PASS)

__kernel void wta_update(__global const uchar* cost, int cost_step, int cost_offset,
                         __global uchar* best, int best_step, int best_offset,
                         __global uchar* disp, int disp_step, int disp_offset, int rows, int cols,
                         int d0, int nvalid, int first SUBPIXEL_PARAMS)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const CT c = ((__global const CT*)(cost + cost_offset + y * cost_step))[x];
    wta_store(c, x, y, best, best_step, best_offset, disp, disp_step, disp_offset, d0, nvalid, first SUBPIXEL_PASS);
}

// Sub-pixel refinement: d + the vertex of the parabola through the costs at d-1, d, d+1, as
// subpixelOffset() in disparity_selection.hpp (an unknown neighbour keeps d integer). The
// sub-pixel planes share best's step and offset.
__kernel void subpixel_fit(__global const uchar* best, int best_step, int best_offset,
                           __global uchar* disp, int disp_step, int disp_offset, int rows, int cols,
                           __global const uchar* below, __global const uchar* above)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const float b = ROWF(best, best_step, best_offset, y)[x];
    const float l = ((__global const float*)(below + best_offset + y * best_step))[x];
    const float a = ((__global const float*)(above + best_offset + y * best_step))[x];
    const float denom = l - 2.f * b + a;
    const float off = denom > 0.f && denom < FLT_MAX ? 0.5f * (l - a) / denom : 0.f;
    ROWF(disp, disp_step, disp_offset, y)[x] += off;
}

#define SORT2(a, b) { const float t_ = MINV(a, b); b = MAXV(a, b); a = t_; }

// 3x3 median, border replicated (cv::medianBlur(src, dst, 3) on CV_32F): the median of
// nine values is exact, so both paths agree bit for bit.
__kernel void median3x3(__global const uchar* src, int src_step, int src_offset,
                        __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const int xm = max(x - 1, 0), xp = min(x + 1, cols - 1);
    __global const float* r0 = ROWF(src, src_step, src_offset, max(y - 1, 0));
    __global const float* r1 = ROWF(src, src_step, src_offset, y);
    __global const float* r2 = ROWF(src, src_step, src_offset, min(y + 1, rows - 1));
    float p0 = r0[xm], p1 = r0[x], p2 = r0[xp];
    float p3 = r1[xm], p4 = r1[x], p5 = r1[xp];
    float p6 = r2[xm], p7 = r2[x], p8 = r2[xp];
    // The 19-exchange median network (Paeth / OpenCV's medianBlur_SortNet for m = 3).
    SORT2(p1, p2); SORT2(p4, p5); SORT2(p7, p8); SORT2(p0, p1);
    SORT2(p3, p4); SORT2(p6, p7); SORT2(p1, p2); SORT2(p4, p5);
    SORT2(p7, p8); SORT2(p0, p3); SORT2(p5, p8); SORT2(p4, p7);
    SORT2(p3, p6); SORT2(p1, p4); SORT2(p2, p5); SORT2(p4, p7);
    SORT2(p4, p2); SORT2(p6, p4); SORT2(p4, p2);
    ROWF(dst, dst_step, dst_offset, y)[x] = p4;
}
