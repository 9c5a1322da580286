#include "swarm/config/scenario.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "scenario.pb.h"
#include "swarm/core/file.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/core/pgm.hpp"

namespace swarm::config {
namespace {

namespace pb = google::protobuf;

class CollectErrors : public pb::io::ErrorCollector {
  public:
    explicit CollectErrors(const std::string& path) : path_(path) {}
    void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
        add(line, column, message);
    }
    void AddWarning(int line, pb::io::ColumnNumber column, const std::string& message) override {
        add(line, column, "warning: " + message);
    }
    const std::string& text() const { return text_; }

  private:
    void add(int line, pb::io::ColumnNumber column, const std::string& message) {
        // Protobuf counts from 0; editors count from 1.
        text_ +=
            path_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message + "\n";
    }
    std::string path_;
    std::string text_;
};

/// Checks values and writes "FILE:LINE:COLUMN: field = value is not allowed: rule" for each bad one,
/// pointing at the field in the file (or at the file when the field is missing).
class Checker {
  public:
    explicit Checker(std::string path) : path_(std::move(path)) {}

    /// `tree` and `message` locate `field` (a field name of `message`) in the file.
    void check(bool ok, const pb::TextFormat::ParseInfoTree* tree, const pb::Message& message,
               const std::string& field, const std::string& shownName, const std::string& value,
               const std::string& rule) {
        if (ok) {
            return;
        }
        errors_ += where(tree, message, field) + ": " + shownName + " = " + value +
                   " is not allowed: " + rule + "\n";
    }
    void fail(const std::string& text) { errors_ += path_ + ": " + text + "\n"; }
    bool ok() const { return errors_.empty(); }
    std::string errors() const { return errors_.substr(0, errors_.empty() ? 0 : errors_.size() - 1); }

