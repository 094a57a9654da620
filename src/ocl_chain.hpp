// This file is part of the stereoview module.
// OpenCL device path of the functional chain (paper Fig. 2): one host function per stage,
// kernels in src/opencl/<stage>.cl. Every public entry point calls its function through
// CV_OCL_RUN(<outputs are UMat>, ocl_xxx(...)) in front of the CPU code; a function returns
// false (and the CPU code runs) when a kernel does not build or run, or the input is of a
// kind the kernels do not take. Inside ocl_synthesize() / ocl_estimateFrontEnd() the data
// stays in device buffers from the input images to the view.
#ifndef OPENCV_STEREOVIEW_OCL_CHAIN_HPP
#define OPENCV_STEREOVIEW_OCL_CHAIN_HPP

#include "precomp.hpp"
#include "disparity_estimation.hpp"

/* CV_OCL_RUN as in OpenCV's opencv2/core/opencl/ocl_defs.hpp (an OpenCV build has it; the
   installed copy of that header includes "cvconfig.h" by a path that does not resolve, so a
   standalone build defines it here): run `func` when OpenCL is in use and `condition` holds,
   return on success, fall through to the CPU code on false or on a cv::Exception. The
   condition comes first so that Mat-only callers never initialise OpenCL.
   The cv::ocl API exists in every OpenCV build (without OpenCL, useOpenCL() is false), so
   the device path is compiled unconditionally. */
#ifndef CV_OCL_RUN
#define CV_OCL_RUN(condition, func)                                                                \
    try                                                                                            \
    {                                                                                              \
        if ((condition) && cv::ocl::useOpenCL() && (func))                                         \
            return;                                                                                \
    }                                                                                              \
    catch (const cv::Exception&)                                                                   \
    {                                                                                              \
    }
#endif

namespace cv {
namespace stereoview {
namespace detail {

/** Number of OpenCL kernels this module has enqueued successfully since the process started
(all stages, all threads). Tests compare it before and after a call to prove the device path
ran. */
CV_EXPORTS int64 oclKernelLaunches();

//! TruncatedAbsoluteDifference::compute(): one cost plane (CV_32FC1 UMat).
bool ocl_tadCost(InputArray left, InputArray right, int disparity, double s, int truncation, OutputArray cost);

//! CostAggregator::aggregate() of a module aggregator on one CV_32FC1 plane.
bool ocl_aggregate(const CostAggregator& aggregator, InputArray cost, OutputArray aggregated);

//! selectWinnerTakesAll(): running-minimum update in place.
bool ocl_selectWinnerTakesAll(InputArray cost, int disparity, InputOutputArray bestCost,
                              InputOutputArray bestDisparity);

//! refineDisparityMedian(): 3x3 median, border replicated.
bool ocl_refineDisparityMedian(InputArray disparity, OutputArray refined);

/** Front end on validated input (DisparityEstimator::compute()): guide preparation, the
packed plane sweep (eight disparities per float8: cost -> aggregation -> WTA), median. */
bool ocl_estimateFrontEnd(InputArray left, InputArray right, double s, int numDisparities, int truncation,
                          CostAggregator& aggregator, bool median, OutputArray disparity,
                          FrontEndTimes* times = nullptr);

//! ForwardWarper::warp() (`source`: ForwardWarper::Source).
bool ocl_forwardWarp(InputArray left, InputArray right, InputArray disparity, double s, int source,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);

//! InverseWarper::warp() with hole detection (threshold l).
bool ocl_inverseWarp(InputArray left, InputArray right, InputArray disparity, double s, double colorThreshold,
                     OutputArray view, OutputArray holeMask, OutputArray viewDisparity);

/** HoleHandler::handle() in place on UMat view / viewDisparity; `lastBorderWidth` (optional)
receives the Bw used. */
bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray view, InputArray holeMask,
                     InputOutputArray viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth);

/** ViewSynthesizer::synthesize() after its prepare(): front end, warping, hole handling on
the device; fills `times` (stage boundaries are synchronised so that the times are real). */
bool ocl_synthesize(const ViewSynthesizer& synthesizer, InputArray left, InputArray right, double s,
                    OutputArray view, OutputArray disparity, OutputArray holeMask, StageTimes& times);

/** ViewSynthesizer::synthesizeViews() after its prepare(), for a std::vector<UMat> `views`:
forward mode runs the front end once (D0, s = 0) and warps + fills every view from it; inverse
mode runs the front end at each s. Each view is written into views.getUMatRef(i). Fills the
stage sums of `times` (its rangeEstimation is kept) only on success; returns false (nothing
of the inputs written) when `views` is not a vector of UMat or a view aliases an input. */
bool ocl_synthesizeViews(const ViewSynthesizer& synthesizer, InputArray left, InputArray right,
                         const std::vector<double>& positions, OutputArrayOfArrays views, StageTimes& times);

/** AdaptiveWeightsAggregator on the device, per aggregator instance (the caller owns the
buffers, unlike the front end's per-thread ones): the normalised AW weights of `guide`
(CV_8U/CV_32F, 1 or 3 channels, as given to setGuideImage()) by `aw_weights`, layout
[y*K + k][x] with K = 2*radius+1 rows per image row. */
bool ocl_awWeights(const UMat& guide, int radius, double gammaColor, double gammaProximity, UMat& wH, UMat& wV);

//! `aw_horizontal` + `aw_vertical` (NPACK = 1) of one CV_32FC1 plane with ocl_awWeights() weights.
bool ocl_awAggregate(const UMat& cost, const UMat& wH, const UMat& wV, int radius, UMat& out);

} // namespace detail
}} // namespace cv::stereoview
#endif
