// Unified hole handling (paper 3.4.3), as hole_handling.cpp (see its header comment for the
// reading of the points the paper leaves open). A run is a maximal horizontal sequence of
// non-confident pixels (hole mask != 0 or invalid disparity); runs depend on their
// neighbours along the row, so one work-item owns one row, scans it once and fills only the
// run pixels (the work is proportional to the holes). Two kernels: hole_scan (largest
// confident disparity per row, validity) and hole_fill (border width from the rows' maxima,
// then the fill).
//
// Build options: -D CN=1|3, -D T=uchar|float (image depth), -D T_UCHAR when T is uchar,
// -D USE_DOUBLE (band widths in double like the CPU path, when the device has fp64).

#define INVALID_DISPARITY (-1.f)
#define CONFIDENT(H, D, x) ((H)[x] == 0 && (D)[x] >= 0.f)

// rowMax[y]: largest confident disparity of row y (-1 if none); rowBad[y]: first x whose
// disparity is not finite, >= 0 and below the width, or INVALID_DISPARITY (-1 if none).
__kernel void hole_scan(__global const uchar* hole, int hole_step, int hole_offset,
                        __global const uchar* disp, int disp_step, int disp_offset,
                        __global float* rowMax, __global int* rowBad, int rows, int cols)
{
    const int y = get_global_id(0);
    if (y >= rows)
        return;
    __global const uchar* H = hole + hole_offset + y * hole_step;
    __global const float* D = (__global const float*)(disp + disp_offset + y * disp_step);
    const float Wf = (float)cols;
    float m = -1.f;
    int bad = -1;
    for (int x = 0; x < cols; x++)
    {
        const float d = D[x];
        if (!(d < Wf) || (!(d >= 0.f) && d != INVALID_DISPARITY))
        {
            bad = x;
            break;
        }
        if (H[x] == 0 && d >= 0.f)
            m = MAXV(m, d);
    }
    rowMax[y] = m;
    rowBad[y] = bad;
}

inline void sampleLinear(__global const T* row, int cols, float p, float* out)
{
    const float fl = floor(p), f = p - fl;
    const int i = (int)fl;
    const int a = clamp(i, 0, cols - 1), b = clamp(i + 1, 0, cols - 1);
    for (int c = 0; c < CN; c++)
    {
        const float va = (float)row[a * CN + c], vb = (float)row[b * CN + c];
        out[c] = va + f * (vb - va);
    }
}

// 3,2,1-weighted disparity and colour of the confident pixels first, first+step, first+2step.
inline void sideStats(__global const uchar* H, __global const float* D, __global const T* V, int cols, int first,
                      int step, float* d, float* colour)
{
    const float w[3] = { 3.f, 2.f, 1.f };
    float sw = 0.f, sd = 0.f, sc[3] = { 0.f, 0.f, 0.f };
    for (int k = 0; k < 3; k++)
    {
        const int x = first + k * step;
        if (x < 0 || x >= cols || !CONFIDENT(H, D, x))
            continue;
        sw += w[k];
        sd += w[k] * D[x];
        for (int c = 0; c < CN; c++)
            sc[c] += w[k] * (float)V[x * CN + c];
    }
    *d = sd / sw;
    for (int c = 0; c < CN; c++)
        colour[c] = sc[c] / sw;
}

inline T toT(float v)
{
#ifdef T_UCHAR
    return TO_UCHAR(v); // = saturate_cast<uchar>(float)
#else
    return v;
#endif
}

//! The largest confident disparity of the view, from hole_scan's row maxima (-1 if none).
inline float largestConfident(__global const float* rowMax, int rows)
{
    float maxD = -1.f;
    for (int i = 0; i < rows; i++)
        maxD = MAXV(maxD, rowMax[i]);
    return maxD;
}