  private:
    std::string where(const pb::TextFormat::ParseInfoTree* tree, const pb::Message& message,
                      const std::string& field) const {
        const pb::FieldDescriptor* descriptor = message.GetDescriptor()->FindFieldByName(field);
        if (tree != nullptr && descriptor != nullptr) {
            const pb::TextFormat::ParseLocation location =
                tree->GetLocation(descriptor, descriptor->is_repeated() ? 0 : -1);
            if (location.line >= 0) {
                return path_ + ":" + std::to_string(location.line + 1) + ":" +
                       std::to_string(location.column + 1);
            }
        }
        return path_;
    }
    std::string path_;
    std::string errors_;
};

std::string show(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

std::string show(const core::Vec2& p) {
    std::ostringstream out;
    out << '(' << p.x() << ", " << p.y() << ')';
    return out.str();
}

const pb::TextFormat::ParseInfoTree* nested(const pb::TextFormat::ParseInfoTree& tree,
                                            const pb::Message& message, const std::string& field,
                                            int index = -1) {
    const pb::FieldDescriptor* descriptor = message.GetDescriptor()->FindFieldByName(field);
    return descriptor != nullptr
               ? const_cast<pb::TextFormat::ParseInfoTree&>(tree).GetTreeForNested(descriptor, index)
               : nullptr;
}

core::Vec2 toVec(const proto::Point& p) {
    return {p.x(), p.y()};
}

void readDvf(const proto::Dvf& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
             core::DvfParams& out) {
    check.check(in.speed() > 0 && in.speed() <= 10, tree, in, "speed", "dvf.speed", show(in.speed()),
                "the speed V must be in (0, 10] cells per tick");
    check.check(in.d_max() > 0 && in.d_max() <= 1000, tree, in, "d_max", "dvf.d_max", show(in.d_max()),
                "the perception range must be in (0, 1000] cells");
    check.check(in.a() > 0 && in.a() < 1, tree, in, "a", "dvf.a", show(in.a()),
                "the force constant a must be in (0, 1) (Eq. 8)");
    check.check(in.d_alpha_step() >= 0, tree, in, "d_alpha_step", "dvf.d_alpha_step", show(in.d_alpha_step()),
                "the d_alpha growth step must be >= 0 cells per tick");
    check.check(in.epsilon() > 0, tree, in, "epsilon", "dvf.epsilon", show(in.epsilon()),
                "the convergence threshold must be > 0 cells");
    check.check(in.history_moves() >= 1 && in.history_moves() <= 10000, tree, in, "history_moves",
                "dvf.history_moves", std::to_string(in.history_moves()), "q must be in 1..10000 moves");
    check.check(in.lambda() > 1, tree, in, "lambda", "dvf.lambda", show(in.lambda()),
                "the density constant lambda must be > 1 (Eq. 12)");
    out.speedCellsPerTick = in.speed();
    out.perceptionCells = in.d_max();
    out.forceBase = in.a();
    out.dAlphaStepCells = in.d_alpha_step();
    out.epsilonCells = in.epsilon();
    out.historyMoves = static_cast<int>(in.history_moves());
    out.densityLambda = in.lambda();
    out.holdWhenConverged = in.hold_when_converged();
}

void readNoise(const proto::Noise& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
               double tickMs, core::NoiseParams& out) {
    check.check(in.range_noise_factor() >= 0 && in.range_noise_factor() <= 1, tree, in, "range_noise_factor",
                "noise.range_noise_factor", show(in.range_noise_factor()),
                "the range noise factor a (sigma = a * d_max) must be in [0, 1]");
    check.check(in.actuator_delay_ms() >= 0 && in.actuator_delay_ms() <= 60000, tree, in, "actuator_delay_ms",
                "noise.actuator_delay_ms", show(in.actuator_delay_ms()),
                "the actuator delay must be in [0, 60000] ms");
    out.rangeNoiseFactor = in.range_noise_factor();
    out.staleTicks = static_cast<int>(in.stale_ticks());
    out.actuatorDelayTicks = in.actuator_delay_ms() / tickMs;
}

void readLink(const proto::Link& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
              const Overrides& overrides, core::LinkParams& out) {
    const auto probability = [&](double v, const char* field) {
        check.check(v >= 0 && v <= 1, tree, in, field, std::string("link.") + field, show(v),
                    "a probability must be in [0, 1]");
    };
    out.lossProbability = overrides.lossProbability.value_or(in.loss());
    out.burstStart = in.burst_start();
    out.burstEnd = in.burst_end();
    out.lossInBurst = in.loss_in_burst();
    out.latencyMs = overrides.latencyMs.value_or(in.latency_ms());
    out.jitterMs = overrides.jitterMs.value_or(in.jitter_ms());
    out.rangeCells = in.range_cells();
    out.rangeSoftnessCells = in.range_softness_cells();
    probability(out.lossProbability, "loss");
    probability(out.burstStart, "burst_start");
    probability(out.lossInBurst, "loss_in_burst");
    check.check(out.burstEnd > 0 && out.burstEnd <= 1, tree, in, "burst_end", "link.burst_end",
                show(out.burstEnd), "must be in (0, 1]: 1 / the mean burst length in beacons");
    check.check(out.latencyMs >= 0 && out.latencyMs <= 60000, tree, in, "latency_ms", "link.latency_ms",
                show(out.latencyMs), "the latency must be in [0, 60000] ms");
    check.check(out.jitterMs >= 0 && out.jitterMs <= 60000, tree, in, "jitter_ms", "link.jitter_ms",
                show(out.jitterMs), "the jitter must be in [0, 60000] ms");
    check.check(out.rangeCells >= 0, tree, in, "range_cells", "link.range_cells", show(out.rangeCells),
                "the radio range must be >= 0 cells (0: off)");
    check.check(out.rangeSoftnessCells > 0, tree, in, "range_softness_cells", "link.range_softness_cells",
                show(out.rangeSoftnessCells), "the range softness must be > 0 cells");
}

void readDynamics(const proto::Dynamics& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
                  Dynamics& out) {
    check.check(in.every_ticks() >= 1, tree, in, "every_ticks", "dynamics.every_ticks",
                std::to_string(in.every_ticks()), "events must be at least 1 tick apart");
    check.check(in.grow_probability() >= 0 && in.grow_probability() <= 1, tree, in, "grow_probability",
                "dynamics.grow_probability", show(in.grow_probability()), "a probability must be in [0, 1]");
    check.check(in.shrink_probability() >= 0 && in.shrink_probability() <= 1, tree, in, "shrink_probability",
                "dynamics.shrink_probability", show(in.shrink_probability()),
                "a probability must be in [0, 1]");
    out.events = static_cast<int>(in.events());
    out.firstTick = static_cast<int>(in.first_tick());
    out.everyTicks = static_cast<int>(std::max(1u, in.every_ticks()));
    out.stepsPerEvent = static_cast<int>(in.steps_per_event());
    out.growProbability = in.grow_probability();
    out.shrinkProbability = in.shrink_probability();
}

}  // namespace

int ScenarioSpec::lastScheduledChangeTick() const {
    int last = dynamics.lastEventTick();
    for (const Failure& f : failures) {
        last = std::max(last, f.tick);
    }
    for (const core::Partition& p : partitions) {
        last = std::max(last, p.endTick);
    }
    return last;
}

core::Result<ScenarioSpec> parseScenario(const std::string& text, const std::string& path,
                                         const Overrides& overrides, MapSource mapSource) {
    proto::Scenario scenario;
    pb::TextFormat::Parser parser;
    CollectErrors syntaxErrors(path);
    pb::TextFormat::ParseInfoTree tree;
    parser.RecordErrorsTo(&syntaxErrors);
    parser.WriteLocationsTo(&tree);
    if (!parser.ParseFromString(text, &scenario)) {
        std::string message = syntaxErrors.text();
        if (!message.empty() && message.back() == '\n') {
            message.pop_back();
        }
        return core::Error{message.empty() ? path + ": not a valid scenario" : message};
    }

    Checker check(path);
    ScenarioSpec spec;
    spec.sourcePath = path;
    spec.name = scenario.has_name() ? scenario.name() : std::filesystem::path(path).stem().string();
    spec.description = scenario.description();
    spec.tickMs = scenario.tick_ms();
    check.check(spec.tickMs > 0 && spec.tickMs <= 60000, &tree, scenario, "tick_ms", "tick_ms",
                show(spec.tickMs), "a tick must last (0, 60000] ms");

    const std::uint32_t agents =
        overrides.agents ? static_cast<std::uint32_t>(std::max(0, *overrides.agents)) : scenario.agents();
    if (!scenario.has_agents() && !overrides.agents) {
        check.fail("agents is missing: set `agents: N` with N in 1.." + std::to_string(core::kMaxAgents));
    } else {
        check.check(agents >= 1 && agents <= core::kMaxAgents, overrides.agents ? nullptr : &tree, scenario,
                    "agents", "agents", std::to_string(agents),
                    "the number of agents must be in 1.." + std::to_string(core::kMaxAgents));
    }
    spec.agents = static_cast<int>(agents);

    spec.seed = overrides.seed.value_or(scenario.seed());
    spec.maxTicks = overrides.maxTicks.value_or(static_cast<int>(scenario.max_ticks()));
    check.check(spec.maxTicks >= 1 && spec.maxTicks <= core::kMaxTicks, overrides.maxTicks ? nullptr : &tree,
                scenario, "max_ticks", "max_ticks", std::to_string(spec.maxTicks),
                "the tick limit must be in 1.." + std::to_string(core::kMaxTicks));
    spec.rCovCells = overrides.rCovCells.value_or(scenario.r_cov());
    check.check(spec.rCovCells > 0 && spec.rCovCells <= 1000, overrides.rCovCells ? nullptr : &tree, scenario,
                "r_cov", "r_cov", show(spec.rCovCells), "the coverage radius must be in (0, 1000] cells");
    spec.stopAtConvergence = scenario.stop_at_convergence();

    readDvf(scenario.dvf(), nested(tree, scenario, "dvf"), check, spec.dvf);
    readNoise(scenario.noise(), nested(tree, scenario, "noise"), check, spec.tickMs, spec.noise);
    readDynamics(scenario.dynamics(), nested(tree, scenario, "dynamics"), check, spec.dynamics);
    readLink(scenario.link(), nested(tree, scenario, "link"), check, overrides, spec.link);

    const proto::Placement& placement = scenario.placement();
    const auto* placementTree = nested(tree, scenario, "placement");
    spec.placement.kind = placement.kind() == proto::Placement::CONCENTRATED ? Placement::Kind::Concentrated
                          : placement.kind() == proto::Placement::EXPLICIT   ? Placement::Kind::Explicit
                                                                             : Placement::Kind::Random;
    spec.placement.radiusCells = placement.radius();
    check.check(placement.radius() > 0, placementTree, placement, "radius", "placement.radius",
                show(placement.radius()), "the concentration radius must be > 0 cells");
    if (placement.has_centre()) {
        spec.placement.centre = toVec(placement.centre());
    }
    for (const proto::Point& p : placement.position()) {
        spec.placement.positions.push_back(toVec(p));
    }
    if (spec.placement.kind == Placement::Kind::Explicit) {
        check.check(
            static_cast<int>(spec.placement.positions.size()) == spec.agents, placementTree, placement,
            "position", "the number of placement.position entries",
            std::to_string(spec.placement.positions.size()),
            "EXPLICIT placement needs exactly one position per agent (" + std::to_string(spec.agents) + ")");
    }

    for (int i = 0; i < scenario.failure_size(); ++i) {
        const proto::Failure& f = scenario.failure(i);
        const auto* failureTree = nested(tree, scenario, "failure", i);
        check.check(f.has_tick(), failureTree, f, "tick", "failure.tick", "(missing)",
                    "each failure needs the tick at which it happens");
        check.check((f.count() > 0) != (f.agent_id_size() > 0), failureTree, f, "count", "failure.count",
                    std::to_string(f.count()), "give either count >= 1 or a list of agent_id, not both");
        Failure failure{static_cast<int>(f.tick()), static_cast<int>(f.count()), {}};
        for (const std::uint32_t id : f.agent_id()) {
            check.check(id < agents, failureTree, f, "agent_id", "failure.agent_id", std::to_string(id),
                        "agent ids are 0.." + std::to_string(agents > 0 ? agents - 1 : 0));
            failure.ids.push_back(id);
        }
        spec.failures.push_back(std::move(failure));
    }

    for (int i = 0; i < scenario.partition_size(); ++i) {
        const proto::Partition& p = scenario.partition(i);
        const auto* partitionTree = nested(tree, scenario, "partition", i);
        check.check(p.end_tick() > p.start_tick(), partitionTree, p, "end_tick", "partition.end_tick",
                    std::to_string(p.end_tick()),
                    "a partition must end after its start_tick (" + std::to_string(p.start_tick()) + ")");
        check.check(p.agent_id_size() > 0, partitionTree, p, "agent_id", "partition.agent_id", "(none)",
                    "list the agents cut off from the others");
        core::Partition partition{static_cast<int>(p.start_tick()), static_cast<int>(p.end_tick()), {}};
        for (const std::uint32_t id : p.agent_id()) {
            check.check(id < agents, partitionTree, p, "agent_id", "partition.agent_id", std::to_string(id),
                        "agent ids are 0.." + std::to_string(agents > 0 ? agents - 1 : 0));
            partition.group.push_back(id);
        }
        std::sort(partition.group.begin(), partition.group.end());
        spec.partitions.push_back(std::move(partition));
    }

    // The map: an override is relative to the working directory, the scenario's own is relative to it.
    if (mapSource == MapSource::External) {
        spec.mapPath = scenario.map();
    } else if (overrides.mapPath) {
        spec.mapPath = *overrides.mapPath;
    } else if (scenario.has_map()) {
        const std::filesystem::path mapPath(scenario.map());
        spec.mapPath =
            mapPath.is_absolute()
                ? mapPath.string()
                : (std::filesystem::path(path).parent_path() / mapPath).lexically_normal().string();
    } else {
        check.fail("map is missing: set `map: \"FILE.pgm\"` (a path relative to the scenario file)");
    }
    if (mapSource == MapSource::File && !spec.mapPath.empty()) {
        core::Result<core::AreaGrid> map = core::loadPgm(spec.mapPath);
        if (map) {
            spec.map = std::move(map).value();
        } else {
            check.fail("map: " + map.error());
        }
    }
    if (spec.map.width() > 0) {
        const auto onMap = [&](const core::Vec2& p) {
            return p.x() >= 0 && p.y() >= 0 && p.x() < spec.map.width() && p.y() < spec.map.height();
        };
        const std::string rule = "positions must lie on the map: 0 <= x < " +
                                 std::to_string(spec.map.width()) + ", 0 <= y < " +
                                 std::to_string(spec.map.height()) + " (cells)";
        for (const core::Vec2& p : spec.placement.positions) {
            check.check(onMap(p), placementTree, placement, "position", "placement.position", show(p), rule);
        }
        if (spec.placement.centre) {
            check.check(onMap(*spec.placement.centre), placementTree, placement, "centre", "placement.centre",
                        show(*spec.placement.centre), rule);
        }
    }
    if (!check.ok()) {
        return core::Error{check.errors()};
    }
    return spec;
}

core::Result<ScenarioSpec> loadScenario(const std::string& path, const Overrides& overrides) {
    const auto text = core::readInputFile(path, "the scenario file");
    if (!text) {
        return core::Error{text.error()};
    }
    return parseScenario(text.value(), path, overrides);
}

core::Result<std::string> scenarioTextWithNoise(const std::string& path, const NoiseEdit& edit) {
    const auto valid = loadScenario(path);
    if (!valid) {
        return core::Error{valid.error()};
    }
    const auto text = core::readInputFile(path, "the scenario file");
    proto::Scenario scenario;
    if (!text || !pb::TextFormat::ParseFromString(text.value(), &scenario)) {
        return core::Error{path + ": changed while being read"};
    }
    scenario.set_map(std::filesystem::absolute(valid.value().mapPath).string());
    scenario.mutable_noise()->set_range_noise_factor(edit.rangeNoiseFactor);
    scenario.mutable_noise()->set_actuator_delay_ms(edit.actuatorDelayMs);
    scenario.mutable_link()->set_loss(edit.linkLoss);
    std::string out;
    pb::TextFormat::PrintToString(scenario, &out);
    return out;
}

}  // namespace swarm::config
