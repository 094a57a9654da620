// Semi-global aggregation (SGM) on the device, as aggregation_semiglobal.cpp: the 8-bit cost
// volume from the module's packed TAD planes, one launch per path direction r adding
// L_r(p, d) = C(p, d) + min(L_r(p-r, d), L_r(p-r, d-1) + P1, L_r(p-r, d+1) + P1,
//                           min_k L_r(p-r, k) + P2(p)) - min_k L_r(p-r, k)
// into a 16-bit volume, then the winner-takes-all (ties to the smaller d) and the optional
// sub-pixel fit. Integer arithmetic throughout: given the same 8-bit costs the result is the
// CPU path's bit for bit (lanes d >= S are never read as costs; path costs there are KINF).
//
// Volumes: row y of a volume holds W pixels of SP lanes (SP = S rounded up to 16), lane d of
// pixel x at y * step + x * SP + d (bytes for the cost, ushort for the sum).
//
// Build options: -D SP=<padded range, a multiple of 16>.

#define KINF 65535

// Packed plane (float8 per pixel: disparities d0..d0+7) -> lanes d0..d0+nvalid-1 of the 8-bit
// cost volume, rounded as the CPU's (floor(c + 0.5), saturated to 255; costs are >= 0).
__kernel void sgm_store_cost(__global const uchar* plane, int plane_step, int plane_offset,
                             __global uchar* cost, int cost_step, int cost_offset, int rows, int cols,
                             int d0, int nvalid)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    const float8 c = vload8(x, (__global const float*)(plane + plane_offset + y * plane_step));
    float v[8];
    vstore8(c, 0, v);
    __global uchar* o = cost + cost_offset + y * cost_step + x * SP + d0;
    for (int j = 0; j < nvalid; j++)
        o[j] = (uchar)min(255, (int)(v[j] + 0.5f));
}

// The first pixel of path line `line` for direction (dx, dy): the pixels whose predecessor
// p - r lies outside the image, enumerated as the entry row (W of them, vertical and diagonal
// directions) then the rest of the entry column (horizontal: the H rows; diagonal: H - 1).
inline int2 line_start(int line, int dx, int dy, int W, int H)
{
    if (dy == 0)
        return (int2)(dx > 0 ? 0 : W - 1, line);
    if (line < W)
        return (int2)(line, dy > 0 ? 0 : H - 1);
    const int k = line - W + 1; // 1 .. H-1: the entry column without the corner
    return (int2)(dx > 0 ? 0 : W - 1, dy > 0 ? k : H - 1 - k);
}

#define NV (SP / 16) // 16-lane vectors per pixel

inline ushort hmin16(ushort16 v)
{
    const ushort8 a = min(v.lo, v.hi);
    const ushort4 b = min(a.lo, a.hi);
    const ushort2 c = min(b.lo, b.hi);
    return min(c.x, c.y);
}

// One work-item walks one line of direction (dx, dy), the disparities in 16-lane vectors as
// the CPU's pathStep() (saturating 16-bit adds: KINF + P1 stays KINF). `first` != 0: this
// direction's L is stored into the sum (the first launch), else added. lut[g]: P2 adapted to
// the guide's step g = |I(p) - I(p-r)| (0..255). `lanes`: the pad mask, KINF for d >= S.
__kernel void sgm_path(__global const uchar* cost, int cost_step, int cost_offset,
                       __global uchar* sum, int sum_step, int sum_offset,
                       __global const uchar* guide, int guide_step, int guide_offset, int rows, int cols,
                       __global const int* lut, __global const ushort* padMask, int lines, int dx, int dy, int P1,
                       int first)
{
    const int line = get_global_id(0), W = cols, H = rows;
    if (line >= lines)
        return;
    ushort16 L[NV]; // L_r(p-r, d), then L_r(p, d)
    int2 p = line_start(line, dx, dy, W, H);
    int minPrev = 0, prevGuide = 0;
    const ushort16 vP1 = (ushort16)((ushort)P1);
    for (int step = 0; p.x >= 0 && p.x < W && p.y >= 0 && p.y < H; step++, p.x += dx, p.y += dy)
    {
        __global const uchar* C = cost + cost_offset + p.y * cost_step + p.x * SP;
        __global ushort* A = (__global ushort*)(sum + sum_offset + p.y * sum_step) + p.x * SP;
        const int g = guide[guide_offset + p.y * guide_step + p.x];
        ushort16 vbest = (ushort16)((ushort)KINF);
        if (step == 0)
        {
            for (int v = 0; v < NV; v++)
            {
                const ushort16 l = convert_ushort16(vload16(v, C)) | vload16(v, padMask);
                L[v] = l;
                vbest = min(vbest, l);
                vstore16(first ? l : add_sat(vload16(v, A), l), v, A);
            }
        }
        else
        {
            const int P2p = lut[abs(g - prevGuide)];
            const ushort16 vMin = (ushort16)((ushort)minPrev), vMinP2 = (ushort16)((ushort)(minPrev + P2p));
            ushort below = (ushort)KINF; // old L at d - 1 of this vector's lane 0
            for (int v = 0; v < NV; v++)
            {
                const ushort16 a = L[v];
                const ushort above = v + 1 < NV ? L[v + 1].s0 : (ushort)KINF;
                const ushort16 b = add_sat((ushort16)(below, a.s0123, a.s4567, a.s89ab, a.scde), vP1);
                const ushort16 e = add_sat((ushort16)(a.s1234, a.s5678, a.s9abc, a.sdef, above), vP1);
                const ushort16 m = min(min(a, b), min(e, vMinP2)); // >= minPrev
                const ushort16 l = add_sat(convert_ushort16(vload16(v, C)), m - vMin) | vload16(v, padMask);
                below = a.sf;
                L[v] = l;
                vbest = min(vbest, l);
                vstore16(first ? l : add_sat(vload16(v, A), l), v, A);
            }
        }
        minPrev = hmin16(vbest);
        prevGuide = g;
    }
}

// Winner over d < S of the summed path costs (a strictly smaller sum wins: ties to the smaller
// d), with -D SUBPIXEL the parabola through the sums beside it (subpixelOffset() of the CPU
// path; a winner at either end of the range stays integer).
__kernel void sgm_wta(__global const uchar* sum, int sum_step, int sum_offset,
                      __global uchar* disp, int disp_step, int disp_offset, int rows, int cols, int S)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
    __global const ushort* A = (__global const ushort*)(sum + sum_offset + y * sum_step) + x * SP;
    int best = 0, bv = A[0];
    for (int d = 1; d < S; d++)
    {
        const int v = A[d];
        if (v < bv)
        {
            bv = v;
            best = d;
        }
    }
    float out = (float)best;
#ifdef SUBPIXEL
    if (best > 0 && best < S - 1)
    {
        const float l = (float)A[best - 1], b = (float)bv, a = (float)A[best + 1];
        const float denom = l - 2.f * b + a;
        out += denom > 0.f ? 0.5f * (l - a) / denom : 0.f;
    }
#endif
    ((__global float*)(disp + disp_offset + y * disp_step))[x] = out;
}
