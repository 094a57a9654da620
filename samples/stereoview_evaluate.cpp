// stereoview_evaluate: the evaluation protocol of Rogmans et al. (2009), section 5.
// For every scene x aggregator x warping mode: synthesize the centre view (s = 0.5), compare
// it with the true centre view (NRMSE on all / non-occluded pixels, PSNR), rate the left
// disparity D0 against the truth, time the chain per stage; then the median on/off and
// truncation sweeps. Writes CSV, a Markdown report and PNG plots.
#include "plot.hpp"
#include "sample_common.hpp"

#include <opencv2/calib3d.hpp> // StereoSGBM: its maps through our back end
#include <opencv2/stereoview.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

namespace sv = cv::stereoview;
using namespace stereoview_samples;

static const char* kUsage =
    "Usage: stereoview_evaluate --data DIR --out OUTDIR [options]\n"
    "\n"
    "Synthesizes the centre view (s = 0.5) of every scene with every aggregator and\n"
    "warping mode and compares it with the true centre view (paper section 5).\n"
    "\n"
    "  --data DIR             a directory of scene directories (or one scene directory)\n"
    "  --out OUTDIR           output directory (created): results.csv, results.md,\n"
    "                         stage_times.csv, scenes.csv, sweep_median.csv,\n"
    "                         sweep_truncation.csv and PNG plots\n"
    "  --scenes a,b           scene directory names under DIR; 'all' = every recognised\n"
    "                         one (default: the paper's tsukuba,venus,teddy,cones where\n"
    "                         present, else all)\n"
    "  --aggregators list     subset of sq,sh,bo,tr,aw,sgm (default the paper's five)\n"
    "  --sgm P1,P2[,g[,paths[,win[,dw[,dt]]]]]  parameters of sgm: penalties, P2 gradient\n"
    "                         scale, 4 or 8 paths, cost window, derivative weight and\n"
    "                         truncation (default: its create() defaults)\n"
    "  --derivative w[,t]     the front end's derivative term for the paper's aggregators,\n"
    "                         weight and truncation, in every mode (default: the mode's own,\n"
    "                         0.5,2 in forward, 0 otherwise)\n"
    "  --modes list           subset of splat,forward,inverse (default all three): splat =\n"
    "                         the paper's forward path (FORWARD_WARPING, D0 splat), forward =\n"
    "                         D0 and D1 once, DisparityFirstWarper (DISPARITY_FIRST_WARPING)\n"
    "  --num-disparities R    'truth' (default): the scene's largest true disparity + 1,\n"
    "                         rounded up to a multiple of 16 (estimate when a scene has no\n"
    "                         truth); 0: estimate per pair; N: this range for every scene\n"
    "  --truncation T         TAD truncation of the main grid (default 32)\n"
    "  --median on|off        median refinement of the main grid (default on)\n"
    "  --subpixel on|off      sub-pixel disparities in every run (default: the module's default)\n"
    "  --boundary-smoothing on|off  the hole handling's blur of depth boundaries in every run\n"
    "                         (default: the synthesizer's, on) and in the true-disparity rows\n"
    "                         (default off there: exact maps have nothing to hide)\n"
    "  --repeat N             runs per combination; ms_per_view is the MEDIAN of the N\n"
    "                         end-to-end times of ViewSynthesizer::synthesize (default 3)\n"
    "  --sweeps on|off        run the median and truncation sweeps (default on)\n"
    "  --sweep-scenes list    scenes of the sweeps (default teddy if evaluated, else the first)\n"
    "  --sweep-modes list     modes of the sweeps (default inverse)\n"
    "  --truncations list     truncation values of the sweep (default 4,8,16,32,64,128,255)\n"
    "  --sweep-repeat N       runs per sweep combination (default 1)\n"
    "  --true-disparities on|off  the back end alone with the scenes' true D0 (and D1):\n"
    "                         true_disparities.csv and a section of results.md (default on)\n"
    "  --sgbm-maps on|off     OpenCV StereoSGBM's left and right maps (the peers' settings)\n"
    "                         through this module's back end, and its left map alone:\n"
    "                         sgbm_maps.csv and a section of results.md (default on)\n"
    "  --help                 this text\n"
    "\n"
    "Columns of results.csv (and of the sweep CSVs):\n"
    "  scene,aggregator,mode,median,truncation,nrmse_all,nrmse_nonocc,psnr_all,bad_nonocc,\n"
    "  bad_all,ms_per_view\n"
    "nrmse_nonocc uses computeNonOccludedMask(true D0, true D1, 0.5). bad_* are the rates\n"
    "(fractions 0..1) of left-disparity pixels off by more than 1 px: D0 of the forward path,\n"
    "and for inverse rows D0 of the same front end run at s = 0 (not timed), so forward and\n"
    "inverse rows of one aggregator share their bad_* values. bad_nonocc uses\n"
    "computeNonOccludedMask(true D0, true D1, 0) (left pixels visible in the right view).\n"
    "Scenes without left/right truth (Tsukuba) leave nrmse_nonocc and bad_* empty.\n"
    "\n"
    "Scene layouts recognised:\n"
    "%s"
    "\n"
    "Exit status: 0 success, 1 runtime error, 2 bad command line.\n";

