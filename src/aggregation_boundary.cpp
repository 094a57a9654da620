// This file is part of the stereoview module.
// Boundary-guided aggregation (BO, paper 3.3.3; Gong and Yang's real-time variant): a boundary
// map computed once per guide image steers a per-pixel choice among three 5-tap kernels,
// iterated k times horizontally then vertically (window 4k + 1).
#include "aggregation.hpp"

#include "aggregation_boundary.simd.hpp"
#include "aggregation_boundary.simd_declarations.hpp"

namespace cv {
namespace stereoview {
namespace detail {
namespace {

//! Kernel choice codes; the weights of tap offsets -2..+2 are (a, a, 1, 2-a, 2-a) / 5.
enum KernelCode : uchar { KERNEL_LEFT_EDGE = 0 /* wl */, KERNEL_FULL = 1 /* wf */, KERNEL_RIGHT_EDGE = 2 /* wr */ };

// Kernel code of a tap line, with an edge "before" when a boundary pixel is at offset -1 or -2
// and "after" at +1 or +2: FULL when both or neither, LEFT_EDGE before only, RIGHT_EDGE after
// only, i.e. 1 - before + after (updateBoundaryMap()).
CV_StaticAssert(KERNEL_LEFT_EDGE == 0 && KERNEL_FULL == 1 && KERNEL_RIGHT_EDGE == 2, "code = 1 - before + after");

// ---- the CPU boundary map and passes: src/aggregation_boundary.simd.hpp ----------------------

void symmetricNeighbourhoodFilter(const Mat& src, Mat& dst)
{
    CV_CPU_DISPATCH(symmetricNeighbourhoodFilter, (src, dst), CV_CPU_DISPATCH_MODES_ALL);
}

void boundaryFromGradients(const Mat& smooth, double threshold, Mat& boundary)
{
    CV_CPU_DISPATCH(boundaryFromGradients, (smooth, threshold, boundary), CV_CPU_DISPATCH_MODES_ALL);
}

void boundaryGuidedBand(const Mat& cost, int costRow0, int y0, int y1, int k, const Mat& codeH, const Mat& coefH,
                        const Mat& codeV, const Mat& coefV, Mat& out, BandScratch& scratch)
{
    CV_CPU_DISPATCH(boundaryGuidedBand, (cost, costRow0, y0, y1, k, codeH, coefH, codeV, coefV, out, scratch),
                    CV_CPU_DISPATCH_MODES_ALL);
}

// ---- OpenCL host code (kernels: src/opencl/aggregation_boundary.cl) ------------------------

//! This stage's device buffers, per thread (see deviceScratch()).
struct BoundaryDeviceBuffers
{
    UMat boundary, codes;
};

/** The boundary map (made on the host by setGuideImage(), uploaded once per frame) turned
into kernel codes (bo_codes), then k iterations of bo_horizontal + bo_vertical; the last
vertical pass fused with the WTA. */
class BoundaryGuidedDevicePass CV_FINAL : public DeviceAggregationPass
{
public:
    BoundaryGuidedDevicePass(int iterations, int npack)
        : iterations_(iterations), opts_(typeOpt(npack)), codes_(deviceScratch<BoundaryDeviceBuffers>().codes)
    {
    }
    bool makeCodes(const Mat& boundaryMap)
    {
        UMat& ub = deviceScratch<BoundaryDeviceBuffers>().boundary;
        boundaryMap.copyTo(ub);
        if (iterations_ == 0)
            return true;
        codes_.create(boundaryMap.size(), CV_8UC2);
        Launch l("bo_codes", ocl::stereoview::aggregation_boundary_oclsrc, opts_);
        return l.args(KA::ReadOnlyNoSize(ub), KA::WriteOnly(codes_)).run(boundaryMap.cols, boundaryMap.rows);
    }
    bool run(const UMat& cost, UMat& out, const WtaTarget* wta) CV_OVERRIDE
    {
        if (iterations_ == 0)
        {
            cost.copyTo(out);
            return !wta; // no pass to fuse: the caller runs the separate WTA
        }
        DeviceAggregationBuffers& buf = deviceScratch<DeviceAggregationBuffers>();
        buf.tmp1.create(cost.size(), cost.type());
        buf.tmp2.create(cost.size(), cost.type());
        for (int i = 1; i <= iterations_; i++)
        {
            const UMat& src = i == 1 ? cost : buf.tmp2;
            const bool last = i == iterations_;
            const WtaTarget* w = last ? wta : nullptr;
            UMat& dst = last ? (wta ? *wta->best : out) : buf.tmp2;
            if (!w)
                dst.create(cost.size(), cost.type());
            Launch h("bo_horizontal", ocl::stereoview::aggregation_boundary_oclsrc, opts_);
            if (!h.args(KA::ReadOnlyNoSize(src), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(buf.tmp1))
                     .run(cost.cols, cost.rows))
                return false;
            Launch v("bo_vertical", ocl::stereoview::aggregation_boundary_oclsrc, opts_, w);
            if (!v.args(KA::ReadOnlyNoSize(buf.tmp1), KA::ReadOnlyNoSize(codes_), KA::WriteOnly(dst))
                     .wta(w)
                     .run(cost.cols, cost.rows))
                return false;
        }
        return true;
    }

private:
    int iterations_;
    String opts_;
    UMat& codes_;
};

// ---- the aggregator ---------------------------------------------------------------------

class BoundaryGuidedAggregatorImpl CV_FINAL : public AggregatorBase<BoundaryGuidedAggregator>
{
public:
    BoundaryGuidedAggregatorImpl(int windowSize, double edgeThreshold, int smoothingIterations)
        : AggregatorBase(windowSize)
    {
        validateWindowSize(windowSize); // the base constructor only checked "odd, >= 1"
        checkEdgeThreshold(edgeThreshold);
        checkSmoothingIterations(smoothingIterations);
        edgeThreshold_ = edgeThreshold;
        smoothingIterations_ = smoothingIterations;
    }

