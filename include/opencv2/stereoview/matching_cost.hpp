// This file is part of the stereoview module.
#ifndef OPENCV_STEREOVIEW_MATCHING_COST_HPP
#define OPENCV_STEREOVIEW_MATCHING_COST_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace stereoview {

//! @addtogroup stereoview
//! @{

//! Marks a pixel without a disparity in every `CV_32F` disparity map of this module.
static const float INVALID_DISPARITY = -1.f;

/** @brief Truncated absolute difference matching cost (paper eq. 5-6).

\f[C(x,y,d) = \frac{255}{t}\,\min\big(g\cdot|I_0(x+sd,y) - I_1(x-(1-s)d,y)|,\ t\big)\f]

with the absolute difference taken per channel and `g = (0.299, 0.587, 0.114)` applied to
R, G, B (grey images: the plain absolute difference). Fractional sample positions
(`s*d` not integer) are linearly interpolated; positions outside the image replicate the
border pixel. The cost lies in [0, 255] whatever `t` is.
*/
class CV_EXPORTS_W TruncatedAbsoluteDifference : public Algorithm
{
public:
    /** @brief One cost plane.
    @param left  I0, see the module conventions for accepted types.
    @param right I1, same size and type as `left`.
    @param disparity d, >= 0 and < image width.
    @param s view position in [0, 1]: 0 for the left-view disparity of forward warping.
    @param cost output, `CV_32FC1`, size of the inputs.
    */
    CV_WRAP virtual void compute(InputArray left, InputArray right, int disparity, double s,
                                 OutputArray cost) const = 0;

    //! Truncation t, 1..255 (default 32).
    CV_WRAP virtual int getTruncation() const = 0;
    CV_WRAP virtual void setTruncation(int truncation) = 0;

    //! @param truncation t in 1..255.
    CV_WRAP static Ptr<TruncatedAbsoluteDifference> create(int truncation = 32);
};

//! @}

}} // namespace cv::stereoview
#endif
