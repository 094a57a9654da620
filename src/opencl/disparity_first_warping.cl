// Disparity-first forward warping from both cameras, as disparity_first_warping.cpp: the
// left-right check (dfw_cross_check), the projection of D0 (and D1) to the view with crack
// closing (dfw_project: a row per work-item, the CPU's sequential row code), then the texture
// fetched backwards from both cameras (dfw_texture: a pixel per work-item).
//
// Build options: -D CN=1|3 (images as to_pixels() pixels: float or float4 B,G,R,0),
// -D DST_T=uchar|float (view depth, -D DST_UCHAR for uchar), -D CUBIC (cubic sampling).

#define DROW(base, step, off, y) ((__global float*)((base) + (off) + (y) * (step)))
#define INVALID (-1.f)
#define FLAGGED (-2.f) // a pixel the left-right check rejected, before the fill
#define EDGE_RADIUS 2

// ---- left-right check -------------------------------------------------------------------

#if CN == 3
#define PS 4
#else
#define PS 1
#endif

// Sum over the channels of |I(i) - I(j)| of a row of pixels (PS floats apart): FillColours of the
// CPU path, the same additions in the same order.
inline float colour_distance(__global const float* px, int i, int j)
{
    float s = 0.f;
    for (int c = 0; c < CN; c++)
        s += fabs(px[i * PS + c] - px[j * PS + c]);
    return s;
}

// Runs of FLAGGED pixels take the smaller (background) of the valid disparities on their two
// ends. With edge_jump > 0 and a pixel row px, a run whose end on the side where its camera has no
// half-occlusions (the left end for the left camera, right_camera 0; the right end for the right
// camera) is nearer than the other by more than edge_jump starts with the nearer surface's
// silhouette: from that end inwards, the nearer disparity while the colour is at least as close
// to the nearer end's pixel as to the farther end's (fillBackground() of the CPU path).
inline void fill_background(__global float* d, int W, int right_camera, float edge_jump, __global const float* px)
{
    int x = 0;
    while (x < W)
    {
        if (d[x] != FLAGGED)
        {
            x++;
            continue;
        }
        const int a = x;
        while (x < W && d[x] == FLAGGED)
            x++;
        const float l = a > 0 ? d[a - 1] : -1.f, r = x < W ? d[x] : -1.f;
        const float v = l >= 0.f && r >= 0.f ? min(l, r) : max(l, r);
        int k0 = a, k1 = x;
        if (px && edge_jump > 0.f && l >= 0.f && r >= 0.f && (right_camera ? r - l : l - r) > edge_jump)
        {
            // from the nearer end inwards (the far end is the run's other neighbour)
            const int step = right_camera ? -1 : 1, near = right_camera ? x : a - 1, far = right_camera ? a - 1 : x;
            int k = near + step;
            for (; k != far && colour_distance(px, k, near) <= colour_distance(px, k, far); k += step)
                d[k] = max(l, r);
            if (right_camera)
                k1 = k + 1;
            else
                k0 = k;
        }
        for (int k = k0; k < k1; k++)
            d[k] = v >= 0.f ? v : INVALID;
    }
}

// One row per work-item: f = D with each run of invalid pixels filled from the background
// neighbour, a run on the occluding side of a depth edge from its silhouette first
// (fillInvalidDisparities() of the CPU path); pix: the camera's pixels (to_pixels()).
__kernel void dfw_fill_invalid(__global const uchar* d, int d_step, int d_offset, __global uchar* f, int f_step,
                               int f_offset, __global const uchar* pix, int pix_step, int pix_offset, int rows,
                               int cols, int right_camera, float edge_jump)
{
    const int y = get_global_id(0), W = cols;
    if (y >= rows)
        return;
    __global const float* a = DROW(d, d_step, d_offset, y);
    __global float* o = DROW(f, f_step, f_offset, y);
    for (int x = 0; x < W; x++)
        o[x] = a[x] < 0.f ? FLAGGED : a[x];
    fill_background(o, W, right_camera, edge_jump, DROW(pix, pix_step, pix_offset, y));
}

// The linear sample at p of a row of pixels (PS floats apart), channel c, border replicated: the
// CPU's sampleLinear(); sample() below without CUBIC.
inline float sample_linear(__global const float* row, int W, float p, int c)
{
    const float fl = floor(p), t = p - fl;
    const int i = (int)fl, Wm1 = W - 1;
    const float l = row[clamp(i, 0, Wm1) * PS + c], h = row[clamp(i + 1, 0, Wm1) * PS + c];
    return l + t * (h - l);
}