    double getEdgeThreshold() const CV_OVERRIDE { return edgeThreshold_; }
    void setEdgeThreshold(double edgeThreshold) CV_OVERRIDE
    {
        checkEdgeThreshold(edgeThreshold);
        edgeThreshold_ = edgeThreshold;
        updateBoundaryMap();
    }
    int getSmoothingIterations() const CV_OVERRIDE { return smoothingIterations_; }
    void setSmoothingIterations(int iterations) CV_OVERRIDE
    {
        checkSmoothingIterations(iterations);
        smoothingIterations_ = iterations;
        updateBoundaryMap();
    }
    void getBoundaryMap(OutputArray boundaryMap) const CV_OVERRIDE
    {
        if (boundary_.empty())
            boundaryMap.release();
        else
            boundary_.copyTo(boundaryMap);
    }

    bool usesGuideImage() const CV_OVERRIDE { return true; }
    void setGuideImage(InputArray image) CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        checkImage(image, "guide image");
        {
            // The pixels of the last guide again (another view, another call on this frame):
            // the boundary map is kept.
            const Mat m = image.getMat();
            if (guideKey_.matchOrStore(m) && !boundary_.empty())
                return;
        }
        toLuma(image, guideLuma_);
        updateBoundaryMap();
    }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        if (boundary_.empty())
            CV_Error(Error::StsError, "stereoview: BoundaryGuidedAggregator has no guide image; "
                                      "call setGuideImage() with the left view before aggregating");
        if (boundary_.size() != costSize)
            CV_Error_(Error::StsUnmatchedSizes,
                      ("stereoview: BoundaryGuidedAggregator: cost is %dx%d but the guide image is %dx%d",
                       costSize.width, costSize.height, boundary_.cols, boundary_.rows));
        AggregatorBase::checkReady(costSize);
    }

    int supportRadius() const CV_OVERRIDE { return 2 * iterations(); }

    void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                       BandScratch& scratch) const CV_OVERRIDE
    {
        const int W = cost.cols, k = iterations();
        if (k == 0)
        {
            cost.rowRange(y0 - costRow0, y1 - costRow0).copyTo(out.rowRange(0, y1 - y0).colRange(0, W));
            return;
        }
        boundaryGuidedBand(cost, costRow0, y0, y1, k, codeH_, coefH_, codeV_, coefV_, out, scratch);
    }

    Ptr<DeviceAggregationPass> makeDevicePass(Size size, int npack, const UMat&, int) const CV_OVERRIDE
    {
        // The boundary map of the last setGuideImage() (the front end calls it, guideOnHost()).
        if (boundary_.empty() || boundary_.size() != size || boundary_.type() != CV_8UC1)
            return Ptr<DeviceAggregationPass>();
        Ptr<BoundaryGuidedDevicePass> pass = makePtr<BoundaryGuidedDevicePass>(iterations(), npack);
        return preparedPass(pass, pass->makeCodes(boundary_));
    }
    String getShortName() const CV_OVERRIDE { return "bo"; }
    String getDefaultName() const CV_OVERRIDE { return "StereoView.BoundaryGuidedAggregator"; }

protected:
    void validateWindowSize(int windowSize) const CV_OVERRIDE
    {
        checkWindowSize(windowSize, "windowSize");
        if ((windowSize - 1) % 4 != 0)
            CV_Error_(Error::StsOutOfRange,
                      ("stereoview: BoundaryGuidedAggregator windowSize = %d must be 4k+1 (1, 5, 9, ..., 21, ...): "
                       "k iterations of 5-tap kernels", windowSize));
    }
    void writeParams(FileStorage& fs) const CV_OVERRIDE
    {
        fs << "edgeThreshold" << edgeThreshold_ << "smoothingIterations" << smoothingIterations_;
    }
    void readParams(const FileNode& fn) CV_OVERRIDE
    {
        const double thr = fn["edgeThreshold"].empty() ? edgeThreshold_ : (double)fn["edgeThreshold"];
        const int n = fn["smoothingIterations"].empty() ? smoothingIterations_ : (int)fn["smoothingIterations"];
        checkEdgeThreshold(thr);
        checkSmoothingIterations(n);
        edgeThreshold_ = thr;
        smoothingIterations_ = n;
        updateBoundaryMap();
    }

private:
    static void checkEdgeThreshold(double t)
    {
        if (!(t >= 0.0) || !std::isfinite(t))
            CV_Error_(Error::StsOutOfRange, ("stereoview: edgeThreshold = %g must be finite and >= 0 "
                                             "(grey levels per pixel)", t));
    }
    static void checkSmoothingIterations(int n)
    {
        if (n < 0)
            CV_Error_(Error::StsOutOfRange, ("stereoview: smoothingIterations = %d must be >= 0", n));
    }
    int iterations() const { return (windowSize_ - 1) / 4; }

