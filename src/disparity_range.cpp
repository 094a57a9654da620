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
    int W = 0, H = 0, S = 0, cn = 0, rh = 0; // rh: horizontal window radius (the window is one row)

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
        std::vector<float> C(n), A(n);
        std::vector<float> invX(W), bestL(W), secL(W), bestR(W), secR(W), dL(W), dR(W);
        detail::clippedWindowCounts(W, rh, invX.data());
        const float keep = (float)(1.0 - kUniqueness);
#if CV_SIMD
        const int VL = v_float32::nlanes;
        const v_float32 vone = vx_setall_f32(1.f), vinf = vx_setall_f32(FLT_MAX);
#endif
        for (int y = y0; y < y1; y++)
        {
            costRow(y, C.data());
            // horizontal box of 2*rh+1 (clipped and renormalised: the right WTA compares
            // different x)
            for (int d = 0; d < S; d++)
            {
                const float* v = &C[(size_t)d * W];
                float* a = &A[(size_t)d * W];
                int x = 0;
                for (; x < std::min(rh, W); x++)
                {
                    float acc = 0.f;
                    for (int k = 0; k <= std::min(W - 1, x + rh); k++)
                        acc += v[k];
                    a[x] = acc * invX[x];
                }
#if CV_SIMD
                for (; x <= W - rh - VL; x += VL)
                {
                    v_float32 acc = vx_load(v + x - rh);
                    for (int k = -rh + 1; k <= rh; k++)
                        acc += vx_load(v + x + k);
                    v_store(a + x, acc * vx_load(&invX[x]));
                }
#endif
                for (; x < W; x++)
                {
                    float acc = 0.f;
                    for (int k = x - rh; k <= std::min(W - 1, x + rh); k++)
                        acc += v[k];
                    a[x] = acc * invX[x];
                }
            }
            // left WTA over d <= x, right WTA over d <= W-1-xr (the first minimum), then the
            // runner-up more than one disparity away from each winner
            std::fill(bestL.begin(), bestL.end(), FLT_MAX);
            std::fill(bestR.begin(), bestR.end(), FLT_MAX);
            std::fill(secL.begin(), secL.end(), FLT_MAX);
            std::fill(secR.begin(), secR.end(), FLT_MAX);
            std::fill(dL.begin(), dL.end(), -1.f);
            std::fill(dR.begin(), dR.end(), -1.f);
            for (int pass = 0; pass < 2; pass++)
                for (int d = 0; d < S; d++)
                {
                    const float* a = &A[(size_t)d * W];
                    const float fd = (float)d;
                    float* bl = &bestL[0];
                    float* br = &bestR[0] - d; // br[x] = bestR[x - d]
                    float* ql = pass ? &secL[0] : &dL[0];
                    float* qr = pass ? &secR[0] - d : &dR[0] - d;
                    const float* wl = &dL[0];
                    const float* wr = &dR[0] - d;
                    int x = d;
#if CV_SIMD
                    const v_float32 vd = vx_setall_f32(fd);
                    for (; x <= W - VL; x += VL)
                    {
                        const v_float32 c = vx_load(a + x);
                        if (pass == 0)
                        {
                            const v_float32 lb = vx_load(bl + x), rb = vx_load(br + x);
                            const v_float32 ml = c < lb, mr = c < rb;
                            v_store(bl + x, v_select(ml, c, lb));
                            v_store(ql + x, v_select(ml, vd, vx_load(ql + x)));
                            v_store(br + x, v_select(mr, c, rb));
                            v_store(qr + x, v_select(mr, vd, vx_load(qr + x)));
                        }
                        else
                        {
                            // |d - winner| > 1: the runner-up candidates
                            const v_float32 fl = v_abs(vd - vx_load(wl + x)) > vone;
                            const v_float32 fr = v_abs(vd - vx_load(wr + x)) > vone;
                            v_store(ql + x, v_min(vx_load(ql + x), v_select(fl, c, vinf)));
                            v_store(qr + x, v_min(vx_load(qr + x), v_select(fr, c, vinf)));
                        }
                    }
#endif
                    for (; x < W; x++)
                    {
                        const float c = a[x];
                        if (pass == 0)
                        {
                            if (c < bl[x]) { bl[x] = c; ql[x] = fd; }
                            if (c < br[x]) { br[x] = c; qr[x] = fd; }
                        }
                        else
                        {
                            if (std::abs(fd - wl[x]) > 1.f) ql[x] = std::min(ql[x], c);
                            if (std::abs(fd - wr[x]) > 1.f) qr[x] = std::min(qr[x], c);
                        }
                    }
                }
            for (int x = 0; x < W; x++)
            {
                const int d = (int)dL[x];
                if (d < 0 || !(bestL[x] <= keep * secL[x]))
                    continue;
                const int xr = x - d, e = (int)dR[xr];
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
