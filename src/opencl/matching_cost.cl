// Truncated absolute difference matching cost (paper eq. 5-6) on the device.
//
// Build options:
//   -D CN=1|3       channels of the input images
//   -D SRC_T=uchar|float   input depth (to_pixels only)
//   -D NPACK=8      disparities per output pixel of tad_cost_x4 and tad_cost_lattice (one
//                   float8; the paper packed four into an RGBA texel); tad_cost computes one
//                   plane
//
// Pixels are first converted once per image to float (CN=1) or float4 B,G,R,0 (CN=3), so
// that a sample is one aligned load. Samples at x + s*d and x - (1-s)*d use linear
// interpolation with a replicated border, exactly as tadCostRow() in matching_cost.cpp:
// the host passes the integer part i = floor(offset) and the fraction f of each disparity's
// offset, computed in double like the CPU path.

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

// The horizontal luma derivative (lumaDerivativeRows() in matching_cost.cpp) of the derivative
// term of the cost (CostSettings: sgm's, and the front end's with setDerivativeWeight): out(x) = (Y(x+1) - Y(x-1)) / 2, columns clamped at the borders,
// Y = LUMA_R R + (LUMA_G G + LUMA_B B) as the CPU's fma chain; a grey pixel is its own Y.
inline float lumaOf(PIX p)
{
#if CN == 3
    return fma(LUMA_R, p.z, fma(LUMA_G, p.y, LUMA_B * p.x));
#else
    return p;
#endif
}

__kernel void luma_derivative(__global const uchar* src, int src_step, int src_offset,
                              __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const PIX* row = PIX_PTR(src, src_step, src_offset, y);
    const float a = lumaOf(row[max(x - 1, 0)]), b = lumaOf(row[min(x + 1, cols - 1)]);
    ((__global float*)(dst + dst_offset + y * dst_step))[x] = 0.5f * (b - a);
}

// The cost blend of CostSettings (derivativeCostRow() on the CPU) on a packed plane of NPACK
// floats per pixel: a = a + w (b - a), a the TAD plane, b the derivative TAD plane.
__kernel void blend_cost(__global uchar* a, int a_step, int a_offset, int rows, int cols,
                         __global const uchar* b, int b_step, int b_offset, float w)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global float* pa = (__global float*)(a + a_offset + y * a_step) + x * NPACK;
    __global const float* pb = (__global const float*)(b + b_offset + y * b_step) + x * NPACK;
    for (int k = 0; k < NPACK; k++)
        pa[k] = fma(w, pb[k] - pa[k], pa[k]);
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

// One cost plane (TruncatedAbsoluteDifference::compute): iL/fL, iR/fR are the left and right
// sample offsets of its disparity.
__kernel void tad_cost(__global const uchar* left, int left_step, int left_offset,
                       __global const uchar* right, int right_step, int right_offset,
                       __global uchar* dst, int dst_step, int dst_offset, int rows, int cols,
                       int iL, float fL, int iR, float fR, float scale, float trunc)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const PIX* L = PIX_PTR(left, left_step, left_offset, y);
    __global const PIX* R = PIX_PTR(right, right_step, right_offset, y);
    ((__global float*)(dst + dst_offset + y * dst_step))[x] = tad(L, R, cols, x, iL, fL, iR, fR, scale, trunc);
}

#if NPACK == 8
// Four pixels x4 .. x4+3 of one row per work-item, NPACK disparity lanes each: the samples of
// one lane at four consecutive pixels are four consecutive pixels of the source row, loaded
// as one vector (float16 = four B,G,R,0 pixels, or float4 grey) and interpolated with one
// fraction, so the arithmetic runs four pixels wide instead of one. The operations and their
// order are those of tad() above, so the result is the same bit for bit.
#if CN == 3
#define PIX4 float16
#define VLOAD_PIX4(p) vload16(0, (__global const float*)(p))
#else
#define PIX4 float4
#define VLOAD_PIX4(p) vload4(0, (__global const float*)(p))
#endif


// Pixels x .. x+3 of `row` (x may lie outside the row: clamped like sampleRow()).
inline PIX4 load4(__global const PIX* row, int cols, int x)
{
    if (x >= 0 && x + 3 < cols)
        return VLOAD_PIX4(row + x);
#if CN == 3
    return (float16)(row[clamp(x, 0, cols - 1)], row[clamp(x + 1, 0, cols - 1)], row[clamp(x + 2, 0, cols - 1)],
                     row[clamp(x + 3, 0, cols - 1)]);
#else
    return (float4)(row[clamp(x, 0, cols - 1)], row[clamp(x + 1, 0, cols - 1)], row[clamp(x + 2, 0, cols - 1)],
                    row[clamp(x + 3, 0, cols - 1)]);
#endif
}

