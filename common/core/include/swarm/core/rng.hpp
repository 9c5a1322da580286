#pragma once
/// Seeded pseudo-random numbers that are identical on every platform and compiler.
///
/// The standard library's distributions are implementation-defined, so runs would not be bit-for-bit
/// reproducible across toolchains; this generator (xoshiro256**, seeded with SplitMix64) and its
/// distributions are fully specified here.

#include <cstdint>

namespace swarm::core {

class Rng {
  public:
    /// A generator for one independent stream of a run: the same (seed, stream) gives the same
    /// numbers. Each robot uses stream = its id, so a robot draws the same numbers in the simulator
    /// and in its own agent process.
    Rng(std::uint64_t seed, std::uint64_t stream);

    std::uint64_t nextU64();
    /// Uniform in [0, 1), 53 random bits.
    double uniform01();
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
    /// Uniform integer in [0, n); n must be > 0.
    std::uint64_t below(std::uint64_t n);
    /// Standard normal deviate (Box–Muller, one value per call).
    double normal();
    /// True with probability p.
    bool bernoulli(double p) { return uniform01() < p; }

  private:
    std::uint64_t s_[4];
};

}  // namespace swarm::core
