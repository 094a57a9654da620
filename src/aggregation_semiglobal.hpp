// This file is part of the stereoview module.
// Semi-global aggregation (SGM), internal: the path aggregation itself (driven directly by the
// tests); the aggregator reaches the front end through VolumeAggregation (aggregation.hpp).
#ifndef OPENCV_STEREOVIEW_AGGREGATION_SEMIGLOBAL_HPP
#define OPENCV_STEREOVIEW_AGGREGATION_SEMIGLOBAL_HPP

#include "aggregation.hpp"
#include "matching_cost.hpp" // CostSettings

namespace cv {
namespace stereoview {
namespace detail {

//! The cost of lanes that never win a minimum (the padding lanes d >= S, the slot guards), on
//! the CPU (aggregation_semiglobal.simd.hpp) and in the device pad mask.
const ushort kSgmInf = 0xFFFF;

//! SGM parameters, validated by the aggregator.
struct SgmParams
{
    int S = 1;          //!< disparities 0..S-1
    int P1 = 64, P2 = 2048;
    double gradientScale = 64.0;
    int numPaths = 8;
};

/** The semi-global aggregator's matching cost at view position s: `cost` (CostSettings: the TAD
of the colour planes, blended with the TAD of the luma derivative, made per block by
lumaDerivativeRows(), when its weight is > 0), then an optional box of radius R. */
struct SgmCostInputs
{
    const Mat* left = nullptr;  //!< the images (8U or 32F, 1 or 3 channels)
    const Mat* right = nullptr;
    int pad = 0;                //!< replicated columns of their float planes (ImagePlanes::pad)
    uint64 call = 0;            //!< unique per call: names the block rows a worker converted
    double s = 0.0;
    int S = 1, R = 0;
    CostSettings cost;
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
thread count. `costCache` (optional): made H x W*Sp bytes; the first pass keeps the cost of
every block there and the second pass reads it (the source is asked once per block, not
twice); the result is the same. */
CV_EXPORTS void semiGlobalAggregate(const SgmCostSource& source, const Mat& guide, const SgmParams& p, Mat& volume,
                         Mat& disparity, Mat* costCache = nullptr);

} // namespace detail
}} // namespace cv::stereoview
#endif
