// Adaptive support weights (AW, paper 3.3.5, Yoon and Kweon) in the separable form of Gong
// et al., as aggregation_adaptive.cpp: per-pixel weights
//   w(x,y,u) = exp(-||I0(x,y) - I0(x+u,y)||_2 / gs - |u|/gp), normalised by their in-image sum,
// computed once per guide image ([y*K + k][x] layout, K = 2r+1 taps), then per plane a
// horizontal pass and a vertical pass on its result. Out-of-image taps have weight 0 and are
// not read.
//
// Build options: -D R=radius; -D CN=1|3 (guide pixels as to_pixels in matching_cost.cl writes
// them, PIX in common.cl) for aw_weights; -D T=float|float8 for the passes.

#define K (2 * R + 1)

#ifdef CN
// Eight pixels x .. x+7 of one row per work-item, so that sqrt and exp run eight wide (PoCL
// vectorises vector types, not work-items: with one pixel per work-item and scalar exp this
// kernel took 60 ms at 450x375, a third of AW's chain).
// The guide's channels of pixels p .. p+7 (clamped into the row; the weight of a tap outside
// the image is set to 0 afterwards).
#if CN == 3
typedef struct { float8 b, g, r; } Pix8;
#else
typedef struct { float8 b; } Pix8;
#endif

inline Pix8 load8(__global const PIX* row, int cols, int p)
{
    Pix8 o;
    if (p >= 0 && p + 8 <= cols)
    {
#if CN == 3
        const float16 u = vload16(0, (__global const float*)(row + p)), v = vload16(0, (__global const float*)(row + p + 4));
        o.b = (float8)(u.s048c, v.s048c);
        o.g = (float8)(u.s159d, v.s159d);
        o.r = (float8)(u.s26ae, v.s26ae);
#else
        o.b = vload8(0, row + p);
#endif
        return o;
    }
    float b[8], g[8], r[8];
    for (int j = 0; j < 8; j++)
    {
        const PIX q = row[clamp(p + j, 0, cols - 1)];
#if CN == 3
        b[j] = q.x;
        g[j] = q.y;
        r[j] = q.z;
#else
        b[j] = q;
#endif
    }
    o.b = vload8(0, b);
#if CN == 3
    o.g = vload8(0, g);
    o.r = vload8(0, r);
#endif
    return o;
}

// exp(-||a - c|| / gs - prox), as the CPU path: -(sqrt(d2) * invGs) - prox in one fma.
inline float8 weight8(Pix8 c, Pix8 o, float invGs, float prox)
{
    const float8 eb = o.b - c.b;
    float8 d = eb * eb;
#if CN == 3
    const float8 eg = o.g - c.g, er = o.r - c.r;
    d += eg * eg;
    d += er * er;
#endif
    return exp(fma(-sqrt(d), (float8)(invGs), (float8)(-prox)));
}

// Pixels x .. x+7: their K horizontal and K vertical weights, normalised by their in-image
// sums; the unnormalised weights wait in private arrays (one exp per weight). prox[k] = |k-r|/gp.
__kernel void aw_weights(__global const uchar* guide, int guide_step, int guide_offset,
                         __global uchar* wh, int wh_step, int wh_offset,
                         __global uchar* wv, int wv_step, int wv_offset, int rows, int cols,
                         __global const float* prox, float invGs)
{
    const int x = 8 * get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
#define GROW(yy) ((__global const PIX*)(guide + guide_offset + (yy) * guide_step))
    const Pix8 c = load8(GROW(y), cols, x);
    const float8 xs = (float8)(0.f, 1.f, 2.f, 3.f, 4.f, 5.f, 6.f, 7.f) + (float)x;
    float8 w[K], v[K];
    float8 sumH = (float8)(0.f), sumV = (float8)(0.f);
    for (int k = 0; k < K; k++)
    {
        const int t = k - R;
        // horizontal taps at x+j+t outside [0, cols) have weight 0
        const float8 pos = xs + (float)t;
        w[k] = select(weight8(c, load8(GROW(y), cols, x + t), invGs, prox[k]), (float8)(0.f),
                      (pos < 0.f) | (pos > (float)(cols - 1)));
        v[k] = y + t >= 0 && y + t < rows ? weight8(c, load8(GROW(y + t), cols, x), invGs, prox[k]) : (float8)(0.f);
        // The CPU path's 16-bit fixed point (AwWeights): round(65535 w) / 65535.
        w[k] = rint(w[k] * 65535.f) * (1.f / 65535.f);
        v[k] = rint(v[k] * 65535.f) * (1.f / 65535.f);
        sumH += w[k];
        sumV += v[k];
    }
#undef GROW
    // The centre tap has weight 1, so the sums are >= 1.
    const float8 nH = 1.f / sumH, nV = 1.f / sumV;
    for (int k = 0; k < K; k++)
    {
        __global float* oh = (__global float*)(wh + wh_offset + (y * K + k) * wh_step) + x;
        __global float* ov = (__global float*)(wv + wv_offset + (y * K + k) * wv_step) + x;
        const float8 a = w[k] * nH, b = v[k] * nV;
        if (x + 8 <= cols)
        {
            vstore8(a, 0, oh);
            vstore8(b, 0, ov);
        }
        else
        {
            const float ta[8] = { a.s0, a.s1, a.s2, a.s3, a.s4, a.s5, a.s6, a.s7 };
            const float tb[8] = { b.s0, b.s1, b.s2, b.s3, b.s4, b.s5, b.s6, b.s7 };
            for (int j = 0; x + j < cols; j++)
            {
                oh[j] = ta[j];
                ov[j] = tb[j];
            }
        }
    }
}
#endif

#ifdef T
#define WROW(base, step, off, y, k) ((__global const float*)((base) + (off) + ((y) * K + (k)) * (step)))

__kernel void aw_horizontal(__global const uchar* src, int src_step, int src_offset,
                            __global const uchar* wh, int wh_step, int wh_offset,
                            __global uchar* dst, int dst_step, int dst_offset, int rows, int cols)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const T* c = ROW(src, src_step, src_offset, y);
    T s = (T)(0.f);
    if (x >= R && x + R < cols)
    {
        #pragma unroll
        for (int k = 0; k < K; k++)
            s = fma((T)(WROW(wh, wh_step, wh_offset, y, k)[x]), c[x + k - R], s);
    }
    else
    {
        const int ka = max(0, R - x), kb = min(K, cols - x + R);
        for (int k = ka; k < kb; k++)
            s = fma((T)(WROW(wh, wh_step, wh_offset, y, k)[x]), c[x + k - R], s);
    }
    ROW(dst, dst_step, dst_offset, y)[x] = s;
}

__kernel void aw_vertical(__global const uchar* src, int src_step, int src_offset,
                          __global const uchar* wv, int wv_step, int wv_offset,
                          __global uchar* dst, int dst_step, int dst_offset, int rows, int cols LAST_PASS_ARGS)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const int ka = max(0, R - y), kb = min(K, rows - y + R);
    T s = (T)(0.f);
    for (int k = ka; k < kb; k++)
        s = fma((T)(WROW(wv, wv_step, wv_offset, y, k)[x]), ROW(src, src_step, src_offset, y + k - R)[x], s);
    LAST_PASS_STORE(s, x, y);
}
#endif
