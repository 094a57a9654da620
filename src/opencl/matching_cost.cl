// Truncated absolute difference matching cost (paper eq. 5-6) on the device.
//
// Build options:
//   -D CN=1|3       channels of the input images
//   -D SRC_T=uchar|float   input depth (to_pixels only)
//   -D NPACK=1|4    disparities per output pixel: 4 packs four consecutive disparity planes
//                   into one float4, as the paper packs them into one RGBA texel
//
// Pixels are first converted once per image to float (CN=1) or float4 B,G,R,0 (CN=3), so
// that a sample is one aligned load. Samples at x + s*d and x - (1-s)*d use linear
// interpolation with a replicated border, exactly as tadCostRow() in matching_cost.cpp:
// the host passes the integer part i = floor(offset) and the fraction f of each disparity's
// offset, computed in double like the CPU path.

// fmin/fmax are library calls that PoCL does not vectorise (10x slower on the median); the
// select() form is vectorised and equal for the finite values handled here.
#define MINV(a, b) select((a), (b), (b) < (a))
#define MAXV(a, b) select((a), (b), (b) > (a))

#if CN == 3
#define PIX float4
#else
#define PIX float
#endif

#if NPACK == 4
#define CT float4
#else
#define CT float
#endif

#define PIX_PTR(base, step, off, y) ((__global const PIX*)((base) + (off) + (y) * (step)))

__kernel void to_pixels(__global const uchar* src, int src_step, int src_offset,
                        __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const SRC_T* p = (__global const SRC_T*)(src + src_offset + y * src_step) + x * CN;
#if CN == 3
    const PIX v = (float4)(convert_float(p[0]), convert_float(p[1]), convert_float(p[2]), 0.f);
#else
    const PIX v = convert_float(p[0]);
#endif
    ((__global PIX*)(dst + dst_offset + y * dst_step))[x] = v;
}

// g . |a - b| (eq. 6) in B, G, R order, accumulated like the CPU path: B, then G, then R.
inline float lumaAbsDiff(PIX a, PIX b)
{
#if CN == 3
    const float4 d = fabs(a - b);
    float s = 0.114f * d.x;
    s = fma(0.587f, d.y, s);
    s = fma(0.299f, d.z, s);
    return s;
#else
    return fabs(a - b);
#endif
}

inline PIX sampleRow(__global const PIX* row, int cols, int x, int i, float f)
{
    const PIX a = row[clamp(x + i, 0, cols - 1)];
    if (f == 0.f)
        return a;
    const PIX b = row[clamp(x + i + 1, 0, cols - 1)];
    return fma((PIX)(f), b - a, a);
}

inline float tad(__global const PIX* L, __global const PIX* R, int cols, int x, int iL, float fL, int iR, float fR,
                 float scale, float trunc)
{
    return scale * MINV(lumaAbsDiff(sampleRow(L, cols, x, iL, fL), sampleRow(R, cols, x, iR, fR)), trunc);
}

// One cost value per disparity lane; iL/fL, iR/fR: left and right sample offsets of the lanes.
__kernel void tad_cost(__global const uchar* left, int left_step, int left_offset,
                       __global const uchar* right, int right_step, int right_offset,
                       __global uchar* dst, int dst_step, int dst_offset, int rows, int cols,
                       int4 iL, float4 fL, int4 iR, float4 fR, float scale, float trunc)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const PIX* L = PIX_PTR(left, left_step, left_offset, y);
    __global const PIX* R = PIX_PTR(right, right_step, right_offset, y);
    CT c;
#if NPACK == 4
    c.x = tad(L, R, cols, x, iL.x, fL.x, iR.x, fR.x, scale, trunc);
    c.y = tad(L, R, cols, x, iL.y, fL.y, iR.y, fR.y, scale, trunc);
    c.z = tad(L, R, cols, x, iL.z, fL.z, iR.z, fR.z, scale, trunc);
    c.w = tad(L, R, cols, x, iL.w, fL.w, iR.w, fR.w, scale, trunc);
#else
    c = tad(L, R, cols, x, iL.x, fL.x, iR.x, fR.x, scale, trunc);
#endif
    ((__global CT*)(dst + dst_offset + y * dst_step))[x] = c;
}
