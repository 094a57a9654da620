// The scenes of opencv_perf_stereoview (both frameworks): the bundled Teddy pair, Middlebury
// scenes from $STEREOVIEW_DATA or ../shared/data/middlebury, rendered synthetic pairs. In
// OpenCV's tree this file also holds main() (STEREOVIEW_PERF_MAIN, perf_precomp.hpp).
#include "perf_precomp.hpp"
#include "scene.hpp"
#include "image_io.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

namespace stereoview_perf {

static std::string middleburyDir()
{
    const char* env = std::getenv("STEREOVIEW_DATA");
    return env && *env ? std::string(env) : std::string(STEREOVIEW_DEFAULT_DATA);
}
static bool exists(const std::string& p) { return std::ifstream(p).good(); }

//! A textured layered scene of any size with disparities up to 0.95*S (test/scene.hpp).
static void renderSynthetic(cv::Size size, int S, ScenePair& sc)
{
    stereoview_test::Scene s;
    s.size = size;
    s.channels = 3;
    const double W = size.width, H = size.height;
    // slanted background 0.1S..0.3S, three fronto-parallel boxes up to 0.95S
    s.layers.push_back({ cv::Rect2d(0, 0, 0, 0), 0.1 * S, 0.2 * S / W, 11u });
    s.layers.push_back({ cv::Rect2d(0.15 * W, 0.15 * H, 0.3 * W, 0.4 * H), 0.55 * S, 0.0, 23u });
    s.layers.push_back({ cv::Rect2d(0.5 * W, 0.4 * H, 0.3 * W, 0.45 * H), 0.8 * S, 0.0, 37u });
    s.layers.push_back({ cv::Rect2d(0.3 * W, 0.6 * H, 0.15 * W, 0.25 * H), 0.95 * S, 0.0, 41u });
    cv::Mat d;
    s.render(0.0, sc.left, d);
    s.render(1.0, sc.right, d);
    sc.numDisparities = S;
    sc.ok = true;
}

void useCpuOpenCLDeviceByDefault()
{
    static const bool done = [] {
        setenv("OPENCV_OPENCL_DEVICE", ":CPU:", 0);
        return true;
    }();
    (void)done;
}

const ScenePair& scene(const std::string& name)
{
    static std::map<std::string, ScenePair> cache;
    static std::mutex mtx;
    std::lock_guard<std::mutex> lock(mtx);
    auto it = cache.find(name);
    if (it != cache.end())
        return it->second;
    ScenePair& sc = cache[name];
    sc.name = name;
    try
    {
        const std::string dir = middleburyDir();
        if (name == "teddy")
        {
            std::string l = dir + "/teddy/im2.png", r = dir + "/teddy/im6.png";
            if (!exists(l) || !exists(r))
            {
                l = std::string(STEREOVIEW_BUNDLED_DATA) + "/teddy/im2.png";
                r = std::string(STEREOVIEW_BUNDLED_DATA) + "/teddy/im6.png";
            }
            sc.left = stereoview_io::readImage(l);
            sc.right = stereoview_io::readImage(r);
            sc.numDisparities = 60;
            sc.ok = true;
        }
        else if (name == "conesH")
        {
            sc.left = stereoview_io::readImage(dir + "/conesH/view1.png");
            sc.right = stereoview_io::readImage(dir + "/conesH/view5.png");
            sc.numDisparities = 120;
            sc.ok = true;
        }
        else if (name == "synth1080")
            renderSynthetic(cv::Size(1920, 1080), 128, sc);
        else if (name.compare(0, 5, "synth") == 0)
        {
            int w = 0, h = 0, S = 0;
            if (std::sscanf(name.c_str() + 5, "%dx%dx%d", &w, &h, &S) != 3)
                throw std::runtime_error("bad synthetic scene name (synthWxHxS)");
            renderSynthetic(cv::Size(w, h), S, sc);
        }
        else
            throw std::runtime_error("unknown scene");
        if (sc.ok && sc.left.channels() == 1)
        {
            cv::Mat l, r;
            cv::merge(std::vector<cv::Mat>{ sc.left, sc.left, sc.left }, l);
            cv::merge(std::vector<cv::Mat>{ sc.right, sc.right, sc.right }, r);
            sc.left = l;
            sc.right = r;
        }
        if (sc.ok)
        {
            sc.nextLeft = sc.left.clone();
            sc.nextRight = sc.right.clone();
            sc.nextLeft.ptr<uchar>(0)[0] ^= 1;
            sc.nextRight.ptr<uchar>(0)[0] ^= 1;
        }
    }
    catch (const std::exception& e)
    {
        sc.ok = false;
        sc.error = e.what();
    }
    return sc;
}

} // namespace stereoview_perf

STEREOVIEW_PERF_MAIN()
