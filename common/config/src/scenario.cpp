#include "swarm/config/scenario.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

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

/// A number as the messages show it: whole numbers in full (2147483648, not 2.14748e+09).
std::string show(double v) {
    char text[64];
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
        std::snprintf(text, sizeof text, "%.0f", v);
    } else {
        std::snprintf(text, sizeof text, "%g", v);
    }
    return text;
}

/// The values a numeric field may take: finite, from `lo` to `hi`, an end left out when open. Every field's
/// range is in scenario.proto's comments and in docs/simulator.md ("What a scenario may say").
struct Range {
    double lo;
    double hi;
    bool loOpen = false;
    bool hiOpen = false;

    bool holds(double v) const {
        return std::isfinite(v) && (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
    }
    std::string text() const {
        std::string t(loOpen ? "(" : "[");
        t.append(show(lo)).append(", ").append(show(hi)).append(hiOpen ? ")" : "]");
        return t;
    }
};

/// [lo, hi]
constexpr Range closed(double lo, double hi) {
    return {lo, hi, false, false};
}
/// (lo, hi]
constexpr Range aboveUpTo(double lo, double hi) {
    return {lo, hi, true, false};
}
/// [lo, hi)
constexpr Range fromBelow(double lo, double hi) {
    return {lo, hi, false, true};
}
/// (lo, hi)
constexpr Range between(double lo, double hi) {
    return {lo, hi, true, true};
}

// Bounds shared by many fields: no grid here is wider than this many cells, no weight larger.
constexpr double kMaxCells = 1000;
constexpr double kMaxWeight = 1e6;
constexpr double kMaxMs = 60000;
constexpr double kMaxActuatorDelayTicks = 100;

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
    /// `value` of `field` must lie in `range`: "<what> must be in (0, 1000] cells".
    void range(double value, const Range& range, const pb::TextFormat::ParseInfoTree* tree,
               const pb::Message& message, const std::string& field, const std::string& shownName,
               const std::string& what, const std::string& unit = "") {
        check(range.holds(value), tree, message, field, shownName, show(value),
              what + " must be in " + range.text() + (unit.empty() ? "" : " " + unit));
    }
    /// A whole number of `field` must lie in lo..hi: "<what> must be in 1..10000 ticks".
    void count(std::uint64_t value, std::uint64_t lo, std::uint64_t hi,
               const pb::TextFormat::ParseInfoTree* tree, const pb::Message& message,
               const std::string& field, const std::string& shownName, const std::string& what,
               const std::string& unit = "") {
        check(value >= lo && value <= hi, tree, message, field, shownName, std::to_string(value),
              what + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) +
                  (unit.empty() ? "" : " " + unit));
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

std::string show(const core::Vec2& p) {
    std::string t("(");
    t.append(show(p.x())).append(", ").append(show(p.y())).append(")");
    return t;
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
    check.range(in.a(), between(0, 1), tree, in, "a", "dvf.a", "the force constant a (Eq. 8)");
    check.range(in.d_alpha_step(), closed(0, kMaxCells), tree, in, "d_alpha_step", "dvf.d_alpha_step",
                "the d_alpha growth step", "cells per tick");
    check.range(in.epsilon(), aboveUpTo(0, kMaxCells), tree, in, "epsilon", "dvf.epsilon",
                "the convergence threshold", "cells");
    check.count(in.history_moves(), 1, 10000, tree, in, "history_moves", "dvf.history_moves", "q", "moves");
    check.range(in.lambda(), aboveUpTo(1, kMaxWeight), tree, in, "lambda", "dvf.lambda",
                "the density constant lambda (Eq. 12)");
    out.forceBase = in.a();
    out.dAlphaStepCells = in.d_alpha_step();
    out.epsilonCells = in.epsilon();
    out.historyMoves = static_cast<int>(in.history_moves());
    out.densityLambda = in.lambda();
    out.holdWhenConverged = in.hold_when_converged();
}

/// One robot-wide value: robot's own field, else the one older scenarios set in dvf (same default), never
/// two different ones.
double readRobotValue(const proto::Robot& robot, const pb::TextFormat::ParseInfoTree* robotTree,
                      const std::string& robotField, const proto::Dvf& dvf,
                      const pb::TextFormat::ParseInfoTree* dvfTree, const std::string& dvfField,
                      Checker& check, const Range& allowed, const std::string& what,
                      const std::string& unit) {
    const pb::Reflection& robotFields = *robot.GetReflection();
    const pb::Reflection& dvfFields = *dvf.GetReflection();
    const pb::FieldDescriptor* inRobot = robot.GetDescriptor()->FindFieldByName(robotField);
    const pb::FieldDescriptor* inDvf = dvf.GetDescriptor()->FindFieldByName(dvfField);
    const double fromRobot = robotFields.GetDouble(robot, inRobot);
    const double fromDvf = dvfFields.GetDouble(dvf, inDvf);
    const bool setInRobot = robotFields.HasField(robot, inRobot);
    if (setInRobot && dvfFields.HasField(dvf, inDvf)) {
        check.check(
            fromRobot == fromDvf, dvfTree, dvf, dvfField, "dvf." + dvfField, show(fromDvf),
            "robot." + robotField + " = " + show(fromRobot) + " says otherwise; set it in robot { } only");
    }
    if (setInRobot || !dvfFields.HasField(dvf, inDvf)) {
        check.range(fromRobot, allowed, robotTree, robot, robotField, "robot." + robotField, what, unit);
        return fromRobot;
    }
    check.range(fromDvf, allowed, dvfTree, dvf, dvfField, "dvf." + dvfField, what, unit);
    return fromDvf;
}

core::SettleParams readSettle(const proto::Settle& in, const pb::TextFormat::ParseInfoTree* tree,
                              Checker& check, const std::string& prefix) {
    check.range(in.epsilon(), aboveUpTo(0, kMaxCells), tree, in, "epsilon", prefix + ".settle.epsilon",
                "the convergence threshold", "cells");
    check.count(in.history_moves(), 1, 10000, tree, in, "history_moves", prefix + ".settle.history_moves",
                "q", "moves");
    return {in.epsilon(), static_cast<int>(in.history_moves()), in.hold_when_converged()};
}

/// VFA's fields, which OAVFA shares (Vfa or Oavfa messages).
template <typename Message>
core::VirtualForceParams readVirtualForce(const Message& in, const pb::TextFormat::ParseInfoTree* tree,
                                          Checker& check, const std::string& prefix) {
    check.range(in.threshold(), aboveUpTo(0, kMaxCells), tree, in, "threshold", prefix + ".threshold",
                "the spacing threshold", "cells");
    check.range(in.attraction(), closed(0, kMaxWeight), tree, in, "attraction", prefix + ".attraction",
                "the attraction weight");
    check.range(in.repulsion(), closed(0, kMaxWeight), tree, in, "repulsion", prefix + ".repulsion",
                "the repulsion weight");
    core::VirtualForceParams out;
    out.thresholdCells = in.threshold();
    out.attraction = in.attraction();
    out.repulsion = in.repulsion();
    out.settle =
        readSettle(in.settle(), tree != nullptr ? nested(*tree, in, "settle") : nullptr, check, prefix);
    return out;
}

/// The controller the scenario chose, with its parameters.
core::ControllerSpec readController(const proto::Controller& in, const proto::Dvf& dvf,
                                    const pb::TextFormat::ParseInfoTree* tree,
                                    const pb::TextFormat::ParseInfoTree* dvfTree, Checker& check) {
    const auto caseTree = [&](const std::string& field) {
        return tree != nullptr ? nested(*tree, in, field) : nullptr;
    };
    switch (in.kind_case()) {
        case proto::Controller::kVfa:
            return readVirtualForce(in.vfa(), caseTree("vfa"), check, "vfa");
        case proto::Controller::kOavfa: {
            core::VirtualForceParams oavfa = readVirtualForce(in.oavfa(), caseTree("oavfa"), check, "oavfa");
            check.range(in.oavfa().obstacle_repulsion(), aboveUpTo(0, kMaxWeight), caseTree("oavfa"),
                        in.oavfa(), "obstacle_repulsion", "oavfa.obstacle_repulsion",
                        "OAVFA's obstacle repulsion (0 is VFA: choose vfa)");
            oavfa.obstacleRepulsion = in.oavfa().obstacle_repulsion();
            return oavfa;
        }
        case proto::Controller::kKmeansDcc: {
            const proto::KMeansDcc& k = in.kmeans_dcc();
            const auto* kTree = caseTree("kmeans_dcc");
            check.count(k.window_ticks(), 1, 1000, kTree, k, "window_ticks", "kmeans_dcc.window_ticks",
                        "the sliding window (1: Lloyd's CVT step)", "ticks");
            check.range(k.gain(), aboveUpTo(0, 10), kTree, k, "gain", "kmeans_dcc.gain", "the gain");
            core::KMeansDccParams out;
            out.windowTicks = static_cast<int>(k.window_ticks());
            out.gain = k.gain();
            out.settle = readSettle(k.settle(), kTree != nullptr ? nested(*kTree, k, "settle") : nullptr,
                                    check, "kmeans_dcc");
            return out;
        }
        case proto::Controller::kBaps: {
            const proto::Baps& b = in.baps();
            const auto* bTree = caseTree("baps");
            check.range(b.deposit(), aboveUpTo(0, kMaxWeight), bTree, b, "deposit", "baps.deposit",
                        "the deposit", "per tick");
            check.range(b.evaporation(), fromBelow(0, 1), bTree, b, "evaporation", "baps.evaporation",
                        "the evaporation", "per tick");
            check.range(b.diffusion(), closed(0, 0.25), bTree, b, "diffusion", "baps.diffusion",
                        "the diffusion (above, the field oscillates)");
            check.range(b.sense_range(), closed(1, 100), bTree, b, "sense_range", "baps.sense_range",
                        "the sensing range", "cells");
            check.range(b.stand_below(), closed(0, kMaxWeight), bTree, b, "stand_below", "baps.stand_below",
                        "the gradient below which a robot stands", "deposits per cell");
            core::BapsParams out;
            out.field = {b.deposit(), b.evaporation(), b.diffusion()};
            out.senseCells = b.sense_range();
            out.standBelow = b.stand_below();
            out.settle = readSettle(b.settle(), bTree != nullptr ? nested(*bTree, b, "settle") : nullptr,
                                    check, "baps");
            return out;
        }
        case proto::Controller::kDisperse: {
            const proto::Disperse& d = in.disperse();
            const auto* dTree = caseTree("disperse");
            check.range(d.spacing(), aboveUpTo(0, kMaxCells), dTree, d, "spacing", "disperse.spacing",
                        "the spacing", "cells");
            core::DisperseParams out;
            out.spacingCells = d.spacing();
            out.settle = readSettle(d.settle(), dTree != nullptr ? nested(*dTree, d, "settle") : nullptr,
                                    check, "disperse");
            return out;
        }
        case proto::Controller::kDvf:
        case proto::Controller::KIND_NOT_SET:
            break;
    }
    core::DvfParams params;
    readDvf(dvf, dvfTree, check, params);
    return params;
}

/// Gives every field `message` leaves unset its default, in its sub-messages too (oneofs and repeated fields
/// are left as they are): the parameters a run really used.
void fillDefaults(pb::Message& message) {
    const pb::Descriptor* type = message.GetDescriptor();
    const pb::Reflection* fields = message.GetReflection();
    for (int i = 0; i < type->field_count(); ++i) {
        const pb::FieldDescriptor* f = type->field(i);
        if (f->is_repeated() || f->real_containing_oneof() != nullptr) {
            continue;
        }
        if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
            fillDefaults(*fields->MutableMessage(&message, f));
        } else if (!fields->HasField(message, f)) {
            switch (f->cpp_type()) {
                case pb::FieldDescriptor::CPPTYPE_DOUBLE:
                    fields->SetDouble(&message, f, f->default_value_double());
                    break;
                case pb::FieldDescriptor::CPPTYPE_FLOAT:
                    fields->SetFloat(&message, f, f->default_value_float());
                    break;
                case pb::FieldDescriptor::CPPTYPE_INT32:
                    fields->SetInt32(&message, f, f->default_value_int32());
                    break;
                case pb::FieldDescriptor::CPPTYPE_UINT32:
                    fields->SetUInt32(&message, f, f->default_value_uint32());
                    break;
                case pb::FieldDescriptor::CPPTYPE_INT64:
                    fields->SetInt64(&message, f, f->default_value_int64());
                    break;
                case pb::FieldDescriptor::CPPTYPE_UINT64:
                    fields->SetUInt64(&message, f, f->default_value_uint64());
                    break;
                case pb::FieldDescriptor::CPPTYPE_BOOL:
                    fields->SetBool(&message, f, f->default_value_bool());
                    break;
                case pb::FieldDescriptor::CPPTYPE_ENUM:
                    fields->SetEnum(&message, f, f->default_value_enum());
                    break;
                case pb::FieldDescriptor::CPPTYPE_STRING:
                    fields->SetString(&message, f, f->default_value_string());
                    break;
                case pb::FieldDescriptor::CPPTYPE_MESSAGE:
                    break;
            }
        }
    }
}

