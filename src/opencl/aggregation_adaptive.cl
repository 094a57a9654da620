// Adaptive support weights (AW, paper 3.3.5, Yoon and Kweon) in the separable form of Gong
// et al., as aggregation_adaptive.cpp: per-pixel weights
//   w(x,y,u) = exp(-||I0(x,y) - I0(x+u,y)||_2 / gs - |u|/gp), normalised by their in-image sum,
// computed once per guide image ([y*K + k][x] layout, K = 2r+1 taps), then per plane a
// horizontal pass and a vertical pass on its result. Out-of-image taps have weight 0 and are
// not read.
//
// Build options: -D R=radius; -D CN=1|3 and -D PIX=float|float4 (guide pixels, as produced
// by to_pixels in matching_cost.cl) for aw_weights; -D T=float|float4 for the passes.

#define K (2 * R + 1)

#ifdef PIX
inline float colourDistance2(PIX a, PIX b)
{
#if CN == 3
    const float4 e = b - a;
    float d = e.x * e.x;
    d += e.y * e.y;
    d += e.z * e.z;
    return d;
#else
    const float e = b - a;
    return e * e;
#endif
}

// One pixel: its K horizontal and K vertical weights, normalised. prox[k] = |k-r|/gp.
__kernel void aw_weights(__global const uchar* guide, int guide_step, int guide_offset,
                         __global uchar* wh, int wh_step, int wh_offset,
                         __global uchar* wv, int wv_step, int wv_offset, int rows, int cols,
                         __global const float* prox, float invGs)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const PIX* g = (__global const PIX*)(guide + guide_offset + y * guide_step);
    const PIX c = g[x];
    float sumH = 0.f, sumV = 0.f;
    for (int k = 0; k < K; k++)
    {
        const int t = k - R;
        float w = 0.f;
        if (x + t >= 0 && x + t < cols)
            w = exp(-sqrt(colourDistance2(c, g[x + t])) * invGs - prox[k]);
        ((__global float*)(wh + wh_offset + (y * K + k) * wh_step))[x] = w;
        sumH += w;
        float v = 0.f;
        if (y + t >= 0 && y + t < rows)
        {
            const PIX o = ((__global const PIX*)(guide + guide_offset + (y + t) * guide_step))[x];
            v = exp(-sqrt(colourDistance2(c, o)) * invGs - prox[k]);
        }
        ((__global float*)(wv + wv_offset + (y * K + k) * wv_step))[x] = v;
        sumV += v;
    }
    // The centre tap has weight 1, so the sums are >= 1.
    const float nH = 1.f / sumH, nV = 1.f / sumV;
    for (int k = 0; k < K; k++)
    {
        ((__global float*)(wh + wh_offset + (y * K + k) * wh_step))[x] *= nH;
        ((__global float*)(wv + wv_offset + (y * K + k) * wv_step))[x] *= nV;
    }
}
#endif

#ifdef T
#define ROW(base, step, off, y) ((__global T*)((base) + (off) + (y) * (step)))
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
                          __global uchar* dst, int dst_step, int dst_offset, int rows, int cols
#ifdef FUSE_WTA
    WTA_ARGS
#endif
)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const int ka = max(0, R - y), kb = min(K, rows - y + R);
    T s = (T)(0.f);
    for (int k = ka; k < kb; k++)
        s = fma((T)(WROW(wv, wv_step, wv_offset, y, k)[x]), ROW(src, src_step, src_offset, y + k - R)[x], s);
#ifdef FUSE_WTA
    WTA_STORE(s, x, y);
#else
    ROW(dst, dst_step, dst_offset, y)[x] = s;
#endif
}
#endif
