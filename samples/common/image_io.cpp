#include "image_io.hpp"

#include <OpenImageIO/imageio.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace stereoview_io {

namespace {
std::string lowerExt(const std::string& path)
{
    const size_t dot = path.find_last_of('.');
    std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
    std::transform(e.begin(), e.end(), e.begin(), ::tolower);
    return e;
}
// A readable message for the common failures before OIIO sees the file: OIIO's own message
// for a zero-byte PNG is "Not a PNG file", which hides the cause.
void checkReadable(const std::string& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
        CV_Error_(cv::Error::StsObjectNotFound, ("cannot open image '%s': no such file", path.c_str()));
    if (fs::is_directory(st))
        CV_Error_(cv::Error::StsBadArg, ("cannot open image '%s': it is a directory", path.c_str()));
    const auto size = fs::file_size(path, ec);
    if (!ec && size == 0)
        CV_Error_(cv::Error::StsBadArg, ("cannot open image '%s': the file is empty (0 bytes)", path.c_str()));
}

std::unique_ptr<OIIO::ImageInput> openInput(const std::string& path)
{
    checkReadable(path);
    auto in = OIIO::ImageInput::open(path);
    if (!in)
        CV_Error_(cv::Error::StsError, ("cannot open image '%s' (unknown format or corrupt header): %s", path.c_str(),
                                        OIIO::geterror().c_str()));
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
        CV_Error_(cv::Error::StsError, ("image '%s' has no pixels or is not a 2-D image", path.c_str()));
    return in;
}
// OIIO 2.4 reads PFM but has no PFM writer: write it here (little endian, rows bottom-up).
bool writePFM(const std::string& path, const cv::Mat& img)
{
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f)
        return false;
    cv::Mat fl;
    img.convertTo(fl, CV_32F);
    bool ok = std::fprintf(f, "%s\n%d %d\n-1.0\n", fl.channels() == 1 ? "Pf" : "PF", fl.cols, fl.rows) > 0;
    const size_t rowBytes = (size_t)fl.cols * fl.channels() * sizeof(float);
    for (int y = fl.rows - 1; ok && y >= 0; y--)
        ok = std::fwrite(fl.ptr(y), 1, rowBytes, f) == rowBytes;
    ok = (std::fclose(f) == 0) && ok;
    return ok;
}
} // namespace

bool isFloatFormat(const std::string& path)
{
    const std::string e = lowerExt(path);
    return e == "exr" || e == "pfm";
}

void checkWritable(const std::string& path)
{
    namespace fs = std::filesystem;
    if (path.empty())
        CV_Error(cv::Error::StsBadArg, "empty output file name");
    const fs::path p(path);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        CV_Error_(cv::Error::StsObjectNotFound, ("cannot write '%s': directory '%s' does not exist", path.c_str(),
                                                 dir.string().c_str()));
    if (fs::is_directory(p, ec))
        CV_Error_(cv::Error::StsBadArg, ("cannot write '%s': it is a directory", path.c_str()));
    if (lowerExt(path) == "pfm")
        return;
    if (!OIIO::ImageOutput::create(path))
        CV_Error_(cv::Error::StsBadArg, ("cannot write '%s': no image writer for the extension '.%s' "
                                         "(use e.g. .png, .ppm/.pgm, .tif, .exr, .pfm)",
                                         path.c_str(), lowerExt(path).c_str()));
}

cv::Mat readImage(const std::string& path, bool keepFloat)
{
    auto in = openInput(path);
    const OIIO::ImageSpec& spec = in->spec();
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
    auto in = openInput(path);
    const OIIO::ImageSpec& spec = in->spec();
    const int nc = spec.nchannels;
    cv::Mat buf(spec.height, spec.width, CV_MAKETYPE(CV_32F, nc));
    // Read as float, then rescale back to the stored integer values (OIIO normalises to 0..1).
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, buf.data))
        CV_Error_(cv::Error::StsError, ("cannot read image '%s' (truncated or corrupt?): %s", path.c_str(), in->geterror().c_str()));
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
    // Convert into a new buffer: an in-place cvtColor on a header copy would swap the
    // caller's channels too.
    cv::Mat img;
    if (image.channels() == 3)
        cv::cvtColor(image, img, cv::COLOR_BGR2RGB);
    else if (image.channels() == 4)
        cv::cvtColor(image, img, cv::COLOR_BGRA2RGBA);
    else
        img = image.isContinuous() ? image : image.clone();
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
    // The pid keeps two processes writing the same name from sharing a temporary file.
    const std::string tmp = dir + ".tmp-" + std::to_string((long)getpid()) + "-" + base;
    if (lowerExt(path) == "pfm")
    {
        if (img.channels() != 1 && img.channels() != 3)
            CV_Error_(cv::Error::StsUnsupportedFormat, ("cannot write '%s': PFM holds 1 or 3 channels", path.c_str()));
        if (!writePFM(tmp, img))
        {
            std::remove(tmp.c_str());
            CV_Error_(cv::Error::StsError, ("cannot write '%s' (directory missing or disk full?)", path.c_str()));
        }
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
        {
            std::remove(tmp.c_str());
            CV_Error_(cv::Error::StsError, ("cannot write '%s' (rename failed)", path.c_str()));
        }
        return;
    }
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
        CV_Error_(cv::Error::StsError, ("cannot write '%s': no writer for this format (%s)", path.c_str(), OIIO::geterror().c_str()));
    OIIO::ImageSpec spec(img.cols, img.rows, img.channels(), td);
    if (!out->open(tmp, spec) || !out->write_image(td, img.data) || !out->close())
    {
        std::string err = out->geterror();
        if (err.empty())
            err = OIIO::geterror();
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
