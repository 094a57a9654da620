// Shared helpers of the stereoview samples: command-line parsing, Middlebury scene loading,
// disparity output. Header-only so that samples/CMakeLists.txt stays "one .cpp = one program".
#ifndef STEREOVIEW_SAMPLES_SAMPLE_COMMON_HPP
#define STEREOVIEW_SAMPLES_SAMPLE_COMMON_HPP

#include "image_io.hpp"

#include <opencv2/core.hpp>
#include <opencv2/stereoview.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace stereoview_samples {

namespace fs = std::filesystem;

//! Exit codes shared by the samples.
enum ExitCode { EXIT_OK = 0, EXIT_RUNTIME = 1, EXIT_USAGE = 2 };

//! A bad command line: printed with a hint to --help, exit code 2.
struct UsageError : std::runtime_error
{
    explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

// ------------------------------------------------------------------------------------------
// Command line: every option is "--name value" or "--name=value"; "--help"/"-h" is the only
// flag. Unknown options, repeated options, stray positional arguments and missing values are
// usage errors.
class Args
{
public:
    Args(int argc, char** argv, const std::set<std::string>& options)
    {
        for (int i = 1; i < argc; i++)
        {
            std::string a = argv[i];
            if (a == "--help" || a == "-h")
            {
                help_ = true;
                continue;
            }
            if (a.size() < 3 || a.compare(0, 2, "--") != 0)
                throw UsageError("unexpected argument '" + a + "' (options start with --)");
            std::string name = a.substr(2), value;
            bool haveValue = false;
            const size_t eq = name.find('=');
            if (eq != std::string::npos)
            {
                value = name.substr(eq + 1);
                name = name.substr(0, eq);
                haveValue = true;
            }
            if (!options.count(name))
                throw UsageError("unknown option '--" + name + "'");
            if (!haveValue)
            {
                if (i + 1 >= argc)
                    throw UsageError("option '--" + name + "' needs a value");
                value = argv[++i];
            }
            if (values_.count(name))
                throw UsageError("option '--" + name + "' given twice");
            values_[name] = value;
        }
    }

    bool help() const { return help_; }
    bool has(const std::string& name) const { return values_.count(name) != 0; }
    bool empty() const { return values_.empty(); }

    std::string str(const std::string& name, const std::string& def = std::string()) const
    {
        auto it = values_.find(name);
        return it == values_.end() ? def : it->second;
    }

    long integer(const std::string& name, long def, long lo, long hi) const
    {
        if (!has(name))
            return def;
        const std::string v = str(name);
        errno = 0;
        char* end = nullptr;
        const long x = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || errno == ERANGE)
            throw UsageError("--" + name + " wants an integer, got '" + v + "'");
        if (x < lo || x > hi)
            throw UsageError("--" + name + " = " + v + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
        return x;
    }

    double real(const std::string& name, double def, double lo, double hi) const
    {
        if (!has(name))
            return def;
        const std::string v = str(name);
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(x))
            throw UsageError("--" + name + " wants a number, got '" + v + "'");
        if (x < lo || x > hi)
        {
            std::ostringstream os;
            os << "--" << name << " = " << v << " is outside [" << lo << ", " << hi << "]";
            throw UsageError(os.str());
        }
        return x;
    }

    std::string choice(const std::string& name, const std::string& def, const std::vector<std::string>& allowed) const
    {
        const std::string v = str(name, def);
        if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
            throw UsageError("--" + name + " = '" + v + "'; accepted: " + join(allowed, "|"));
        return v;
    }

    bool onOff(const std::string& name, bool def) const
    {
        const std::string v = choice(name, def ? "on" : "off", {"on", "off"});
        return v == "on";
    }

    static std::string join(const std::vector<std::string>& v, const std::string& sep)
    {
        std::string out;
        for (size_t i = 0; i < v.size(); i++)
            out += (i ? sep : std::string()) + v[i];
        return out;
    }

private:
    std::map<std::string, std::string> values_;
    bool help_ = false;
};

//! Splits "a,b,c" (empty items dropped).
inline std::vector<std::string> splitList(const std::string& s)
{
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty())
            out.push_back(item);
    return out;
}

//! The module's aggregators (its registry, cv::stereoview::getCostAggregatorNames()).
inline const std::vector<std::string>& aggregatorNames()
{
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const cv::String& a : cv::stereoview::getCostAggregatorNames())
            n.push_back(a);
        return n;
    }();
    return names;
}

