// stereoview_synthesize: the whole chain of Rogmans et al. (2009) on one rectified pair:
// disparity, forward or inverse warping, hole handling; writes the virtual view(s).
//
// With no arguments it synthesizes the centre view of the bundled Middlebury Teddy pair
// (data/teddy) and compares it with the true centre view im4.png.
#include "sample_common.hpp"

#include <opencv2/core/ocl.hpp>
#include <opencv2/stereoview.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace sv = cv::stereoview;
using namespace stereoview_samples;

#ifndef STEREOVIEW_BUNDLED_DATA
#define STEREOVIEW_BUNDLED_DATA "data"
#endif

static const char* kUsage =
    "Usage: stereoview_synthesize [--left L --right R | --data DIR] [options]\n"
    "\n"
    "Synthesizes the view at position s between a rectified pair (0 = left camera,\n"
    "1 = right camera) with the stereoview chain. Without --left/--right it reads a\n"
    "Middlebury scene directory (--data, default the bundled " STEREOVIEW_BUNDLED_DATA "/teddy)\n"
    "and, for s = 0.5, compares the result with the scene's true centre view.\n"
    "\n"
    "Input\n"
    "  --left L, --right R  the rectified pair (PNG, PPM/PGM, TIFF, EXR, ...)\n"
    "  --data DIR           a scene directory in a Middlebury layout, or a directory that\n"
    "                       holds one named teddy/ (see below)\n"
    "  --truth C            true view at s: prints NRMSE (all pixels) and PSNR\n"
    "Views\n"
    "  --s S                view position in [0, 1] (default 0.5, the centre view)\n"
    "  --views N            N >= 2 evenly spaced views s = i/(N-1), i = 0..N-1, through\n"
    "                       ViewSynthesizer::synthesizeViews (forward: D0 and D1 once,\n"
    "                       splat: D0 once, inverse: Ds per view)\n"
    "Chain\n"
    "  --aggregator A       sq | sh | bo | tr | aw | sgm (default sgm, as synthesize())\n"
    "  --mode M             forward | splat | inverse (default inverse); forward: D0 and D1\n"
    "                       once, DisparityFirstWarper from both cameras; splat:\n"
    "                       the paper's forward path (D0 splat, ForwardWarper)\n"
    "  --num-disparities N  range 0..N-1, 1 <= N < width; 0 = estimate (default 0)\n"
    "  --truncation T       TAD truncation t, 1..255 (default 32)\n"
    "  --median on|off      3x3 median refinement of the disparity (default on)\n"
    "  --boundary-smoothing on|off  blur the view within two pixels of a depth step after the\n"
    "                       hole handling (default on; off = the paper's back end)\n"
    "  --repeat N           run N times, report the run with the median total time (default 1)\n"
    "Output\n"
    "  --out VIEW           the view (default centre_view.png for s = 0.5, view.png otherwise,\n"
    "                       in the current directory). With --views N the files are\n"
    "                       VIEW-stem + _%%02d + VIEW-extension, e.g. view_00.png .. view_04.png\n"
    "  --disparity-out D    the disparity used (forward, splat: D0, inverse: Ds); .exr/.pfm hold\n"
    "                       float pixels, other formats round(d * K)\n"
    "  --scale K            K for integer disparity files (default 4)\n"
    "  --holes-out H        the hole mask before hole handling, 8-bit, 255 = hole\n"
    "                       (with --views, the disparities and masks get the same _%%02d\n"
    "                       numbering and every view is synthesized on its own)\n"
    "\n"
    "Scene layouts recognised by --data:\n"
    "%s"
    "\n"
    "Exit status: 0 success, 1 runtime error (unreadable input, library error), 2 bad\n"
    "command line. Outputs are written to a temporary file and renamed, so a failure never\n"
    "leaves a partial file over an existing one.\n";