// disp0: the disparities before the fill (confidence is decided on them); dispOut may be the
// same buffer as the caller's map (only run pixels are written). bwOut[0] = Bw used.
__kernel void hole_fill(__global const uchar* left, int left_step, int left_offset,
                        __global const uchar* right, int right_step, int right_offset,
                        __global uchar* view, int view_step, int view_offset,
                        __global const uchar* hole, int hole_step, int hole_offset,
                        __global const uchar* disp0, int disp0_step, int disp0_offset,
                        __global uchar* dispOut, int dispOut_step, int dispOut_offset,
                        __global const float* rowMax, __global int* bwOut, int rows, int cols,
                        REAL s, float gap, int borderWidth)
{
    const int y = get_global_id(0);
    if (y >= rows)
        return;
    const float maxD = largestConfident(rowMax, rows);
    const int bw = borderWidth >= 0 ? borderWidth : (maxD > 0.f ? (int)ceil(maxD) : 0);
    const REAL eps = (REAL)1e-9;
    const int leftBand = min(cols, (int)ceil(((REAL)1 - s) * bw - eps));
    const int rightBand = min(cols - leftBand, (int)ceil(s * bw - eps));
    const int rightBandStart = cols - rightBand;
    if (y == 0)
        bwOut[0] = bw;

    __global const uchar* H = hole + hole_offset + y * hole_step;
    __global const float* D = (__global const float*)(disp0 + disp0_offset + y * disp0_step);
    __global float* Do = (__global float*)(dispOut + dispOut_offset + y * dispOut_step);
    __global T* V = (__global T*)(view + view_offset + y * view_step);
    __global const T* I0 = (__global const T*)(left + left_offset + y * left_step);
    __global const T* I1 = (__global const T*)(right + right_offset + y * right_step);
    const float sf = (float)s, s1 = 1.f - sf;
    const float g[CN] = CHANNEL_WEIGHTS;
    // At s = 0 (s = 1) the view is the left (right) camera, which sees all of it: every
    // lookup goes to that image (HoleHandler's srcBegin / srcEnd).
    const int srcBegin = s == (REAL)1 ? 1 : 0, srcEnd = s == (REAL)0 ? 1 : 2;
    float col[3];
    int x = 0;
    while (x < cols)
    {
        while (x < cols && CONFIDENT(H, D, x))
            x++;
        if (x >= cols)
            break;
        const int a = x;
        while (x < cols && !CONFIDENT(H, D, x))
            x++;
        const int b = x;
        const bool hasL = a > 0, hasR = b < cols;
        float dL = 0.f, dR = 0.f, nL = 0.f, nR = 0.f, cL[3] = { 0.f, 0.f, 0.f }, cR[3] = { 0.f, 0.f, 0.f };
        if (hasL)
        {
            nL = D[a - 1];
            sideStats(H, D, V, cols, a - 1, -1, &dL, cL);
        }
        if (hasR)
        {
            nR = D[b];
            sideStats(H, D, V, cols, b, 1, &dR, cR);
        }
        // Centre decision for the whole run: 0 occlusion, 1 colour match, 2 one-sided.
        int mode;
        float centreD = 0.f;
        bool centreLeft = true;
        if (hasL && hasR)
        {
            if (fabs(dL - dR) > gap)
            {
                mode = 0;
                centreLeft = dL < dR;
                centreD = MINV(dL, dR);
            }
            else
                mode = 1;
        }
        else
        {
            mode = 2;
            centreD = hasL ? dL : (hasR ? dR : 0.f);
            centreLeft = !hasL && (hasR || sf <= 0.5f);
        }
        const float padLeftBand = hasR ? nR : (hasL ? nL : 0.f);
        const float padRightBand = hasL ? nL : (hasR ? nR : 0.f);
        const float len = (float)(b - a + 1);
        for (int xx = a; xx < b; xx++)
        {
            float d;
            bool fromLeft;
            const float xf = (float)xx;
            if (xx < leftBand)
            {
                d = padLeftBand;
                fromLeft = true;
            }
            else if (xx >= rightBandStart)
            {
                d = padRightBand;
                fromLeft = false;
            }
            else if (mode != 1)
            {
                d = centreD;
                fromLeft = centreLeft;
            }
            else
            {
                const float wl = (float)(b - xx) / len, wr = (float)(xx - a + 1) / len;
                float ref[3];
                for (int c = 0; c < CN; c++)
                    ref[c] = wl * cL[c] + wr * cR[c];
                float best = FLT_MAX;
                d = dL;
                fromLeft = true;
                for (int k = 0; k < 2; k++)
                    for (int src = srcBegin; src < srcEnd; src++)
                    {
                        const float dk = k == 0 ? dL : dR;
                        if (src == 0)
                            sampleLinear(I0, cols, xf + sf * dk, col);
                        else
                            sampleLinear(I1, cols, xf - s1 * dk, col);
                        float dist = 0.f;
                        for (int c = 0; c < CN; c++)
                            dist += g[c] * fabs(col[c] - ref[c]);
                        if (dist < best)
                        {
                            best = dist;
                            d = dk;
                            fromLeft = src == 0;
                        }
                    }
            }
            if (srcEnd - srcBegin == 1)
                fromLeft = srcBegin == 0;
            if (fromLeft)
                sampleLinear(I0, cols, xf + sf * d, col);
            else
                sampleLinear(I1, cols, xf - s1 * d, col);
            for (int c = 0; c < CN; c++)
                V[xx * CN + c] = toT(col[c]);
            Do[xx] = d;
        }
    }
}

