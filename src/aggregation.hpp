// This file is part of the stereoview module.
// Internal base of the cost aggregators (paper section 3.3): the band interface the CPU plane
// sweep drives, the device interface the OpenCL sweep drives, parameters and persistence,
// and the registry of the module's aggregators. One aggregator per aggregation_*.cpp, its
// CPU and OpenCL host code side by side, its kernels in src/opencl/aggregation_*.cl.
#ifndef OPENCV_STEREOVIEW_AGGREGATION_HPP
#define OPENCV_STEREOVIEW_AGGREGATION_HPP

#include "precomp.hpp"
#include "ocl_runtime.hpp"

namespace cv {
namespace stereoview {
namespace detail {

struct DeviceImages; // matching_cost.hpp

/** Scratch buffers of one band, reused across disparity planes. */
struct BandScratch
{
    std::vector<Mat> buffers;
    //! Buffer i, at least rows x cols CV_32F (re-allocated only when it grows).
    Mat& get(int i, int rows, int cols, int type = CV_32F)
    {
        if ((int)buffers.size() <= i) buffers.resize(i + 1);
        Mat& m = buffers[i];
        if (m.rows < rows || m.cols < cols || m.type() != type)
            m.create(std::max(rows, m.rows), std::max(cols, m.cols), type);
        return m;
    }
};

/** What DisparityEstimator needs from an aggregator: a band-wise kernel.
A band is a run of output rows [y0, y1); the cost rows handed in cover
[max(0, y0 - R), min(H, y1 + R)) with R = supportRadius() (row 0 of `cost` is image row
`costRow0`), so a window clipped to the band is a window clipped to the image. */
class BandAggregation
{
public:
    virtual ~BandAggregation() {}
    //! Rows of cost needed above and below an output row.
    virtual int supportRadius() const = 0;
    //! Throws when the guide image is missing or of another size than `costSize`.
    virtual void checkReady(Size costSize) const = 0;
    /** Aggregates image rows [y0, y1) into rows 0..y1-y0 of `out` (CV_32F, >= cost.cols
    columns). `cost` may be a view into a larger buffer. */
    virtual void aggregateBand(const Mat& cost, int costRow0, int y0, int y1, Mat& out,
                               BandScratch& scratch) const = 0;
    //! Disparity planes the sweep hands to aggregateBands() at once (1: aggregateBand() only).
    virtual int planesPerPass() const { return 1; }
    /** aggregateBand() of `count` planes (count <= planesPerPass()) with the same band
    geometry: must give the same floats as `count` calls of aggregateBand(). */
    virtual void aggregateBands(const Mat* cost, int count, int costRow0, int y0, int y1, Mat* out,
                                BandScratch& scratch) const
    {
        for (int p = 0; p < count; p++)
            aggregateBand(cost[p], costRow0, y0, y1, out[p], scratch);
    }
    /** R when aggregateBand() gives exactly boxAggregateBand() of radius R (SQ; SH without
    shift), -1 otherwise: the plane sweep then runs its fused box sweep (at any s),
    bit-identical to the band chain. */
    virtual int boxRadius() const { return -1; }
    /** Output rows per band of an image of `rows` rows (the plane sweep's and aggregate()'s
    layout); a function of the image and the aggregator's settings only, never of the thread
    count. Default: bandHeight(rows, supportRadius()). */
    virtual int bandRows(int rows) const;
};

/** The pixels of the guide image a guided aggregator made its per-frame data from (a private
copy), so that setGuideImage() with the same pixels again (another view or another call on the
same frame) keeps that data instead of making it again. Compared byte by byte: a buffer that
was overwritten in place (a video capture's frame) is a new frame. */
class GuideKey
{
public:
    /** True when `image` has the stored guide's size, type and bytes; otherwise stores a copy of
    it and returns false. */
    bool matchOrStore(const Mat& image);
    void clear() { last_.release(); }
    //! The stored copy (empty before the first matchOrStore() or after clear()).
    const Mat& image() const { return last_; }

private:
    Mat last_;
};

//! Runs a BandAggregation over a whole plane (the public CostAggregator::aggregate()).
void aggregatePlane(const BandAggregation& agg, InputArray cost, OutputArray aggregated);
//! Number of output rows per band for a given support radius and image.
int bandHeight(int rows, int radius);

//! Box sum over a clipped window, renormalised (SQ): shared by SQ and SH.
void boxAggregateBand(const Mat& cost, int costRow0, int y0, int y1, int radius, Mat& out,
                      BandScratch& scratch, int scratchBase = 0);

//! Aggregator implementation behind a public CostAggregator (nullptr for foreign ones).
CV_EXPORTS const BandAggregation* bandAggregation(const CostAggregator* aggregator);

/** An aggregator that needs the whole disparity range at once (SGM) and cannot stream plane
by plane: the plane sweep (sweepDisparities) hands it the images and takes the raw WTA map. */
class VolumeAggregation
{
public:
    virtual ~VolumeAggregation() {}
    /** Cost, aggregation and WTA (ties to the smaller d) of disparities 0..S-1 at view position
    s; `rawDisparity` CV_32F of the image size, refined to sub-pixel values (subpixelOffset())
    when `subpixel` is set. The guide is the one given to setGuideImage() (the front end gives
    it I0); throws when it is missing or of another size. `left`, `right`: the images, read as
    float planes with `pad` replicated columns (ImagePlanes::pad) per block of rows. */
    virtual void estimateWinners(const Mat& left, const Mat& right, int pad, double s, int S,
                                 int truncation, bool subpixel, Mat& rawDisparity) const = 0;
    /** The same on the device from the pair `im` (to_pixels() planes), into `rawDisparity`
    (CV_32F UMat of the image size). False: no device form for these inputs, or a kernel did
    not build or run; the caller then runs the CPU path. */
    virtual bool estimateWinnersDevice(const DeviceImages& im, double s, int S, int truncation, bool subpixel,
                                       UMat& rawDisparity) const = 0;
};

//! The VolumeAggregation behind an aggregator, nullptr for the streaming ones.
inline const VolumeAggregation* volumeAggregation(const CostAggregator* aggregator)
{
    return dynamic_cast<const VolumeAggregation*>(aggregator);
}

/** The device form of one aggregator for one frame (DeviceAggregation::makeDevicePass()):
per-image data made once, then run() per packed cost plane. */
class DeviceAggregationPass
{
public:
    virtual ~DeviceAggregationPass() {}
    /** Aggregates the packed cost plane `cost` into `out`, or, with `wta`, its last pass fused
    with the WTA update straight into the running minimum (`out` is then not written). False:
    a kernel did not build or run, or (with `wta`) the pass has no fused form, in which case
    the caller runs it without and then the separate WTA. */
    virtual bool run(const UMat& cost, UMat& out, const WtaTarget* wta) = 0;
};

/** What the device plane sweep and the UMat aggregate() need from an aggregator (the device
analogue of BandAggregation): the sweep never asks an aggregator its name. */
class DeviceAggregation
{
public:
    virtual ~DeviceAggregation() {}
    /** True when the device pass reads per-image data that setGuideImage() makes on the host
    (BO's boundary map); false when it makes its own from the guide pixels (AW) or has none. */
    virtual bool guideOnHost() const = 0;
    /** The pass for planes of `size` with `npack` disparities per pixel (1 or kPack).
    `guidePixels`: the guide image I0 as to_pixels() output with `guideChannels` channels, or
    empty (the public aggregate() of one plane). An empty Ptr: this aggregator does not run
    on the device for these inputs, and the CPU path runs. */
    virtual Ptr<DeviceAggregationPass> makeDevicePass(Size size, int npack, const UMat& guidePixels,
                                                      int guideChannels) const = 0;
};

//! `pass` when its per-frame preparation succeeded, else empty (the CPU path runs).
template <class Pass>
Ptr<DeviceAggregationPass> preparedPass(const Ptr<Pass>& pass, bool prepared)
{
    return prepared ? Ptr<DeviceAggregationPass>(pass) : Ptr<DeviceAggregationPass>();
}

//! Device side of a module aggregator (nullptr for foreign ones, which run on the CPU).
const DeviceAggregation* deviceAggregation(const CostAggregator* aggregator);

/** Intermediate planes of the device aggregation passes, per thread, shared by the
aggregators (one runs at a time on a thread). */
struct DeviceAggregationBuffers
{
    UMat tmp1, tmp2, tmp3, tmp4;
};

/** SQ's device passes (box_vertical, box_horizontal; the second fused with the WTA when `wta`
is given) over packed planes: shared by SQ and SH. */
bool deviceBoxPass(const UMat& cost, int R, int npack, UMat& out, const WtaTarget* wta);

//! CostAggregator::aggregate() of one CV_32FC1 UMat plane through the aggregator's device pass.
bool ocl_aggregatePlane(const BandAggregation& band, const DeviceAggregation& device, InputArray cost,
                        OutputArray aggregated);

/** Common part of every aggregator: the window size, aggregate() over a whole plane on the
CPU or the device, `write/read` of the window size. `Interface` is the public class. */
template <class Interface>
class AggregatorBase : public Interface, public BandAggregation, public DeviceAggregation
{
public:
    explicit AggregatorBase(int windowSize) { setWindowSizeChecked(windowSize); }

