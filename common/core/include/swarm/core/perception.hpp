#pragma once
/// What one robot perceives of the others, written once for both worlds: the simulator offers it the beacon
/// of every robot within range each tick, an agent process every beacon it takes from DDS. Between a beacon
/// and the controller stand the network partition, the link model (loss, bursts, latency, reception range),
/// the beacon's time in flight, staleness, range noise and the range filter (docs/network.md).
///
/// One clock: a beacon's sent tick, the tick whose move it reports. At tick `now` the freshest beacon
/// possible is the one of tick now − 1; its latency runs from the start of tick now. A neighbour whose newest
/// beacon is more than stale_ticks older than that is forgotten. Units: cells, ticks, milliseconds of the run
/// clock (tick k starts at k · tick_ms).

#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include "swarm/core/controller.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

/// One robot's beacon as it reaches another robot's radio.
struct Beacon {
    std::uint32_t from = 0;
    Vec2 pos = Vec2::Zero();
    int sentTick = 0;        ///< the tick whose move `pos` is the result of
    std::uint64_t seq = 0;   ///< the sender's numbering, carried for the driver's counters (unused here)
    long long stampNs = 0;   ///< the sender's clock at sending, carried likewise
    std::uint32_t node = 0;  ///< the key of the sender's node (host), carried likewise
};

/// What became of an offered beacon.
enum class Offered {
    NotForUs,  ///< from beyond the perception range, or across a partition: never on our link
    Lost,      ///< the link lost it
    InFlight,  ///< on its way; perceive() delivers it once its latency has run out
};

class Perception {
  public:
    /// The perception of robot `self` of a run with these parameters.
    Perception(std::uint32_t self, const RobotParams& robot, const NoiseParams& noise, const LinkParams& link,
               const std::vector<Partition>& partitions, double tickMs);

    /// Whether robot `from`, at `fromPos`, is on our link at tick `now`, we standing at `position`: within
    /// the perception range (the simulator's spatial index makes the same test) and across no partition.
    /// The one definition of who can hear whom, for offer() and for the simulator's direct sensing.
    bool inReach(std::uint32_t from, const Vec2& fromPos, const Vec2& position, int now) const {
        return (fromPos - position).squaredNorm() <= robot_.perceptionCells * robot_.perceptionCells &&
               !anyCuts(partitions_, now, self_, from);
    }

    /// A beacon reaches the radio during tick `now`, the robot standing at `position`. Beacons not
    /// inReach() are not heard; the others cross their sender's link (drawn from the receiver's `rng`),
    /// which may lose them or hold them for their latency.
    Offered offer(const Beacon& beacon, const Vec2& position, int now, Rng& rng);

    /// Without a link model every beacon of the tick before is delivered at once, so the simulator senses
    /// robot `id` at `pos` directly at tick `now`: sense(), if it is inReach(). Inline: called for every
    /// robot in range of every robot, every tick.
    void senseDirectly(std::uint32_t id, const Vec2& pos, const Vec2& position, int now, Rng& rng,
                       std::vector<Perceived>& out) const {
        if (inReach(id, pos, position, now)) {
            sense(id, pos, position, rng, out);
        }
    }

    /// The neighbours the controller sees at tick `now`: the beacons due by the tick's start delivered (a
    /// newer sent tick replaces an older one, never the reverse), those silent too long forgotten, then each
    /// held position sensed (sense()), in the order of the senders' ids. `delivered` (when given) receives
    /// every beacon delivered this tick, for counting.
    void perceive(const Vec2& position, int now, Rng& rng, std::vector<Perceived>& out,
                  std::vector<Beacon>* delivered = nullptr);

    /// The range sensor: `pos` with the range noise drawn from `rng`, added to `out` when it falls within
    /// range. Without a link model the simulator senses the robots around it directly, the same way.
    /// Inline: the simulator calls it for every robot in range of every robot, every tick.
    void sense(std::uint32_t id, const Vec2& pos, const Vec2& position, Rng& rng,
               std::vector<Perceived>& out) const {
        const Vec2 seen = sigmaCells_ > 0 ? perturbRange(position, pos, sigmaCells_, rng) : pos;
        if ((seen - position).norm() <= robot_.perceptionCells) {
            out.push_back({id, seen});
        }
    }

    /// The neighbours the last perceive() forgot though they are still within reach, wherever they went
    /// since their last beacon: that one came from closer than the range by more than a robot can move in
    /// the ticks since, and no partition cuts them off. Silent while surely in reach: failed, cut off from
    /// us, or not delivered to us (what an agent on discovery servers makes its participant again for).
    const std::vector<std::uint32_t>& silencedInReach() const { return silencedInReach_; }

    /// The newest beacon held of each neighbour now (after the last perceive()), by sender.
    const std::map<std::uint32_t, Beacon>& held() const { return held_; }
    std::size_t heldCount() const { return held_.size(); }
    /// Of them, those within range of `position` whose newest beacon is at most one tick older than the
    /// freshest possible at `now` (the one of tick now − 1), each passed to `visit`.
    template <typename Visit>
    void visitFreshInRange(const Vec2& position, int now, Visit&& visit) const {
        const double reachSq = robot_.perceptionCells * robot_.perceptionCells;
        for (const auto& [id, b] : held_) {
            if (b.sentTick >= now - 2 && (b.pos - position).squaredNorm() <= reachSq) {
                visit(b);
            }
        }
    }

  private:
    struct InFlight {
        Beacon beacon;
        double dueMs;
    };

    std::uint32_t self_;
    RobotParams robot_;
    NoiseParams noise_;
    LinkParams link_;
    std::vector<Partition> partitions_;
    double tickMs_;
    double sigmaCells_;
    std::unordered_map<std::uint32_t, Link> links_;  // one per sender, with its burst state
    std::vector<InFlight> inFlight_;
    std::map<std::uint32_t, Beacon> held_;  // the newest beacon delivered of each sender
    std::vector<std::uint32_t> silencedInReach_;
};

}  // namespace swarm::core
