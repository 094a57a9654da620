// This file is part of the stereoview module.
// Semi-global aggregation (SGM, Hirschmueller 2008) on the module's TAD cost: not one of the
// paper's aggregators. It cannot stream plane by plane (the path recursion links the
// disparities of a pixel), so it holds one 16-bit W x H x S' volume and is driven by the front
// end through VolumeAggregation instead of BandAggregation.
//
// Layout: two passes over the rows.
//  - top to bottom: paths -> (running vector over x), down, down-right, down-left (the
//    previous row's L per direction in a W x S' row buffer); their sum is stored in the volume;
//  - bottom to top: paths <-, up, up-left, up-right, added to the volume; the WTA of each
//    pixel runs as soon as its sum is complete.
// 4 paths use -> <- and the two vertical ones. The 8-bit cost rows are computed per block of
// 16 rows (again in the second pass, so that no 8-bit volume is held), in groups of 16
// disparities: the groups of the next block run as tasks beside the paths of the current one
// (one worker runs the paths, the others compute the next block and the first one joins them
// when its paths are done). Everything after the cost is integer arithmetic (vectorised over
// d, 16 lanes of 16 bits), so the result does not depend on the thread count.
#include "aggregation_semiglobal.hpp"
#include "matching_cost.hpp" // tadCostRow

#include <cstring>
#include <mutex>