// One right pixel per work-item, in place (dropInconsistentRight() of the CPU path): without D1,
// the right camera's map d (D0 projected to s = 1) loses the pixels whose colour differs from the
// left sample at x + d (linear) by more than l (luma-weighted |I0 - I1|): there the right camera
// sees a surface that the left one does not.
__kernel void dfw_right_consistency(__global uchar* d, int d_step, int d_offset,
                                    __global const uchar* left, int left_step, int left_offset,
                                    __global const uchar* right, int right_step, int right_offset,
                                    int rows, int cols, float l)
{
    const int x = get_global_id(0), y = get_global_id(1), W = cols;
    if (x >= cols || y >= rows)
        return;
    __global float* D = DROW(d, d_step, d_offset, y);
    const float dx = D[x];
    if (!(dx >= 0.f))
        return;
    __global const float* L = DROW(left, left_step, left_offset, y);
    __global const float* R = DROW(right, right_step, right_offset, y);
    const float g[CN] = CHANNEL_WEIGHTS;
    float diff = 0.f;
    for (int c = 0; c < CN; c++)
        diff += g[c] * fabs(sample_linear(L, W, (float)x + dx, c) - R[x * PS + c]);
    if (diff > l)
        D[x] = INVALID;
}

// One row per work-item: c0, c1 = D0, D1 with the inconsistent pixels flagged, then filled
// (the silhouette rule with the cameras' pixels pix0, pix1).
__kernel void dfw_cross_check(__global const uchar* d0, int d0_step, int d0_offset,
                              __global const uchar* d1, int d1_step, int d1_offset,
                              __global uchar* c0, int c0_step, int c0_offset,
                              __global uchar* c1, int c1_step, int c1_offset,
                              __global const uchar* pix0, int pix0_step, int pix0_offset,
                              __global const uchar* pix1, int pix1_step, int pix1_offset, int rows, int cols, float gap)
{
    const int y = get_global_id(0), W = cols;
    if (y >= rows)
        return;
    __global const float* a0 = DROW(d0, d0_step, d0_offset, y);
    __global const float* a1 = DROW(d1, d1_step, d1_offset, y);
    __global float* o0 = DROW(c0, c0_step, c0_offset, y);
    __global float* o1 = DROW(c1, c1_step, c1_offset, y);
    for (int x = 0; x < W; x++)
    {
        const float a = a0[x], b = a1[x];
        const int x1 = (int)floor((float)x - a + 0.5f), x0 = (int)floor((float)x + b + 0.5f);
        const bool bad0 = a >= 0.f && !((uint)x1 < (uint)W && fabs(a1[x1] - a) <= gap);
        const bool bad1 = b >= 0.f && !((uint)x0 < (uint)W && fabs(a0[x0] - b) <= gap);
        o0[x] = bad0 ? FLAGGED : a;
        o1[x] = bad1 ? FLAGGED : b;
    }
    fill_background(o0, W, 0, gap, DROW(pix0, pix0_step, pix0_offset, y));
    fill_background(o1, W, 1, gap, DROW(pix1, pix1_step, pix1_offset, y));
}

// ---- mixed pixels -----------------------------------------------------------------------------

// One pixel per work-item: m = D without its mixed pixels (dropMixedPixels() of the CPU path): a
// valid pixel with a pixel nearer by more than `jump` within EDGE_RADIUS on its row becomes
// invalid (the largest disparity there decides; invalid pixels are never nearer).
__kernel void dfw_mixed_pixels(__global const uchar* d, int d_step, int d_offset, __global uchar* m, int m_step,
                               int m_offset, int rows, int cols, float jump)
{
    const int x = get_global_id(0), y = get_global_id(1), W = cols;
    if (x >= cols || y >= rows)
        return;
    __global const float* D = DROW(d, d_step, d_offset, y);
    const float v = D[x];
    float near = v;
    for (int k = max(x - EDGE_RADIUS, 0); k <= min(x + EDGE_RADIUS, W - 1); k++)
        near = max(near, D[k]);
    DROW(m, m_step, m_offset, y)[x] = v >= 0.f && near - v > jump ? INVALID : v;
}

// ---- projection and crack closing -----------------------------------------------------------

inline void zwrite(__global float* z, int W, int xi, float d)
{
    if ((uint)xi < (uint)W && d > z[xi])
        z[xi] = d;
}

