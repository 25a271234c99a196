#include "sweep/margin_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace protoplan::app::sweep {
namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

}  // namespace

std::vector<double> roundProbes(double from, double to, int k, bool integer) {
    std::vector<double> out;
    for (int j = 1; j <= k; ++j) {
        double x = from + (to - from) * double(j) / double(k + 1);
        if (integer) {
            x = std::round(x);
            if (x == from || x == to || (!out.empty() && x == out.back())) continue;
        }
        out.push_back(x);
    }
    return out;
}

MarginResult searchMargin(const MarginQuery& q, const MarginEvaluate& evaluate) {
    MarginResult r;
    std::vector<bool> ok;
    if (!evaluate({q.lo, q.hi}, ok, r.stopped)) return r;
    r.probes = {{q.lo, ok[0], 0}, {q.hi, ok[1], 0}};
    if (ok[0] == ok[1]) return r;
    r.found = true;
    r.largest = ok[0];
    double s = r.largest ? q.lo : q.hi, f = r.largest ? q.hi : q.lo;
    const double tol = q.integer ? std::max(1.0, q.tolerance) : q.tolerance;
    for (int round = 1; std::abs(f - s) > tol; ++round) {
        const std::vector<double> xs = roundProbes(s, f, q.probesPerRound, q.integer);
        if (xs.empty()) break;  // adjacent integers
        if (!evaluate(xs, ok, r.stopped)) break;
        std::size_t firstFail = xs.size();
        for (std::size_t j = 0; j < xs.size(); ++j) {
            r.probes.push_back({xs[j], ok[j], round});
            if (!ok[j] && firstFail == xs.size()) firstFail = j;
            if (ok[j] && firstFail < xs.size())
                r.notes.push_back("not monotone: succeeds at " + num(xs[j]) + " beyond a failure at " + num(xs[firstFail]) +
                                  "; the boundary below is the first one from the " + (r.largest ? "low" : "high") + " end");
        }
        if (firstFail > 0) s = xs[firstFail - 1];
        if (firstFail < xs.size()) f = xs[firstFail];
    }
    r.lastSuccess = s;
    r.firstFailure = f;
    return r;
}

}  // namespace protoplan::app::sweep