namespace cv {
namespace stereoview {
namespace detail {

namespace {

const ushort kInf = 0xFFFF;
//! Each L_r <= 255 + P2, and 8 * (255 + 7936) = 65528 < 65535: the 16-bit sum never saturates.
const int kMaxP2 = 7936;

#if CV_SIMD
//! Stores one vector of path costs: cur = l, and acc = l (ACC 1) or acc += l (ACC 2).
template <int ACC>
inline void storePathCosts(const v_uint16& l, ushort* cur, ushort* acc)
{
    v_store(cur, l);
    if (ACC == 1)
        v_store(acc, l);
    else if (ACC == 2)
        v_store(acc, vx_load(acc) + l);
}
#endif

/** One path step at pixel p, vectorised over d:
cur[d] = C[d] + min(prev[d], prev[d-1] + P1, prev[d+1] + P1, minPrev + P2p) - minPrev.
`prev`, `cur` point at lane 0 of a slot whose lanes -1 and Sp are kInf; lanes S..Sp-1 are
forced to kInf by `padMask`, so they never win a minimum. ACC 1: acc = cur, 2: acc += cur.
Returns min over d of cur. With prev == nullptr the path starts here: cur = C. */
template <int ACC>
inline int pathStep(const uchar* C, const ushort* prev, int minPrev, int P1, int P2p, ushort* cur, ushort* acc,
                    int Sp, const ushort* padMask)
{
#if CV_SIMD
    const int VL = v_uint16::nlanes;
    v_uint16 vbest = vx_setall_u16(kInf);
    if (!prev)
    {
        for (int d = 0; d < Sp; d += VL)
        {
            const v_uint16 l = vx_load_expand(C + d) | vx_load(padMask + d);
            vbest = v_min(vbest, l);
            storePathCosts<ACC>(l, cur + d, acc + d);
        }
        return (int)v_reduce_min(vbest);
    }
    const v_uint16 vP1 = vx_setall_u16((ushort)P1), vMin = vx_setall_u16((ushort)minPrev);
    const v_uint16 vMinP2 = vx_setall_u16((ushort)(minPrev + P2p));
    for (int d = 0; d < Sp; d += VL)
    {
        const v_uint16 a = vx_load(prev + d);
        const v_uint16 b = vx_load(prev + d - 1) + vP1; // saturating: kInf + P1 stays kInf
        const v_uint16 e = vx_load(prev + d + 1) + vP1;
        const v_uint16 m = v_min(v_min(a, b), v_min(e, vMinP2)); // >= minPrev
        const v_uint16 l = (vx_load_expand(C + d) + (m - vMin)) | vx_load(padMask + d);
        vbest = v_min(vbest, l);
        storePathCosts<ACC>(l, cur + d, acc + d);
    }
    return (int)v_reduce_min(vbest);
#else
    int best = kInf;
    for (int d = 0; d < Sp; d++)
    {
        int l;
        if (!prev)
            l = C[d];
        else
        {
            int m = std::min((int)prev[d], minPrev + P2p);
            m = std::min(m, std::min((int)prev[d - 1], (int)prev[d + 1]) + P1);
            l = C[d] + m - minPrev;
        }
        if (padMask[d])
            l = kInf;
        cur[d] = (ushort)l;
        best = std::min(best, l);
        if (ACC == 1)
            acc[d] = (ushort)l;
        else if (ACC == 2)
            acc[d] = (ushort)std::min(65535, acc[d] + l);
    }
    return best;
#endif
}

//! P2 adapted to the guide's step g = |I(p) - I(p-r)|, for g = 0..255 (both paths use it).
void penaltyTable(const SgmParams& p, int lut[256])
{
    for (int g = 0; g < 256; g++)
    {
        double v = p.P2;
        if (p.gradientScale > 0)
            v = std::floor(p.P2 / (1.0 + g / p.gradientScale));
        lut[g] = std::max(p.P1, std::min(p.P2, (int)v));
    }
}

//! argmin over d of acc[0..Sp) (lanes >= S hold kInf), ties to the smaller d.
inline int winner(const ushort* acc, int Sp)
{
#if CV_SIMD
    const int VL = v_uint16::nlanes;
    ushort iota[v_uint16::nlanes];
    for (int i = 0; i < VL; i++)
        iota[i] = (ushort)i;
    v_uint16 vd = vx_load(iota), vbd = vx_setzero_u16(), vbest = vx_setall_u16(kInf);
    const v_uint16 vstep = vx_setall_u16((ushort)VL);
    for (int d = 0; d < Sp; d += VL)
    {
        const v_uint16 v = vx_load(acc + d);
        const v_uint16 less = v < vbest; // strict: the earlier (smaller) d of a lane stays
        vbest = v_min(vbest, v);
        vbd = v_select(less, vd, vbd);
        vd = vd + vstep;
    }
    const ushort m = v_reduce_min(vbest);
    return (int)v_reduce_min(v_select(vbest == vx_setall_u16(m), vbd, vx_setall_u16(kInf)));
#else
    int best = 0;
    for (int d = 1; d < Sp; d++)
        if (acc[d] < acc[best])
            best = d;
    return best;
#endif
}

/** The two passes. Row buffers: per vertical/diagonal direction the previous and the current
row's L (W slots of Sp + 2 lanes, guards at both ends) and minima; the horizontal path a
running pair of slots. */
class PathAggregator
{
public:
    PathAggregator(const SgmCostSource& source, const Mat& guide, const SgmParams& p, Mat& volume, Mat& disparity)
        : src_(source), guide_(guide), p_(p), volume_(volume), disp_(disparity)
    {
        H_ = guide.rows;
        W_ = guide.cols;
        Sp_ = sgmPaddedRange(p.S);
        Ls_ = Sp_ + 2;
        nv_ = p.numPaths == 8 ? 3 : 1;
        padMask_.assign(Sp_, 0);
        for (int d = p.S; d < Sp_; d++)
            padMask_[d] = kInf;
        penaltyTable(p, lut_);
        for (int v = 0; v < 3; v++)
            for (int b = 0; b < 2; b++)
            {
                rowL_[v][b].assign((size_t)W_ * Ls_, kInf);
                rowMin_[v][b].assign(W_, 0);
            }
        for (int b = 0; b < 2; b++)
            h_[b].assign(Ls_, kInf);
        B_ = std::max(1, source.blockRows());
        nb_ = (H_ + B_ - 1) / B_;
        for (int b = 0; b < 2; b++)
            block_[b] = Mat::zeros(B_, W_ * Sp_, CV_8U);
    }

