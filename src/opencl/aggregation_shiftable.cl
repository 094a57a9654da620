// Shiftable windows (SH, paper 3.3.2, eqs. 9-10): the square-window average (SQ kernels of
// aggregation_square.cl) followed by a separable min filter of radius t, clipped to the
// image, as aggregation_shiftable.cpp.
//
// Build options: -D T=float|float8, -D RT=shift radius t (>= 1).


__kernel void min_horizontal(__global const uchar* src, int src_step, int src_offset,
                             __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const T* in = ROW(src, src_step, src_offset, y);
    const int a = max(0, x - RT), b = min(cols - 1, x + RT);
    T m = in[a];
    for (int k = a + 1; k <= b; k++)
        m = MINV(m, in[k]);
    ROW(dst, dst_step, dst_offset, y)[x] = m;
}

__kernel void min_vertical(__global const uchar* src, int src_step, int src_offset,
                           __global uchar* dst, int dst_step, int dst_offset, int rows, int cols LAST_PASS_ARGS)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const int a = max(0, y - RT), b = min(rows - 1, y + RT);
    T m = ROW(src, src_step, src_offset, a)[x];
    for (int yy = a + 1; yy <= b; yy++)
        m = MINV(m, ROW(src, src_step, src_offset, yy)[x]);
    LAST_PASS_STORE(m, x, y);
}