    void aggregate(InputArray cost, OutputArray aggregated) const CV_OVERRIDE
    {
        CV_INSTRUMENT_REGION();
        CV_OCL_RUN(aggregated.isUMat(), ocl_aggregatePlane(*this, *this, cost, aggregated))
        aggregatePlane(*this, cost, aggregated);
    }
    int getWindowSize() const CV_OVERRIDE { return windowSize_; }
    void setWindowSize(int windowSize) CV_OVERRIDE { setWindowSizeChecked(windowSize); }
    bool usesGuideImage() const CV_OVERRIDE { return false; }
    void setGuideImage(InputArray image) CV_OVERRIDE { checkImage(image, "guide image"); }
    void checkReady(Size costSize) const CV_OVERRIDE
    {
        checkWindowSize(windowSize_, "windowSize", costSize);
    }
    bool guideOnHost() const CV_OVERRIDE { return this->usesGuideImage(); }

    void write(FileStorage& fs) const CV_OVERRIDE
    {
        this->writeFormat(fs);
        fs << "name" << this->getDefaultName() << "windowSize" << windowSize_;
        writeParams(fs);
    }
    void read(const FileNode& fn) CV_OVERRIDE
    {
        checkStoredName(fn, *this);
        setWindowSize((int)fn["windowSize"]);
        readParams(fn);
    }

protected:
    virtual void writeParams(FileStorage&) const {}
    virtual void readParams(const FileNode&) {}
    virtual void validateWindowSize(int windowSize) const { checkWindowSize(windowSize, "windowSize"); }
    int radius() const { return windowSize_ / 2; }