    void run()
    {
        pass(true);
        pass(false);
    }

private:
    void pass(bool forward)
    {
        auto blockAt = [&](int i) { return forward ? i : nb_ - 1 - i; };
        const int parts = std::max(1, src_.blockParts());
        parallel_for_(Range(0, parts), [&](const Range& r) {
            for (int t = r.start; t < r.end; t++)
                src_.computeBlock(blockAt(0), t, block_[0]);
        });
        for (int i = 0; i < nb_; i++)
        {
            const int k = blockAt(i);
            Mat& cur = block_[i & 1];
            if (i + 1 < nb_)
            {
                // Task 0: the paths of this block; tasks 1..parts: the next block's cost, taken
                // by the other workers (and by the first one when its paths are done).
                Mat& next = block_[(i + 1) & 1];
                const int kn = blockAt(i + 1);
                parallel_for_(Range(0, parts + 1), [&](const Range& r) {
                    for (int t = r.start; t < r.end; t++)
                        if (t == 0)
                            rows(k, cur, forward);
                        else
                            src_.computeBlock(kn, t - 1, next);
                }, parts + 1);
            }
            else
                rows(k, cur, forward);
        }
    }

    void rows(int k, const Mat& block, bool forward)
    {
        const int y0 = k * B_, y1 = std::min(H_, y0 + B_);
        if (forward)
            for (int y = y0; y < y1; y++)
                row(y, block.ptr<uchar>(y - y0), true);
        else
            for (int y = y1 - 1; y >= y0; y--)
                row(y, block.ptr<uchar>(y - y0), false);
    }

    void row(int y, const uchar* Crow, bool forward)
    {
        const int W = W_, Sp = Sp_, Ls = Ls_, P1 = p_.P1;
        const int step = forward ? 1 : -1;
        const bool firstRow = forward ? y == 0 : y == H_ - 1;
        const uchar* g = guide_.ptr<uchar>(y);
        const uchar* gp = firstRow ? nullptr : guide_.ptr<uchar>(y - step);
        ushort* vol = volume_.ptr<ushort>(y);
        float* disp = disp_.ptr<float>(y);
        const ushort* mask = padMask_.data();
        // prev x of the vertical (0) and the two diagonal directions
        static const int offsets[3] = { 0, -1, 1 };
        const int cb = cur_, pb = cur_ ^ 1;
        int hmin = 0, hb = 0;
        for (int i = 0; i < W; i++)
        {
            const int x = forward ? i : W - 1 - i;
            const uchar* C = Crow + (size_t)x * Sp;
            ushort* acc = vol + (size_t)x * Sp;
            // horizontal: -> in the first pass (stores), <- in the second (adds)
            {
                const ushort* prev = i == 0 ? nullptr : h_[hb].data() + 1;
                ushort* cur = h_[hb ^ 1].data() + 1;
                const int P2p = i == 0 ? 0 : lut_[std::abs(g[x] - g[x - step])];
                hmin = forward ? pathStep<1>(C, prev, hmin, P1, P2p, cur, acc, Sp, mask)
                               : pathStep<2>(C, prev, hmin, P1, P2p, cur, acc, Sp, mask);
                hb ^= 1;
            }
            for (int v = 0; v < nv_; v++)
            {
                const int px = x + offsets[v];
                ushort* cur = rowL_[v][cb].data() + (size_t)x * Ls + 1;
                if (firstRow || px < 0 || px >= W)
                    rowMin_[v][cb][x] = pathStep<2>(C, nullptr, 0, P1, 0, cur, acc, Sp, mask);
                else
                    rowMin_[v][cb][x] = pathStep<2>(C, rowL_[v][pb].data() + (size_t)px * Ls + 1, rowMin_[v][pb][px], P1,
                                                    lut_[std::abs(g[x] - gp[px])], cur, acc, Sp, mask);
            }
            if (!forward)
                disp[x] = (float)winner(acc, Sp);
        }
        cur_ ^= 1;
    }