inline PIX4 sample4(__global const PIX* row, int cols, int x, int i, float f)
{
    const PIX4 a = load4(row, cols, x + i);
    if (f == 0.f)
        return a;
    const PIX4 b = load4(row, cols, x + i + 1);
    return fma((PIX4)(f), b - a, a);
}

// Cost of one lane at the four pixels.
inline float4 tad4(__global const PIX* L, __global const PIX* R, int cols, int x, int iL, float fL, int iR, float fR,
                   float scale, float trunc)
{
    const PIX4 d = fabs(sample4(L, cols, x, iL, fL) - sample4(R, cols, x, iR, fR));
#if CN == 3
    float4 g = LUMA_B * d.s048c;
    g = fma(LUMA_G, d.s159d, g);
    g = fma(LUMA_R, d.s26ae, g);
#else
    const float4 g = d;
#endif
    return scale * MINV(g, (float4)(trunc));
}

__kernel void tad_cost_x4(__global const uchar* left, int left_step, int left_offset,
                          __global const uchar* right, int right_step, int right_offset,
                          __global uchar* dst, int dst_step, int dst_offset, int rows, int cols,
                          int8 iL, float8 fL, int8 iR, float8 fR, float scale, float trunc)
{
    const int x = 4 * get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const PIX* L = PIX_PTR(left, left_step, left_offset, y);
    __global const PIX* R = PIX_PTR(right, right_step, right_offset, y);
    const float4 c0 = tad4(L, R, cols, x, iL.s0, fL.s0, iR.s0, fR.s0, scale, trunc);
    const float4 c1 = tad4(L, R, cols, x, iL.s1, fL.s1, iR.s1, fR.s1, scale, trunc);
    const float4 c2 = tad4(L, R, cols, x, iL.s2, fL.s2, iR.s2, fR.s2, scale, trunc);
    const float4 c3 = tad4(L, R, cols, x, iL.s3, fL.s3, iR.s3, fR.s3, scale, trunc);
    const float4 c4 = tad4(L, R, cols, x, iL.s4, fL.s4, iR.s4, fR.s4, scale, trunc);
    const float4 c5 = tad4(L, R, cols, x, iL.s5, fL.s5, iR.s5, fR.s5, scale, trunc);
    const float4 c6 = tad4(L, R, cols, x, iL.s6, fL.s6, iR.s6, fR.s6, scale, trunc);
    const float4 c7 = tad4(L, R, cols, x, iL.s7, fL.s7, iR.s7, fR.s7, scale, trunc);
#define PIXEL_LANES(j) (float8)(c0.j, c1.j, c2.j, c3.j, c4.j, c5.j, c6.j, c7.j)
    // Transposed to pixel-major: each pixel's eight lanes are contiguous.
    __global float* out = (__global float*)(dst + dst_offset + y * dst_step) + x * 8;
    vstore8(PIXEL_LANES(s0), 0, out);
    if (x + 1 < cols)
        vstore8(PIXEL_LANES(s1), 1, out);
    if (x + 2 < cols)
        vstore8(PIXEL_LANES(s2), 2, out);
    if (x + 3 < cols)
        vstore8(PIXEL_LANES(s3), 3, out);
}
#endif

#ifdef LATTICE
// s in {0, 0.5, 1}: every sample lies on a lattice of step 1/Q (-D Q=1|2), so the cost of
// NPACK consecutive disparities reads NPACK consecutive lattice values, one vector load per
// image and channel, as fusedSquareSweep() does on the CPU. A lattice row holds, for every
// lattice index m in [-PAD, Q*cols + PAD), the value sampleRow() gives at position m / Q
// (the replicated border included), channel planes stacked (row y*CN + c). -D LA, RB (0|1):
// lattice index Q*x + LA*d on the left, Q*x - RB*d on the right, where the lanes run
// backwards (one load, then the lanes reversed). The values and the order of operations are
// tad()'s, so the result is the same.
#define PAD (NPACK + 1)

#if NPACK != 8
#error "the lattice cost kernels take -D NPACK=8"
#endif
#define LANES_T float8
#define VLOADN vload8
#define REVERSED(v) (v).s76543210

#define LAT_OUT(c) ((__global float*)(dst + dst_offset + (CN * y + (c)) * dst_step) + PAD)