namespace {

const double NaN = std::numeric_limits<double>::quiet_NaN();

struct SceneData
{
    Scene scene;
    cv::Mat nonoccCentre, nonoccLeft; //!< empty without left/right truth
    int numDisparities = 0;           //!< 0 = estimate
};

struct Row
{
    std::string scene, aggregator, mode;
    bool median = true;
    int truncation = 32;
    double nrmseAll = NaN, nrmseNonocc = NaN, psnrAll = NaN, badNonocc = NaN, badAll = NaN, ms = NaN;
    sv::StageTimes stages; //!< of the median run
    int numDisparities = 0;
};

std::string num(double v, int digits)
{
    if (std::isnan(v))
        return std::string();
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string mdNum(double v, int digits)
{
    const std::string s = num(v, digits);
    return s.empty() ? "–" : s;
}

const char* kCsvHeader = "scene,aggregator,mode,median,truncation,nrmse_all,nrmse_nonocc,psnr_all,bad_nonocc,bad_all,ms_per_view";

std::string csvRow(const Row& r)
{
    std::ostringstream os;
    os << r.scene << ',' << r.aggregator << ',' << r.mode << ',' << (r.median ? "on" : "off") << ',' << r.truncation
       << ',' << num(r.nrmseAll, 4) << ',' << num(r.nrmseNonocc, 4) << ',' << num(r.psnrAll, 2) << ','
       << num(r.badNonocc, 4) << ',' << num(r.badAll, 4) << ',' << num(r.ms, 1);
    return os.str();
}

//! Writes a text file through a temporary file and a rename (never a partial file).
void writeText(const fs::path& path, const std::string& content)
{
    const fs::path tmp = path.parent_path() / (".tmp-" + path.filename().string());
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f)
            CV_Error_(cv::Error::StsError, ("cannot write '%s'", tmp.string().c_str()));
        f << content;
        f.flush();
        if (!f)
        {
            f.close();
            fs::remove(tmp);
            CV_Error_(cv::Error::StsError, ("cannot write '%s' (disk full?)", path.string().c_str()));
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec)
    {
        fs::remove(tmp);
        CV_Error_(cv::Error::StsError, ("cannot write '%s': %s", path.string().c_str(), ec.message().c_str()));
    }
}

std::string csvTable(const std::vector<Row>& rows)
{
    std::string s = std::string(kCsvHeader) + "\n";
    for (const auto& r : rows)
        s += csvRow(r) + "\n";
    return s;
}

std::string mdTable(const std::vector<Row>& rows)
{
    std::ostringstream os;
    os << "| scene | aggregator | mode | median | t | NRMSE all | NRMSE nonocc | PSNR all (dB) | bad nonocc | bad all | ms/view |\n"
       << "| --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const auto& r : rows)
        os << "| " << r.scene << " | " << r.aggregator << " | " << r.mode << " | " << (r.median ? "on" : "off") << " | "
           << r.truncation << " | " << mdNum(r.nrmseAll, 4) << " | " << mdNum(r.nrmseNonocc, 4) << " | "
           << mdNum(r.psnrAll, 2) << " | " << mdNum(r.badNonocc, 4) << " | " << mdNum(r.badAll, 4) << " | "
           << mdNum(r.ms, 1) << " |\n";
    return os.str();
}

// --- one combination ------------------------------------------------------------------------
//! --derivative w[,t']: the front end's derivative term (paper aggregators) in every mode (empty: the mode's default).
std::vector<std::string> g_derivativeParams;
int g_boundarySmoothing = -1; //!< --boundary-smoothing: -1 the synthesizer's default, else 0 / 1

//! --sgm P1,P2[,gradientScale[,paths[,windowSize[,derivativeWeight[,derivativeTruncation]]]]]: parameters of the sgm aggregator (empty: its defaults).
std::vector<std::string> g_sgmParams;

cv::Ptr<sv::CostAggregator> makeAggregator(const std::string& agg)
{
    cv::Ptr<sv::CostAggregator> a = sv::createCostAggregator(agg);
    cv::Ptr<sv::SemiGlobalAggregator> sgm = a.dynamicCast<sv::SemiGlobalAggregator>();
    if (sgm && !g_sgmParams.empty())
    {
        const std::vector<std::string>& p = g_sgmParams;
        if (p.size() > 1)
            sgm->setP2(std::stoi(p[1])); // P2 first: P2 >= P1 is checked on every set
        sgm->setP1(std::stoi(p[0]));
        if (p.size() > 1)
            sgm->setP2(std::stoi(p[1]));
        if (p.size() > 2)
            sgm->setGradientScale(std::stod(p[2]));
        if (p.size() > 3)
            sgm->setNumPaths(std::stoi(p[3]));
        if (p.size() > 4)
            sgm->setWindowSize(std::stoi(p[4]));
        if (p.size() > 5)
            sgm->setDerivativeWeight(std::stod(p[5]));
        if (p.size() > 6)
            sgm->setDerivativeTruncation(std::stoi(p[6]));
    }
    return a;
}

class Evaluator
{
public:
    explicit Evaluator(int subpixel) : subpixel_(subpixel) {}
    Row run(const SceneData& sd, const std::string& agg, int mode, bool median, int truncation, int repeat)
    {
        const Scene& sc = sd.scene;
        Row r;
        r.scene = sc.name;
        r.aggregator = agg;
        r.mode = modeName(mode);
        r.median = median;
        r.truncation = truncation;
        cv::Ptr<sv::ViewSynthesizer> synth =
            sv::ViewSynthesizer::create(makeAggregator(agg), mode, sd.numDisparities, truncation, median);
        if (subpixel_ >= 0)
            synth->setSubpixelRefinement(subpixel_ != 0);
        if (g_boundarySmoothing >= 0)
            synth->setBoundarySmoothing(g_boundarySmoothing != 0);
        if (!g_derivativeParams.empty())
        {
            synth->setDerivativeWeight(std::stod(g_derivativeParams[0]));
            if (g_derivativeParams.size() > 1)
                synth->setDerivativeTruncation(std::stoi(g_derivativeParams[1]));
        }
        std::vector<sv::StageTimes> times;
        cv::Mat view, disparity;
        for (int i = 0; i < repeat; i++)
        {
            synth->synthesize(sc.left, sc.right, 0.5, view, disparity);
            times.push_back(synth->getLastStageTimes());
        }
        std::sort(times.begin(), times.end(), [](const sv::StageTimes& a, const sv::StageTimes& b) { return a.total < b.total; });
        r.stages = times[times.size() / 2]; // median run (the upper one for even counts)
        r.ms = r.stages.total;
        r.numDisparities = synth->getLastNumDisparities();

        r.nrmseAll = sv::computeNRMSE(view, sc.centre);
        r.psnrAll = sv::computePSNR(view, sc.centre);
        if (!sd.nonoccCentre.empty())
            r.nrmseNonocc = sv::computeNRMSE(view, sc.centre, sd.nonoccCentre);

        if (sc.hasLeftRightTruth())
        {
            // the front end's cost settings are part of the key: the disparity-first mode's
            // derivative term gives it a D0 of its own
            const std::string key = sc.name + "/" + agg + "/" + (median ? "1" : "0") + "/" + std::to_string(truncation) +
                                    "/" + std::to_string(sd.numDisparities) + "/" +
                                    std::to_string(synth->getDerivativeWeight()) + "/" +
                                    std::to_string(synth->getDerivativeTruncation());
            cv::Mat d0;
            auto it = d0Cache_.find(key);
            if (it != d0Cache_.end())
                d0 = it->second;
            else
            {
                if (mode != sv::INVERSE_WARPING)
                    d0 = disparity; // the forward path's own D0
                else
                {
                    cv::Ptr<sv::DisparityEstimator> est =
                        sv::DisparityEstimator::create(makeAggregator(agg), sd.numDisparities, truncation, median);
                    est->setDerivativeWeight(synth->getDerivativeWeight());
                    est->setDerivativeTruncation(synth->getDerivativeTruncation());
                    est->setSubpixelRefinement(synth->getSubpixelRefinement());
                    est->compute(sc.left, sc.right, d0, 0.0);
                }
                d0Cache_[key] = d0;
            }
            r.badAll = sv::computeBadPixelRate(d0, sc.trueLeft, 1.0);
            r.badNonocc = sv::computeBadPixelRate(d0, sc.trueLeft, 1.0, sd.nonoccLeft);
        }
        return r;
    }

private:
    int subpixel_; // -1: the module's default, else 0 / 1
    std::map<std::string, cv::Mat> d0Cache_;
};

// --- true disparities + our back end ---------------------------------------------------------
/** The back end alone: the scene's true D0 (and D1) instead of estimated ones, so that
back-end quality is tracked apart from the front end. Unknown truth (0) is INVALID_DISPARITY. */
struct TruthRow
{
    std::string scene;
    // NRMSE all / nonocc: the paper's splat with true D0; DisparityFirstWarper with true D0;
    // DisparityFirstWarper with true D0 and D1 (each followed by HoleHandler)
    double splatAll = NaN, splatNonocc = NaN, d0All = NaN, d0Nonocc = NaN, d01All = NaN, d01Nonocc = NaN;
    double ms = NaN; //!< DisparityFirstWarper + HoleHandler with D0 and D1, one view
};

double meanOf(const std::vector<double>& v);

//! One of the six 2005 scenes, whose means the tables report apart.
bool isScene2005(const std::string& name)
{
    for (const char* n : { "Art", "Books", "Dolls", "Laundry", "Moebius", "Reindeer" })
        if (name == n)
            return true;
    return false;
}

TruthRow runTrueDisparities(const SceneData& sd)
{
    const Scene& sc = sd.scene;
    TruthRow r;
    r.scene = sc.name;
    cv::Mat d0 = sc.trueLeft.clone(), d1 = sc.trueRight.clone();
    d0.setTo(sv::INVALID_DISPARITY, sc.trueLeft <= 0);
    d1.setTo(sv::INVALID_DISPARITY, sc.trueRight <= 0);
    // boundary smoothing hides the errors of estimated maps at depth edges and blurs the edges
    // that exact maps place right (doc/evaluation.md, "Boundary smoothing"): off here unless asked
    const bool smooth = g_boundarySmoothing == 1;
    cv::Ptr<sv::HoleHandler> holes = sv::HoleHandler::create();
    holes->setBoundarySmoothing(smooth);
    auto score = [&](const cv::Mat& view, double& all, double& nonocc) {
        all = sv::computeNRMSE(view, sc.centre);
        nonocc = sd.nonoccCentre.empty() ? NaN : sv::computeNRMSE(view, sc.centre, sd.nonoccCentre);
    };
    cv::Mat view, mask, vd;
    sv::ForwardWarper::create(sv::ForwardWarper::FROM_LEFT)->warp(sc.left, sc.right, d0, 0.5, view, mask, vd);
    holes->handle(sc.left, sc.right, 0.5, view, mask, vd);
    score(view, r.splatAll, r.splatNonocc);
    // the disparity-first renderer takes every pixel a camera sees from that camera (without
    // D1, the right view's pixels D0 does not describe take the background neighbour): the
    // holes left no camera sees, and take the view's background (as in the synthesizer's
    // disparity-first mode)
    cv::Ptr<sv::HoleHandler> unseen = sv::HoleHandler::create();
    unseen->setFillMethod(sv::HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    unseen->setBoundarySmoothing(smooth);
    cv::Ptr<sv::DisparityFirstWarper> dfw = sv::DisparityFirstWarper::create();
    dfw->warp(sc.left, sc.right, d0, 0.5, view, mask, vd);
    unseen->handle(sc.left, sc.right, 0.5, view, mask, vd);
    score(view, r.d0All, r.d0Nonocc);
    const int64 t = cv::getTickCount();
    dfw->warp(sc.left, sc.right, d0, d1, 0.5, view, mask, vd);
    unseen->handle(sc.left, sc.right, 0.5, view, mask, vd);
    r.ms = (cv::getTickCount() - t) * 1000.0 / cv::getTickFrequency();
    score(view, r.d01All, r.d01Nonocc);
    return r;
}

std::string truthTable(const std::vector<TruthRow>& rows)
{
    std::ostringstream os;
    os << "| scene | splat, true D0 | forward, true D0 | forward, true D0, D1 | ms (D0, D1) |\n"
       << "| --- | ---: | ---: | ---: | ---: |\n";
    auto cell = [](double a, double n) { return mdNum(a, 4) + " / " + mdNum(n, 4); };
    auto line = [&](const TruthRow& r) {
        os << "| " << r.scene << " | " << cell(r.splatAll, r.splatNonocc) << " | " << cell(r.d0All, r.d0Nonocc) << " | "
           << cell(r.d01All, r.d01Nonocc) << " | " << mdNum(r.ms, 1) << " |\n";
    };
    for (const auto& r : rows)
        line(r);
    // means: over every row, and over the six 2005 scenes when all of them are there
    auto meanRow = [&](const std::string& name, const std::vector<const TruthRow*>& sub) {
        TruthRow m;
        m.scene = name;
        std::vector<double TruthRow::*> f = { &TruthRow::splatAll, &TruthRow::splatNonocc, &TruthRow::d0All,
                                              &TruthRow::d0Nonocc, &TruthRow::d01All, &TruthRow::d01Nonocc, &TruthRow::ms };
        for (auto p : f)
        {
            std::vector<double> v;
            for (const TruthRow* r : sub)
                v.push_back(r->*p);
            m.*p = meanOf(v);
        }
        line(m);
    };
    std::vector<const TruthRow*> all, six;
    for (const auto& r : rows)
    {
        all.push_back(&r);
        if (isScene2005(r.scene))
            six.push_back(&r);
    }
    if (rows.size() > 1)
        meanRow("**mean**", all);
    if (six.size() == 6 && rows.size() > 6)
        meanRow("**mean of the six 2005 scenes**", six);
    return os.str();
}

// --- StereoSGBM's maps + our back end ----------------------------------------------------------
/** OpenCV's StereoSGBM with the peers' settings (`docs/peers.md` of the shared folder: 3-way,
block 5, P1 = 8*3*25, P2 = 32*3*25, uniqueness 10, speckle 100 / 2, the scene's range rounded up
to a power of two) for the left view and, on
the mirrored pair, the right view, given as CV_16S to DisparityFirstWarper (its fill of the
unknown pixels, photometric holes at l = 40, no left-right check of its own: SGBM's uniqueness
test has rejected those pixels already) + HoleHandler (the view's background, boundary
smoothing as the synthesizer). What a user who glues StereoSGBM to this module's renderer gets,
beside the peers' StereoSGBM + a standard DIBR renderer; and the same with SGBM's left map
alone (the renderer makes the right camera's map from it). */
struct SgbmRow
{
    std::string scene;
    int numDisparities = 0;
    double all = NaN, nonocc = NaN, ms = NaN; //!< ms: the renderer and hole handling, one view
    double allD0 = NaN, nonoccD0 = NaN;       //!< SGBM's left map alone
};

SgbmRow runSgbmMaps(const SceneData& sd)
{
    const Scene& sc = sd.scene;
    SgbmRow r;
    r.scene = sc.name;
    const int S = sd.numDisparities > 0 ? sd.numDisparities : sv::estimateDisparityRange(sc.left, sc.right);
    // the next power of two, at least 16 (StereoSGBM takes multiples of 16): the peers' ranges
    // (32, 64, 128 on the shared scenes)
    r.numDisparities = 16;
    while (r.numDisparities < S)
        r.numDisparities *= 2;
    cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, r.numDisparities, 5, 8 * 3 * 25, 32 * 3 * 25, 0, 0, 10, 100,
                                                          2, cv::StereoSGBM::MODE_SGBM_3WAY);
    cv::Mat d0, d1, d1m, lm, rm;
    sgbm->compute(sc.left, sc.right, d0);
    cv::flip(sc.left, lm, 1);
    cv::flip(sc.right, rm, 1);
    sgbm->compute(rm, lm, d1m); // the right view's disparities, mirrored
    cv::flip(d1m, d1, 1);
    cv::Ptr<sv::DisparityFirstWarper> dfw = sv::DisparityFirstWarper::create(40.0);
    dfw->setPhotometricHoles(true);
    cv::Ptr<sv::HoleHandler> holes = sv::HoleHandler::create();
    holes->setFillMethod(sv::HoleHandler::FILL_FROM_VIEW_BACKGROUND);
    holes->setBoundarySmoothing(g_boundarySmoothing != 0);
    cv::Mat view, mask, vd;
    const int64 t = cv::getTickCount();
    dfw->warp(sc.left, sc.right, d0, d1, 0.5, view, mask, vd);
    holes->handle(sc.left, sc.right, 0.5, view, mask, vd);
    r.ms = (cv::getTickCount() - t) * 1000.0 / cv::getTickFrequency();
    r.all = sv::computeNRMSE(view, sc.centre);
    r.nonocc = sd.nonoccCentre.empty() ? NaN : sv::computeNRMSE(view, sc.centre, sd.nonoccCentre);
    dfw->warp(sc.left, sc.right, d0, 0.5, view, mask, vd);
    holes->handle(sc.left, sc.right, 0.5, view, mask, vd);
    r.allD0 = sv::computeNRMSE(view, sc.centre);
    r.nonoccD0 = sd.nonoccCentre.empty() ? NaN : sv::computeNRMSE(view, sc.centre, sd.nonoccCentre);
    return r;
}

std::string sgbmTable(const std::vector<SgbmRow>& rows)
{
    std::ostringstream os;
    os << "| scene | S (SGBM) | NRMSE all | NRMSE nonocc | ms (renderer + holes) | left map alone: all | nonocc |\n"
       << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    std::vector<double> a6, n6, a06, n06;
    for (const auto& r : rows)
    {
        os << "| " << r.scene << " | " << r.numDisparities << " | " << mdNum(r.all, 4) << " | " << mdNum(r.nonocc, 4)
           << " | " << mdNum(r.ms, 1) << " | " << mdNum(r.allD0, 4) << " | " << mdNum(r.nonoccD0, 4) << " |\n";
        if (isScene2005(r.scene))
        {
            a6.push_back(r.all);
            n6.push_back(r.nonocc);
            a06.push_back(r.allD0);
            n06.push_back(r.nonoccD0);
        }
    }
    if (a6.size() == 6 && rows.size() > 6)
        os << "| **mean of the six 2005 scenes** | | " << mdNum(meanOf(a6), 4) << " | " << mdNum(meanOf(n6), 4) << " | | "
           << mdNum(meanOf(a06), 4) << " | " << mdNum(meanOf(n06), 4) << " |\n";
    return os.str();
}

// --- plots ----------------------------------------------------------------------------------
const std::vector<cv::Scalar>& aggColors()
{
    // BGR: blue, orange, green, red, purple, brown (matplotlib's tab10 order)
    static const std::vector<cv::Scalar> c = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                                              {75, 86, 140}};
    return c;
}
int aggIndex(const std::string& a)
{
    const auto& n = aggregatorNames();
    return (int)((std::find(n.begin(), n.end(), a) - n.begin()) % (int)aggColors().size());
}
std::string aggLabel(const std::string& a)
{
    static const std::map<std::string, std::string> m = {{"sq", "SQ square"}, {"sh", "SH shiftable"},
                                                         {"bo", "BO boundary"}, {"tr", "TR truncated"},
                                                         {"aw", "AW adaptive"}, {"sgm", "SGM semi-global"}};
    auto it = m.find(a);
    return it == m.end() ? a : it->second;
}

