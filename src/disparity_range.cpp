// This file is part of the stereoview module.
// "Model only what the scene requires": the disparity range from a coarse pass.
#include "precomp.hpp"

#include <mutex>

namespace cv {
namespace stereoview {

namespace {

/* The estimate (issue 12, part 4): both images reduced by one area average to at most
kCoarseWidth columns (whatever the input size, so the work is that of a ~256-pixel-wide image
and nothing of full size is allocated), a 1x9 box-aggregated TAD cost over disparities
0..Wc/2 of the coarse image (one row: the nearest points are often a floor in the last rows),
WTA for the left and for the right image from the same aggregated rows, and only matches that
are left-right consistent (within 1) and unique (the best cost at most 85 % of the best one
more than one disparity away) vote. The largest vote disparity d whose neighbourhood
d-1..d+1 holds 0.4 % of the votes (at least the 99th percentile), plus 2.5 coarse pixels,
scaled back, is the range. Textureless and repetitive areas, which inflated the previous
estimate (plain 5x5 WTA + left-right check, 99.5th percentile), fail the uniqueness test, and
small false clusters beyond the scene's range fall below the share. Chosen on the eleven shared
scenes (doc/evaluation.md, issue 12 part 4). */
const int kCoarseWidth = 256;      // widest coarse level
const float kCoarseTruncation = 32.f; // TAD truncation at the coarse level (grey levels)
const double kUniqueness = 0.15;     // best <= (1 - kUniqueness) * second best
const double kPercentile = 0.99;     // of the votes: the range reaches at least this far
const double kTau = 0.004;           // share of the votes a cluster d-1..d+1 needs to count
const double kMarginCoarse = 2.5;    // coarse pixels added (Teddy: its floor, 7 rows, votes 2.4 short)

struct CoarseMatcher
{
    std::vector<Mat> L, R; // coarse float planes
    int W = 0, H = 0, S = 0, cn = 0, r = 0, rh = 0; // vertical, horizontal window radius

    //! Cost row of image row y into out[d * W + x]; x < d (no right sample) gets the truncation.
    void costRow(int y, float* out) const
    {
        const float luma[3] = { detail::kLumaB, detail::kLumaG, detail::kLumaR }, gray[1] = { 1.f };
        const float* g = cn == 1 ? gray : luma;
        const float* lp[3];
        const float* rp[3];
        for (int c = 0; c < cn; c++)
        {
            lp[c] = L[c].ptr<float>(y);
            rp[c] = R[c].ptr<float>(y);
        }
        for (int d = 0; d < S; d++)
        {
            float* o = out + (size_t)d * W;
            const int xs = std::min(d, W);
            for (int x = 0; x < xs; x++)
                o[x] = kCoarseTruncation;
            int x = xs;
#if CV_SIMD
            const int VL = v_float32::nlanes;
            const v_float32 vt = vx_setall_f32(kCoarseTruncation);
            for (; x <= W - VL; x += VL)
            {
                v_float32 sum = vx_setzero_f32();
                for (int c = 0; c < cn; c++)
                    sum = v_fma(vx_setall_f32(g[c]), v_absdiff(vx_load(lp[c] + x), vx_load(rp[c] + x - d)), sum);
                v_store(o + x, v_min(sum, vt));
            }
#endif
            for (; x < W; x++)
            {
                float sum = 0.f;
                for (int c = 0; c < cn; c++)
                    sum += g[c] * std::abs(lp[c][x] - rp[c][x - d]);
                o[x] = std::min(sum, kCoarseTruncation);
            }
        }
    }

