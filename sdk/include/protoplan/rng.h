#pragma once

/// @file
/// The run's random number generator. All randomness in a run comes from one of these,
/// seeded from the study's seed and passed in, so that the same study and seed give the same
/// trajectory bit for bit. The generator (xoshiro256** seeded by splitmix64) and the
/// distributions are implemented here, not taken from <random>, so results do not depend on
/// the standard library.

#include "protoplan/geometry.h"

#include <cstdint>

namespace protoplan::sdk {

class Rng {
public:
    Rng() : Rng(0) {}
    explicit Rng(std::uint64_t seed);

    /// 64 uniformly distributed bits.
    std::uint64_t next();
    /// Uniform in [0, 1), 53 bits of resolution.
    double uniform();
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [0, n), n > 0, without modulo bias.
    std::uint64_t below(std::uint64_t n);
    /// Standard normal deviate (Marsaglia polar method).
    double normal();
    /// Uniform point in the box.
    Vec3 uniformIn(const Aabb& box);
    /// Uniformly distributed unit quaternion (Shoemake).
    Quat uniformRotation();

private:
    std::uint64_t s_[4];
};

}  // namespace protoplan::sdk