/// The parameters of the controller `name` as `chosen` (the scenario's Controller, or one with only that
/// case set when --controller chose another) gives them, defaults filled in, as JSON.
std::string controllerParametersJson(const std::string& name, proto::Controller chosen,
                                     const proto::Dvf& topLevelDvf) {
    std::string caseName = name;
    std::replace(caseName.begin(), caseName.end(), '-', '_');
    const pb::FieldDescriptor* field = proto::Controller::descriptor()->FindFieldByName(caseName);
    if (field == nullptr) {
        return "null";  // not every name is a case of its own: none is yet, but the record must not lie
    }
    const bool dvfAtTopLevel = name == "dvf" && !chosen.has_dvf();
    pb::Message* params = chosen.GetReflection()->MutableMessage(&chosen, field);
    if (dvfAtTopLevel) {
        params->CopyFrom(topLevelDvf);
    }
    fillDefaults(*params);
    if (name == "dvf") {
        // The older home of the robot's speed and range: the robot's, recorded as such, not DVF's.
        chosen.mutable_dvf()->clear_speed();
        chosen.mutable_dvf()->clear_d_max();
    }
    std::string json;
    pb::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    if (!pb::util::MessageToJsonString(*params, &json, options).ok()) {
        return "null";
    }
    return json;
}