//! "forward": D0 and D1 once, disparity-first rendering from both cameras
//! (DISPARITY_FIRST_WARPING); "splat": the paper's forward path (FORWARD_WARPING, D0 splat);
//! "inverse": INVERSE_WARPING.
inline int parseMode(const std::string& m)
{
    return m == "forward" ? cv::stereoview::DISPARITY_FIRST_WARPING
         : m == "splat"   ? cv::stereoview::FORWARD_WARPING
                          : cv::stereoview::INVERSE_WARPING;
}

inline const char* modeName(int mode)
{
    return mode == cv::stereoview::DISPARITY_FIRST_WARPING ? "forward"
         : mode == cv::stereoview::FORWARD_WARPING         ? "splat"
                                                           : "inverse";
}

// ------------------------------------------------------------------------------------------
// Input files: a readable message for missing, empty and non-regular files before OIIO sees
// them (OIIO's own message for a zero-byte PNG is "Not a PNG file", which hides the cause).
inline void checkInputFile(const std::string& path, const char* what)
{
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st))
        CV_Error_(cv::Error::StsObjectNotFound, ("%s '%s' does not exist", what, path.c_str()));
    if (fs::is_directory(st))
        CV_Error_(cv::Error::StsBadArg, ("%s '%s' is a directory, not an image file", what, path.c_str()));
    const auto size = fs::file_size(path, ec);
    if (!ec && size == 0)
        CV_Error_(cv::Error::StsBadArg, ("%s '%s' is empty (0 bytes)", what, path.c_str()));
}

inline cv::Mat readInputImage(const std::string& path, const char* what)
{
    checkInputFile(path, what);
    return stereoview_io::readImage(path);
}

// ------------------------------------------------------------------------------------------
// Middlebury scenes in the layouts of shared/data/middlebury/SOURCES.md.
struct Scene
{
    std::string name, dir, layout;
    std::string leftPath, centrePath, rightPath, leftDispPath, rightDispPath, centreDispPath;
    double dispScale = 1;            //!< stored grey value / dispScale = disparity in pixels (left/right pair)
    cv::Mat left, centre, right;     //!< images as read (BGR 8-bit or grey)
    cv::Mat trueLeft, trueRight;     //!< true D0, D1 in pixels (CV_32F, 0 = unknown); empty if absent
    cv::Mat trueCentre;              //!< true disparity of the centre view (Tsukuba only)
    double trueMaxDisparity = -1;    //!< largest known true disparity (pixels), -1 if no truth

    bool hasLeftRightTruth() const { return !trueLeft.empty() && !trueRight.empty(); }
};

namespace detail {
inline bool allExist(const std::string& dir, const std::vector<std::string>& names)
{
    for (const auto& n : names)
        if (!fs::is_regular_file(fs::path(dir) / n))
            return false;
    return true;
}
inline std::string firstExisting(const std::string& dir, const std::vector<std::string>& names)
{
    for (const auto& n : names)
        if (fs::is_regular_file(fs::path(dir) / n))
            return (fs::path(dir) / n).string();
    return std::string();
}
inline cv::Mat readDisparity(const std::string& path, double scale)
{
    checkInputFile(path, "true disparity");
    cv::Mat d = stereoview_io::readGray(path);
    d.convertTo(d, CV_32F, 1.0 / scale);
    return d;
}
} // namespace detail

//! Text naming the layouts and the files each expects (for error messages and --help).
inline std::string sceneLayoutsHelp()
{
    return "  Middlebury 2003 (teddy, cones): im2.png, im4.png (centre), im6.png [+ disp2.pgm, disp6.pgm; value/4]\n"
           "  Tsukuba: scene1.row3.col2.ppm, scene1.row3.col3.ppm (centre), scene1.row3.col4.ppm\n"
           "           [+ truedisp.row3.col3.pgm, centre-view truth; col2-col4 disparity = 2*value/16]\n"
           "  Venus: view1.png, view3.png (centre), view5.png [+ disp1__.png, disp5__.png; value/8]\n"
           "  2005/2006 half size, conesH: view1.png, view3.png (centre), view5.png\n"
           "           [+ disp1.png, disp5.png or disp1_.png, disp5_.png (Laundry); value/2]\n";
}

//! True when `dir` holds the three views of one of the known layouts.
inline bool isSceneDir(const std::string& dir)
{
    return detail::allExist(dir, {"im2.png", "im4.png", "im6.png"}) ||
           detail::allExist(dir, {"scene1.row3.col2.ppm", "scene1.row3.col3.ppm", "scene1.row3.col4.ppm"}) ||
           detail::allExist(dir, {"view1.png", "view3.png", "view5.png"});
}