    const SgmCostSource& src_;
    const Mat& guide_;
    const SgmParams p_;
    Mat& volume_;
    Mat& disp_;
    int H_ = 0, W_ = 0, Sp_ = 0, Ls_ = 0, nv_ = 1, B_ = 1, nb_ = 0, cur_ = 0;
    int lut_[256];
    std::vector<ushort> padMask_;
    std::vector<ushort> rowL_[3][2], h_[2];
    std::vector<int> rowMin_[3][2];
    Mat block_[2];
};

//! The module's TAD cost (optionally box-filtered), rounded to 8 bits, per block of rows.
class TadCostSource CV_FINAL : public SgmCostSource
{
public:
    TadCostSource(const ImagePlanes& left, const ImagePlanes& right, double s, int S, int truncation, int radius)
        : left_(left), right_(right), s_(s), S_(S), t_(truncation), R_(radius)
    {
    }
    int blockRows() const CV_OVERRIDE { return 16; }
    //! Groups of 16 disparities (whole 16-byte lane groups: few shared cache lines).
    int blockParts() const CV_OVERRIDE { return (S_ + 15) / 16; }
    void computeBlock(int k, int part, Mat& buffer) const CV_OVERRIDE
    {
        const int H = left_.rows(), W = left_.cols(), B = blockRows(), R = R_;
        const int Sp = sgmPaddedRange(S_), G = 16;
        const int y0 = k * B, y1 = std::min(H, y0 + B);
        const int c0 = std::max(0, y0 - R), c1 = std::min(H, y1 + R);
        const int d0 = part * G, nd = std::min(S_ - d0, G);
        // per worker thread, reused: the B float rows of 16 planes (the box output, or the TAD
        // rows themselves without a window; the TAD rows of one plane with its margins before
        // the box), then one 16-byte store per pixel
        thread_local Mat fcost, fagg;
        thread_local BandScratch scratch;
        const int nrows = B + 2 * R;
        if (fcost.rows < (R > 0 ? nrows : G * B) || fcost.cols != W)
            fcost.create(R > 0 ? nrows : G * B, W, CV_32F);
        if (R > 0 && (fagg.rows < G * B || fagg.cols != W))
            fagg.create(G * B, W, CV_32F);
        const float* rowsOf[16][64];
        CV_Assert(B <= 64);
        for (int j = 0; j < nd; j++)
        {
            Mat fc = R > 0 ? fcost.rowRange(0, c1 - c0) : fcost.rowRange(j * B, j * B + (c1 - c0));
            for (int y = c0; y < c1; y++)
                tadCostRow(left_, right_, y, d0 + j, s_, t_, fc.ptr<float>(y - c0));
            if (R > 0)
            {
                Mat out = fagg.rowRange(j * B, j * B + (y1 - y0));
                boxAggregateBand(fc, c0, y0, y1, R, out, scratch);
                for (int y = y0; y < y1; y++)
                    rowsOf[j][y - y0] = out.ptr<float>(y - y0);
            }
            else // c0 == y0 without a window
                for (int y = y0; y < y1; y++)
                    rowsOf[j][y - y0] = fc.ptr<float>(y - c0);
        }
        thread_local std::vector<float> zeros;
        zeros.assign(W + 16, 0.f);
        for (int y = y0; y < y1; y++)
        {
            uchar* o = buffer.ptr<uchar>(y - y0) + d0;
            const float* rp[16];
            for (int j = 0; j < G; j++) // lanes >= S read zeros (ignored by the paths)
                rp[j] = j < nd ? rowsOf[j][y - y0] : zeros.data();
            int x = 0;
#if CV_SIMD
            // 16 x 16 tiles: 16 planes x 16 pixels rounded to bytes (floor(c + 0.5), saturated
            // to 255 by the packs), then transposed by four rounds of byte interleaving, so that
            // each pixel gets one 16-byte store of its 16 disparity lanes.
#if CV_SIMD256
            const v_float32 half = vx_setall_f32(0.5f);
#endif
            uchar tile[16][16];
            for (; x <= W - 16; x += 16)
            {
                for (int j = 0; j < G; j++)
                {
#if CV_SIMD256 // two float vectors make the 16 lanes of one v_int16
                    v_pack_u_store(tile[j], v_pack(v_trunc(vx_load(rp[j] + x) + half), v_trunc(vx_load(rp[j] + x + 8) + half)));
#else
                    for (int i = 0; i < 16; i++)
                        tile[j][i] = (uchar)std::min(255, (int)(rp[j][x + i] + 0.5f));
#endif
                }
                v_uint8x16 t[16], u[16];
                for (int j = 0; j < 16; j++)
                    t[j] = v_load(tile[j]);
                for (int round = 0; round < 4; round++)
                {
                    for (int i = 0; i < 8; i++)
                        v_zip(t[i], t[i + 8], u[2 * i], u[2 * i + 1]);
                    for (int i = 0; i < 16; i++)
                        t[i] = u[i];
                }
                for (int i = 0; i < 16; i++)
                    v_store(o + (size_t)(x + i) * Sp, t[i]);
            }
#endif
            for (; x < W; x++)
            {
                uchar tmp[16];
                for (int j = 0; j < G; j++)
                    tmp[j] = (uchar)std::min(255, (int)(rp[j][x] + 0.5f));
                std::memcpy(o + (size_t)x * Sp, tmp, G);
            }
        }
    }

private:
    const ImagePlanes& left_;
    const ImagePlanes& right_;
    const double s_;
    const int S_, t_, R_;
};

// ---- OpenCL host code (kernels: src/opencl/aggregation_semiglobal.cl) -----------------------

//! The device volumes and planes of the semi-global front end, per thread.
struct SgmDeviceBuffers
{
    UMat plane, boxed, cost, sum, guide, lut, padMask;
};

/** The front end of semiGlobalAggregate() on the device: the 8-bit cost volume from the packed
TAD planes (box-filtered as the CPU source when R > 0), one launch per path direction, then the
WTA (and sub-pixel fit): one work-item per path line, 16 disparity lanes per vector as the CPU
path. Holds an 8-bit and a 16-bit W x H x Sp volume on the device. */
bool ocl_semiGlobalAggregate(const DeviceImages& im, const Mat& guide, const SgmParams& p, double s, int truncation,
                             int R, bool subpixel, UMat& disparity)
{
    const Size size = im.left.size();
    const int W = size.width, H = size.height, Sp = sgmPaddedRange(p.S), cn = im.left.channels();
    const String opts = format("-D SP=%d%s", Sp, subpixel ? " -D SUBPIXEL" : "");
    const ocl::internal::ProgramEntry& src = ocl::stereoview::aggregation_semiglobal_oclsrc;
    SgmDeviceBuffers& b = deviceScratch<SgmDeviceBuffers>();
    b.cost.create(H, W * Sp, CV_8U);
    b.sum.create(H, W * Sp, CV_16U);
    guide.copyTo(b.guide);
    int lut[256];
    penaltyTable(p, lut);
    Mat(1, 256, CV_32S, lut).copyTo(b.lut);
    Mat pad(1, Sp, CV_16U, Scalar(0));
    pad.colRange(p.S, Sp).setTo(kInf); // lanes d >= S never win a minimum
    pad.copyTo(b.padMask);

    CostLattice lattice;
    const bool useLattice = lattice.init(im.leftPix, im.rightPix, cn, s, kPack);
    for (int d0 = 0; d0 < p.S; d0 += kPack)
    {
        if (!tadCostPacked(im.leftPix, im.rightPix, cn, d0, kPack, s, truncation, useLattice ? &lattice : nullptr,
                           b.plane))
            return false;
        if (R > 0 && !deviceBoxPass(b.plane, R, kPack, b.boxed, nullptr))
            return false;
        Launch l("sgm_store_cost", src, opts);
        if (!l.args(KA::ReadOnlyNoSize(R > 0 ? b.boxed : b.plane), KA::WriteOnlyNoSize(b.cost), H, W, d0,
                    std::min(kPack, p.S - d0))
                 .run(W, H))
            return false;
    }
    // r = (dx, dy): -> <- and the vertical ones (4 paths), then the diagonals (8)
    static const int dirs[8][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 }, { 1, 1 }, { -1, 1 }, { 1, -1 }, { -1, -1 } };
    for (int i = 0; i < p.numPaths; i++)
    {
        const int dx = dirs[i][0], dy = dirs[i][1];
        const int lines = dy == 0 ? H : dx == 0 ? W : W + H - 1;
        Launch l("sgm_path", src, opts);
        if (!l.args(KA::ReadOnlyNoSize(b.cost), KA::ReadWriteNoSize(b.sum), KA::ReadOnlyNoSize(b.guide), H, W,
                    KA::PtrReadOnly(b.lut), KA::PtrReadOnly(b.padMask), lines, dx, dy, p.P1, i == 0 ? 1 : 0)
                 .run(lines, 0))
            return false;
    }
    Launch l("sgm_wta", src, opts);
    return l.args(KA::ReadOnlyNoSize(b.sum), KA::WriteOnly(disparity), p.S).run(W, H);
}

// ---- the aggregator ---------------------------------------------------------------------

void checkNumPaths(int numPaths)
{
    if (numPaths != 4 && numPaths != 8)
        CV_Error_(Error::StsOutOfRange, ("stereoview: SemiGlobalAggregator numPaths = %d; accepted: 4 or 8", numPaths));
}
void checkGradientScale(double gradientScale)
{
    if (!(gradientScale >= 0) || !std::isfinite(gradientScale))
        CV_Error_(Error::StsOutOfRange,
                  ("stereoview: SemiGlobalAggregator gradientScale = %g must be finite and >= 0 (0: constant P2)",
                   gradientScale));
}

class SemiGlobalAggregatorImpl CV_FINAL : public SemiGlobalAggregator, public VolumeAggregation
{
public:
    SemiGlobalAggregatorImpl(int numPaths, int P1, int P2, double gradientScale, int windowSize)
    {
        setNumPaths(numPaths);
        setPenalties(P1, P2);
        setGradientScale(gradientScale);
        setWindowSize(windowSize);
    }

    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        checkImage(image, "guide image");
        Mat luma;
        toLuma(image, luma);
        luma.convertTo(guide_, CV_8U); // rounded, saturated
    }
    void aggregate(InputArray, OutputArray) const CV_OVERRIDE
    {
        CV_Error(Error::StsNotImplemented,
                 "stereoview: SemiGlobalAggregator (sgm) aggregates the whole cost volume inside the front end "
                 "(DisparityEstimator, ViewSynthesizer, estimateDisparity, synthesize); aggregate() of one cost "
                 "plane is not defined for it (no neighbouring disparity planes)");
    }
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, WindowSize, windowSize_, checkWindowSize(value, "windowSize"))
    bool usesGuideImage() const CV_OVERRIDE { return true; }
    String getShortName() const CV_OVERRIDE { return "sgm"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.SemiGlobalAggregator"; }

    int getP1() const CV_OVERRIDE { return P1_; }
    void setP1(int P1) CV_OVERRIDE { setPenalties(P1, P2_); }
    int getP2() const CV_OVERRIDE { return P2_; }
    void setP2(int P2) CV_OVERRIDE { setPenalties(P1_, P2); }
    STEREOVIEW_IMPL_PROPERTY_CHECKED(int, NumPaths, numPaths_, checkNumPaths(value))
    STEREOVIEW_IMPL_PROPERTY_CHECKED(double, GradientScale, gamma_, checkGradientScale(value))

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        writeFormat(fs);
        fs << "name" << getDefaultName() << "windowSize" << windowSize_ << "numPaths" << numPaths_ << "P1" << P1_
           << "P2" << P2_ << "gradientScale" << gamma_;
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        checkStoredName(fn, *this);
        setWindowSize((int)fn["windowSize"]);
        setNumPaths((int)fn["numPaths"]);
        setPenalties((int)fn["P1"], (int)fn["P2"]);
        setGradientScale((double)fn["gradientScale"]);
    }

