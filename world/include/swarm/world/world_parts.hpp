#pragma once
/// The world's decisions without DDS: the run's timeline (area, failures and the world's random stream,
/// tick by tick, exactly as the simulator draws them), when a waiting run starts or gives up, and how
/// often its refusals are published. WorldApp wires them to the topics.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/area_grid.hpp"
#include "swarm/core/rng.hpp"
#include "swarm/dds/sample_check.hpp"

namespace swarm::world {

/// The area, the robots' failures and the world's random stream of one run. Placement draws first, then
/// each tick's scheduled changes in order: the simulator's order, so the area evolves identically.
class WorldTimeline {
  public:
    /// One tick's changes, to publish.
    struct Step {
        int tick = 0;
        std::vector<core::Cell> changedCells;  ///< empty: the area did not change
        bool failuresApplied = false;
    };

    /// Over `spec`, which it reads as the run goes (the world settles spec.agents before the start).
    explicit WorldTimeline(const config::ScenarioSpec& spec);

    /// The run starts with spec.agents robots, all alive: placement draws from the stream.
    void start();
    /// Applies every tick after the last applied through `tick`; returns each tick's changes, in order.
    std::vector<Step> advanceTo(long long tick);

    const core::AreaGrid& area() const { return area_; }
    /// How many times the area has changed.
    std::uint32_t mapVersion() const { return mapVersion_; }
    long long appliedTick() const { return appliedTick_; }
    /// The robots the scenario has failed so far, in id order.
    std::vector<std::uint32_t> failedIds() const;

  private:
    const config::ScenarioSpec& spec_;
    core::AreaGrid area_;
    core::Rng rng_;
    std::vector<bool> alive_;
    std::uint32_t mapVersion_ = 0;
    long long appliedTick_ = 0;
};

/// What a waiting run does next.
enum class Assembly {
    Wait,    ///< not every robot is here yet
    Start,   ///< every expected robot joined and hears the robots that start within its d_max (or,
             ///< settling, none joined for the settle time)
    GiveUp,  ///< the join timeout passed with robots missing or deaf to a start neighbour: a smaller run,
             ///< or one whose first ticks decide on neighbours not yet heard, is not the one asked for
};

struct AssemblyRule {
    int expected = 0;                     ///< robots asked for (ignored when settling)
    double joinTimeoutSeconds = 0;        ///< from the world's start
    std::optional<double> settleSeconds;  ///< as many as join: start once none has joined for this long
    /// Decides at `nowNs` with `joined` robots in, `hearingAll` of them hearing all their start neighbours
    /// (a settling run cannot know them before it starts), the last join at `lastJoinNs`, the world up
    /// since `bootNs`.
    Assembly decide(int joined, int hearingAll, long long nowNs, long long bootNs,
                    long long lastJoinNs) const;
};

/// The world's refusals reach the record through the run control: at most once a second, and only when
/// they changed (a flood of joins must not become a flood of run controls).
class RefusalPublisher {
  public:
    using Counts = std::array<std::uint64_t, dds::kSampleFaultKinds>;
    /// Whether `counts` should go out now; when it says so, they count as published.
    bool due(const Counts& counts, long long nowNs);

  private:
    Counts published_{};
    long long publishedNs_ = 0;
};

}  // namespace swarm::world