// One lattice row segment per work-item: pixels 4i .. 4i+3 (the last work-item of a row
// writes the padding). Values as sampleRow(): v(p), and for Q = 2 also
// fma(0.5, v(p+1) - v(p), v(p)) with v(cols) = v(cols-1).
__kernel void build_lattice(__global const uchar* src, int src_step, int src_offset,
                            __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int i = get_global_id(0), y = get_global_id(1), groups = (cols + 3) / 4;
    if (i > groups || y >= rows)
        return;
    __global const PIX* row = PIX_PTR(src, src_step, src_offset, y);
    if (i == groups)
    {
        const PIX first = row[0], last = row[cols - 1];
        for (int k = 0; k < PAD; k++)
        {
#if CN == 3
            LAT_OUT(0)[k - PAD] = first.x;
            LAT_OUT(1)[k - PAD] = first.y;
            LAT_OUT(2)[k - PAD] = first.z;
            LAT_OUT(0)[Q * cols + k] = last.x;
            LAT_OUT(1)[Q * cols + k] = last.y;
            LAT_OUT(2)[Q * cols + k] = last.z;
#else
            LAT_OUT(0)[k - PAD] = first;
            LAT_OUT(0)[Q * cols + k] = last;
#endif
        }
        return;
    }
    const int p0 = 4 * i, p1 = min(cols, p0 + 4);
    for (int p = p0; p < p1; p++)
    {
        const PIX v = row[p];
#if Q == 2
        const PIX h = fma((PIX)(0.5f), row[min(p + 1, cols - 1)] - v, v);
#endif
#if CN == 3
        LAT_OUT(0)[Q * p] = v.x;
        LAT_OUT(1)[Q * p] = v.y;
        LAT_OUT(2)[Q * p] = v.z;
#if Q == 2
        LAT_OUT(0)[2 * p + 1] = h.x;
        LAT_OUT(1)[2 * p + 1] = h.y;
        LAT_OUT(2)[2 * p + 1] = h.z;
#endif
#else
        LAT_OUT(0)[Q * p] = v;
#if Q == 2
        LAT_OUT(0)[2 * p + 1] = h;
#endif
#endif
    }
}

#define LAT_ROW(base, step, off, r) ((__global const float*)((base) + (off) + (r) * (step)) + PAD)

// Cost of the NPACK lanes d0 .. d0+NPACK-1 at (x, y).
inline LANES_T latticeCost(__global const uchar* latL, int latL_step, int latL_offset, __global const uchar* latR,
                           int latR_step, int latR_offset, int cols, int x, int y, int d0, float scale, float trunc)
{
    const int QW = Q * cols;
    // Start indices clamped into the padding: a run that starts beyond it lies wholly in it.
    // (The right run, read forwards, starts at Q*x - RB*(d0 + NPACK-1), clamped alike.)
    const int mL = clamp(Q * x + LA * d0, -PAD, QW);
    const int mR = QW - NPACK - clamp(QW - 1 - Q * x + RB * d0, -PAD, QW) + (RB ? 0 : NPACK - 1);
    // Channel c of row y is lattice row CN*y + c (written out: twice as fast on PoCL as a loop).
    __global const float* lr = LAT_ROW(latL, latL_step, latL_offset, CN * y) + mL;
    __global const float* rr = LAT_ROW(latR, latR_step, latR_offset, CN * y) + mR;
#if LA
#define SAMPLE_L(c) VLOADN(0, lr + (c) * (latL_step / 4))
#else
#define SAMPLE_L(c) ((LANES_T)(lr[(c) * (latL_step / 4)]))
#endif
#if RB
#define SAMPLE_R(c) REVERSED(VLOADN(0, rr + (c) * (latR_step / 4)))
#else
#define SAMPLE_R(c) ((LANES_T)(rr[(c) * (latR_step / 4)]))
#endif
#if CN == 3
    LANES_T g = LUMA_B * fabs(SAMPLE_L(0) - SAMPLE_R(0));
    g = fma(LUMA_G, fabs(SAMPLE_L(1) - SAMPLE_R(1)), g);
    g = fma(LUMA_R, fabs(SAMPLE_L(2) - SAMPLE_R(2)), g);
#else
    const LANES_T g = fabs(SAMPLE_L(0) - SAMPLE_R(0));
#endif
    return scale * MINV(g, (LANES_T)(trunc));
}

__kernel void tad_cost_lattice(__global const uchar* latL, int latL_step, int latL_offset,
                               __global const uchar* latR, int latR_step, int latR_offset,
                               __global uchar* dst, int dst_step, int dst_offset, int rows, int cols,
                               int d0, float scale, float trunc)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    ((__global LANES_T*)(dst + dst_offset + y * dst_step))[x] =
        latticeCost(latL, latL_step, latL_offset, latR, latR_step, latR_offset, cols, x, y, d0, scale, trunc);
}

#endif