void savePlot(const fs::path& path, const Plot& p, std::vector<std::string>& written)
{
    stereoview_io::writeImage(path.string(), p.image());
    written.push_back(path.filename().string());
}

//! Quality-complexity: NRMSE all vs ms per view (paper Fig. 12c / 14c).
void plotQualityComplexity(const std::vector<Row>& rows, const std::string& title, const fs::path& path,
                           std::vector<std::string>& written)
{
    std::vector<double> xs, ys;
    for (const auto& r : rows)
        if (!std::isnan(r.nrmseAll))
        {
            xs.push_back(r.ms);
            ys.push_back(r.nrmseAll);
        }
    if (xs.empty())
        return;
    Plot p(820, 520, title, "ms per view (end to end, this CPU)", "NRMSE all");
    p.fitRange(xs, ys, false, true);
    p.axes();
    // thin line forward -> inverse per aggregator
    std::map<std::string, std::map<std::string, cv::Point2d>> pos;
    for (const auto& r : rows)
        pos[r.aggregator][r.mode] = cv::Point2d(r.ms, r.nrmseAll);
    for (const auto& kv : pos)
        if (kv.second.count("forward") && kv.second.count("inverse"))
            p.polyline({kv.second.at("forward"), kv.second.at("inverse")}, cv::Scalar::all(200), 1);
    std::vector<LegendEntry> legend;
    std::vector<std::string> seen;
    for (const auto& r : rows)
    {
        const int k = aggIndex(r.aggregator);
        p.marker(r.ms, r.nrmseAll, k, aggColors()[k], r.mode == "inverse", 6);
        if (std::find(seen.begin(), seen.end(), r.aggregator) == seen.end())
        {
            seen.push_back(r.aggregator);
            legend.push_back({aggLabel(r.aggregator), aggColors()[k], k, true});
        }
    }
    legend.push_back({"filled: inverse", cv::Scalar::all(90), MARKER_CIRCLE, true});
    legend.push_back({"hollow: forward", cv::Scalar::all(90), MARKER_CIRCLE, false});
    p.legend(legend, "aggregator");
    p.note("lower left is better; grey lines join the forward and inverse results of one aggregator");
    savePlot(path, p, written);
}

