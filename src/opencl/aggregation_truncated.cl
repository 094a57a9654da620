// Truncated windows (TR, paper 3.3.4, Lu et al.): four quadrant windows UL, UR, BL, BR with
// separable Laplacian weights q^|u| q^|v|, each normalised by its weight sum inside the
// image, combined into A = min(min(UL,UR,BL,BR) + 255a, min(L,U,R,B) + 255b, F).
// Conventions and recursions as aggregation_truncated.cpp: one-sided sums are first-order
// recursive filters S(x) = c(x) + q S(x-1) - q^(r+1) c(x-r-1), O(1) per pixel; a work-item
// runs one chain along a row (horizontal pass) or a column (vertical pass), so the x-adjacent
// work-items of the vertical pass read adjacent memory.
//
// Build options: -D T=float|float8, -D R=window radius r.
// invGeo[n-1] = 1 / sum_{k<n} q^k for n = 1..r+1 in-image taps (host, in double).


// One row per work-item: HL(x) = sum_{u=0..r} q^u c(x-u) / WL(x), HR(x) likewise to the right.
__kernel void tr_horizontal(__global const uchar* src, int src_step, int src_offset,
                            __global uchar* hl, int hl_step, int hl_offset,
                            __global uchar* hr, int hr_step, int hr_offset, int rows, int cols,
                            __global const float* invGeo, float q, float nq)
{
    const int y = get_global_id(0);
    if (y >= rows)
        return;
    __global const T* c = ROW(src, src_step, src_offset, y);
    __global T* L = ROW(hl, hl_step, hl_offset, y);
    __global T* Rt = ROW(hr, hr_step, hr_offset, y);
    T sl = (T)(0.f), sr = (T)(0.f);
    const int xs = min(cols, R + 1);
    int x = 0;
    for (; x < xs; x++)
    {
        const int xr = cols - 1 - x;
        sl = q * sl + c[x];
        sr = q * sr + c[xr];
        L[x] = sl * invGeo[min(R, x)];
        Rt[xr] = sr * invGeo[min(R, cols - 1 - xr)];
    }
    for (; x < cols; x++)
    {
        const int xr = cols - 1 - x;
        sl = q * sl + (c[x] + nq * c[x - R - 1]);
        sr = q * sr + (c[xr] + nq * c[xr + R + 1]);
        L[x] = sl * invGeo[min(R, x)];
        Rt[xr] = sr * invGeo[min(R, cols - 1 - xr)];
    }
}

// One column per work-item: the upward sums of HL, HR give UL, UR (kept in ul/ur), then the
// downward sums give BL, BR and the nine-window combination.
__kernel void tr_vertical(__global const uchar* hl, int hl_step, int hl_offset,
                          __global const uchar* hr, int hr_step, int hr_offset,
                          __global uchar* ul, int ul_step, int ul_offset,
                          __global uchar* ur, int ur_step, int ur_offset,
                          __global uchar* dst, int dst_step, int dst_offset, int rows, int cols,
                          __global const float* invGeo, float q, float nq, float pa, float pb LAST_PASS_ARGS)
{
    const int x = get_global_id(0);
    if (x >= cols)
        return;
    T stL = (T)(0.f), stR = (T)(0.f);
    for (int y = 0; y < rows; y++)
    {
        const T hL = ROW(hl, hl_step, hl_offset, y)[x], hR = ROW(hr, hr_step, hr_offset, y)[x];
        if (y - R - 1 >= 0)
        {
            stL = q * stL + (hL + nq * ROW(hl, hl_step, hl_offset, y - R - 1)[x]);
            stR = q * stR + (hR + nq * ROW(hr, hr_step, hr_offset, y - R - 1)[x]);
        }
        else
        {
            stL = q * stL + hL;
            stR = q * stR + hR;
        }
        const float s = invGeo[min(R, y)];
        ROW(ul, ul_step, ul_offset, y)[x] = stL * s;
        ROW(ur, ur_step, ur_offset, y)[x] = stR * s;
    }
    T sdL = (T)(0.f), sdR = (T)(0.f);
    for (int y = rows - 1; y >= 0; y--)
    {
        const T hL = ROW(hl, hl_step, hl_offset, y)[x], hR = ROW(hr, hr_step, hr_offset, y)[x];
        if (y + R + 1 <= rows - 1)
        {
            sdL = q * sdL + (hL + nq * ROW(hl, hl_step, hl_offset, y + R + 1)[x]);
            sdR = q * sdR + (hR + nq * ROW(hr, hr_step, hr_offset, y + R + 1)[x]);
        }
        else
        {
            sdL = q * sdL + hL;
            sdR = q * sdR + hR;
        }
        const float s = invGeo[min(R, rows - 1 - y)];
        const T vul = ROW(ul, ul_step, ul_offset, y)[x], vur = ROW(ur, ur_step, ur_offset, y)[x];
        const T vbl = sdL * s, vbr = sdR * s;
        const T me = MINV(MINV(vul, vur), MINV(vbl, vbr));
        const T Lr = (vul + vbl) * 0.5f, Rr = (vur + vbr) * 0.5f;
        const T Ur = (vul + vur) * 0.5f, Br = (vbl + vbr) * 0.5f;
        const T mr = MINV(MINV(Lr, Rr), MINV(Ur, Br));
        const T F = (Ur + Br) * 0.5f;
        LAST_PASS_STORE(MINV(MINV(me + pa, mr + pb), F), x, y);
    }
}
