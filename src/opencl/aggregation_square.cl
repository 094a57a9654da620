// Square window aggregation (SQ, paper 3.3.1): separable box sum renormalised over the part
// of the window inside the image, as boxAggregateBand() in aggregation_square.cpp:
// out = (sum over the clipped window) * (1/countX) * (1/countY).
//
// Build options: -D T=float|float8 (one plane or eight packed disparity planes), -D R=radius.


// Vertical clipped sums of the columns.
__kernel void box_vertical(__global const uchar* src, int src_step, int src_offset,
                           __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const int a = max(0, y - R), b = min(rows - 1, y + R);
    T s = ROW(src, src_step, src_offset, a)[x];
    for (int yy = a + 1; yy <= b; yy++)
        s += ROW(src, src_step, src_offset, yy)[x];
    ROW(dst, dst_step, dst_offset, y)[x] = s;
}

// Horizontal clipped sums of the column sums, then the renormalisation.
__kernel void box_horizontal(__global const uchar* src, int src_step, int src_offset,
                             __global uchar* dst, int dst_step, int dst_offset, int rows, int cols LAST_PASS_ARGS)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const T* in = ROW(src, src_step, src_offset, y);
    T s;
    if (x >= R && x + R < cols)
    {
        s = in[x - R];
        #pragma unroll
        for (int k = -R + 1; k <= R; k++)
            s += in[x + k];
    }
    else
    {
        const int a = max(0, x - R), b = min(cols - 1, x + R);
        s = in[a];
        for (int k = a + 1; k <= b; k++)
            s += in[k];
    }
    const float invX = 1.f / (float)(min(cols - 1, x + R) - max(0, x - R) + 1);
    const float invY = 1.f / (float)(min(rows - 1, y + R) - max(0, y - R) + 1);
    LAST_PASS_STORE(s * invX * invY, x, y);
}

