// stereoview_disparity: the front end of the chain (matching cost -> aggregation -> WTA ->
// median) on one rectified pair; writes the disparity map.
//
//   stereoview_disparity --left im2.png --right im6.png --aggregator tr --num-disparities 64
//                        --out disp.png --scale 4
#include "sample_common.hpp"

#include <opencv2/stereoview.hpp>

#include <cstdio>
#include <iostream>

namespace sv = cv::stereoview;
using namespace stereoview_samples;

static const char* kUsage =
    "Usage: stereoview_disparity --left L --right R --out D [options]\n"
    "\n"
    "Estimates the disparity of a rectified pair with the stereoview front end\n"
    "(TAD cost, aggregation, winner-takes-all, optional 3x3 median).\n"
    "\n"
    "  --left L             left image I0 (PNG, PPM/PGM, TIFF, EXR, ...)\n"
    "  --right R            right image I1, same size and type\n"
    "  --out D              output disparity map. .exr/.pfm: float, disparities in pixels\n"
    "                       (unscaled). Other formats: round(disparity * K); 8-bit when that\n"
    "                       fits in 255, 16-bit otherwise (PNG, PGM, TIFF)\n"
    "  --scale K            K for integer outputs (default 4, the Middlebury quarter-size\n"
    "                       convention: value/4 = disparity)\n"
    "  --aggregator A       sq | sh | bo | tr | aw | sgm (default tr)\n"
    "  --num-disparities N  search range 0..N-1, 1 <= N < width; 0 = estimate from the\n"
    "                       images (default 0)\n"
    "  --s S                view position in [0, 1] (default 0: the left-view disparity D0;\n"
    "                       other values give the view-dependent Ds of inverse warping, on\n"
    "                       the lattice of the view at S)\n"
    "  --truncation T       TAD truncation t, 1..255 (default 32)\n"
    "  --median on|off      3x3 median refinement (default on)\n"
    "  --help               this text\n"
    "\n"
    "Prints the time taken and the disparity range used. Exit status: 0 success,\n"
    "1 runtime error (unreadable input, library error), 2 bad command line.\n";

int main(int argc, char** argv)
{
    return runSample("stereoview_disparity", [&]() -> int {
        Args args(argc, argv, {"left", "right", "out", "scale", "aggregator", "num-disparities", "s",
                               "truncation", "median"});
        if (args.help())
        {
            std::cout << kUsage;
            return EXIT_OK;
        }
        if (!args.has("left") || !args.has("right") || !args.has("out"))
            throw UsageError("--left, --right and --out are required");
        const std::string aggName = args.choice("aggregator", "tr", aggregatorNames());
        const int numDisparities = (int)args.integer("num-disparities", 0, 0, 1 << 20);
        const double s = args.real("s", 0.0, 0.0, 1.0);
        const double scale = args.real("scale", 4.0, 1e-6, 65535.0);
        const int truncation = (int)args.integer("truncation", 32, 1, 255);
        const bool median = args.onOff("median", true);
        const std::string outPath = args.str("out");
        stereoview_io::checkWritable(outPath); // fail before the work, not after it

        cv::Mat left = readInputImage(args.str("left"), "left image");
        cv::Mat right = readInputImage(args.str("right"), "right image");
        std::printf("input      %dx%d, %d channel(s)\n", left.cols, left.rows, left.channels());
        if (numDisparities >= left.cols)
            throw UsageError("--num-disparities " + std::to_string(numDisparities) + " must be below the image width " +
                             std::to_string(left.cols) + " (or 0 to estimate)");

        cv::Ptr<sv::DisparityEstimator> estimator =
            sv::DisparityEstimator::create(sv::createCostAggregator(aggName), numDisparities, truncation, median);
        cv::Mat disparity;
        const int64 t0 = cv::getTickCount();
        estimator->compute(left, right, disparity, s);
        const double ms = (cv::getTickCount() - t0) * 1000.0 / cv::getTickFrequency();
        const int S = estimator->getLastNumDisparities();

        double dmin = 0, dmax = 0;
        cv::minMaxLoc(disparity, &dmin, &dmax, nullptr, nullptr, disparity >= 0);
        std::printf("aggregator %s, truncation %d, median %s, s = %g\n", aggName.c_str(), truncation,
                    median ? "on" : "off", s);
        std::printf("range      0..%d (%d disparities, %s)\n", S - 1, S, numDisparities ? "given" : "estimated");
        std::printf("time       %.1f ms\n", ms);
        std::printf("disparity  min %.0f, max %.0f\n", dmin, dmax);
        const std::string what = writeDisparity(outPath, disparity, scale);
        std::printf("wrote      %s (%s)\n", outPath.c_str(), what.c_str());
        return EXIT_OK;
    });
}
