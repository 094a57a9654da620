// This file is part of the stereoview module.
// Unified hole handling (paper 3.4.3), internal: the device form (src/opencl/hole_handling.cl)
// that the public HoleHandler and the chain driver call.
#ifndef OPENCV_STEREOVIEW_SRC_HOLE_HANDLING_HPP
#define OPENCV_STEREOVIEW_SRC_HOLE_HANDLING_HPP
#include "precomp.hpp"
#include "ocl_runtime.hpp"

namespace cv {
namespace stereoview {
namespace detail {

/** Hole handling in place on the device: `view` and `viewDisparity` are filled where `hole`
is set. `validate`: check the disparities first (false, and the CPU path raises the error, on
a bad one); `lastBorderWidth` (optional) receives the Bw used; `fillMethod`: a
HoleHandler::FillMethod; `boundarySmoothing`: HoleHandler::setBoundarySmoothing. */
bool handleHolesDevice(const UMat& left, const UMat& right, double s, UMat& view, const UMat& hole,
                       UMat& viewDisparity, int borderWidth, double gapThreshold, bool validate, int* lastBorderWidth,
                       int fillMethod, bool boundarySmoothing);

/** HoleHandler::handle() in place on UMat view / viewDisparity; `lastBorderWidth` (optional)
receives the Bw used. False: the CPU path runs. */
CV_EXPORTS bool ocl_handleHoles(InputArray left, InputArray right, double s, InputOutputArray view, InputArray holeMask,
                     InputOutputArray viewDisparity, int borderWidth, double gapThreshold, int* lastBorderWidth,
                     int fillMethod = HoleHandler::FILL_FROM_CAMERAS, bool boundarySmoothing = false);

// ---- the CPU scan of the rows (hole_handling.simd.hpp) and its callers share these ----

//! A run [a, b) of non-confident pixels with the statistics of its two sides.
struct HoleRun
{
    int a, b;
    bool hasL, hasR;
    float dL, dR;     // 3,2,1-weighted disparities
    float nL, nR;     // nearest confident disparities D(a-1), D(b)
    float cL[3], cR[3]; // 3,2,1-weighted colours of the view
};

struct HoleRowInfo
{
    std::vector<HoleRun> runs;
    float maxConfident = -1.f;
    int badX = -1; // first invalid disparity value on the row
    /** runs.push_back(r), defined in hole_handling.cpp: the vector's growth is then compiled
    once, for the baseline. An instantiation in each variant would be compiled with that
    variant's instruction set (AVX moves), and the linker keeps any one of the copies. */
    void addRun(const HoleRun& r);
};

} // namespace detail
}} // namespace cv::stereoview
#endif