// projectRow() of the CPU path: pixel x lands at x + kd * d; neighbours of one surface span
// the segment between them with the interpolated disparity, other sides extend half a pixel.
inline void project_row(__global const float* D, int W, float kd, float gap, __global float* z)
{
    bool segLeft = false;
    for (int x = 0; x < W; x++)
    {
        const float d = D[x];
        if (!(d >= 0.f))
        {
            segLeft = false;
            continue;
        }
        const float p = (float)x + kd * d;
        const int fp = (int)floor(p);
        bool segRight = false;
        float q = 0.f, dn = 0.f;
        if (x + 1 < W)
        {
            dn = D[x + 1];
            q = (float)(x + 1) + kd * dn;
            segRight = dn >= 0.f && fabs(dn - d) <= gap && q > p;
        }
        if (!segLeft)
            for (int xi = (int)floor(p - 0.5f) + 1; xi <= fp; xi++)
                zwrite(z, W, xi, d);
        if (segRight)
        {
            const float inv = 1.f / (q - p);
            const int fq = (int)floor(q);
            for (int xi = fp + 1; xi <= fq; xi++)
                zwrite(z, W, xi, d + (dn - d) * (((float)xi - p) * inv));
        }
        else
        {
            const int e = (int)floor(p + 0.5f);
            for (int xi = fp + 1; xi <= e; xi++)
                zwrite(z, W, xi, d);
        }
        segLeft = segRight;
    }
}

// closeCracks() of the CPU path: runs of one or two pixels behind both neighbours of one
// surface take their interpolated disparity.
inline void close_cracks(__global float* z, int W, float gap)
{
    for (int a = 1; a < W - 1; a++)
    {
        const float zl = z[a - 1];
        if (!(zl >= 0.f) || z[a] >= zl - gap)
            continue;
        for (int len = 1; len <= 2; len++)
        {
            const int b = a + len;
            if (b >= W)
                break;
            const float zr = z[b];
            if (!(zr >= 0.f) || fabs(zl - zr) > gap)
                continue;
            const float behind = min(zl, zr) - gap;
            bool open = true;
            for (int x = a; x < b && open; x++)
                open = z[x] < behind;
            if (!open)
                continue;
            for (int x = a; x < b; x++)
                z[x] = zl + (zr - zl) * (float)(x - a + 1) / (float)(len + 1);
            break;
        }
    }
}

// One row per work-item: z = D0 projected with kd0 (and D1 with kd1 when haveD1), cracks closed.
__kernel void dfw_project(__global const uchar* d0, int d0_step, int d0_offset,
                          __global const uchar* d1, int d1_step, int d1_offset,
                          __global uchar* zz, int z_step, int z_offset, int rows, int cols,
                          float kd0, float kd1, int haveD1, float gap)
{
    const int y = get_global_id(0), W = cols;
    if (y >= rows)
        return;
    __global float* z = DROW(zz, z_step, z_offset, y);
    for (int x = 0; x < W; x++)
        z[x] = INVALID;
    project_row(DROW(d0, d0_step, d0_offset, y), W, kd0, gap, z);
    if (haveD1)
        project_row(DROW(d1, d1_step, d1_offset, y), W, kd1, gap, z);
    close_cracks(z, W, gap);
}

// ---- texture --------------------------------------------------------------------------------

// sees() of the CPU path: 0 not seen, 1 seen next to an occluding edge, 2 seen clearly.
inline int sees(__global const float* D, int W, float p, float d, float gap)
{
    const int i = (int)floor(p);
    const int i0 = clamp(i, 0, W - 1), i1 = clamp(i + 1, 0, W - 1);
    if (!(fabs(D[i0] - d) <= gap || fabs(D[i1] - d) <= gap))
        return 0;
    const int a = max(i - EDGE_RADIUS + 1, 0), b = min(i + EDGE_RADIUS, W - 1);
    const float limit = d + gap;
    for (int k = a; k <= b; k++)
        if (D[k] > limit)
            return 1;
    return 2;
}

