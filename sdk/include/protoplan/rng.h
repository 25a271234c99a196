#pragma once

/// @file
/// The run's random number generator. All randomness in a run comes from one of these,
/// seeded from the study's seed and passed in, so that the same study and seed give the same
/// trajectory bit for bit. The generator (xoshiro256** seeded by splitmix64) and the
/// distributions are implemented here, not taken from <random>, so results do not depend on
/// the standard library.
///
/// An Rng is a 32-byte value: copying it copies the stream (the engine's copy of the previous
/// step's RunState includes it). Not thread-safe: every call advances the state. The host owns
/// the run's generator (RunState::rng) and lends it to the sampler (SamplerQuery::rng);
/// plugins draw from the one they are given (a generator seeded from anything else, the clock
/// say, would break "same study and seed, same trajectory").

#include "protoplan/geometry.h"

#include <cstdint>

namespace protoplan::sdk {

/// xoshiro256** with its own distributions. The same seed gives the same sequence on every
/// platform and standard library.
class Rng {
public:
    /// Seeded with 0.
    Rng() : Rng(0) {}
    /// The state from `seed` through splitmix64 (every seed, 0 included, is fine).
    explicit Rng(std::uint64_t seed);

    /// 64 uniformly distributed bits.
    std::uint64_t next();
    /// Uniform in [0, 1), 53 bits of resolution.
    double uniform();
    /// Uniform in [lo, hi) (lo > hi gives (hi, lo]; lo == hi gives lo).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [0, n), n > 0, without modulo bias (draws again when a value falls in
    /// the biased tail). Throws std::logic_error for n == 0.
    std::uint64_t below(std::uint64_t n);
    /// Standard normal deviate (Marsaglia polar method; one deviate per call, the pair's second
    /// is discarded).
    double normal();
    /// Uniform point in the box (three uniform() draws, x then y then z); the box must not be
    /// empty.
    Vec3 uniformIn(const Aabb& box);
    /// Uniformly distributed unit quaternion (Shoemake).
    Quat uniformRotation();

private:
    std::uint64_t s_[4];
};

}  // namespace protoplan::sdk