namespace {

void printStageTimes(const sv::StageTimes& t, int views = 1)
{
    std::printf("time       cost %.1f | aggregation %.1f | selection %.1f | refinement %.1f | "
                "warping %.1f | hole handling %.1f ms\n",
                t.cost, t.aggregation, t.selection, t.refinement, t.warping, t.holeHandling);
    std::printf("           total %.1f ms for %d view(s) (%.1f views/s)\n", t.total, views, t.total > 0 ? 1000.0 * views / t.total : 0.0);
}

std::string absolute(const std::string& p)
{
    std::error_code ec;
    fs::path a = fs::absolute(p, ec);
    return ec ? p : a.lexically_normal().string();
}

struct Quality
{
    double nrmseAll = -1, nrmseNonocc = -1, psnrAll = 0;
};

//! Luma g . RGB as CV_32FC1 (the metrics' own grey), for comparing a grey view with a colour truth.
cv::Mat luma(const cv::Mat& m)
{
    cv::Mat f, g;
    m.convertTo(f, CV_32F);
    if (f.channels() == 1)
        return f;
    cv::transform(f, g, cv::Matx13f(0.114f, 0.587f, 0.299f)); // B, G, R
    return g;
}

Quality evaluate(const cv::Mat& viewIn, const cv::Mat& truthIn, const cv::Mat& nonoccMask)
{
    cv::Mat view = viewIn, truth = truthIn;
    if (view.channels() != truth.channels())
    {
        view = luma(view);
        truth = luma(truth);
    }
    Quality q;
    q.nrmseAll = sv::computeNRMSE(view, truth);
    q.psnrAll = sv::computePSNR(view, truth);
    if (!nonoccMask.empty())
        q.nrmseNonocc = sv::computeNRMSE(view, truth, nonoccMask);
    return q;
}

void printQuality(const Quality& q, const std::string& truthPath)
{
    std::printf("quality    vs %s: NRMSE all %.4f", truthPath.c_str(), q.nrmseAll);
    if (q.nrmseNonocc >= 0)
        std::printf(", nonocc %.4f", q.nrmseNonocc);
    std::printf(", PSNR all %.2f dB\n", q.psnrAll);
}

} // namespace

