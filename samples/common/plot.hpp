// Minimal 2-D plots drawn with OpenCV imgproc (lines, circles, text on a white canvas), for
// the evaluation sample. Not a plotting library: axes with ticks, markers, polylines, bars,
// a legend.
#ifndef STEREOVIEW_SAMPLES_PLOT_HPP
#define STEREOVIEW_SAMPLES_PLOT_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace stereoview_samples {

enum MarkerShape { MARKER_CIRCLE, MARKER_SQUARE, MARKER_TRIANGLE, MARKER_DIAMOND, MARKER_TRIANGLE_DOWN, MARKER_CROSS };

struct LegendEntry
{
    std::string label;
    cv::Scalar color;
    int shape = MARKER_CIRCLE; //!< marker shape, or -1 for a filled box (bars), -2 for a line
    bool filled = true;
};

class Plot
{
public:
    Plot(int width, int height, const std::string& title, const std::string& xlabel, const std::string& ylabel)
        : canvas_(height, width, CV_8UC3, cv::Scalar::all(255)), xlabel_(xlabel), ylabel_(ylabel)
    {
        area_ = cv::Rect(78, 64, width - 78 - 190, height - 64 - 62);
        text(title, cv::Point(area_.x, 24), 0.6, cv::Scalar::all(0), 1);
    }

    //! Data range; with logX the x axis is logarithmic (x > 0).
    void setRange(double x0, double x1, double y0, double y1, bool logX = false)
    {
        if (x1 <= x0) x1 = x0 + 1;
        if (y1 <= y0) y1 = y0 + 1;
        x0_ = x0; x1_ = x1; y0_ = y0; y1_ = y1; logX_ = logX;
    }

    //! Range from data with a margin; y from 0 when `yFromZero`.
    void fitRange(const std::vector<double>& xs, const std::vector<double>& ys, bool yFromZero, bool xFromZero = false)
    {
        double a = *std::min_element(xs.begin(), xs.end()), b = *std::max_element(xs.begin(), xs.end());
        double c = *std::min_element(ys.begin(), ys.end()), d = *std::max_element(ys.begin(), ys.end());
        const double mx = std::max((b - a) * 0.08, 1e-9 + std::abs(b) * 0.02);
        const double my = std::max((d - c) * 0.1, 1e-9 + std::abs(d) * 0.02);
        a = xFromZero ? 0 : std::max(0.0, a - mx);
        b += mx;
        c = yFromZero ? 0 : std::max(0.0, c - my);
        d += my;
        setRange(a, b, c, d);
    }

    cv::Point map(double x, double y) const
    {
        double fx = logX_ ? (std::log(x) - std::log(x0_)) / (std::log(x1_) - std::log(x0_)) : (x - x0_) / (x1_ - x0_);
        double fy = (y - y0_) / (y1_ - y0_);
        return cv::Point(area_.x + (int)std::lround(fx * area_.width), area_.y + area_.height - (int)std::lround(fy * area_.height));
    }

