#include "image_io.hpp"

#include <OpenImageIO/imageio.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <algorithm>

namespace stereoview_io {

namespace {
std::string lowerExt(const std::string& path)
{
    const size_t dot = path.find_last_of('.');
    std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
    std::transform(e.begin(), e.end(), e.begin(), ::tolower);
    return e;
}
} // namespace

bool isFloatFormat(const std::string& path)
{
    const std::string e = lowerExt(path);
    return e == "exr" || e == "pfm";
}

cv::Mat readImage(const std::string& path, bool keepFloat)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        CV_Error_(cv::Error::StsError, ("cannot open image '%s': %s", path.c_str(), OIIO::geterror().c_str()));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        CV_Error_(cv::Error::StsError, ("image '%s' has no pixels", path.c_str()));
    const bool isFloat = spec.format == OIIO::TypeDesc::FLOAT || spec.format == OIIO::TypeDesc::HALF;
    const bool asFloat = keepFloat && isFloat;
    const int nc = spec.nchannels;
    cv::Mat buf(spec.height, spec.width, CV_MAKETYPE(asFloat ? CV_32F : CV_8U, nc));
    const bool ok = in->read_image(0, 0, 0, nc, asFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8, buf.data);
    if (!ok)
    {
        const std::string err = in->geterror();
        CV_Error_(cv::Error::StsError, ("cannot read image '%s' (truncated or corrupt?): %s", path.c_str(), err.c_str()));
    }
    in->close();
    cv::Mat out;
    if (nc == 1)
        out = buf;
    else if (nc == 2)
        cv::extractChannel(buf, out, 0); // grey + alpha
    else if (nc == 3)
        cv::cvtColor(buf, out, cv::COLOR_RGB2BGR);
    else
        cv::cvtColor(buf, out, cv::COLOR_RGBA2BGR);
    return out;
}

cv::Mat readGray(const std::string& path)
{
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        CV_Error_(cv::Error::StsError, ("cannot open image '%s': %s", path.c_str(), OIIO::geterror().c_str()));
    const OIIO::ImageSpec& spec = in->spec();
    const int nc = spec.nchannels;
    cv::Mat buf(spec.height, spec.width, CV_MAKETYPE(CV_32F, nc));
    // Read as float, then rescale back to the stored integer values (OIIO normalises to 0..1).
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, buf.data))
        CV_Error_(cv::Error::StsError, ("cannot read image '%s': %s", path.c_str(), in->geterror().c_str()));
    in->close();
    cv::Mat g;
    cv::extractChannel(buf, g, 0);
    double scale = 1.0;
    if (spec.format == OIIO::TypeDesc::UINT8) scale = 255.0;
    else if (spec.format == OIIO::TypeDesc::UINT16) scale = 65535.0;
    g.convertTo(g, CV_32F, scale);
    if (scale > 1.0)
        g.forEach<float>([](float& v, const int*) { v = std::round(v); });
    return g;
}

void writeImage(const std::string& path, const cv::Mat& image)
{
    CV_Assert(!image.empty());
    cv::Mat img = image;
    if (img.channels() == 3)
        cv::cvtColor(img, img, cv::COLOR_BGR2RGB);
    else if (img.channels() == 4)
        cv::cvtColor(img, img, cv::COLOR_BGRA2RGBA);
    img = img.isContinuous() ? img : img.clone();
    OIIO::TypeDesc td;
    switch (img.depth())
    {
    case CV_8U: td = OIIO::TypeDesc::UINT8; break;
    case CV_16U: td = OIIO::TypeDesc::UINT16; break;
    case CV_32F: td = OIIO::TypeDesc::FLOAT; break;
    default: CV_Error_(cv::Error::StsUnsupportedFormat, ("cannot write depth %d to '%s'", img.depth(), path.c_str()));
    }
    // Temporary name keeps the extension so OIIO picks the format.
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    const std::string tmp = dir + ".tmp-" + base;
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        CV_Error_(cv::Error::StsError, ("cannot write '%s': no writer for this format (%s)", path.c_str(), OIIO::geterror().c_str()));
    OIIO::ImageSpec spec(img.cols, img.rows, img.channels(), td);
    if (!out->open(tmp, spec) || !out->write_image(td, img.data) || !out->close())
    {
        const std::string err = out->geterror();
        std::remove(tmp.c_str());
        CV_Error_(cv::Error::StsError, ("cannot write '%s': %s", path.c_str(), err.c_str()));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
    {
        std::remove(tmp.c_str());
        CV_Error_(cv::Error::StsError, ("cannot write '%s' (rename failed)", path.c_str()));
    }
}

} // namespace stereoview_io
