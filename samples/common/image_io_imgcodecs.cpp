// stereoview_io's readers on OpenCV's imgcodecs, for the in-tree build (the ocv_define_module
// branch of CMakeLists.txt compiles this file into the test and perf binaries; the standalone
// build uses image_io.cpp on OpenImageIO). Same results on the module's data: 8-bit PNG/PGM,
// palette PNGs expanded (readGray keeps the first channel, as image_io.cpp does: R).
// Only what the tests and benchmarks call: readImage, readGray.
#include "image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace stereoview_io {

static cv::Mat readUnchanged(const std::string& path)
{
    cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (m.empty())
        CV_Error_(cv::Error::StsError, ("cannot read image '%s' (missing, truncated or corrupt?)", path.c_str()));
    return m;
}

cv::Mat readImage(const std::string& path, bool keepFloat)
{
    cv::Mat m = readUnchanged(path);
    if (m.depth() == CV_32F && !keepFloat)
        m.convertTo(m, CV_8U, 255.0);
    else if (m.depth() == CV_16U)
        m.convertTo(m, CV_8U, 1.0 / 257.0);
    cv::Mat out;
    if (m.channels() == 2)
        cv::extractChannel(m, out, 0); // grey + alpha
    else if (m.channels() == 4)
        cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
    else
        out = m;
    return out;
}

cv::Mat readGray(const std::string& path)
{
    cv::Mat m = readUnchanged(path);
    cv::Mat g;
    // imgcodecs gives B, G, R(, A): image_io.cpp's first channel is R.
    cv::extractChannel(m, g, m.channels() >= 3 ? 2 : 0);
    g.convertTo(g, CV_32F);
    return g;
}

} // namespace stereoview_io
