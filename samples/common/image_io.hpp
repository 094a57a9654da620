// Image I/O for the samples, tests and benchmarks, through OpenImageIO.
// Not part of the library: stereoview itself takes and returns cv::Mat / cv::UMat only.
#ifndef STEREOVIEW_SAMPLES_IMAGE_IO_HPP
#define STEREOVIEW_SAMPLES_IMAGE_IO_HPP

#include <opencv2/core.hpp>
#include <string>

namespace stereoview_io {

/** Reads an image (PNG, PPM/PGM, TIFF, EXR, palette PNGs included) as CV_8UC3 (BGR) or
CV_8UC1, or as CV_32FC1/3 for float files when `keepFloat`. Throws cv::Exception naming
the path on unreadable, truncated or corrupt files. */
cv::Mat readImage(const std::string& path, bool keepFloat = false);

/** Reads a grey image (e.g. a ground-truth disparity) as CV_32FC1 holding the stored values
(0..255 for 8-bit files, 0..65535 for 16-bit). */
cv::Mat readGray(const std::string& path);

/** Writes an image: 8-bit or 16-bit for PNG/PPM/PGM/TIFF (from CV_8U / CV_16U), float for
.exr / .pfm. BGR input is written as RGB. Writes to a temporary file first and renames it,
so a failure never leaves a partial file over an existing one. */
void writeImage(const std::string& path, const cv::Mat& image);

/** Checks before any work that `path` can be written: a writer exists for its extension and
its directory exists. Throws cv::Exception naming the path otherwise. */
void checkWritable(const std::string& path);

//! True when the path names a float format (.exr, .pfm).
bool isFloatFormat(const std::string& path);

} // namespace stereoview_io
#endif