    //! Frame, grid, ticks and labels. Empty tick lists pick "nice" steps.
    void axes(std::vector<double> xticks = {}, std::vector<double> yticks = {},
              const std::vector<std::string>& xtickLabels = {})
    {
        if (xticks.empty() && xtickLabels.empty())
            xticks = niceTicks(x0_, x1_);
        if (yticks.empty())
            yticks = niceTicks(y0_, y1_);
        const cv::Scalar grid(225, 225, 225), ink(0, 0, 0);
        for (double y : yticks)
        {
            const cv::Point p = map(x0_, y);
            cv::line(canvas_, p, cv::Point(area_.x + area_.width, p.y), grid, 1);
            cv::line(canvas_, cv::Point(area_.x - 5, p.y), p, ink, 1);
            const std::string s = fmt(y, y1_ - y0_);
            int base = 0;
            const cv::Size ts = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base);
            text(s, cv::Point(area_.x - 8 - ts.width, p.y + ts.height / 2), 0.4, ink, 1);
        }
        for (size_t i = 0; i < xticks.size(); i++)
        {
            const cv::Point p = map(xticks[i], y0_);
            cv::line(canvas_, p, cv::Point(p.x, area_.y), grid, 1);
            cv::line(canvas_, p, cv::Point(p.x, p.y + 5), ink, 1);
            const std::string s = i < xtickLabels.size() ? xtickLabels[i] : fmt(xticks[i], logX_ ? xticks[i] : x1_ - x0_);
            centredText(s, cv::Point(p.x, p.y + 20), 0.4);
        }
        cv::rectangle(canvas_, area_, ink, 1);
        centredText(xlabel_, cv::Point(area_.x + area_.width / 2, area_.y + area_.height + 44), 0.5);
        text(ylabel_, cv::Point(8, area_.y - 20), 0.45, ink, 1);
    }

    void marker(double x, double y, int shape, const cv::Scalar& color, bool filled, int size = 6)
    {
        drawMarker(map(x, y), shape, color, filled, size);
    }

    void polyline(const std::vector<cv::Point2d>& pts, const cv::Scalar& color, int thickness = 2)
    {
        for (size_t i = 1; i < pts.size(); i++)
            cv::line(canvas_, map(pts[i - 1].x, pts[i - 1].y), map(pts[i].x, pts[i].y), color, thickness, cv::LINE_AA);
    }

    //! A vertical bar from y = a to y = b centred at x with the given width in pixels.
    void bar(double x, double a, double b, int widthPx, const cv::Scalar& color)
    {
        const cv::Point p = map(x, a), q = map(x, b);
        cv::rectangle(canvas_, cv::Point(p.x - widthPx / 2, p.y), cv::Point(p.x + widthPx / 2, q.y), color, cv::FILLED);
        cv::rectangle(canvas_, cv::Point(p.x - widthPx / 2, p.y), cv::Point(p.x + widthPx / 2, q.y), cv::Scalar::all(60), 1);
    }

    void label(double x, double y, const std::string& s, double scale = 0.35, int dy = -6)
    {
        const cv::Point p = map(x, y);
        centredText(s, cv::Point(p.x, p.y + dy), scale);
    }

    //! Text below the plot area at data x (e.g. group names of bar charts), row 0 or 1.
    void xText(double x, const std::string& s, int row = 0, double scale = 0.4)
    {
        const cv::Point p = map(x, y0_);
        centredText(s, cv::Point(p.x, p.y + 18 + 16 * row), scale);
    }

    void legend(const std::vector<LegendEntry>& entries, const std::string& heading = std::string())
    {
        int x = area_.x + area_.width + 18, y = area_.y + 8;
        if (!heading.empty())
        {
            text(heading, cv::Point(x, y + 4), 0.42, cv::Scalar::all(0), 1);
            y += 22;
        }
        for (const auto& e : entries)
        {
            const cv::Point c(x + 8, y);
            if (e.shape == -1)
            {
                cv::rectangle(canvas_, cv::Rect(c.x - 7, c.y - 6, 14, 12), e.color, cv::FILLED);
                cv::rectangle(canvas_, cv::Rect(c.x - 7, c.y - 6, 14, 12), cv::Scalar::all(60), 1);
            }
            else if (e.shape == -2)
                cv::line(canvas_, cv::Point(c.x - 9, c.y), cv::Point(c.x + 9, c.y), e.color, 2, cv::LINE_AA);
            else
                drawMarker(c, e.shape, e.color, e.filled, 6);
            text(e.label, cv::Point(x + 24, y + 5), 0.42, cv::Scalar::all(0), 1);
            y += 22;
        }
    }

    void note(const std::string& s, int row = 0)
    {
        text(s, cv::Point(area_.x, canvas_.rows - 8 - 16 * row), 0.38, cv::Scalar::all(80), 1);
    }

    const cv::Mat& image() const { return canvas_; }

private:
    void text(const std::string& s, cv::Point p, double scale, const cv::Scalar& color, int thick)
    {
        cv::putText(canvas_, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, color, thick, cv::LINE_AA);
    }
    void centredText(const std::string& s, cv::Point p, double scale)
    {
        int base = 0;
        const cv::Size ts = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
        text(s, cv::Point(p.x - ts.width / 2, p.y), scale, cv::Scalar::all(0), 1);
    }
    void drawMarker(cv::Point c, int shape, const cv::Scalar& color, bool filled, int r)
    {
        const int th = filled ? cv::FILLED : 2;
        std::vector<cv::Point> poly;
        switch (shape)
        {
        case MARKER_CIRCLE: cv::circle(canvas_, c, r, color, th, cv::LINE_AA); return;
        case MARKER_SQUARE: cv::rectangle(canvas_, cv::Point(c.x - r, c.y - r), cv::Point(c.x + r, c.y + r), color, th, cv::LINE_AA); return;
        case MARKER_TRIANGLE: poly = {{c.x, c.y - r - 1}, {c.x - r - 1, c.y + r}, {c.x + r + 1, c.y + r}}; break;
        case MARKER_DIAMOND: poly = {{c.x, c.y - r - 2}, {c.x - r - 1, c.y}, {c.x, c.y + r + 2}, {c.x + r + 1, c.y}}; break;
        case MARKER_TRIANGLE_DOWN: poly = {{c.x, c.y + r + 1}, {c.x - r - 1, c.y - r}, {c.x + r + 1, c.y - r}}; break;
        default:
            cv::line(canvas_, cv::Point(c.x - r, c.y - r), cv::Point(c.x + r, c.y + r), color, 2, cv::LINE_AA);
            cv::line(canvas_, cv::Point(c.x - r, c.y + r), cv::Point(c.x + r, c.y - r), color, 2, cv::LINE_AA);
            return;
        }
        if (filled)
            cv::fillConvexPoly(canvas_, poly, color, cv::LINE_AA);
        else
            cv::polylines(canvas_, poly, true, color, 2, cv::LINE_AA);
    }
    static std::vector<double> niceTicks(double a, double b)
    {
        const double raw = (b - a) / 5;
        const double mag = std::pow(10.0, std::floor(std::log10(raw)));
        const double f = raw / mag;
        const double step = (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
        std::vector<double> t;
        for (double v = std::ceil(a / step) * step; v <= b + step * 1e-6; v += step)
            t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
        return t;
    }
    static std::string fmt(double v, double span)
    {
        char buf[32];
        const int digits = span >= 10 ? 0 : span >= 1 ? 1 : span >= 0.1 ? 2 : 3;
        std::snprintf(buf, sizeof buf, "%.*f", digits, v);
        return buf;
    }

    cv::Mat canvas_;
    cv::Rect area_;
    std::string xlabel_, ylabel_;
    double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
    bool logX_ = false;
};

} // namespace stereoview_samples
#endif