// The sample at p of a row of pixels (PS floats apart), channel c: linear, or cubic
// convolution (Keys, a = -0.75 as cv::INTER_CUBIC) with a replicated border.
inline float sample(__global const float* row, int W, float p, int c)
{
#ifdef CUBIC
    const float fl = floor(p), t = p - fl;
    const int i = (int)fl, Wm1 = W - 1;
    // the CPU's sampleCubic() operation by operation: the outer taps' polynomial at t + 1, the
    // inner ones' at t and 1 - t (two lanes), the last weight from the sum
    const float A = -0.75f, t1 = t + 1.f;
    const float w0 = ((A * t1 - 5.f * A) * t1 + 8.f * A) * t1 - 4.f * A;
    const float2 in = (float2)(t, 1.f - t);
    const float2 w12 = ((A + 2.f) * in - (A + 3.f)) * in * in + 1.f;
    const float w3 = 1.f - w0 - w12.x - w12.y;
    return w0 * row[clamp(i - 1, 0, Wm1) * PS + c] + w12.x * row[clamp(i, 0, Wm1) * PS + c] +
           w12.y * row[clamp(i + 1, 0, Wm1) * PS + c] + w3 * row[clamp(i + 2, 0, Wm1) * PS + c];
#else
    return sample_linear(row, W, p, c);
#endif
}

// One view pixel per work-item (textureRow() of the CPU path): the left sample at x + s*d and
// the right one at x - (1-s)*d through d = z(x); a blend where both cameras see the point and
// agree (g . |v0 - v1| <= l), one camera otherwise, a hole (0, 255, z invalid) where neither does.
__kernel void dfw_texture(__global const uchar* left, int left_step, int left_offset,
                          __global const uchar* right, int right_step, int right_offset,
                          __global const uchar* d0, int d0_step, int d0_offset,
                          __global const uchar* d1, int d1_step, int d1_offset,
                          __global uchar* zz, int z_step, int z_offset,
                          __global uchar* view, int view_step, int view_offset,
                          __global uchar* hole, int hole_step, int hole_offset,
                          int rows, int cols, float s, float l, float gap, int photometricHoles)
{
    const int x = get_global_id(0), y = get_global_id(1), W = cols;
    if (x >= cols || y >= rows)
        return;
    __global float* z = DROW(zz, z_step, z_offset, y);
    __global const float* D0 = DROW(d0, d0_step, d0_offset, y);
    __global const float* D1 = DROW(d1, d1_step, d1_offset, y);
    const float d = z[x], s1 = 1.f - s;
    int visL = 0, visR = 0;
    float p0 = 0.f, p1 = 0.f;
    if (d >= 0.f)
    {
        p0 = (float)x + s * d;
        p1 = (float)x - s1 * d;
        visL = p0 <= (float)(W - 1) ? sees(D0, W, p0, d, gap) : 0;
        visR = p1 >= 0.f ? sees(D1, W, p1, d, gap) : 0;
        if (visL == 2 && visR == 1)
            visR = 0;
        else if (visR == 2 && visL == 1)
            visL = 0;
    }
    const bool inL = visL > 0, inR = visR > 0;
    __global DST_T* out = (__global DST_T*)(view + view_offset + y * view_step) + x * CN;
    if (!inL && !inR)
    {
        for (int c = 0; c < CN; c++)
            out[c] = (DST_T)0;
        hole[hole_offset + y * hole_step + x] = 255;
        z[x] = INVALID;
        return;
    }
    hole[hole_offset + y * hole_step + x] = 0;
    __global const float* L = (__global const float*)(left + left_offset + y * left_step);
    __global const float* R = (__global const float*)(right + right_offset + y * right_step);
    const float g[CN] = CHANNEL_WEIGHTS;
    float v0[CN], v1[CN];
    float diff = 0.f;
    // photometric holes: both samples inside the images (whatever the visibility) and further
    // apart than l
    const bool test = photometricHoles && p0 <= (float)(W - 1) && p1 >= 0.f;
    for (int c = 0; c < CN; c++)
    {
        v0[c] = inL || test ? sample(L, W, p0, c) : 0.f;
        v1[c] = inR || test ? sample(R, W, p1, c) : 0.f;
        diff += g[c] * fabs(v0[c] - v1[c]);
    }
    const bool blend = inL && inR && diff <= l;
    if (test && !(diff <= l))
    {
        // InverseWarper's hole detection: the disparity (kept in z) is doubtful
        for (int c = 0; c < CN; c++)
            out[c] = (DST_T)0;
        hole[hole_offset + y * hole_step + x] = 255;
        return;
    }
    const bool useLeft = inL && (s <= 0.5f || !inR);
    for (int c = 0; c < CN; c++)
    {
        const float o = blend ? s1 * v0[c] + s * v1[c] : (useLeft ? v0[c] : v1[c]);
#ifdef DST_UCHAR
        out[c] = TO_UCHAR(o);
#else
        out[c] = o;
#endif
    }
}
