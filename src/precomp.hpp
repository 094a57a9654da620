// This file is part of the stereoview module.
// Internal helpers shared by the stages; nothing here is public API.
#ifndef OPENCV_STEREOVIEW_PRECOMP_HPP
#define OPENCV_STEREOVIEW_PRECOMP_HPP

#include "opencv2/stereoview.hpp"
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/core/ocl.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <vector>

// OpenCV's trace macro lives in its private headers (absent from Debian's packages).
#ifndef CV_INSTRUMENT_REGION
#define CV_INSTRUMENT_REGION()
#endif

namespace cv {
namespace stereoview {
namespace detail {

//! Luma weights g of eq. 6, in OpenCV's B, G, R channel order.
static const float kLumaB = 0.114f, kLumaG = 0.587f, kLumaR = 0.299f;

/** Validates a stereo pair: non-empty, same size and type, depth CV_8U or CV_32F,
1 or 3 channels, finite float pixels. `what` names the pair in messages. */
void checkImagePair(InputArray left, InputArray right);
//! Validates one image with the module's conventions; `name` appears in the message.
void checkImage(InputArray image, const char* name);
//! s must be finite and in [0, 1].
void checkViewPosition(double s, const char* name = "s");
//! t in 1..255.
void checkTruncation(int truncation);
//! Odd window size >= 1 that fits the image (when `imageSize` is non-empty).
void checkWindowSize(int windowSize, const char* name, Size imageSize = Size());
//! S: 0 (estimate) or 1..width-1.
void checkNumDisparities(int numDisparities, int width, bool allowZero = true);

/** An image as float planes (one per channel, values 0..255), the form every CPU stage
reads. Colour images keep B, G, R planes. */
struct ImagePlanes
{
    std::vector<Mat> planes; // CV_32FC1 each
    int rows() const { return planes.empty() ? 0 : planes[0].rows; }
    int cols() const { return planes.empty() ? 0 : planes[0].cols; }
    int channels() const { return (int)planes.size(); }
    Size size() const { return planes.empty() ? Size() : planes[0].size(); }
};
void toPlanes(InputArray image, ImagePlanes& out);
//! Grey (luma) image as CV_32FC1, 0..255.
void toLuma(InputArray image, Mat& luma);

/** Converts a disparity map (CV_32FC1 pixels or CV_16SC1 x16) to CV_32FC1 pixels with
INVALID_DISPARITY for unknown. Throws for NaN/Inf, negative values other than
INVALID_DISPARITY, and values >= maxDisparity when maxDisparity > 0. */
void toDisparity32F(InputArray disparity, Mat& out, const char* name, Size expectedSize,
                    float maxDisparity = 0.f);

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
};

//! Runs a BandAggregation over a whole plane (the public CostAggregator::aggregate()).
void aggregatePlane(const BandAggregation& agg, InputArray cost, OutputArray aggregated);
//! Number of output rows per band for a given support radius and image.
int bandHeight(int rows, int radius);

//! Box sum over a clipped window, renormalised (SQ): shared by SQ and SH.
void boxAggregateBand(const Mat& cost, int costRow0, int y0, int y1, int radius, Mat& out,
                      BandScratch& scratch, int scratchBase = 0);

/** One TAD cost row: cost[x] for x in [0, W) of image row y, disparity d, view position s.
Shared by TruncatedAbsoluteDifference::compute() and the estimator's plane sweep. */
void tadCostRow(const ImagePlanes& left, const ImagePlanes& right, int y, int d, double s,
                int truncation, float* cost);

//! Aggregator implementation behind a public CostAggregator (nullptr for foreign ones).
const BandAggregation* bandAggregation(const CostAggregator* aggregator);

} // namespace detail
}} // namespace cv::stereoview

#endif