// HoleHandler::FILL_FROM_VIEW_BACKGROUND, after hole_fill (hole_handling.cpp, fillFromViewRow:
// the same order of operations). One work-item per row; each non-confident pixel without a
// disparity (decided on disp0, the disparities before the fill) looks along the 8 directions for the nearest
// confident pixel within R = max(16, ceil(dmax)); the hits within `gap` of the smallest hit
// disparity give the colour and disparity, weighted 1 / distance. Only confident pixels are
// read and only non-confident ones written, so the rows run in parallel in place.
__kernel void hole_fill_view(__global uchar* view, int view_step, int view_offset,
                             __global const uchar* hole, int hole_step, int hole_offset,
                             __global const uchar* disp0, int disp0_step, int disp0_offset,
                             __global uchar* dispOut, int dispOut_step, int dispOut_offset,
                             __global const float* rowMax, int rows, int cols, float gap)
{
    const int y = get_global_id(0);
    if (y >= rows)
        return;
    const float maxD = largestConfident(rowMax, rows);
    const int R = min(maxD > 16.f ? (int)ceil(maxD) : 16, max(cols, rows));
    const int dx[8] = { 1, -1, 0, 0, 1, 1, -1, -1 }, dy[8] = { 0, 0, 1, -1, 1, -1, 1, -1 };
    __global const uchar* Hy = hole + hole_offset + y * hole_step;
    __global const float* Dy = (__global const float*)(disp0 + disp0_offset + y * disp0_step);
    __global float* Do = (__global float*)(dispOut + dispOut_offset + y * dispOut_step);
    __global T* V = (__global T*)(view + view_offset + y * view_step);
    for (int x = 0; x < cols; x++)
    {
        if (CONFIDENT(Hy, Dy, x) || Dy[x] >= 0.f)
            continue; // confident, or a hole with a disparity (hole_fill's value stays)
        float hd[8], hw[8];
        int hx[8], hy[8];
        int n = 0;
        float dmin = FLT_MAX;
        for (int k = 0; k < 8; k++)
        {
            int X = x, Y = y;
            for (int t = 1; t <= R; t++)
            {
                X += dx[k];
                Y += dy[k];
                if ((uint)X >= (uint)cols || (uint)Y >= (uint)rows)
                    break;
                __global const uchar* HY = hole + hole_offset + Y * hole_step;
                __global const float* DY = (__global const float*)(disp0 + disp0_offset + Y * disp0_step);
                if (CONFIDENT(HY, DY, X))
                {
                    hd[n] = DY[X];
                    hw[n] = 1.f / (k < 4 ? (float)t : (float)t * 1.41421356f);
                    hx[n] = X;
                    hy[n] = Y;
                    dmin = MINV(dmin, hd[n]);
                    n++;
                    break;
                }
            }
        }
        if (n == 0)
            continue; // hole_fill's value stays
        float acc[3] = { 0.f, 0.f, 0.f }, wsum = 0.f, dsum = 0.f;
        for (int i = 0; i < n; i++)
            if (hd[i] <= dmin + gap)
            {
                __global const T* c = (__global const T*)(view + view_offset + hy[i] * view_step) + hx[i] * CN;
                for (int ch = 0; ch < CN; ch++)
                    acc[ch] += hw[i] * (float)c[ch];
                wsum += hw[i];
                dsum += hw[i] * hd[i];
            }
        for (int ch = 0; ch < CN; ch++)
            V[x * CN + ch] = toT(acc[ch] / wsum);
        Do[x] = dsum / wsum;
    }
}