    //! Votes of rows [y0, y1) into hist (S bins).
    void band(int y0, int y1, std::vector<int>& hist) const
    {
        const size_t n = (size_t)S * W;
        const int ring = 2 * r + 2;
        std::vector<float> rows((size_t)ring * n), V(n, 0.f), A(n);
        std::vector<float> invX(W), bestL(W), secL(W), bestR(W), secR(W);
        std::vector<int> dL(W), dR(W);
        for (int x = 0; x < W; x++)
            invX[x] = 1.f / (float)(std::min(W - 1, x + rh) - std::max(0, x - rh) + 1);
        auto slot = [&](int y) { return &rows[(size_t)(((y % ring) + ring) % ring) * n]; };
        auto addRow = [&](const float* src, float sign) {
            int i = 0;
#if CV_SIMD
            const int VL = v_float32::nlanes;
            const v_float32 vs = vx_setall_f32(sign);
            for (; i <= (int)n - VL; i += VL)
                v_store(&V[i], v_fma(vs, vx_load(src + i), vx_load(&V[i])));
#endif
            for (; i < (int)n; i++)
                V[i] += sign * src[i];
        };
        // rows y0-r .. y0+r-1 in V (clipped to the image); the loop adds y+r
        for (int yy = std::max(0, y0 - r); yy < std::min(H, y0 + r); yy++)
        {
            costRow(yy, slot(yy));
            addRow(slot(yy), 1.f);
        }
        for (int y = y0; y < y1; y++)
        {
            if (y + r < H)
            {
                costRow(y + r, slot(y + r));
                addRow(slot(y + r), 1.f);
            }
            if (y - r - 1 >= 0)
                addRow(slot(y - r - 1), -1.f);
            // horizontal box (clipped, renormalised: the right WTA compares different x)
            for (int d = 0; d < S; d++)
            {
                const float* v = &V[(size_t)d * W];
                float* a = &A[(size_t)d * W];
                float acc = 0.f;
                for (int x = 0; x < std::min(rh, W); x++)
                    acc += v[x];
                for (int x = 0; x < W; x++)
                {
                    if (x + rh < W)
                        acc += v[x + rh];
                    if (x - rh - 1 >= 0)
                        acc -= v[x - rh - 1];
                    a[x] = acc * invX[x];
                }
            }
            // left WTA over d <= x, right WTA over d <= W-1-xr; then the runner-up more than one
            // disparity away from each winner
            std::fill(bestL.begin(), bestL.end(), FLT_MAX);
            std::fill(bestR.begin(), bestR.end(), FLT_MAX);
            std::fill(secL.begin(), secL.end(), FLT_MAX);
            std::fill(secR.begin(), secR.end(), FLT_MAX);
            std::fill(dL.begin(), dL.end(), -1);
            std::fill(dR.begin(), dR.end(), -1);
            for (int d = 0; d < S; d++)
            {
                const float* a = &A[(size_t)d * W];
                for (int x = d; x < W; x++)
                {
                    const float c = a[x];
                    if (c < bestL[x]) { bestL[x] = c; dL[x] = d; }
                    const int xr = x - d;
                    if (c < bestR[xr]) { bestR[xr] = c; dR[xr] = d; }
                }
            }
            for (int d = 0; d < S; d++)
            {
                const float* a = &A[(size_t)d * W];
                for (int x = d; x < W; x++)
                {
                    const float c = a[x];
                    if (std::abs(d - dL[x]) > 1 && c < secL[x]) secL[x] = c;
                    const int xr = x - d;
                    if (std::abs(d - dR[xr]) > 1 && c < secR[xr]) secR[xr] = c;
                }
            }
            const float keep = (float)(1.0 - kUniqueness);
            for (int x = 0; x < W; x++)
            {
                const int d = dL[x];
                if (d < 0 || !(bestL[x] <= keep * secL[x]))
                    continue;
                const int xr = x - d, e = dR[xr];
                if (e < 0 || std::abs(e - d) > 1 || !(bestR[xr] <= keep * secR[xr]))
                    continue;
                hist[d]++;
            }
        }
    }
};

} // namespace

int estimateDisparityRange(InputArray left, InputArray right)
{
    CV_INSTRUMENT_REGION();
    detail::checkImagePair(left, right);
    const int W = left.cols(), H = left.rows();
    if (W < 3)
        CV_Error_(Error::StsBadArg, ("stereoview: cannot estimate a disparity range on an image %d pixels wide; it needs at least 3 columns", W));
    // Coarse level: a power-of-two reduction to at most kCoarseWidth columns (and 8 rows).
    int f = 1;
    while (W / f > kCoarseWidth && H / (2 * f) >= 8)
        f *= 2;
    Mat l = left.getMat(), r = right.getMat();
    if (f > 1)
    {
        // an exact integer factor (INTER_AREA's fast path, a plain f x f average); the last
        // H mod f rows make one more coarse row (the nearest points are often there), the last
        // W mod f columns are left out
        const int Wc = W / f, Hf = H / f, Hc = (H + f - 1) / f;
        const Rect roi(0, 0, Wc * f, Hf * f);
        Mat lc(Hc, Wc, l.type()), rc(Hc, Wc, r.type());
        resize(l(roi), lc.rowRange(0, Hf), Size(Wc, Hf), 0, 0, INTER_AREA);
        resize(r(roi), rc.rowRange(0, Hf), Size(Wc, Hf), 0, 0, INTER_AREA);
        if (Hc > Hf)
        {
            const Rect strip(0, Hf * f, Wc * f, H - Hf * f);
            Mat ls, rs;
            resize(l(strip), ls, Size(Wc, 1), 0, 0, INTER_AREA);
            resize(r(strip), rs, Size(Wc, 1), 0, 0, INTER_AREA);
            ls.copyTo(lc.row(Hf));
            rs.copyTo(rc.row(Hf));
        }
        l = lc;
        r = rc;
    }
    CoarseMatcher m;
    detail::ImagePlanes Lp, Rp;
    detail::toPlanes(l, Lp);
    detail::toPlanes(r, Rp);
    m.L = Lp.planes;
    m.R = Rp.planes;
    m.W = l.cols;
    m.H = l.rows;
    m.cn = Lp.channels();
    m.S = std::max(1, std::min(m.W - 1, m.W / 2));
    m.r = 0; // one row: the nearest points are often a floor in the last rows (Teddy: 7 of 375)
    m.rh = std::min(4, (m.W - 1) / 2);
    const double scale = (double)f; // full-size pixels per coarse pixel
    std::vector<int> hist(m.S, 0);
    std::mutex mu;
    const int nbands = std::max(1, std::min(m.H, 2 * getNumThreads()));
    parallel_for_(Range(0, nbands), [&](const Range& rg) {
        std::vector<int> h(m.S, 0);
        for (int b = rg.start; b < rg.end; b++)
            m.band(b * m.H / nbands, (b + 1) * m.H / nbands, h);
        std::lock_guard<std::mutex> lock(mu);
        for (int d = 0; d < m.S; d++)
            hist[d] += h[d];
    });
    long long total = 0;
    for (int d = 0; d < m.S; d++)
        total += hist[d];
    double upper = 0;
    if (total > 0)
    {
        const long long k = (long long)std::ceil(kPercentile * (double)total);
        long long acc = 0;
        int d = 0;
        for (; d < m.S; d++)
            if ((acc += hist[d]) >= k)
                break;
        upper = std::min(d, m.S - 1);
        // the largest disparity whose neighbourhood (d-1..d+1) holds kTau of the votes
        for (int e = m.S - 1; e > upper; e--)
        {
            const long long mass = hist[e] + (e > 0 ? hist[e - 1] : 0) + (e + 1 < m.S ? hist[e + 1] : 0);
            if ((double)mass >= kTau * (double)total)
            {
                upper = e;
                break;
            }
        }
    }
    int S = (int)std::ceil((upper + kMarginCoarse) * scale) + 1;
    S = std::max(S, 16);
    return std::min(S, W - 1);
}

}} // namespace cv::stereoview