/** Finds the files of a scene directory (any layout of SOURCES.md) and reads them. The three
views are required; the true disparities are optional (a warning is printed when absent).
Throws cv::Exception naming the expected files when the layout is unknown. */
inline Scene loadScene(const std::string& dirIn, bool verbose = true)
{
    using namespace detail;
    Scene sc;
    fs::path p(dirIn);
    if (!fs::is_directory(p))
        CV_Error_(cv::Error::StsObjectNotFound, ("scene directory '%s' does not exist", dirIn.c_str()));
    sc.dir = p.string();
    sc.name = p.filename().string();
    if (sc.name.empty() || sc.name == ".")
        sc.name = fs::absolute(p).lexically_normal().parent_path().filename().string();
    if (sc.name.empty() || sc.name == ".")
        sc.name = fs::absolute(p).lexically_normal().filename().string();
    const std::string d = sc.dir;
    auto at = [&](const char* n) { return (p / n).string(); };

    if (allExist(d, {"im2.png", "im4.png", "im6.png"}))
    {
        sc.layout = "middlebury2003";
        sc.leftPath = at("im2.png"); sc.centrePath = at("im4.png"); sc.rightPath = at("im6.png");
        sc.leftDispPath = firstExisting(d, {"disp2.pgm", "disp2.png"});
        sc.rightDispPath = firstExisting(d, {"disp6.pgm", "disp6.png"});
        sc.dispScale = 4;
    }
    else if (allExist(d, {"scene1.row3.col2.ppm", "scene1.row3.col3.ppm", "scene1.row3.col4.ppm"}))
    {
        sc.layout = "tsukuba";
        sc.leftPath = at("scene1.row3.col2.ppm"); sc.centrePath = at("scene1.row3.col3.ppm");
        sc.rightPath = at("scene1.row3.col4.ppm");
        sc.centreDispPath = firstExisting(d, {"truedisp.row3.col3.pgm"});
        sc.dispScale = 8; // 16 per one-column step, col2-col4 is two steps: 2*value/16
    }
    else if (allExist(d, {"view1.png", "view3.png", "view5.png"}) && allExist(d, {"disp1__.png", "disp5__.png"}))
    {
        sc.layout = "venus";
        sc.leftPath = at("view1.png"); sc.centrePath = at("view3.png"); sc.rightPath = at("view5.png");
        sc.leftDispPath = at("disp1__.png"); sc.rightDispPath = at("disp5__.png");
        sc.dispScale = 8;
    }
    else if (allExist(d, {"view1.png", "view3.png", "view5.png"}))
    {
        sc.layout = "middlebury2005";
        sc.leftPath = at("view1.png"); sc.centrePath = at("view3.png"); sc.rightPath = at("view5.png");
        sc.leftDispPath = firstExisting(d, {"disp1_.png", "disp1.png"});  // Laundry: unfilled disp1_.png
        sc.rightDispPath = firstExisting(d, {"disp5_.png", "disp5.png"});
        sc.dispScale = 2;
    }
    else
    {
        throw std::runtime_error("'" + dirIn + "' is not a recognised scene directory; expected the files of one of:\n" +
                                 sceneLayoutsHelp());
    }

    sc.left = readInputImage(sc.leftPath, "left view");
    sc.centre = readInputImage(sc.centrePath, "centre view");
    sc.right = readInputImage(sc.rightPath, "right view");
    if (sc.left.size() != sc.right.size() || sc.left.size() != sc.centre.size())
        CV_Error_(cv::Error::StsUnmatchedSizes, ("scene '%s': the left, centre and right views differ in size", dirIn.c_str()));
    // Mixed grey/colour views (e.g. one PGM among PPMs): bring all to colour.
    if (sc.left.channels() != sc.right.channels() || sc.left.channels() != sc.centre.channels())
    {
        for (cv::Mat* m : {&sc.left, &sc.centre, &sc.right})
            if (m->channels() == 1)
                cv::merge(std::vector<cv::Mat>{*m, *m, *m}, *m);
    }

    if (!sc.leftDispPath.empty() && !sc.rightDispPath.empty())
    {
        sc.trueLeft = readDisparity(sc.leftDispPath, sc.dispScale);
        sc.trueRight = readDisparity(sc.rightDispPath, sc.dispScale);
        if (sc.trueLeft.size() != sc.left.size() || sc.trueRight.size() != sc.left.size())
            CV_Error_(cv::Error::StsUnmatchedSizes, ("scene '%s': true disparities and views differ in size", dirIn.c_str()));
        double m0 = 0, m1 = 0;
        cv::minMaxLoc(sc.trueLeft, nullptr, &m0);
        cv::minMaxLoc(sc.trueRight, nullptr, &m1);
        sc.trueMaxDisparity = std::max(m0, m1);
    }
    else if (!sc.centreDispPath.empty())
    {
        sc.trueCentre = readDisparity(sc.centreDispPath, sc.dispScale);
        if (sc.trueCentre.size() != sc.left.size())
            CV_Error_(cv::Error::StsUnmatchedSizes, ("scene '%s': true disparity and views differ in size", dirIn.c_str()));
        cv::minMaxLoc(sc.trueCentre, nullptr, &sc.trueMaxDisparity);
    }
    else if (verbose)
    {
        std::cerr << "note: scene '" << sc.name << "' has no true disparities; nonocc and bad-pixel rates are skipped\n";
    }
    return sc;
}