    int windowSize_ = 1;

private:
    void setWindowSizeChecked(int windowSize)
    {
        validateWindowSize(windowSize);
        windowSize_ = windowSize;
    }
};

//! Length of the running-sum blocks of boxSumRow() (the fused box sweep follows them).
const int kBoxBlock = 32;

/** Clipped (border-renormalised) horizontal box sum of one row: out[x] = sum of in[x-R..x+R]
inside [0, W). O(1) per pixel for large R, direct SIMD taps for small R. */
void boxSumRow(const float* in, float* out, int W, int R);
//! Horizontal min over in[x-R..x+R] clipped to [0, W).
CV_EXPORTS void minRow(const float* in, float* out, int W, int R);

/** Writes `aggregator` as the map `key` (its own write(): "name" is its getDefaultName()),
the one format in which every class that holds an aggregator saves it. */
void writeAggregator(FileStorage& fs, const String& key, const CostAggregator& aggregator);
/** Reads a map written by writeAggregator(): the module aggregator whose getDefaultName() is
its "name", with its parameters. Throws for an unknown name. */
Ptr<CostAggregator> readAggregator(const FileNode& node);

//! TR's recursion constants of one set of parameters (makeCoeffs() in aggregation_truncated.cpp),
//! shared by its caller and every variant of aggregation_truncated.simd.hpp.
struct TrCoeffs
{
    int r;
    double qd, qr1d; // per-tap decay q and q^(r+1) (the leaving tap's weight), for the double chains
    float q, qr1;    // the same for the float chains; qr1 = q^(r+1) of the rounded q
    std::vector<float> qpow;    // qpow[v] = q^v, v = 0..r (direct sums at restarts)
    std::vector<double> invGeo; // invGeo[n-1] = 1 / sum_{k<n} q^k, n = 1..r+1 in-image taps
    int restart;                // vertical chains are recomputed directly every `restart` rows
};


/** AW's CPU weights of one guide image (aggregation_adaptive.cpp, made by adaptiveSupportWeights()
in aggregation_adaptive.simd.hpp): the unnormalised weight of a pixel pair is symmetric,
w(p, q) = w(q, p), so only the taps towards +x and +y are kept, as 16-bit fixed point
q = round(65535 w) (the centre tap, w = 1, is 65535 and not stored), with one float factor
per pixel and direction, 1 / (sum of its in-image taps' q): 4r + 8 bytes per pixel for both
directions instead of 2 (2r + 1) floats (r = 16: 72 against 264 bytes). */
struct AwWeights
{
    int r = -1;     //!< the radius they were made for (-1: none yet)
    Size size;      //!< the guide's size
    int Wp = 0;     //!< the width padded to a multiple of 16 pixels
    /** The image row of row 0 of every Mat below: the weights of a band of rows (the band
    form, AdaptiveWeightsAggregator::setWeightMemoryLimit) hold rows row0 .. row0 + rows - 1,
    of which only those a band's passes read are made; 0 for a whole image. */
    int row0 = 0;
    const ushort* qHRow(int y) const { return qH.ptr<ushort>(y - row0); }
    const ushort* qVRow(int y) const { return qV.ptr<ushort>(y - row0); }
    const float* nHRow(int y) const { return nH.ptr<float>(y - row0); }
    const float* nVRow(int y) const { return nV.ptr<float>(y - row0); }
    /** Row y: r segments of Wp + r ushorts; element r + x of segment u - 1 is q of the pair
    (x, y), (x + u, y), for x in [-r, Wp); 0 where either pixel lies outside the image. */
    Mat qH;
    //! Row y: r segments of Wp ushorts; element x of segment v - 1 is q of (x, y), (x, y + v), 0 if y + v >= H.
    Mat qV;
    //! H x Wp floats: 1 / (65535 + the q of every in-image tap), horizontal and vertical; 0 for x >= W.
    Mat nH, nV;
};
//! The fixed-point scale of AwWeights: the centre tap's q.
const int kAwOne = 65535;

} // namespace detail
}} // namespace cv::stereoview
#endif