//! Per-stage time shares, stacked bars per aggregator and mode (paper Fig. 21).
void plotStageShares(const std::vector<Row>& rows, const std::vector<std::string>& aggs,
                     const std::vector<std::string>& modes, const std::string& title, const fs::path& path,
                     std::vector<std::string>& written)
{
    struct Acc { double st[7] = {0, 0, 0, 0, 0, 0, 0}; double total = 0; int n = 0; };
    std::map<std::string, Acc> acc;
    for (const auto& r : rows)
    {
        Acc& a = acc[r.aggregator + "/" + r.mode];
        const sv::StageTimes& t = r.stages;
        const double parts[6] = {t.cost, t.aggregation, t.selection, t.refinement, t.warping, t.holeHandling};
        double sum = 0;
        for (int i = 0; i < 6; i++)
        {
            a.st[i] += parts[i];
            sum += parts[i];
        }
        a.st[6] += std::max(0.0, t.total - sum);
        a.total += t.total;
        a.n++;
    }
    if (acc.empty())
        return;
    static const char* names[7] = {"cost", "aggregation", "selection", "refinement", "warping", "hole handling", "other"};
    static const cv::Scalar colors[7] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                         {189, 103, 148}, {75, 86, 140}, {190, 190, 190}};
    const int nBars = (int)(aggs.size() * modes.size());
    Plot p(std::max(820, 120 + 62 * nBars + 190), 520, title, "", "share of the time per view (%)");
    p.setRange(-0.7, nBars - 0.3, 0, 100);
    p.axes({}, {0, 20, 40, 60, 80, 100}, {" "}); // no numeric x ticks: the bars are named below
    int i = 0;
    for (const auto& a : aggs)
        for (const auto& m : modes)
        {
            auto it = acc.find(a + "/" + m);
            if (it != acc.end() && it->second.total > 0)
            {
                double y = 0;
                for (int k = 0; k < 7; k++)
                {
                    const double share = 100.0 * it->second.st[k] / it->second.total;
                    if (share > 0)
                        p.bar(i, y, y + share, 40, colors[k]);
                    y += share;
                }
                p.label(i, 100, num(it->second.total / it->second.n, 0) + " ms", 0.36, -6);
            }
            p.xText(i, a, 0, 0.45);
            p.xText(i, m == "forward" ? "fwd" : "inv", 1, 0.38);
            i++;
        }
    std::vector<LegendEntry> legend;
    for (int k = 6; k >= 0; k--)
        legend.push_back({names[k], colors[k], -1, true});
    p.legend(legend, "stage");
    p.note("bar tops: mean end-to-end ms per view; 'other' = total minus the six stages (range, copies)");
    savePlot(path, p, written);
}

