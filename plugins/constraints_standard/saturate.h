#pragma once

// The saturation the soft constraints share: v scaled down to length `limit` when longer.

#include "protoplan/geometry.h"

namespace protoplan::plugins::constraints_standard {

inline sdk::Vec3 saturate(const sdk::Vec3& v, double limit) {
    const double n = v.norm();
    return n > limit ? sdk::Vec3(v * (limit / n)) : v;
}

}  // namespace protoplan::plugins::constraints_standard