/// The robot's parameters and the controller, with its own (`dvf` at the top level is controller { dvf }).
void readRobotAndController(const proto::Scenario& scenario, const pb::TextFormat::ParseInfoTree& tree,
                            Checker& check, const std::optional<std::string>& chosenByFlag,
                            core::RobotParams& robot, core::ControllerSpec& controller,
                            std::string& controllerParameters) {
    if (scenario.has_dvf() && scenario.has_controller()) {
        check.fail("dvf { } and controller { } are both set: choose the controller in controller { } only");
    }
    const bool chosen = scenario.controller().has_dvf();
    const proto::Dvf& dvf = chosen ? scenario.controller().dvf() : scenario.dvf();
    const pb::TextFormat::ParseInfoTree* controllerTree = nested(tree, scenario, "controller");
    const pb::TextFormat::ParseInfoTree* dvfTree = !chosen ? nested(tree, scenario, "dvf")
                                                   : controllerTree != nullptr
                                                       ? nested(*controllerTree, scenario.controller(), "dvf")
                                                       : nullptr;
    const auto* robotTree = nested(tree, scenario, "robot");
    robot.speedCellsPerTick = readRobotValue(scenario.robot(), robotTree, "speed", dvf, dvfTree, "speed",
                                             check, aboveUpTo(0, 10), "the speed", "cells per tick");
    robot.perceptionCells =
        readRobotValue(scenario.robot(), robotTree, "perception_range", dvf, dvfTree, "d_max", check,
                       aboveUpTo(0, kMaxCells), "the perception range", "cells");
    controller = readController(scenario.controller(), dvf, controllerTree, dvfTree, check);
    bool replaced = false;
    if (chosenByFlag && *chosenByFlag != core::controllerName(controller)) {
        // Another controller than the file's: its defaults (the file's parameters are for the file's choice).
        if (const auto byName = core::defaultController(*chosenByFlag)) {
            controller = *byName;
            replaced = true;
        } else {
            std::string names;
            for (const std::string& name : core::controllerNames()) {
                names += (names.empty() ? "" : ", ") + name;
            }
            check.fail("--controller " + *chosenByFlag + " is not a controller: one of " + names);
        }
    }
    controllerParameters =
        controllerParametersJson(core::controllerName(controller),
                                 replaced ? proto::Controller() : scenario.controller(), scenario.dvf());
}

