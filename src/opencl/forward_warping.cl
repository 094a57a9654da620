// Forward warping (paper 3.4.1), as forward_warping.cpp: every source pixel x0 with a valid
// disparity d splats to xs = x0 - round(s d) (from the left; x0 + round((1-s) d) from the
// right), round(v) = floor(v + 0.5), and a z-buffer on the disparity keeps the largest one
// (occlusion-compatible order). Pixels nothing lands on are holes (view 0, mask 255).
// A splat is a scatter with write conflicts inside a row, so one work-item owns one row and
// runs the CPU loop; rows are independent.
//
// Build options: -D CN=1|3, -D SRC_T=uchar|float, -D FROM_LEFT=0|1, -D USE_DOUBLE (k*d in
// double like the CPU path, when the device has fp64).

__kernel void forward_splat(__global const uchar* src, int src_step, int src_offset,
                            __global const uchar* disp, int disp_step, int disp_offset,
                            __global uchar* view, int view_step, int view_offset,
                            __global uchar* hole, int hole_step, int hole_offset,
                            __global uchar* vdisp, int vdisp_step, int vdisp_offset,
                            __global uchar* from, int from_step, int from_offset,
                            int rows, int cols, REAL k)
{
    const int y = get_global_id(0);
    if (y >= rows)
        return;
    __global const float* D = (__global const float*)(disp + disp_offset + y * disp_step);
    __global float* z = (__global float*)(vdisp + vdisp_offset + y * vdisp_step);
    __global int* f = (__global int*)(from + from_offset + y * from_step);
    for (int x = 0; x < cols; x++)
    {
        z[x] = -1.f; // INVALID_DISPARITY
        f[x] = -1;
    }
    for (int x = 0; x < cols; x++)
    {
        const float d = D[x];
        if (!(d >= 0.f))
            continue;
        const int dm = (int)floor(k * (REAL)d + (REAL)0.5);
#if FROM_LEFT
        const int xs = x - dm;
#else
        const int xs = x + dm;
#endif
        if (xs >= 0 && xs < cols && d > z[xs])
        {
            z[xs] = d;
            f[xs] = x;
        }
    }
    __global const SRC_T* s = (__global const SRC_T*)(src + src_offset + y * src_step);
    __global SRC_T* v = (__global SRC_T*)(view + view_offset + y * view_step);
    __global uchar* h = hole + hole_offset + y * hole_step;
    for (int x = 0; x < cols; x++)
    {
        const int x0 = f[x];
        for (int c = 0; c < CN; c++)
            v[x * CN + c] = x0 >= 0 ? s[x0 * CN + c] : (SRC_T)0;
        h[x] = x0 >= 0 ? 0 : 255;
    }
}