    void estimateWinners(const ImagePlanes& left, const ImagePlanes& right, double s, int S, int truncation,
                         bool subpixel, Mat& rawDisparity) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const SgmParams p = params(left.size(), S);
        TadCostSource source(left, right, s, S, truncation, windowSize_ / 2);
        // The volume is kept between calls: a fresh 506 MiB volume (1080p, S = 128) cost about
        // 1.5 s of page faults per call on this VM. A second caller of the same instance at the
        // same time gets a volume of its own.
        std::unique_lock<std::mutex> lock(volumeMutex_, std::try_to_lock);
        Mat local;
        Mat& volume = lock.owns_lock() ? volume_ : local;
        semiGlobalAggregate(source, guide_, p, volume, rawDisparity);
        if (subpixel)
            fitSubpixel(volume, S, rawDisparity);
    }

    bool estimateWinnersDevice(const DeviceImages& im, double s, int S, int truncation, bool subpixel,
                               UMat& rawDisparity) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        const SgmParams p = params(im.left.size(), S);
        return ocl_semiGlobalAggregate(im, guide_, p, s, truncation, windowSize_ / 2, subpixel, rawDisparity);
    }

private:
    //! The checked parameters of one call on images of `size` with S disparities.
    SgmParams params(Size size, int S) const
    {
        if (guide_.empty())
            CV_Error(Error::StsError, "stereoview: SemiGlobalAggregator has no guide image; call setGuideImage() "
                                      "with the left view first");
        if (guide_.size() != size)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: SemiGlobalAggregator guide image is %dx%d, the images are %dx%d", guide_.cols,
                       guide_.rows, size.width, size.height));
        if (S < 1)
            CV_Error_(Error::StsOutOfRange, ("stereoview: numDisparities = %d must be >= 1", S));
        checkWindowSize(windowSize_, "windowSize", size);
        SgmParams p;
        p.S = S;
        p.P1 = P1_;
        p.P2 = P2_;
        p.gradientScale = gamma_;
        p.numPaths = numPaths_;
        return p;
    }

    //! Sub-pixel winners from the summed path costs around each integer winner.
    static void fitSubpixel(const Mat& volume, int S, Mat& disparity)
    {
        const int Sp = sgmPaddedRange(S), W = disparity.cols;
        parallel_for_(Range(0, disparity.rows), [&](const Range& r) {
            for (int y = r.start; y < r.end; y++)
            {
                const ushort* v = volume.ptr<ushort>(y);
                float* d = disparity.ptr<float>(y);
                for (int x = 0; x < W; x++)
                {
                    const int k = (int)d[x];
                    if (k <= 0 || k >= S - 1)
                        continue; // a winner at either end of the range stays integer
                    const ushort* c = v + (size_t)x * Sp + k;
                    d[x] += subpixelOffset((float)c[-1], (float)c[0], (float)c[1]);
                }
            }
        });
    }

    void setPenalties(int P1, int P2)
    {
        if (P1 < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: SemiGlobalAggregator P1 = %d must be >= 0", P1));
        if (P2 < P1)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: SemiGlobalAggregator P2 = %d must be >= P1 = %d (set P2 first to raise both)", P2, P1));
        if (P2 > kMaxP2)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: SemiGlobalAggregator P2 = %d exceeds %d (8 paths x (255 + P2) must fit 16 bits)", P2,
                       kMaxP2));
        P1_ = P1;
        P2_ = P2;
    }

    int numPaths_ = 8, P1_ = 64, P2_ = 2048, windowSize_ = 5;
    double gamma_ = 64.0;
    Mat guide_; // CV_8UC1 luma of the guide image
    mutable std::mutex volumeMutex_;
    mutable Mat volume_; // the summed path costs of the last call, reused
};

} // namespace

void semiGlobalAggregate(const SgmCostSource& source, const Mat& guide, const SgmParams& p, Mat& volume,
                         Mat& disparity)
{
    CV_Assert(guide.type() == CV_8UC1 && !guide.empty());
    CV_Assert(p.S >= 1 && (p.numPaths == 4 || p.numPaths == 8) && p.P1 >= 0 && p.P2 >= p.P1 && p.P2 <= kMaxP2);
    const int H = guide.rows, W = guide.cols, Sp = sgmPaddedRange(p.S);
    volume.create(H, W * Sp, CV_16U);
    disparity.create(H, W, CV_32F);
    PathAggregator agg(source, guide, p, volume, disparity);
    agg.run();
}

} // namespace detail

Ptr<SemiGlobalAggregator> SemiGlobalAggregator::create(int numPaths, int P1, int P2, double gradientScale,
                                                       int windowSize)
{
    return makePtr<detail::SemiGlobalAggregatorImpl>(numPaths, P1, P2, gradientScale, windowSize);
}

}} // namespace cv::stereoview
