#pragma once

// The search behind `protoplan margin`: the boundary of a parameter between values for which
// a study succeeds and values for which it does not, by bisection — or, with k probes per
// round, k-section: k evenly spaced probes between the last success and the first failure
// shrink the interval k+1 times per round, as fast as k rounds of bisection would in log2(k+1).
//
// It assumes one boundary (monotone: success on one side, failure on the other) and checks
// both ends first: which end succeeds says whether the largest or the smallest succeeding
// value is sought; if both ends agree there is no boundary to find in the range. A round whose
// probes contradict the assumption (a success beyond a failure) is reported, and the search
// keeps to the first failure from the successful side.

#include <functional>
#include <string>
#include <vector>

namespace protoplan::app::sweep {

struct MarginQuery {
    double lo = 0, hi = 1;   ///< the range, lo < hi
    double tolerance = 0;    ///< stop when last success and first failure are this close
    bool integer = false;    ///< probe integers only (the study holds an integer there)
    int probesPerRound = 1;  ///< k
};

struct MarginProbe {
    double value = 0;
    bool success = false;
    int round = 0;  ///< 0: the ends
};

struct MarginResult {
    bool found = false;        ///< one end succeeds and the other does not
    bool largest = true;       ///< the largest succeeding value was sought (lo succeeds)
    double lastSuccess = 0;    ///< the boundary from the successful side
    double firstFailure = 0;   ///< and from the failing side
    std::vector<MarginProbe> probes;  ///< in the order they were run
    std::vector<std::string> notes;   ///< contradictions of the monotone assumption
    std::string stopped;       ///< set when `evaluate` gave up (a probe without a result)
};

/// `evaluate` runs a round of probes and says for each whether it succeeded; it returns false
/// (with why in `stopped`) when a probe could not be decided.
using MarginEvaluate = std::function<bool(const std::vector<double>& values, std::vector<bool>& success, std::string& why)>;

MarginResult searchMargin(const MarginQuery& q, const MarginEvaluate& evaluate);

/// The interior probes of a round between `from` and `to` (either order): k evenly spaced,
/// integers without repeats or ends when `integer`.
std::vector<double> roundProbes(double from, double to, int k, bool integer);

}  // namespace protoplan::app::sweep
