// This file is part of the stereoview module.
// Semi-global aggregation (SGM): the whole-volume hook the front end calls instead of the
// per-plane sweep, and the path aggregation itself (driven directly by the tests).
#ifndef OPENCV_STEREOVIEW_AGGREGATION_SEMIGLOBAL_HPP
#define OPENCV_STEREOVIEW_AGGREGATION_SEMIGLOBAL_HPP

#include "precomp.hpp"

namespace cv {
namespace stereoview {
namespace detail {

/** An aggregator that needs the whole disparity range at once (SGM) and cannot stream plane
by plane: the front end (sweepDisparities) hands it the images and takes the raw WTA map. */
class VolumeAggregation
{
public:
    virtual ~VolumeAggregation() {}
    /** Cost, aggregation and WTA (ties to the smaller d) of disparities 0..S-1 at view position
    s; `rawDisparity` CV_32F of the image size. The guide is the one given to setGuideImage()
    (the front end gives it I0); throws when it is missing or of another size. */
    virtual void estimateWinners(const ImagePlanes& left, const ImagePlanes& right, double s, int S,
                                 int truncation, Mat& rawDisparity) const = 0;
};

//! The VolumeAggregation behind an aggregator, nullptr for the streaming ones.
inline const VolumeAggregation* volumeAggregation(const CostAggregator* aggregator)
{
    return dynamic_cast<const VolumeAggregation*>(aggregator);
}

//! SGM parameters, validated by the aggregator.
struct SgmParams
{
    int S = 1;          //!< disparities 0..S-1
    int P1 = 64, P2 = 2048;
    double gradientScale = 64.0;
    int numPaths = 8;
};

//! Disparity lanes per 16-bit vector and the padded range.
inline int sgmPaddedRange(int S) { return (S + 15) / 16 * 16; }

/** Source of the 8-bit cost rows, in blocks of rows: row(y)[x * Sp + d] for d < S (lanes
S..Sp-1 are ignored), Sp = sgmPaddedRange(S). The aggregation asks for the blocks
[k*B, min(H, (k+1)*B)) top to bottom, then bottom to top (the same blocks again). */
class SgmCostSource
{
public:
    virtual ~SgmCostSource() {}
    //! Rows per block B.
    virtual int blockRows() const = 0;
    //! Independent parts of a block (e.g. groups of disparities), run as separate tasks.
    virtual int blockParts() const { return 1; }
    /** Fills part `part` of block `k` into `buffer` (B x W*Sp bytes, row y at (y - k*B)); the
    parts together fill every lane d < S of the block's rows. */
    virtual void computeBlock(int k, int part, Mat& buffer) const = 0;
};

/** Path aggregation and WTA. `guide`: CV_8UC1 H x W. Output: `volume` CV_16UC1
H x W*Sp, the summed path costs (lanes >= S undefined), and `disparity` CV_32F, the WTA
over d < S with ties to the smaller d. Integer arithmetic: the result does not depend on the
thread count. */
void semiGlobalAggregate(const SgmCostSource& source, const Mat& guide, const SgmParams& p, Mat& volume,
                         Mat& disparity);

} // namespace detail
}} // namespace cv::stereoview
#endif
