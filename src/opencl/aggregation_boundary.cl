// Boundary-guided aggregation (BO, paper 3.3.3), as aggregation_boundary.cpp: the boundary
// map of the guide image (computed once per image) selects per pixel and direction one of
// three 5-tap kernels wl = (0,0,1,2,2)/5, wf = (1,1,1,1,1)/5, wr = (2,2,1,0,0)/5, i.e. tap
// weights (a, a, 1, 2-a, 2-a)/5 with a = 0 (edge before the centre), 1 (none or both) or
// 2 (edge after); the pair of passes is iterated k times (window 4k+1). Taps outside the
// image are dropped and the kernel renormalised over the rest.
//
// Build options: -D T=float|float8 (one plane or eight packed disparity planes).

#define BROW(base, step, off, y) ((__global const uchar*)((base) + (off) + (y) * (step)))

inline uchar kernelCode(bool before, bool after)
{
    return before == after ? 1 : (before ? 0 : 2);
}

// codes.x: horizontal kernel code, codes.y: vertical, from the boundary map (255 = edge).
__kernel void bo_codes(__global const uchar* bmap, int bmap_step, int bmap_offset,
                       __global uchar* codes, int codes_step, int codes_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const uchar* b = BROW(bmap, bmap_step, bmap_offset, y);
    const bool left = (x >= 1 && b[x - 1]) || (x >= 2 && b[x - 2]);
    const bool right = (x + 1 < cols && b[x + 1]) || (x + 2 < cols && b[x + 2]);
    const bool up = (y >= 1 && BROW(bmap, bmap_step, bmap_offset, y - 1)[x]) ||
                    (y >= 2 && BROW(bmap, bmap_step, bmap_offset, y - 2)[x]);
    const bool down = (y + 1 < rows && BROW(bmap, bmap_step, bmap_offset, y + 1)[x]) ||
                      (y + 2 < rows && BROW(bmap, bmap_step, bmap_offset, y + 2)[x]);
    ((__global uchar2*)(codes + codes_offset + y * codes_step))[x] = (uchar2)(kernelCode(left, right), kernelCode(up, down));
}

// Border pixels: the in-image taps only, renormalised (the centre tap is always inside).
inline T clippedTaps(const T c[5], const bool inside[5], float a)
{
    const float w[5] = { a, a, 1.f, 2.f - a, 2.f - a };
    T s = (T)(0.f);
    float n = 0.f;
    for (int k = 0; k < 5; k++)
        if (inside[k])
        {
            s += w[k] * c[k];
            n += w[k];
        }
    return s / n;
}

// Interior: o = (a/5)((c-2 + c-1) - (c1 + c2)) + (c0/5 + 2(c1 + c2)/5), the CPU form.
inline T interiorTaps(T m2, T m1, T c0, T p1, T p2, float a)
{
    const T before = m2 + m1, after = p1 + p2;
    return (0.2f * a) * (before - after) + (0.2f * c0 + 0.4f * after);
}

__kernel void bo_horizontal(__global const uchar* src, int src_step, int src_offset,
                            __global const uchar* codes, int codes_step, int codes_offset,
                            __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const T* in = ROW(src, src_step, src_offset, y);
    const float a = (float)((__global const uchar2*)(codes + codes_offset + y * codes_step))[x].x;
    T o;
    if (x >= 2 && x + 2 < cols)
        o = interiorTaps(in[x - 2], in[x - 1], in[x], in[x + 1], in[x + 2], a);
    else
    {
        T c[5];
        bool inside[5];
        for (int k = 0; k < 5; k++)
        {
            const int xx = x + k - 2;
            inside[k] = xx >= 0 && xx < cols;
            c[k] = inside[k] ? in[xx] : (T)(0.f);
        }
        o = clippedTaps(c, inside, a);
    }
    ROW(dst, dst_step, dst_offset, y)[x] = o;
}

__kernel void bo_vertical(__global const uchar* src, int src_step, int src_offset,
                          __global const uchar* codes, int codes_step, int codes_offset,
                          __global uchar* dst, int dst_step, int dst_offset, int rows, int cols LAST_PASS_ARGS)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const float a = (float)((__global const uchar2*)(codes + codes_offset + y * codes_step))[x].y;
    T o;
    if (y >= 2 && y + 2 < rows)
        o = interiorTaps(ROW(src, src_step, src_offset, y - 2)[x], ROW(src, src_step, src_offset, y - 1)[x],
                         ROW(src, src_step, src_offset, y)[x], ROW(src, src_step, src_offset, y + 1)[x],
                         ROW(src, src_step, src_offset, y + 2)[x], a);
    else
    {
        T c[5];
        bool inside[5];
        for (int k = 0; k < 5; k++)
        {
            const int yy = y + k - 2;
            inside[k] = yy >= 0 && yy < rows;
            c[k] = inside[k] ? ROW(src, src_step, src_offset, yy)[x] : (T)(0.f);
        }
        o = clippedTaps(c, inside, a);
    }
    LAST_PASS_STORE(o, x, y);
}
