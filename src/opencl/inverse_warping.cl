// Inverse warping (paper 3.4.2, eq. 20) with photometric hole detection (eq. 21), as
// inverse_warping.cpp: for view pixel x with disparity d = Ds(x), x0 = x + s d and
// x1 = x - (1-s) d are sampled linearly with a replicated border,
// Is = (1-s) I0(x0) + s I1(x1), hole where g . |I0(x0) - I1(x1)| > l or d is invalid
// (invalid pixels are written as 0).
//
// Build options: -D CN=1|3 (the images come as pixels of to_pixels in matching_cost.cl:
// float or float4 B,G,R,0), -D DST_T=uchar|float (view depth).

// One pixel per work-item, channels unrolled, pixels read as floats.
__kernel void inverse_warp(__global const uchar* left, int left_step, int left_offset,
                           __global const uchar* right, int right_step, int right_offset,
                           __global const uchar* disp, int disp_step, int disp_offset,
                           __global uchar* view, int view_step, int view_offset,
                           __global uchar* hole, int hole_step, int hole_offset,
                           int rows, int cols, float s, float l)
{
    const int x = get_global_id(0), y = get_global_id(1);
    if (x >= cols || y >= rows)
        return;
#if CN == 3
    const int PS = 4; // pixels are B, G, R, 0 floats
#else
    const int PS = 1;
#endif
    __global const float* L = (__global const float*)(left + left_offset + y * left_step);
    __global const float* R = (__global const float*)(right + right_offset + y * right_step);
    const float d = ((__global const float*)(disp + disp_offset + y * disp_step))[x];
    const bool valid = d >= 0.f;
    const float dd = valid ? d : 0.f;
    const float xf = (float)x;
    const float p0 = xf + s * dd, p1 = xf - (1.f - s) * dd;
    const float fl0 = floor(p0), fl1 = floor(p1);
    const float f0 = p0 - fl0, f1 = p1 - fl1;
    const int i0 = (int)fl0, i1 = (int)fl1, Wm1 = cols - 1;
    const int a0 = clamp(i0, 0, Wm1) * PS, b0 = clamp(i0 + 1, 0, Wm1) * PS;
    const int a1 = clamp(i1, 0, Wm1) * PS, b1 = clamp(i1 + 1, 0, Wm1) * PS;
    __global DST_T* dst = (__global DST_T*)(view + view_offset + y * view_step) + x * CN;
    float diff = 0.f;
    const float g[CN] = CHANNEL_WEIGHTS;
    #pragma unroll
    for (int c = 0; c < CN; c++)
    {
        const float l0 = L[a0 + c], h0 = L[b0 + c], l1 = R[a1 + c], h1 = R[b1 + c];
        const float v0 = l0 + f0 * (h0 - l0), v1 = l1 + f1 * (h1 - l1);
        const float o = valid ? (1.f - s) * v0 + s * v1 : 0.f;
        diff = fma(g[c], fabs(v0 - v1), diff);
#ifdef DST_UCHAR
        dst[c] = TO_UCHAR(o);
#else
        dst[c] = o;
#endif
    }
    // a sample outside the image is not seen by that camera (as in the CPU path)
    const bool outside = p0 > (float)Wm1 || p1 < 0.f;
    hole[hole_offset + y * hole_step + x] = (!valid || outside || diff > l) ? 255 : 0;
}