//! Median on/off: grouped bars of NRMSE all per aggregator (paper Fig. 19).
void plotMedianSweep(const std::vector<Row>& rows, const std::vector<std::string>& aggs, const std::string& title,
                     const fs::path& path, std::vector<std::string>& written)
{
    std::map<std::string, double> v;
    std::vector<double> ys = {0};
    for (const auto& r : rows)
    {
        v[r.aggregator + (r.median ? "/on" : "/off")] = r.nrmseAll;
        ys.push_back(r.nrmseAll);
    }
    if (rows.empty())
        return;
    Plot p(820, 520, title, "aggregator", "NRMSE all");
    p.fitRange({-0.6, aggs.size() - 0.4}, ys, true);
    p.setRange(-0.6, aggs.size() - 0.4, 0, *std::max_element(ys.begin(), ys.end()) * 1.15);
    p.axes({}, {}, {" "});
    const cv::Scalar off(200, 200, 200), on(180, 119, 31);
    for (size_t i = 0; i < aggs.size(); i++)
    {
        for (int m = 0; m < 2; m++)
        {
            auto it = v.find(aggs[i] + (m ? "/on" : "/off"));
            if (it == v.end())
                continue;
            const double x = i + (m ? 0.18 : -0.18);
            p.bar(x, 0, it->second, 34, m ? on : off);
            p.label(x, it->second, num(it->second, 3), 0.34, -5);
        }
        p.xText((double)i, aggs[i], 0, 0.45);
    }
    p.legend({{"median off", off, -1, true}, {"median on", on, -1, true}}, "3x3 median");
    savePlot(path, p, written);
}

//! Truncation sweep: NRMSE all vs t, one line per aggregator (paper Fig. 20).
void plotTruncationSweep(const std::vector<Row>& rows, const std::vector<std::string>& aggs,
                         const std::vector<int>& truncs, const std::string& title, const fs::path& path,
                         std::vector<std::string>& written)
{
    if (rows.empty())
        return;
    std::vector<double> ys;
    for (const auto& r : rows)
        ys.push_back(r.nrmseAll);
    Plot p(820, 520, title, "truncation t (log scale)", "NRMSE all");
    const double lo = *std::min_element(truncs.begin(), truncs.end()), hi = *std::max_element(truncs.begin(), truncs.end());
    const double ymin = *std::min_element(ys.begin(), ys.end()), ymax = *std::max_element(ys.begin(), ys.end());
    const double my = std::max((ymax - ymin) * 0.1, 1e-3);
    p.setRange(lo / 1.25, hi * 1.25, std::max(0.0, ymin - my), ymax + my, true);
    std::vector<double> xt;
    std::vector<std::string> xl;
    for (int t : truncs)
    {
        xt.push_back(t);
        xl.push_back(std::to_string(t));
    }
    p.axes(xt, {}, xl);
    std::vector<LegendEntry> legend;
    for (const auto& a : aggs)
    {
        std::vector<cv::Point2d> pts;
        for (int t : truncs)
            for (const auto& r : rows)
                if (r.aggregator == a && r.truncation == t)
                    pts.push_back(cv::Point2d(t, r.nrmseAll));
        if (pts.empty())
            continue;
        const int k = aggIndex(a);
        p.polyline(pts, aggColors()[k], 2);
        for (const auto& q : pts)
            p.marker(q.x, q.y, k, aggColors()[k], true, 5);
        legend.push_back({aggLabel(a), aggColors()[k], k, true});
    }
    p.legend(legend, "aggregator");
    savePlot(path, p, written);
}

// --- the Markdown report ----------------------------------------------------------------------
double meanOf(const std::vector<double>& v)
{
    double s = 0;
    int n = 0;
    for (double x : v)
        if (!std::isnan(x))
        {
            s += x;
            n++;
        }
    return n ? s / n : NaN;
}

std::string pivot(const std::vector<Row>& rows, const std::vector<std::string>& sceneNames,
                  const std::vector<std::string>& aggs, const std::vector<std::string>& modes,
                  double Row::*field, int digits, const std::string& what)
{
    std::ostringstream os;
    os << "| " << what << " |";
    for (const auto& s : sceneNames)
        os << ' ' << s << " |";
    os << " mean |\n| --- |";
    for (size_t i = 0; i <= sceneNames.size(); i++)
        os << " ---: |";
    os << "\n";
    for (const auto& m : modes)
        for (const auto& a : aggs)
        {
            os << "| " << a << ' ' << m << " |";
            std::vector<double> vals;
            for (const auto& s : sceneNames)
            {
                double v = NaN;
                for (const auto& r : rows)
                    if (r.scene == s && r.aggregator == a && r.mode == m)
                        v = r.*field;
                vals.push_back(v);
                os << ' ' << mdNum(v, digits) << " |";
            }
            os << ' ' << mdNum(meanOf(vals), digits) << " |\n";
        }
    return os.str();
}

