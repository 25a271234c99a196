#pragma once

// Charts as inline SVG for the HTML report: line charts with axes, ticks, units and labels,
// and horizontal bar charts. Long series are reduced to at most ~800 points per line, keeping
// each bucket's minimum and maximum so that spikes survive.

#include <string>
#include <vector>

namespace protoplan::app {

struct ChartLine {
    std::string name;
    std::vector<double> x, y;  ///< NaN y values are gaps
    std::string color = "#1f5fbf";
    bool points = false;  ///< a dot at each point instead of a line through them (scatter)
};

struct LineChart {
    std::string id;      ///< element id
    std::string title;
    std::string xLabel;  ///< with unit, e.g. "simulated time (s)"
    std::string yLabel;
    bool logY = false;
    std::vector<ChartLine> lines;
};

std::string svgLineChart(const LineChart& chart);

struct BarChart {
    std::string id, title, unit;
    std::vector<std::string> labels;
    std::vector<double> values;
};

std::string svgBarChart(const BarChart& chart);

/// Tick positions for [lo, hi]: about `count` round numbers (1, 2, 5 x 10^k).
std::vector<double> niceTicks(double lo, double hi, int count = 5);

/// Escapes &, <, >, " for HTML and SVG text.
std::string escapeHtml(const std::string& s);

}  // namespace protoplan::app