void readNoise(const proto::Noise& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
               double tickMs, core::NoiseParams& out) {
    check.range(in.range_noise_factor(), closed(0, 1), tree, in, "range_noise_factor",
                "noise.range_noise_factor", "the range noise factor a (sigma = a * d_max)");
    check.count(in.stale_ticks(), 0, 100000, tree, in, "stale_ticks", "noise.stale_ticks",
                "how long a lost neighbour's last position is used", "ticks");
    check.range(in.actuator_delay_ms(), closed(0, kMaxMs), tree, in, "actuator_delay_ms",
                "noise.actuator_delay_ms", "the actuator delay", "ms");
    // The actuator keeps a command per tick of its delay: found by bench/fuzz.sh, a tick of 1e-297 ms made
    // a 100 ms delay 1e299 ticks.
    check.check(in.actuator_delay_ms() <= kMaxActuatorDelayTicks * tickMs, tree, in, "actuator_delay_ms",
                "noise.actuator_delay_ms", show(in.actuator_delay_ms()),
                "the actuator delay must be at most " + show(kMaxActuatorDelayTicks) + " ticks (" +
                    show(kMaxActuatorDelayTicks * tickMs) + " ms at tick_ms " + show(tickMs) + ")");
    out.rangeNoiseFactor = in.range_noise_factor();
    out.staleTicks = static_cast<int>(in.stale_ticks());
    out.actuatorDelayTicks = in.actuator_delay_ms() / tickMs;
}

