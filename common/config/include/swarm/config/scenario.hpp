#pragma once
/// A validated scenario, as plain data: what a run needs, with every default applied and every value
/// checked. Loading is the only place that knows Protobuf.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/core/result.hpp"

namespace swarm::config {

struct Placement {
    enum class Kind { Random, Concentrated, Explicit };
    Kind kind = Kind::Random;
    double radiusCells = 4.0;
    std::optional<core::Vec2> centre;
    std::vector<core::Vec2> positions;
};

/// The random spreading schedule of the dynamic area (Sec. 3.3).
struct Dynamics {
    int events = 0;
    int firstTick = 50;
    int everyTicks = 50;
    int stepsPerEvent = 1;
    double growProbability = 0.5;
    double shrinkProbability = 0.0;

    bool isEventTick(int tick) const {
        return events > 0 && tick >= firstTick && (tick - firstTick) % everyTicks == 0 &&
               (tick - firstTick) / everyTicks < events;
    }
    int lastEventTick() const { return events > 0 ? firstTick + (events - 1) * everyTicks : -1; }
};

/// Robots that fail (are removed) at a tick (Sec. 4.3): `count` drawn from the seed, or exactly `ids`.
struct Failure {
    int tick = 0;
    int count = 0;
    std::vector<std::uint32_t> ids;
};

struct ScenarioSpec {
    std::string name;
    std::string description;
    std::string sourcePath;  ///< the scenario file, or empty when built in code
    std::string mapPath;
    core::AreaGrid map;
    int agents = 0;
    Placement placement;
    core::RobotParams robot;
    core::ControllerSpec controller;  ///< DVF with its defaults unless the scenario chooses
    /// The controller's parameters as its scenario message with every default filled in, as JSON
    /// (`{"threshold": 14, ...}`), for the record: what the robots really ran.
    std::string controllerParameters;
    core::NoiseParams noise;  ///< actuatorDelayTicks already converted from ms with tickMs
    core::LinkParams link;
    std::vector<core::Partition> partitions;
    Dynamics dynamics;
    std::vector<Failure> failures;
    std::uint64_t seed = 1;
    int maxTicks = 2000;
    double rCovCells = 8.0;
    double tickMs = 100.0;
    bool stopAtConvergence = true;

    /// The last tick at which the scenario changes the world by itself (area spreading, failures, a
    /// partition healing), or -1. The swarm counts as converged only after it.
    int lastScheduledChangeTick() const;
};

/// Command-line values that replace the scenario's own.
struct Overrides {
    std::optional<std::string> mapPath;
    std::optional<int> agents;
    std::optional<std::uint64_t> seed;
    std::optional<double> rCovCells;
    std::optional<int> maxTicks;
    std::optional<double> lossProbability;
    std::optional<double> latencyMs;
    std::optional<double> jitterMs;
    std::optional<std::string>
        controller;  ///< a controller name (core::controllerNames()), with its defaults
};

/// Reads, defaults and validates a scenario file. A syntax error reads "FILE:LINE:COLUMN: message";
/// a semantic one names the field, its value and what is allowed. Nothing is started on failure.
core::Result<ScenarioSpec> loadScenario(const std::string& path, const Overrides& overrides = {});

/// Where the map of a parsed scenario comes from.
enum class MapSource {
    File,      ///< load the scenario's `map` file (relative to the scenario's path)
    External,  ///< leave `map` empty: the caller fills it (an agent gets it from the world over DDS)
};

/// Parses scenario text as if it were the file `path` (which only anchors the relative map path and
/// the messages).
core::Result<ScenarioSpec> parseScenario(const std::string& text, const std::string& path,
                                         const Overrides& overrides = {},
                                         MapSource mapSource = MapSource::File);

/// Table 4's noise knobs (Sec. 4.4), as `swarm bench noise` sets them on a scenario.
struct NoiseEdit {
    double rangeNoiseFactor = 0.0;  ///< noise.range_noise_factor
    double linkLoss = 0.0;          ///< link.loss
    double actuatorDelayMs = 0.0;   ///< noise.actuator_delay_ms
};

/// The scenario file at `path` as text that stands on its own (the map path made absolute), with
/// `edit` applied: one scenario both for the simulator and for a distributed run. Fails as
/// loadScenario does.
core::Result<std::string> scenarioTextWithNoise(const std::string& path, const NoiseEdit& edit);

}  // namespace swarm::config
