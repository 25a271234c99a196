#include "report/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace protoplan::app {
namespace {

constexpr double kW = 680, kH = 280, kLeft = 78, kRight = 18, kTop = 34, kBottom = 48;

std::string fmt(double v) {
    char b[32];
    if (v == 0) return "0";
    const double a = std::abs(v);
    if (a >= 1e5 || a < 1e-3) std::snprintf(b, sizeof b, "%.3g", v);
    else std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

// A tick label with enough digits to tell neighbouring ticks `step` apart.
std::string tickLabel(double v, double step, double largest) {
    if (std::abs(v) < step * 1e-9) return "0";
    const int digits = std::clamp(int(std::ceil(std::log10(std::max(largest, 1e-300) / std::max(step, 1e-300)))) + 1, 1, 15);
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

// Min/max per bucket keeps the shape of a long series in few points.
void reduce(const std::vector<double>& x, const std::vector<double>& y, std::vector<double>& ox, std::vector<double>& oy) {
    const std::size_t n = std::min(x.size(), y.size());
    if (n <= 800) {
        ox.assign(x.begin(), x.begin() + n);
        oy.assign(y.begin(), y.begin() + n);
        return;
    }
    const std::size_t buckets = 400;
    for (std::size_t b = 0; b < buckets; ++b) {
        const std::size_t lo = b * n / buckets, hi = std::max(lo + 1, (b + 1) * n / buckets);
        std::size_t imin = lo, imax = lo;
        for (std::size_t i = lo; i < hi; ++i) {
            if (std::isnan(y[i])) continue;
            if (std::isnan(y[imin]) || y[i] < y[imin]) imin = i;
            if (std::isnan(y[imax]) || y[i] > y[imax]) imax = i;
        }
        for (std::size_t i : {std::min(imin, imax), std::max(imin, imax)}) {
            ox.push_back(x[i]);
            oy.push_back(y[i]);
        }
    }
}

}  // namespace

std::string escapeHtml(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

std::vector<double> niceTicks(double lo, double hi, int count) {
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / count;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * p;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * p) {
            step = m * p;
            break;
        }
    std::vector<double> t;
    for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push_back(std::abs(v) < step * 1e-9 ? 0 : v);
    return t;
}

std::string svgLineChart(const LineChart& c) {
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
    for (const auto& l : c.lines)
        for (std::size_t i = 0; i < std::min(l.x.size(), l.y.size()); ++i) {
            if (std::isnan(l.y[i]) || (c.logY && l.y[i] <= 0)) continue;
            xlo = std::min(xlo, l.x[i]);
            xhi = std::max(xhi, l.x[i]);
            ylo = std::min(ylo, l.y[i]);
            yhi = std::max(yhi, l.y[i]);
        }
    std::string s = "<svg id=\"" + escapeHtml(c.id) + "\" class=\"chart\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                    num(kW) + " " + num(kH) + "\" width=\"" + num(kW) + "\" height=\"" + num(kH) + "\" role=\"img\">";
    s += "<title>" + escapeHtml(c.title) + "</title>";
    s += "<text x=\"" + num(kW / 2) + "\" y=\"20\" text-anchor=\"middle\" class=\"chart-title\">" + escapeHtml(c.title) + "</text>";
    const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
    if (!std::isfinite(xlo)) {
        s += "<text x=\"" + num(kW / 2) + "\" y=\"" + num(kH / 2) + "\" text-anchor=\"middle\">no data</text></svg>";
        return s;
    }
    if (xhi == xlo) xhi = xlo + 1;
    if (yhi - ylo <= 1e-9 * std::max(std::abs(ylo), std::abs(yhi))) {  // flat: give it some room
        const double pad = ylo == 0 ? 1 : std::abs(ylo) * 0.1;
        ylo -= pad;
        yhi += pad;
    }
    auto ty = [&](double y) { return c.logY ? std::log10(y) : y; };
    const double tlo = ty(ylo), thi = ty(yhi);
    auto px = [&](double x) { return kLeft + (x - xlo) / (xhi - xlo) * pw; };
    auto py = [&](double y) { return kTop + ph - (ty(y) - tlo) / (thi - tlo) * ph; };
    s += "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
         "\" fill=\"#fff\" stroke=\"#999\"/>";
    const std::vector<double> xt = niceTicks(xlo, xhi);
    const double xstep = xt.size() > 1 ? xt[1] - xt[0] : std::abs(xhi - xlo);
    for (double t : xt) {
        s += "<line x1=\"" + num(px(t)) + "\" y1=\"" + num(kTop) + "\" x2=\"" + num(px(t)) + "\" y2=\"" + num(kTop + ph) +
             "\" stroke=\"#eee\"/>";
        s += "<text x=\"" + num(px(t)) + "\" y=\"" + num(kTop + ph + 16) + "\" text-anchor=\"middle\" class=\"tick\">" +
             tickLabel(t, xstep, std::max(std::abs(xlo), std::abs(xhi))) + "</text>";
    }
    std::vector<double> yt;
    if (c.logY)
        for (double e = std::floor(tlo); e <= std::ceil(thi); e += 1) {
            if (e >= tlo - 1e-9 && e <= thi + 1e-9) yt.push_back(std::pow(10.0, e));
        }
    else
        yt = niceTicks(ylo, yhi);
    const double ystep = yt.size() > 1 ? (c.logY ? yt[1] * 0.5 : yt[1] - yt[0]) : std::abs(yhi - ylo);
    for (double t : yt) {
        s += "<line x1=\"" + num(kLeft) + "\" y1=\"" + num(py(t)) + "\" x2=\"" + num(kLeft + pw) + "\" y2=\"" + num(py(t)) +
             "\" stroke=\"#eee\"/>";
        s += "<text x=\"" + num(kLeft - 6) + "\" y=\"" + num(py(t) + 4) + "\" text-anchor=\"end\" class=\"tick\">" +
             (c.logY ? fmt(t) : tickLabel(t, ystep, std::max(std::abs(ylo), std::abs(yhi)))) + "</text>";
    }
    s += "<text x=\"" + num(kLeft + pw / 2) + "\" y=\"" + num(kH - 8) + "\" text-anchor=\"middle\" class=\"axis-label\">" +
         escapeHtml(c.xLabel) + "</text>";
    s += "<text transform=\"translate(16," + num(kTop + ph / 2) + ") rotate(-90)\" text-anchor=\"middle\" class=\"axis-label\">" +
         escapeHtml(c.yLabel) + "</text>";
    double legendX = kLeft + 8;
    for (const auto& l : c.lines) {
        if (l.points) {
            s += "<g class=\"points\" data-name=\"" + escapeHtml(l.name) + "\" fill=\"" + l.color + "\">";
            for (std::size_t i = 0; i < std::min(l.x.size(), l.y.size()); ++i)
                if (!std::isnan(l.y[i]) && !(c.logY && l.y[i] <= 0))
                    s += "<circle cx=\"" + num(px(l.x[i])) + "\" cy=\"" + num(py(l.y[i])) + "\" r=\"3.5\"/>";
            s += "</g>";
        } else {
            std::vector<double> x, y;
            reduce(l.x, l.y, x, y);
            std::string d;
            bool pen = false;
            for (std::size_t i = 0; i < x.size(); ++i) {
                if (std::isnan(y[i]) || (c.logY && y[i] <= 0)) {
                    pen = false;
                    continue;
                }
                d += (pen ? "L" : "M") + num(px(x[i])) + " " + num(py(y[i]));
                pen = true;
            }
            s += "<path class=\"series\" data-name=\"" + escapeHtml(l.name) + "\" d=\"" + d + "\" fill=\"none\" stroke=\"" + l.color +
                 "\" stroke-width=\"1.6\"/>";
        }
        if (c.lines.size() > 1) {
            s += "<text x=\"" + num(legendX) + "\" y=\"" + num(kTop + 14) + "\" fill=\"" + l.color + "\" class=\"legend\">" +
                 escapeHtml(l.name) + "</text>";
            legendX += 12 + 7 * double(l.name.size());
        }
    }
    s += "</svg>";
    return s;
}

std::string svgBarChart(const BarChart& c) {
    const double rowH = 24, top = 34, left = 150, width = 680;
    const double height = top + rowH * double(c.labels.size()) + 36;
    double vmax = 0;
    for (double v : c.values) vmax = std::max(vmax, v);
    if (vmax <= 0) vmax = 1;
    const double pw = width - left - 110;
    std::string s = "<svg id=\"" + escapeHtml(c.id) + "\" class=\"chart\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                    num(width) + " " + num(height) + "\" width=\"" + num(width) + "\" height=\"" + num(height) + "\" role=\"img\">";
    s += "<title>" + escapeHtml(c.title) + "</title>";
    s += "<text x=\"" + num(width / 2) + "\" y=\"20\" text-anchor=\"middle\" class=\"chart-title\">" + escapeHtml(c.title) + "</text>";
    for (std::size_t i = 0; i < c.labels.size(); ++i) {
        const double y = top + rowH * double(i);
        const double w = std::max(1.0, c.values[i] / vmax * pw);
        s += "<text x=\"" + num(left - 8) + "\" y=\"" + num(y + 16) + "\" text-anchor=\"end\" class=\"tick\">" + escapeHtml(c.labels[i]) + "</text>";
        s += "<rect x=\"" + num(left) + "\" y=\"" + num(y + 4) + "\" width=\"" + num(w) + "\" height=\"" + num(rowH - 8) +
             "\" fill=\"#3b7dd8\"/>";
        s += "<text x=\"" + num(left + w + 6) + "\" y=\"" + num(y + 16) + "\" class=\"tick\">" + fmt(c.values[i]) + " " +
             escapeHtml(c.unit) + "</text>";
    }
    s += "<text x=\"" + num(left + pw / 2) + "\" y=\"" + num(height - 8) + "\" text-anchor=\"middle\" class=\"axis-label\">" +
         escapeHtml(c.unit) + "</text></svg>";
    return s;
}

}  // namespace protoplan::app