int main(int argc, char** argv)
{
    return runSample("stereoview_synthesize", [&]() -> int {
        Args args(argc, argv, {"left", "right", "data", "truth", "s", "views", "aggregator", "mode", "num-disparities",
                               "truncation", "median", "repeat", "device", "out", "disparity-out", "scale",
                               "holes-out", "boundary-smoothing"});
        if (args.help())
        {
            std::printf(kUsage, sceneLayoutsHelp().c_str());
            return EXIT_OK;
        }
        // --- command line -------------------------------------------------------------------
        const bool pairGiven = args.has("left") || args.has("right");
        if (pairGiven && !(args.has("left") && args.has("right")))
            throw UsageError("give both --left and --right");
        if (pairGiven && args.has("data"))
            throw UsageError("give either --data or --left/--right, not both");
        if (args.has("s") && args.has("views"))
            throw UsageError("give either --s or --views, not both");
        const double s = args.real("s", 0.5, 0.0, 1.0);
        const int numViews = (int)args.integer("views", 0, 2, 10000);
        const std::string aggName = args.choice("aggregator", "sgm", aggregatorNames());
        const int mode = parseMode(args.choice("mode", "inverse", {"forward", "splat", "inverse"}));
        const int numDisparities = (int)args.integer("num-disparities", 0, 0, 1 << 20);
        const int truncation = (int)args.integer("truncation", 32, 1, 255);
        const bool median = args.onOff("median", true);
        const bool smoothing = args.onOff("boundary-smoothing", true);
        const int repeat = (int)args.integer("repeat", 1, 1, 1000);
        const bool onDevice = args.choice("device", "cpu", {"cpu", "opencl"}) == "opencl";
        const double scale = args.real("scale", 4.0, 1e-6, 65535.0);
        const std::string outPath = args.str("out", numViews ? "view.png" : (s == 0.5 ? "centre_view.png" : "view.png"));
        const std::string dispOut = args.str("disparity-out"), holesOut = args.str("holes-out");
        if (numViews && repeat > 1)
            throw UsageError("--repeat applies to single views only");
        // fail before the work, not after it
        stereoview_io::checkWritable(numViews ? numberedPath(outPath, 0) : outPath);
        if (!dispOut.empty())
            stereoview_io::checkWritable(dispOut);
        if (!holesOut.empty())
            stereoview_io::checkWritable(holesOut);

        // --- input --------------------------------------------------------------------------
        cv::Mat left, right, truth, nonocc;
        std::string truthPath;
        Scene scene;
        bool haveScene = false;
        if (pairGiven)
        {
            left = readInputImage(args.str("left"), "left image");
            right = readInputImage(args.str("right"), "right image");
            std::printf("input      %s, %s\n", args.str("left").c_str(), args.str("right").c_str());
        }
        else
        {
            std::string dir = args.has("data") ? args.str("data") : std::string(STEREOVIEW_BUNDLED_DATA) + "/teddy";
            if (!isSceneDir(dir) && isSceneDir((fs::path(dir) / "teddy").string()))
                dir = (fs::path(dir) / "teddy").string();
            scene = loadScene(dir);
            haveScene = true;
            left = scene.left;
            right = scene.right;
            std::printf("scene      %s (%s layout): %s, %s\n", scene.dir.c_str(), scene.layout.c_str(),
                        fs::path(scene.leftPath).filename().c_str(), fs::path(scene.rightPath).filename().c_str());
            if (!args.has("truth"))
            {
                truth = scene.centre;
                truthPath = scene.centrePath;
            }
            if (scene.hasLeftRightTruth())
                sv::computeNonOccludedMask(scene.trueLeft, scene.trueRight, 0.5, nonocc);
        }
        if (args.has("truth"))
        {
            truthPath = args.str("truth");
            truth = readInputImage(truthPath, "true view");
            nonocc.release();
        }
        if (left.size() != right.size())
            throw UsageError(cv::format("left (%dx%d) and right (%dx%d) differ in size", left.cols, left.rows,
                                        right.cols, right.rows));
        if (!truth.empty() && (truth.size() != left.size()))
            throw UsageError(cv::format("the true view (%dx%d) and the inputs (%dx%d) differ in size", truth.cols,
                                        truth.rows, left.cols, left.rows));
        if (!truth.empty() && truth.channels() != left.channels() && truth.channels() == 1)
            cv::merge(std::vector<cv::Mat>{truth, truth, truth}, truth); // grey truth, colour inputs
        if (numDisparities >= left.cols)
            throw UsageError(cv::format("--num-disparities %d must be below the image width %d (or 0 to estimate)",
                                        numDisparities, left.cols));

        std::printf("size       %dx%d, %d channel(s)\n", left.cols, left.rows, left.channels());
        std::printf("chain      aggregator %s (window %d), mode %s, truncation %d, median %s, boundary smoothing %s\n",
                    aggName.c_str(), sv::createCostAggregator(aggName)->getWindowSize(), modeName(mode), truncation,
                    median ? "on" : "off", smoothing ? "on" : "off");

        cv::Ptr<sv::ViewSynthesizer> synth =
            sv::ViewSynthesizer::create(sv::createCostAggregator(aggName), mode, numDisparities, truncation, median);
        synth->setBoundarySmoothing(smoothing);
        cv::UMat uLeft, uRight;
        if (onDevice)
        {
            cv::ocl::setUseOpenCL(true);
            if (!cv::ocl::useOpenCL())
                CV_Error(cv::Error::OpenCLApiCallError,
                         "--device opencl: OpenCV finds no usable OpenCL device (on a CPU-only machine set "
                         "OPENCV_OPENCL_DEVICE=:CPU: so that OpenCV takes PoCL)");
            const cv::ocl::Device& dev = cv::ocl::Device::getDefault();
            std::printf("device     OpenCL: %s (%s)\n", dev.name().c_str(), dev.version().c_str());
            left.copyTo(uLeft);
            right.copyTo(uRight);
            // first call builds the kernels (cached afterwards): not part of the reported times
            cv::UMat warm;
            synth->synthesize(uLeft, uRight, numViews ? 0.5 : s, warm);
        }
        else
            std::printf("device     CPU (cv::Mat), %d threads\n", cv::getNumThreads());
        // One view through the chosen path; outputs come back as Mat for writing.
        auto synthesizeOne = [&](double at, cv::Mat& view, cv::Mat& disparity, cv::Mat& holes) {
            if (!onDevice)
            {
                synth->synthesize(left, right, at, view, disparity, holes);
                return;
            }
            cv::UMat v, d, h;
            synth->synthesize(uLeft, uRight, at, v, d, h);
            v.copyTo(view);
            d.copyTo(disparity);
            h.copyTo(holes);
        };
        auto printRange = [&]() {
            const int S = synth->getLastNumDisparities();
            std::printf("range      0..%d (%d disparities, %s)", S - 1, S, numDisparities ? "given" : "estimated");
            if (haveScene && scene.trueMaxDisparity >= 0)
                std::printf("; true max disparity %.2f", scene.trueMaxDisparity);
            std::printf("\n");
        };

        // --- one view -----------------------------------------------------------------------
        if (!numViews)
        {
            std::printf("view       s = %g\n", s);
            std::vector<sv::StageTimes> runs;
            cv::Mat view, disparity, holes;
            for (int r = 0; r < repeat; r++)
            {
                synthesizeOne(s, view, disparity, holes);
                runs.push_back(synth->getLastStageTimes());
            }
            std::vector<sv::StageTimes> sorted = runs;
            std::sort(sorted.begin(), sorted.end(),
                      [](const sv::StageTimes& a, const sv::StageTimes& b) { return a.total < b.total; });
            printRange();
            if (repeat > 1)
                std::printf("repeat     %d runs; times of the median run (fastest %.1f ms)\n", repeat, sorted[0].total);
            printStageTimes(sorted[sorted.size() / 2]);
            const double holeShare = cv::countNonZero(holes) * 100.0 / holes.total();
            std::printf("holes      %.2f %% of the pixels before hole handling\n", holeShare);
            if (!truth.empty())
            {
                if (truthPath.size() && (haveScene && !args.has("truth")) && s != 0.5)
                    std::printf("quality    skipped: the scene's true view is the centre view (s = 0.5), not s = %g\n", s);
                else
                    printQuality(evaluate(view, truth, nonocc), truthPath);
            }
            stereoview_io::writeImage(outPath, view);
            std::printf("wrote      %s\n", absolute(outPath).c_str());
            if (!dispOut.empty())
            {
                const std::string what = writeDisparity(dispOut, disparity, scale);
                std::printf("wrote      %s (%s disparity, %s)\n", absolute(dispOut).c_str(),
                            mode == sv::INVERSE_WARPING ? "Ds" : "D0", what.c_str());
            }
            if (!holesOut.empty())
            {
                stereoview_io::writeImage(holesOut, holes);
                std::printf("wrote      %s (hole mask)\n", absolute(holesOut).c_str());
            }
            return EXIT_OK;
        }

        // --- N views ------------------------------------------------------------------------
        std::vector<double> positions(numViews);
        for (int i = 0; i < numViews; i++)
            positions[i] = (double)i / (numViews - 1);
        std::printf("views      %d, s = i/%d; files %s .. %s\n", numViews, numViews - 1,
                    numberedPath(outPath, 0).c_str(), numberedPath(outPath, numViews - 1).c_str());
        const bool perView = !dispOut.empty() || !holesOut.empty();
        std::vector<cv::Mat> views;
        if (!perView)
        {
            std::printf("running    synthesizeViews (%s)...\n",
                        mode == sv::FORWARD_WARPING ? "D0 estimated once, warped to every view"
                        : mode == sv::DISPARITY_FIRST_WARPING ? "D0 and D1 estimated once, every view rendered from both"
                                                              : "Ds estimated for every view");
            std::fflush(stdout);
            if (onDevice)
            {
                std::vector<cv::UMat> uviews;
                synth->synthesizeViews(uLeft, uRight, positions, uviews);
                views.resize(uviews.size());
                for (size_t i = 0; i < uviews.size(); i++)
                    uviews[i].copyTo(views[i]);
            }
            else
                synth->synthesizeViews(left, right, positions, views);
            printRange();
            const sv::StageTimes t = synth->getLastStageTimes();
            printStageTimes(t, numViews);
            std::printf("           %.1f ms per view\n", t.total / numViews);
        }
        for (int i = 0; i < numViews; i++)
        {
            cv::Mat view;
            if (perView)
            {
                cv::Mat disparity, holes;
                synthesizeOne(positions[i], view, disparity, holes);
                if (!dispOut.empty())
                    writeDisparity(numberedPath(dispOut, i), disparity, scale);
                if (!holesOut.empty())
                    stereoview_io::writeImage(numberedPath(holesOut, i), holes);
                std::printf("[%2d/%d] s = %.4f  %.1f ms", i + 1, numViews, positions[i], synth->getLastStageTimes().total);
            }
            else
            {
                view = views[i];
                std::printf("[%2d/%d] s = %.4f", i + 1, numViews, positions[i]);
            }
            const std::string p = numberedPath(outPath, i);
            stereoview_io::writeImage(p, view);
            std::printf("  -> %s", p.c_str());
            if (!truth.empty() && positions[i] == 0.5 && (args.has("truth") || haveScene))
            {
                const Quality q = evaluate(view, truth, nonocc);
                std::printf("  NRMSE all %.4f", q.nrmseAll);
                if (q.nrmseNonocc >= 0)
                    std::printf(" nonocc %.4f", q.nrmseNonocc);
                std::printf(" PSNR %.2f dB", q.psnrAll);
            }
            std::printf("\n");
            std::fflush(stdout);
        }
        if (perView)
            printRange();
        if (!truth.empty() && (numViews % 2 == 0))
            std::printf("quality    not computed: no view at s = 0.5 with an even --views\n");
        std::printf("wrote      %d views under %s\n", numViews,
                    absolute(fs::path(outPath).parent_path().empty() ? "." : fs::path(outPath).parent_path().string()).c_str());
        return EXIT_OK;
    });
}