void readLink(const proto::Link& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
              const Overrides& overrides, core::LinkParams& out) {
    const auto probability = [&](double v, const char* field) {
        check.range(v, closed(0, 1), tree, in, field, std::string("link.") + field, "a probability");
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
    check.range(out.burstEnd, aboveUpTo(0, 1), tree, in, "burst_end", "link.burst_end",
                "1 / the mean burst length in beacons");
    check.range(out.latencyMs, closed(0, kMaxMs), tree, in, "latency_ms", "link.latency_ms", "the latency",
                "ms");
    check.range(out.jitterMs, closed(0, kMaxMs), tree, in, "jitter_ms", "link.jitter_ms", "the jitter", "ms");
    check.range(out.rangeCells, closed(0, kMaxCells), tree, in, "range_cells", "link.range_cells",
                "the radio range (0: off)", "cells");
    check.range(out.rangeSoftnessCells, aboveUpTo(0, kMaxCells), tree, in, "range_softness_cells",
                "link.range_softness_cells", "the range softness", "cells");
}

void readDynamics(const proto::Dynamics& in, const pb::TextFormat::ParseInfoTree* tree, Checker& check,
                  Dynamics& out) {
    check.count(in.events(), 0, 100000, tree, in, "events", "dynamics.events",
                "the number of spreading events");
    check.count(in.first_tick(), 0, core::kMaxTicks, tree, in, "first_tick", "dynamics.first_tick",
                "the first event's tick");
    check.count(in.every_ticks(), 1, core::kMaxTicks, tree, in, "every_ticks", "dynamics.every_ticks",
                "the ticks between events");
    check.count(in.steps_per_event(), 0, 1000, tree, in, "steps_per_event", "dynamics.steps_per_event",
                "the spreading steps per event");
    check.range(in.grow_probability(), closed(0, 1), tree, in, "grow_probability",
                "dynamics.grow_probability", "a probability");
    check.range(in.shrink_probability(), closed(0, 1), tree, in, "shrink_probability",
                "dynamics.shrink_probability", "a probability");
    out.events = static_cast<int>(in.events());
    out.firstTick = static_cast<int>(in.first_tick());
    out.everyTicks = static_cast<int>(std::max(1u, in.every_ticks()));
    out.stepsPerEvent = static_cast<int>(in.steps_per_event());
    out.growProbability = in.grow_probability();
    out.shrinkProbability = in.shrink_probability();
}

using Tree = pb::TextFormat::ParseInfoTree;

/// The scenario's text parsed, or the parser's errors as one message.
core::Result<proto::Scenario> parseText(const std::string& text, const std::string& path, Tree& tree) {
    proto::Scenario scenario;
    pb::TextFormat::Parser parser;
    CollectErrors syntaxErrors(path);
    parser.RecordErrorsTo(&syntaxErrors);
    parser.WriteLocationsTo(&tree);
    if (!parser.ParseFromString(text, &scenario)) {
        std::string message = syntaxErrors.text();
        if (!message.empty() && message.back() == '\n') {
            message.pop_back();
        }
        return core::Error{message.empty() ? path + ": not a valid scenario" : message};
    }
    return scenario;
}

/// Name, tick, agents, tick limit, coverage radius and stop rule, with the overrides applied.
void readRun(const proto::Scenario& scenario, const Tree& tree, Checker& check, const Overrides& overrides,
             const std::string& path, ScenarioSpec& spec) {
    spec.sourcePath = path;
    spec.name = scenario.has_name() ? scenario.name() : std::filesystem::path(path).stem().string();
    spec.description = scenario.description();
    spec.tickMs = scenario.tick_ms();
    check.range(spec.tickMs, closed(1, kMaxMs), &tree, scenario, "tick_ms", "tick_ms", "a tick's length",
                "ms");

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
    check.range(spec.rCovCells, aboveUpTo(0, kMaxCells), overrides.rCovCells ? nullptr : &tree, scenario,
                "r_cov", "r_cov", "the coverage radius", "cells");
    spec.stopAtConvergence = scenario.stop_at_convergence();
}

/// How the robots start; the positions are checked against the map once it is loaded (checkOnMap).
void readPlacement(const proto::Placement& placement, const Tree* tree, Checker& check, int agents,
                   Placement& out) {
    out.kind = placement.kind() == proto::Placement::CONCENTRATED ? Placement::Kind::Concentrated
               : placement.kind() == proto::Placement::EXPLICIT   ? Placement::Kind::Explicit
                                                                  : Placement::Kind::Random;
    out.radiusCells = placement.radius();
    check.range(placement.radius(), aboveUpTo(0, kMaxCells), tree, placement, "radius", "placement.radius",
                "the concentration radius", "cells");
    if (placement.has_centre()) {
        out.centre = toVec(placement.centre());
    }
    for (const proto::Point& p : placement.position()) {
        out.positions.push_back(toVec(p));
    }
    if (out.kind == Placement::Kind::Explicit) {
        check.check(
            static_cast<int>(out.positions.size()) == agents, tree, placement, "position",
            "the number of placement.position entries", std::to_string(out.positions.size()),
            "EXPLICIT placement needs exactly one position per agent (" + std::to_string(agents) + ")");
    }
}

std::string agentIdRule(std::uint32_t agents) {
    return "agent ids are 0.." + std::to_string(agents > 0 ? agents - 1 : 0);
}

/// The robots the scenario fails, and when.
void readFailures(const proto::Scenario& scenario, const Tree& tree, Checker& check, std::uint32_t agents,
                  std::vector<Failure>& out) {
    for (int i = 0; i < scenario.failure_size(); ++i) {
        const proto::Failure& f = scenario.failure(i);
        const auto* failureTree = nested(tree, scenario, "failure", i);
        check.check(f.has_tick(), failureTree, f, "tick", "failure.tick", "(missing)",
                    "each failure needs the tick at which it happens");
        check.check((f.count() > 0) != (f.agent_id_size() > 0), failureTree, f, "count", "failure.count",
                    std::to_string(f.count()), "give either count >= 1 or a list of agent_id, not both");
        check.count(f.tick(), 0, core::kMaxTicks, failureTree, f, "tick", "failure.tick",
                    "the failure's tick");
        check.count(f.count(), 0, agents, failureTree, f, "count", "failure.count", "the robots failed");
        Failure failure{static_cast<int>(f.tick()), static_cast<int>(f.count()), {}};
        for (const std::uint32_t id : f.agent_id()) {
            check.check(id < agents, failureTree, f, "agent_id", "failure.agent_id", std::to_string(id),
                        agentIdRule(agents));
            failure.ids.push_back(id);
        }
        out.push_back(std::move(failure));
    }
}

/// The groups of robots cut off from the others, and for which ticks.
void readPartitions(const proto::Scenario& scenario, const Tree& tree, Checker& check, std::uint32_t agents,
                    std::vector<core::Partition>& out) {
    for (int i = 0; i < scenario.partition_size(); ++i) {
        const proto::Partition& p = scenario.partition(i);
        const auto* partitionTree = nested(tree, scenario, "partition", i);
        check.check(p.end_tick() > p.start_tick(), partitionTree, p, "end_tick", "partition.end_tick",
                    std::to_string(p.end_tick()),
                    "a partition must end after its start_tick (" + std::to_string(p.start_tick()) + ")");
        check.count(p.end_tick(), 1, core::kMaxTicks, partitionTree, p, "end_tick", "partition.end_tick",
                    "the partition's end");
        check.check(p.agent_id_size() > 0, partitionTree, p, "agent_id", "partition.agent_id", "(none)",
                    "list the agents cut off from the others");
        core::Partition partition{static_cast<int>(p.start_tick()), static_cast<int>(p.end_tick()), {}};
        for (const std::uint32_t id : p.agent_id()) {
            check.check(id < agents, partitionTree, p, "agent_id", "partition.agent_id", std::to_string(id),
                        agentIdRule(agents));
            partition.group.push_back(id);
        }
        std::sort(partition.group.begin(), partition.group.end());
        out.push_back(std::move(partition));
    }
}

/// The map's path and, read from a file, the map: an override is relative to the working directory, the
/// scenario's own is relative to it.
void readMap(const proto::Scenario& scenario, Checker& check, const Overrides& overrides, MapSource mapSource,
             const std::string& path, ScenarioSpec& spec) {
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
}

/// The placement's positions and centre lie on the map (when there is one to check against).
void checkOnMap(const proto::Placement& placement, const Tree* tree, Checker& check,
                const ScenarioSpec& spec) {
    if (spec.map.width() <= 0) {
        return;
    }
    const auto onMap = [&](const core::Vec2& p) {
        return p.x() >= 0 && p.y() >= 0 && p.x() < spec.map.width() && p.y() < spec.map.height();
    };
    const std::string rule = "positions must lie on the map: 0 <= x < " + std::to_string(spec.map.width()) +
                             ", 0 <= y < " + std::to_string(spec.map.height()) + " (cells)";
    for (const core::Vec2& p : spec.placement.positions) {
        check.check(onMap(p), tree, placement, "position", "placement.position", show(p), rule);
    }
    if (spec.placement.centre) {
        check.check(onMap(*spec.placement.centre), tree, placement, "centre", "placement.centre",
                    show(*spec.placement.centre), rule);
    }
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
    Tree tree;
    auto parsed = parseText(text, path, tree);
    if (!parsed) {
        return core::Error{parsed.error()};
    }
    const proto::Scenario& scenario = parsed.value();
    Checker check(path);
    ScenarioSpec spec;
    readRun(scenario, tree, check, overrides, path, spec);
    const auto agents = static_cast<std::uint32_t>(spec.agents);
    readRobotAndController(scenario, tree, check, overrides.controller, spec.robot, spec.controller,
                           spec.controllerParameters);
    readNoise(scenario.noise(), nested(tree, scenario, "noise"), check, spec.tickMs, spec.noise);
    readDynamics(scenario.dynamics(), nested(tree, scenario, "dynamics"), check, spec.dynamics);
    readLink(scenario.link(), nested(tree, scenario, "link"), check, overrides, spec.link);
    const auto* placementTree = nested(tree, scenario, "placement");
    readPlacement(scenario.placement(), placementTree, check, spec.agents, spec.placement);
    readFailures(scenario, tree, check, agents, spec.failures);
    readPartitions(scenario, tree, check, agents, spec.partitions);
    readMap(scenario, check, overrides, mapSource, path, spec);
    checkOnMap(scenario.placement(), placementTree, check, spec);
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
