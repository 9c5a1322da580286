#pragma once
/// What happens to one beacon on one sender → receiver link: Bernoulli loss, Gilbert–Elliott burst loss,
/// latency with jitter (bounded, so reordering is bounded), and reception that falls with distance like a
/// radio's. The simulator and the agents' receive path draw from the same model (docs/network.md).

#include <cstdint>
#include <vector>

#include "swarm/core/rng.hpp"

namespace swarm::core {

struct LinkParams {
    double lossProbability = 0.0;  ///< Bernoulli loss of each beacon, [0, 1] (Table 4's communication noise)
    /// Gilbert–Elliott: a link is Good or Bad; per beacon it goes Good → Bad with burstStart and Bad → Good
    /// with burstEnd (mean burst length 1 / burstEnd beacons); in Bad a beacon is lost with lossInBurst.
    double burstStart = 0.0;
    double burstEnd = 1.0;
    double lossInBurst = 1.0;
    /// Latency of each beacon: latencyMs + jitterMs * z, z ~ N(0, 1) clipped to [-kJitterClip, kJitterClip]
    /// and the result to >= 0; later beacons can overtake earlier ones by at most 2 kJitterClip jitterMs.
    double latencyMs = 0.0;
    double jitterMs = 0.0;
    /// Distance-dependent reception: p(d) = 1 / (1 + exp((d - rangeCells) / rangeSoftnessCells)), so 50 %
    /// at rangeCells; 0 disables it.
    double rangeCells = 0.0;
    double rangeSoftnessCells = 2.0;

    bool any() const {
        return lossProbability > 0 || burstStart > 0 || latencyMs > 0 || jitterMs > 0 || rangeCells > 0;
    }
};

inline constexpr double kJitterClip = 3.0;

/// The state of one directed link (Gilbert–Elliott's Good/Bad).
class Link {
  public:
    struct Outcome {
        bool delivered = false;
        double delayMs = 0.0;
    };
    /// One beacon over the link between robots `distanceCells` apart.
    Outcome transmit(double distanceCells, const LinkParams& params, Rng& rng);
    bool inBurst() const { return bad_; }

  private:
    bool bad_ = false;
};

/// A network partition: from startTick until endTick (exclusive) no beacon crosses between the robots in
/// `group` and the others, in either direction (100 % loss between the two sets); at endTick it heals.
struct Partition {
    int startTick = 0;
    int endTick = 0;
    std::vector<std::uint32_t> group;  ///< sorted robot ids

    bool active(int tick) const { return tick >= startTick && tick < endTick; }
    /// Whether a beacon between robots a and b is cut at `tick`.
    bool cuts(int tick, std::uint32_t a, std::uint32_t b) const;
};

/// Whether any of `partitions` cuts the link between a and b at `tick`. Inline: it is asked for every pair
/// of neighbours every tick, and most runs have no partition.
inline bool anyCuts(const std::vector<Partition>& partitions, int tick, std::uint32_t a, std::uint32_t b) {
    for (const Partition& p : partitions) {
        if (p.cuts(tick, a, b)) {
            return true;
        }
    }
    return false;
}
/// Whether a partition heals at exactly `tick` (robots then meet neighbours they could not hear).
bool anyHeals(const std::vector<Partition>& partitions, int tick);

}  // namespace swarm::core