// HoleHandler::setBoundarySmoothing, after the fill (hole_handling.simd.hpp,
// smoothBoundaryRows: the same arithmetic). One work-item per pixel: a pixel with a depth step
// (adjacent pixels of the filled disparity differing by more than `gap`, recorded at the
// upper / left pixel of the pair) in rows y-2..y+1, columns x-2..x+1 of the image gets the
// 3x3 binomial average of `src`, the filled view before this pass (replicated border).
__kernel void hole_smooth_boundaries(__global const uchar* src, int src_step, int src_offset,
                                     __global const uchar* disp, int disp_step, int disp_offset,
                                     __global uchar* view, int view_step, int view_offset,
                                     int rows, int cols, float gap)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    float m = 0.f;
    for (int v = max(y - 2, 0); v <= min(y + 1, rows - 1); v++)
    {
        __global const float* D = (__global const float*)(disp + disp_offset + v * disp_step);
        __global const float* D1 = (__global const float*)(disp + disp_offset + (v + 1) * disp_step);
        for (int u = max(x - 2, 0); u <= min(x + 1, cols - 1); u++)
        {
            if (u + 1 < cols)
                m = MAXV(m, fabs(D[u + 1] - D[u]));
            if (v + 1 < rows)
                m = MAXV(m, fabs(D1[u] - D[u]));
        }
    }
    if (!(m > gap))
        return;
    const int xl = max(x - 1, 0) * CN, xc = x * CN, xr = min(x + 1, cols - 1) * CN;
    __global const T* r0 = (__global const T*)(src + src_offset + max(y - 1, 0) * src_step);
    __global const T* r1 = (__global const T*)(src + src_offset + y * src_step);
    __global const T* r2 = (__global const T*)(src + src_offset + min(y + 1, rows - 1) * src_step);
    __global T* out = (__global T*)(view + view_offset + y * view_step) + xc;
    for (int c = 0; c < CN; c++)
    {
#ifdef T_UCHAR
        const int l = (int)r0[xl + c] + 2 * (int)r1[xl + c] + (int)r2[xl + c];
        const int m = (int)r0[xc + c] + 2 * (int)r1[xc + c] + (int)r2[xc + c];
        const int r = (int)r0[xr + c] + 2 * (int)r1[xr + c] + (int)r2[xr + c];
        out[c] = (uchar)((l + 2 * m + r + 8) >> 4);
#else
        // vertical sums first, then the horizontal one, as the CPU path adds them
        const float l = (r0[xl + c] + 2.f * r1[xl + c]) + r2[xl + c];
        const float m = (r0[xc + c] + 2.f * r1[xc + c]) + r2[xc + c];
        const float r = (r0[xr + c] + 2.f * r1[xr + c]) + r2[xr + c];
        out[c] = ((l + 2.f * m) + r) * 0.0625f;
#endif
    }
}