    //! Boundary map and per-pixel kernel choice of the stored guide (no-op without one).
    void updateBoundaryMap()
    {
        if (guideLuma_.empty())
            return;
        Mat smooth, tmp;
        GaussianBlur(guideLuma_, smooth, Size(3, 3), 0, 0, BORDER_REPLICATE);
        for (int i = 0; i < smoothingIterations_; i++)
        {
            symmetricNeighbourhoodFilter(smooth, tmp);
            std::swap(smooth, tmp);
        }
        boundaryFromGradients(smooth, edgeThreshold_, boundary_);

        // Kernel choice, once per image: "an edge left of the centre" = a boundary pixel at
        // x-1 or x-2 (the taps the kernel may drop); likewise right, up (y-1, y-2) and down.
        const int W = boundary_.cols, H = boundary_.rows;
        codeH_.create(H, W, CV_8U);
        codeV_.create(H, W, CV_8U);
        coefH_.create(H, W, CV_32F);
        coefV_.create(H, W, CV_32F);
        // code = 1 - edgeBefore + edgeAfter (kernelCode()), branch-free so that it vectorises;
        // rows outside the image read a zero row
        const std::vector<uchar> zeros(W, 0);
        parallel_for_(Range(0, H), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; y++)
        {
            const uchar* b = boundary_.ptr<uchar>(y);
            const uchar* um2 = y >= 2 ? boundary_.ptr<uchar>(y - 2) : zeros.data();
            const uchar* um1 = y >= 1 ? boundary_.ptr<uchar>(y - 1) : zeros.data();
            const uchar* dp1 = y + 1 < H ? boundary_.ptr<uchar>(y + 1) : zeros.data();
            const uchar* dp2 = y + 2 < H ? boundary_.ptr<uchar>(y + 2) : zeros.data();
            uchar* ch = codeH_.ptr<uchar>(y);
            uchar* cv = codeV_.ptr<uchar>(y);
            float* fh = coefH_.ptr<float>(y);
            float* fv = coefV_.ptr<float>(y);
            auto at = [&](int x) { return x >= 0 && x < W && b[x] != 0; };
            auto put = [&](int x, int left, int right) {
                const int h = 1 - left + right, v = 1 - ((um1[x] | um2[x]) != 0) + ((dp1[x] | dp2[x]) != 0);
                ch[x] = (uchar)h;
                cv[x] = (uchar)v;
                fh[x] = 0.2f * (float)h;
                fv[x] = 0.2f * (float)v;
            };
            const int xb = std::min(2, W), xe = std::max(xb, W - 2);
            for (int x = 0; x < xb; x++)
                put(x, at(x - 1) || at(x - 2), at(x + 1) || at(x + 2));
            for (int x = xb; x < xe; x++)
                put(x, (b[x - 1] | b[x - 2]) != 0, (b[x + 1] | b[x + 2]) != 0);
            for (int x = xe; x < W; x++)
                put(x, at(x - 1) || at(x - 2), at(x + 1) || at(x + 2));
        }
        });
    }

    double edgeThreshold_ = 16.0;
    int smoothingIterations_ = 4;
    Mat guideLuma_;            // CV_32F luma of the last guide image
    GuideKey guideKey_;        // the pixels of the last guide image
    Mat boundary_;             // CV_8U, 255 on boundaries
    Mat codeH_, codeV_;        // CV_8U KernelCode per pixel, horizontal / vertical pass
    Mat coefH_, coefV_;        // CV_32F a/5 per pixel (the SIMD form of the kernel)
};

} // namespace
} // namespace detail

Ptr<BoundaryGuidedAggregator> BoundaryGuidedAggregator::create(int windowSize, double edgeThreshold,
                                                               int smoothingIterations)
{
    return makePtr<detail::BoundaryGuidedAggregatorImpl>(windowSize, edgeThreshold, smoothingIterations);
}

}} // namespace cv::stereoview