/** Disparity range from the truth: disparities 0..S-1 must include the true maximum, and S is
rounded up to a multiple of 16 (the paper's GPU-friendly ranges), capped below the width. */
inline int numDisparitiesFromTruth(double trueMax, int width)
{
    int S = (int)std::ceil((std::floor(trueMax) + 1) / 16.0) * 16;
    S = std::max(S, 16);
    return std::min(S, width - 1);
}

// ------------------------------------------------------------------------------------------
/** Writes a disparity map (CV_32F pixels, negative = invalid):
- .exr / .pfm: float values in pixels as they are (invalid stays -1, the module's
  INVALID_DISPARITY); `scale` is not applied;
- other formats: round(value * scale), invalid -> 0; 8-bit when the largest value fits in
  255, else 16-bit (PNG, PGM, TIFF). Returns a short description of what was written. */
inline std::string writeDisparity(const std::string& path, const cv::Mat& disparity, double scale)
{
    CV_Assert(disparity.type() == CV_32FC1);
    if (stereoview_io::isFloatFormat(path))
    {
        stereoview_io::writeImage(path, disparity);
        return "float, pixels";
    }
    cv::Mat valid = disparity >= 0;
    double maxVal = 0;
    cv::minMaxLoc(disparity, nullptr, &maxVal, nullptr, nullptr, valid);
    const double top = std::round(maxVal * scale);
    if (top > 65535)
        CV_Error_(cv::Error::StsOutOfRange, ("disparity * scale reaches %.0f, beyond 16 bits; lower --scale or write .exr", top));
    const int depth = top > 255 ? CV_16U : CV_8U;
    cv::Mat out;
    disparity.convertTo(out, depth, scale); // saturate_cast rounds; negative (invalid) -> 0
    out.setTo(0, ~valid);
    std::ostringstream os;
    os << (depth == CV_8U ? "8-bit" : "16-bit") << ", value = disparity x " << scale;
    stereoview_io::writeImage(path, out);
    return os.str();
}

//! "out/view.png", 3 -> "out/view_03.png".
inline std::string numberedPath(const std::string& path, int index)
{
    fs::path p(path);
    char buf[16];
    std::snprintf(buf, sizeof buf, "_%02d", index);
    return (p.parent_path() / (p.stem().string() + buf + p.extension().string())).string();
}

//! Message of an exception for the user (cv::Exception's err without file/line noise).
inline std::string errorText(const std::exception& e)
{
    auto ce = dynamic_cast<const cv::Exception*>(&e);
    if (!ce)
        return e.what();
    if (ce->err.empty())
        return ce->what();
    // OpenCV prefixes every line of a multi-line message with "> ": undo that.
    std::istringstream in(ce->err);
    std::string line, out;
    while (std::getline(in, line))
    {
        if (line.compare(0, 2, "> ") == 0)
            line = line.substr(2);
        else if (line == ">")
            line.clear();
        out += (out.empty() ? "" : "\n") + line;
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == ' '))
        out.pop_back();
    return out;
}

//! Runs a sample's main body with the shared error policy: usage errors -> 2, others -> 1.
template <class Body>
int runSample(const char* program, Body body)
{
    try
    {
        return body();
    }
    catch (const UsageError& e)
    {
        std::cerr << program << ": " << e.what() << "\n" << "Try '" << program << " --help'.\n";
        return EXIT_USAGE;
    }
    catch (const std::exception& e)
    {
        std::cerr << program << ": error: " << errorText(e) << "\n";
        return EXIT_RUNTIME;
    }
    catch (...)
    {
        std::cerr << program << ": unknown error\n";
        return EXIT_RUNTIME;
    }
}

} // namespace stereoview_samples
#endif