std::vector<int> parseIntList(const std::string& s, const char* opt, int lo, int hi)
{
    std::vector<int> out;
    for (const auto& item : splitList(s))
    {
        char* end = nullptr;
        const long v = std::strtol(item.c_str(), &end, 10);
        if (*end != '\0' || v < lo || v > hi)
            throw UsageError(std::string("--") + opt + ": '" + item + "' is not an integer in " + std::to_string(lo) +
                             ".." + std::to_string(hi));
        out.push_back((int)v);
    }
    if (out.empty())
        throw UsageError(std::string("--") + opt + " is empty");
    return out;
}

std::vector<std::string> parseNameList(const std::string& s, const char* opt, const std::vector<std::string>& allowed)
{
    std::vector<std::string> out = splitList(s);
    if (out.empty())
        throw UsageError(std::string("--") + opt + " is empty");
    for (const auto& x : out)
        if (std::find(allowed.begin(), allowed.end(), x) == allowed.end())
            throw UsageError(std::string("--") + opt + ": '" + x + "'; accepted: " + Args::join(allowed, ","));
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    return runSample("stereoview_evaluate", [&]() -> int {
        Args args(argc, argv, {"data", "out", "scenes", "aggregators", "modes", "num-disparities", "truncation", "median", "subpixel",
                               "repeat", "sweeps", "sweep-scenes", "sweep-modes", "truncations", "sweep-repeat", "sgm",
                               "true-disparities", "sgbm-maps", "derivative", "boundary-smoothing"});
        if (args.help())
        {
            std::printf(kUsage, sceneLayoutsHelp().c_str());
            return EXIT_OK;
        }
        if (!args.has("data") || !args.has("out"))
            throw UsageError("--data and --out are required");
        const std::vector<std::string> aggs = parseNameList(args.str("aggregators", "sq,sh,bo,tr,aw"), "aggregators", aggregatorNames());
        const std::vector<std::string> modes = parseNameList(args.str("modes", "splat,forward,inverse"), "modes", {"splat", "forward", "inverse"});
        const std::string rangeArg = args.str("num-disparities", "truth");
        int fixedRange = -1; // -1 = from the truth
        if (rangeArg != "truth")
            fixedRange = (int)args.integer("num-disparities", 0, 0, 1 << 20);
        const int truncation = (int)args.integer("truncation", 32, 1, 255);
        const bool median = args.onOff("median", true);
        const int subpixel = args.has("subpixel") ? (args.onOff("subpixel", false) ? 1 : 0) : -1;
        if (args.has("boundary-smoothing"))
            g_boundarySmoothing = args.onOff("boundary-smoothing", true) ? 1 : 0;
        const int repeat = (int)args.integer("repeat", 3, 1, 1000);
        const bool sweeps = args.onOff("sweeps", true);
        const bool trueDisparities = args.onOff("true-disparities", true);
        const bool sgbmMaps = args.onOff("sgbm-maps", true);
        const std::vector<std::string> sweepModes = parseNameList(args.str("sweep-modes", "inverse"), "sweep-modes", {"splat", "forward", "inverse"});
        if (args.has("sgm"))
            g_sgmParams = splitList(args.str("sgm"));
        if (args.has("derivative"))
            g_derivativeParams = splitList(args.str("derivative"));
        const std::vector<int> truncs = parseIntList(args.str("truncations", "4,8,16,32,64,128,255"), "truncations", 1, 255);
        const int sweepRepeat = (int)args.integer("sweep-repeat", 1, 1, 1000);
        const fs::path dataDir = args.str("data"), outDir = args.str("out");

        // --- scenes ---------------------------------------------------------------------------
        if (!fs::is_directory(dataDir))
            CV_Error_(cv::Error::StsObjectNotFound, ("--data '%s' is not a directory", dataDir.string().c_str()));
        std::vector<std::string> dirs;
        if (isSceneDir(dataDir.string()))
        {
            if (args.has("scenes"))
                throw UsageError("--data is a scene directory itself; --scenes does not apply");
            dirs.push_back(dataDir.string());
        }
        else
        {
            std::vector<std::string> all;
            for (const auto& e : fs::directory_iterator(dataDir))
                if (e.is_directory() && isSceneDir(e.path().string()))
                    all.push_back(e.path().filename().string());
            std::sort(all.begin(), all.end());
            std::vector<std::string> names;
            if (args.has("scenes") && args.str("scenes") != "all")
                names = splitList(args.str("scenes"));
            else if (args.has("scenes"))
                names = all;
            else
            {
                for (const char* n : {"tsukuba", "venus", "teddy", "cones"})
                    if (std::find(all.begin(), all.end(), n) != all.end())
                        names.push_back(n);
                if (names.empty())
                    names = all;
            }
            if (names.empty())
                throw std::runtime_error("no scene directory found under '" + dataDir.string() +
                                         "'; a scene directory holds the files of one of:\n" + sceneLayoutsHelp());
            for (const auto& n : names)
                dirs.push_back((dataDir / n).string()); // loadScene names the expected files when the layout is unknown
        }

        std::vector<SceneData> scenes;
        std::string scenesCsv = "scene,layout,width,height,disparity_scale,true_max_disparity,num_disparities,nonocc_pixels\n";
        for (const auto& d : dirs)
        {
            SceneData sd;
            sd.scene = loadScene(d);
            const Scene& sc = sd.scene;
            if (sc.hasLeftRightTruth())
            {
                sv::computeNonOccludedMask(sc.trueLeft, sc.trueRight, 0.5, sd.nonoccCentre);
                sv::computeNonOccludedMask(sc.trueLeft, sc.trueRight, 0.0, sd.nonoccLeft);
            }
            if (fixedRange >= 0)
                sd.numDisparities = fixedRange;
            else if (sc.trueMaxDisparity > 0)
                sd.numDisparities = numDisparitiesFromTruth(sc.trueMaxDisparity, sc.left.cols);
            else
                sd.numDisparities = 0;
            if (sd.numDisparities >= sc.left.cols)
                throw UsageError(cv::format("--num-disparities %d must be below the width %d of scene '%s'",
                                            sd.numDisparities, sc.left.cols, sc.name.c_str()));
            std::printf("scene %-9s %-15s %dx%d  true max disparity %s  range %s  nonocc %s\n", sc.name.c_str(),
                        sc.layout.c_str(), sc.left.cols, sc.left.rows, num(sc.trueMaxDisparity, 2).c_str(),
                        sd.numDisparities ? std::to_string(sd.numDisparities).c_str() : "estimated",
                        sd.nonoccCentre.empty() ? "n/a" : num(100.0 * cv::countNonZero(sd.nonoccCentre) / sd.nonoccCentre.total(), 1).append(" %").c_str());
            scenesCsv += sc.name + "," + sc.layout + "," + std::to_string(sc.left.cols) + "," + std::to_string(sc.left.rows) +
                         "," + num(sc.dispScale, 0) + "," + num(sc.trueMaxDisparity, 2) + "," +
                         std::to_string(sd.numDisparities) + "," +
                         (sd.nonoccCentre.empty() ? std::string() : std::to_string(cv::countNonZero(sd.nonoccCentre))) + "\n";
            scenes.push_back(std::move(sd));
        }
        std::error_code ec;
        fs::create_directories(outDir, ec);
        if (ec || !fs::is_directory(outDir))
            CV_Error_(cv::Error::StsError, ("cannot create --out '%s': %s", outDir.string().c_str(), ec.message().c_str()));

        std::vector<std::string> sceneNames;
        for (const auto& sd : scenes)
            sceneNames.push_back(sd.scene.name);

        Evaluator ev(subpixel);
        const int64 tStart = cv::getTickCount();
        // warm-up (thread pool, allocator), not recorded
        ev.run(scenes[0], aggs[0], parseMode(modes[0]), median, truncation, 1);

        // --- main grid ------------------------------------------------------------------------
        std::vector<Row> rows;
        const int total = (int)(scenes.size() * aggs.size() * modes.size());
        for (const auto& sd : scenes)
            for (const auto& a : aggs)
                for (const auto& m : modes)
                {
                    Row r = ev.run(sd, a, parseMode(m), median, truncation, repeat);
                    rows.push_back(r);
                    std::printf("[%3d/%d] %-8s %s %-7s S=%-3d NRMSE all %.4f nonocc %-6s bad %-6s  %7.1f ms\n",
                                (int)rows.size(), total, sd.scene.name.c_str(), a.c_str(), m.c_str(), r.numDisparities,
                                r.nrmseAll, mdNum(r.nrmseNonocc, 4).c_str(), mdNum(r.badNonocc, 4).c_str(), r.ms);
                    std::fflush(stdout);
                }
        writeText(outDir / "results.csv", csvTable(rows));
        writeText(outDir / "scenes.csv", scenesCsv);
        {
            std::string s = "scene,aggregator,mode,num_disparities,cost_ms,aggregation_ms,selection_ms,refinement_ms,warping_ms,hole_handling_ms,total_ms\n";
            for (const auto& r : rows)
                s += r.scene + "," + r.aggregator + "," + r.mode + "," + std::to_string(r.numDisparities) + "," +
                     num(r.stages.cost, 2) + "," + num(r.stages.aggregation, 2) + "," + num(r.stages.selection, 2) + "," +
                     num(r.stages.refinement, 2) + "," + num(r.stages.warping, 2) + "," + num(r.stages.holeHandling, 2) +
                     "," + num(r.stages.total, 2) + "\n";
            writeText(outDir / "stage_times.csv", s);
        }

        // --- true disparities + our back end ----------------------------------------------------
        std::vector<TruthRow> truthRows;
        if (trueDisparities)
        {
            std::string s = "scene,splat_d0_nrmse_all,splat_d0_nrmse_nonocc,forward_d0_nrmse_all,forward_d0_nrmse_nonocc,"
                            "forward_d0_d1_nrmse_all,forward_d0_d1_nrmse_nonocc,forward_d0_d1_ms\n";
            for (const auto& sd : scenes)
                if (sd.scene.hasLeftRightTruth())
                {
                    const TruthRow r = runTrueDisparities(sd);
                    truthRows.push_back(r);
                    std::printf("[truth] %-8s splat D0 %.4f / %s  forward D0 %.4f / %s  forward D0,D1 %.4f / %s\n",
                                r.scene.c_str(), r.splatAll, mdNum(r.splatNonocc, 4).c_str(), r.d0All,
                                mdNum(r.d0Nonocc, 4).c_str(), r.d01All, mdNum(r.d01Nonocc, 4).c_str());
                    s += r.scene + "," + num(r.splatAll, 4) + "," + num(r.splatNonocc, 4) + "," + num(r.d0All, 4) + "," +
                         num(r.d0Nonocc, 4) + "," + num(r.d01All, 4) + "," + num(r.d01Nonocc, 4) + "," + num(r.ms, 2) + "\n";
                }
            writeText(outDir / "true_disparities.csv", s);
        }

        // --- StereoSGBM's maps + our back end -------------------------------------------------------
        std::vector<SgbmRow> sgbmRows;
        if (sgbmMaps)
        {
            std::string s = "scene,num_disparities,nrmse_all,nrmse_nonocc,ms,nrmse_all_left_only,nrmse_nonocc_left_only\n";
            for (const auto& sd : scenes)
            {
                const SgbmRow r = runSgbmMaps(sd);
                sgbmRows.push_back(r);
                std::printf("[sgbm]  %-8s S=%-3d NRMSE all %.4f nonocc %s; left map alone %.4f / %s\n", r.scene.c_str(),
                            r.numDisparities, r.all, mdNum(r.nonocc, 4).c_str(), r.allD0, mdNum(r.nonoccD0, 4).c_str());
                s += r.scene + "," + std::to_string(r.numDisparities) + "," + num(r.all, 4) + "," + num(r.nonocc, 4) + "," +
                     num(r.ms, 2) + "," + num(r.allD0, 4) + "," + num(r.nonoccD0, 4) + "\n";
            }
            writeText(outDir / "sgbm_maps.csv", s);
        }

        // --- sweeps ---------------------------------------------------------------------------
        std::vector<Row> medianRows, truncRows;
        std::vector<const SceneData*> sweepScenes;
        if (sweeps)
        {
            std::vector<std::string> names;
            if (args.has("sweep-scenes"))
                names = splitList(args.str("sweep-scenes"));
            else
                names = {std::find(sceneNames.begin(), sceneNames.end(), "teddy") != sceneNames.end() ? "teddy" : sceneNames[0]};
            for (const auto& n : names)
            {
                auto it = std::find(sceneNames.begin(), sceneNames.end(), n);
                if (it == sceneNames.end())
                    throw UsageError("--sweep-scenes: '" + n + "' is not among the evaluated scenes (" + Args::join(sceneNames, ",") + ")");
                sweepScenes.push_back(&scenes[it - sceneNames.begin()]);
            }
            const int nSweep = (int)(sweepScenes.size() * sweepModes.size() * aggs.size() * (2 + truncs.size()));
            int done = 0;
            for (const SceneData* sd : sweepScenes)
                for (const auto& m : sweepModes)
                    for (const auto& a : aggs)
                    {
                        for (int med = 0; med < 2; med++)
                        {
                            medianRows.push_back(ev.run(*sd, a, parseMode(m), med != 0, truncation, sweepRepeat));
                            const Row& r = medianRows.back();
                            std::printf("[sweep %3d/%d] %-8s %s %-7s median %-3s NRMSE all %.4f\n", ++done, nSweep,
                                        r.scene.c_str(), a.c_str(), m.c_str(), med ? "on" : "off", r.nrmseAll);
                            std::fflush(stdout);
                        }
                        for (int t : truncs)
                        {
                            truncRows.push_back(ev.run(*sd, a, parseMode(m), median, t, sweepRepeat));
                            const Row& r = truncRows.back();
                            std::printf("[sweep %3d/%d] %-8s %s %-7s t %-3d NRMSE all %.4f\n", ++done, nSweep,
                                        r.scene.c_str(), a.c_str(), m.c_str(), t, r.nrmseAll);
                            std::fflush(stdout);
                        }
                    }
            writeText(outDir / "sweep_median.csv", csvTable(medianRows));
            writeText(outDir / "sweep_truncation.csv", csvTable(truncRows));
        }

        // --- plots ----------------------------------------------------------------------------
        std::vector<std::string> plots;
        {
            // mean over scenes per aggregator x mode
            std::vector<Row> mean;
            for (const auto& a : aggs)
                for (const auto& m : modes)
                {
                    Row r;
                    r.aggregator = a;
                    r.mode = m;
                    std::vector<double> n, t;
                    for (const auto& x : rows)
                        if (x.aggregator == a && x.mode == m)
                        {
                            n.push_back(x.nrmseAll);
                            t.push_back(x.ms);
                        }
                    r.nrmseAll = meanOf(n);
                    r.ms = meanOf(t);
                    mean.push_back(r);
                }
            plotQualityComplexity(mean, "Quality vs complexity, mean over " + Args::join(sceneNames, ", "),
                                  outDir / "quality_complexity_mean.png", plots);
            for (const auto& s : sceneNames)
            {
                std::vector<Row> sub;
                for (const auto& x : rows)
                    if (x.scene == s)
                        sub.push_back(x);
                plotQualityComplexity(sub, "Quality vs complexity, " + s, outDir / ("quality_complexity_" + s + ".png"), plots);
            }
            plotStageShares(rows, aggs, modes, "Per-stage time shares, mean over " + Args::join(sceneNames, ", "),
                            outDir / "stage_shares.png", plots);
        }
        for (const SceneData* sd : sweepScenes)
            for (const auto& m : sweepModes)
            {
                std::vector<Row> med, tr;
                for (const auto& r : medianRows)
                    if (r.scene == sd->scene.name && r.mode == m)
                        med.push_back(r);
                for (const auto& r : truncRows)
                    if (r.scene == sd->scene.name && r.mode == m)
                        tr.push_back(r);
                const std::string tag = sd->scene.name + "_" + m;
                plotMedianSweep(med, aggs, "Median refinement on/off, " + sd->scene.name + ", " + m + " warping, t = " +
                                               std::to_string(truncation),
                                outDir / ("sweep_median_" + tag + ".png"), plots);
                plotTruncationSweep(tr, aggs, truncs, "Truncation sweep, " + sd->scene.name + ", " + m + " warping, median " +
                                                          (median ? "on" : "off"),
                                    outDir / ("sweep_truncation_" + tag + ".png"), plots);
            }

        // --- Markdown -------------------------------------------------------------------------
        const double elapsed = (cv::getTickCount() - tStart) / cv::getTickFrequency();
        std::ostringstream md;
        md << "# stereoview evaluation: centre view (s = 0.5)\n\n";
        md << "Command: `";
        for (int i = 0; i < argc; i++)
            md << (i ? " " : "") << argv[i];
        md << "`\n\n";
        md << "Settings: truncation t = " << truncation << ", median " << (median ? "on" : "off")
           << ", range " << (fixedRange < 0 ? "from the truth (max true disparity + 1, rounded up to a multiple of 16)"
                                            : fixedRange == 0 ? "estimated per pair" : std::to_string(fixedRange))
           << ", ms_per_view = median of " << repeat << " end-to-end run(s), " << cv::getNumThreads()
           << " OpenCV thread(s). Wall time of the evaluation: " << num(elapsed, 1) << " s.\n\n";
        md << "bad_* = share of D0 pixels off by more than 1 px (inverse rows: D0 of the same front end at s = 0, untimed). "
              "Empty (–) where the scene has no left/right truth.\n\n";
        md << "## Scenes\n\n| scene | layout | size | true max d | range S |\n| --- | --- | --- | ---: | ---: |\n";
        for (const auto& sd : scenes)
            md << "| " << sd.scene.name << " | " << sd.scene.layout << " | " << sd.scene.left.cols << "x" << sd.scene.left.rows
               << " | " << mdNum(sd.scene.trueMaxDisparity, 2) << " | "
               << (sd.numDisparities ? std::to_string(sd.numDisparities) : std::string("estimated")) << " |\n";
        md << "\n## NRMSE all\n\n" << pivot(rows, sceneNames, aggs, modes, &Row::nrmseAll, 4, "NRMSE all");
        md << "\n## NRMSE nonocc\n\n" << pivot(rows, sceneNames, aggs, modes, &Row::nrmseNonocc, 4, "NRMSE nonocc");
        md << "\n## ms per view\n\n" << pivot(rows, sceneNames, aggs, modes, &Row::ms, 1, "ms/view");
        md << "\n## D0 bad pixels (> 1 px), nonocc\n\n" << pivot(rows, sceneNames, aggs, {modes[0]}, &Row::badNonocc, 4, "bad nonocc");
        if (!truthRows.empty())
            md << "\n## True disparities + our back end (NRMSE all / nonocc)\n\n"
                  "The scenes' true D0 (and D1), unknown truth as invalid, instead of the front end's: "
                  "the back end alone (warping + HoleHandler, s = 0.5). splat = ForwardWarper (the paper), "
                  "forward = DisparityFirstWarper.\n\n"
               << truthTable(truthRows);
        if (!sgbmRows.empty())
            md << "\n## StereoSGBM's maps + our back end\n\n"
                  "OpenCV StereoSGBM (3-way, block 5, P1 = 8*3*25, P2 = 32*3*25, uniqueness 10, speckle 100 / 2) "
                  "for the left and the mirrored right view, given as CV_16S to DisparityFirstWarper "
                  "(photometric holes, l = 40) + HoleHandler (the view's background), s = 0.5; \"left map alone\": "
                  "the same renderer given SGBM's left map only.\n\n"
               << sgbmTable(sgbmRows);
        md << "\n## All results\n\n" << mdTable(rows);
        if (sweeps)
        {
            md << "\n## Sweep: median on/off\n\n" << mdTable(medianRows);
            md << "\n## Sweep: truncation\n\n" << mdTable(truncRows);
        }
        md << "\n## Plots\n\n";
        for (const auto& p : plots)
            md << "![" << p << "](" << p << ")\n";
        writeText(outDir / "results.md", md.str());

        std::printf("wrote %s: results.csv, results.md, scenes.csv, stage_times.csv%s, %d plots (%.1f s)\n",
                    fs::absolute(outDir).lexically_normal().string().c_str(),
                    sweeps ? ", sweep_median.csv, sweep_truncation.csv" : "", (int)plots.size(), elapsed);
        return EXIT_OK;
    });
}
