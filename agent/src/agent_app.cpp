#include "swarm/agent/agent_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>

#include "swarm/agent/beacon_intake.hpp"
#include "swarm/agent/beacon_links.hpp"
#include "swarm/agent/body.hpp"
#include "swarm/agent/join_step.hpp"
#include "swarm/agent/pheromone_link.hpp"
#include "swarm/agent/reports.hpp"
#include "swarm/agent/start_position.hpp"
#include "swarm/agent/tick_schedule.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/run_scenario.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/perception.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

namespace fdds = eprosima::fastdds::dds;
using core::Vec2;

namespace {

// How long a wait for the world's state may last before the stop flag is looked at again.
constexpr long long kStateWaitNs = 100'000'000;
constexpr long long kAssemblyBeaconPeriodNs = 500'000'000;

std::string processToken() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    return std::string(host) + ":" + std::to_string(getpid()) + ":" + std::to_string(dds::wallClockNs());
}

/// The body of robot `self` to take back for run `runId`: the one at `path` when it is this run's. The file
/// is the process's own, not the user's: one it cannot read (an older format, a leftover of another run) is
/// replaced, not obeyed.
std::optional<BodyState> bodyToTakeBack(const std::string& path, const std::string& runId,
                                        std::uint32_t self) {
    auto loaded = BodyFile::load(path);
    if (!loaded) {
        spdlog::warn("agent {}: {}; the robot starts afresh", self, loaded.error());
        return std::nullopt;
    }
    if (!loaded.value() || loaded.value()->runId != runId) {
        return std::nullopt;
    }
    spdlog::info("agent {}: takes its robot back at ({:.2f}, {:.2f}), where its beacon of tick {} put it",
                 self, loaded.value()->x, loaded.value()->y, loaded.value()->tick);
    return loaded.value();
}

}  // namespace

int AgentApp::run() {
    if (!options_.bodyPath.empty()) {
        // Unreadable bodies are reported, and replaced, once the run is known (runOnce).
        const auto predecessor = BodyFile::load(options_.bodyPath);
        const std::optional<int> chosen =
            participantIdAfter(predecessor ? predecessor.value() : std::nullopt,
                               options_.network.participantId, options_.spareParticipantId);
        if (chosen != options_.network.participantId) {
            spdlog::info("agent: its last process died as participant id {}; this one takes the spare id {}",
                         *options_.network.participantId, *chosen);
        }
        options_.network.participantId = chosen;
    }
    const long long deadlineNs = dds::wallClockNs() + static_cast<long long>(options_.maxSeconds * 1e9);
    for (int attempt = 1;; ++attempt) {
        const int status = runOnce(deadlineNs);
        if (status != kNotJoined) {
            return status;
        }
        spdlog::warn(
            "agent: the world or the monitor had not heard it {:.0f} s after joining (attempt {}): "
            "joining again as a new participant",
            *options_.rejoinAfterSeconds, attempt);
    }
}

int AgentApp::runOnce(long long deadlineNs) {
    const auto timeLeft = [&] { return !app::stopRequested() && dds::wallClockNs() < deadlineNs; };
    const long long giveUpNs =
        options_.rejoinAfterSeconds
            ? dds::wallClockNs() + static_cast<long long>(*options_.rejoinAfterSeconds * 1e9)
            : deadlineNs;

    const std::string name =
        options_.id ? "agent-" + std::to_string(*options_.id) : "agent-" + std::to_string(getpid());
    auto created = dds::Node::create(options_.network, name);
    if (!created) {
        spdlog::error("{}", created.error());
        return app::kExitFailure;
    }
    dds::Node& node = *created.value();
    auto* tileTopic = node.topic<msg::AreaTilePubSubType>(dds::kAreaTileTopic);
    auto* controlTopic = node.topic<msg::RunControlPubSubType>(dds::kRunControlTopic);
    auto* telemetryTopic = node.topic<msg::TelemetryPubSubType>(dds::kTelemetryTopic);
    auto* joinTopic = node.topic<msg::JoinRequestPubSubType>(dds::kJoinRequestTopic);
    auto* assignmentTopic = node.topic<msg::AssignmentPubSubType>(dds::kAssignmentTopic);
    auto* stateSubscriber = node.subscriber();
    auto* eventPublisher = node.publisher();
    fdds::DataReader* controlReader = node.reader(stateSubscriber, controlTopic, dds::kStateReaderProfile);
    fdds::DataReader* tileReader = node.reader(stateSubscriber, tileTopic, dds::kStateReaderProfile);
    fdds::DataReader* assignmentReader =
        node.reader(stateSubscriber, assignmentTopic, dds::kStateReaderProfile);
    fdds::DataWriter* joinWriter = node.writer(eventPublisher, joinTopic, dds::kStateWriterProfile);
    fdds::DataWriter* telemetryWriter = node.writer(eventPublisher, telemetryTopic, dds::kEventWriterProfile);
    if (!controlReader || !tileReader || !assignmentReader || !joinWriter || !telemetryWriter) {
        spdlog::error("{}", node.lastError());
        return app::kExitFailure;
    }

    // Announce ourselves (and ask for an id when we have none); the world answers with an assignment.
    JoinStep joining(processToken(), options_.id, giveUpNs);
    msg::JoinRequest join = joining.request();
    joinWriter->write(&join);

    std::optional<msg::RunControl> control;
    dds::Roster roster;  // who the world let in, and as which robot
    dds::AreaAssembler area;
    dds::Refusals refusals;  // every sample refused, reported in telemetry
    dds::StateIntake state(controlReader, tileReader, assignmentReader, node.presence(), refusals, "agent");
    const auto pollState = [&] { joining.assigned(state.take(control, area, roster)); };
    dds::DataWait stateArrives({controlReader, tileReader, assignmentReader});
    for (;;) {
        pollState();
        const JoinStep::State joined = joining.state(control, area.complete(), dds::wallClockNs());
        if (joined == JoinStep::State::Ready) {
            break;
        }
        if (joined == JoinStep::State::RunOver || !timeLeft()) {
            return app::kExitOk;
        }
        if (joined == JoinStep::State::GiveUp) {
            return kNotJoined;
        }
        stateArrives.waitFor(kStateWaitNs);
    }

    auto parsed = app::scenarioOfRun(*control);
    if (!parsed) {
        spdlog::error("{}", parsed.error());
        return app::kExitFailure;
    }
    config::ScenarioSpec spec = std::move(parsed).value();
    spec.map = area.grid();
    const std::uint32_t self = *joining.id();
    spdlog::info("agent {}: joined run {} ({} agents, tick {} ms)", self, control->run_id(), spec.agents,
                 app::nsToMs(control->tick_ns()));

    // A robot of this run whose process died is taken back where its last beacon put it.
    const std::optional<BodyState> body =
        options_.bodyPath.empty() ? std::nullopt : bodyToTakeBack(options_.bodyPath, control->run_id(), self);
    std::optional<BodyFile> bodyFile;
    if (!options_.bodyPath.empty()) {
        auto opened = BodyFile::open(options_.bodyPath);
        if (!opened) {
            spdlog::error("{}", opened.error());
            return app::kExitFailure;
        }
        bodyFile.emplace(std::move(opened).value());
    }

    core::BoundaryField boundary(spec.map);
    core::Robot robot(self, body ? Vec2(body->x, body->y) : startPosition(spec, self), spec.robot,
                      core::makeController(spec.controller, spec.robot), spec.noise.actuatorDelayTicks,
                      body ? Vec2(body->vx, body->vy) : Vec2::Zero());
    const double distanceBefore = body ? body->distance : 0.0;  // moved by this robot's earlier process
    core::Rng rng(spec.seed, self);
    area.takeChanges();

    BeaconLinks beacons(node, spec.robot.perceptionCells);
    if (!beacons.moveTo(robot.position(), dds::wallClockNs())) {
        spdlog::error("{}", node.lastError());
        return app::kExitFailure;
    }

    std::optional<PheromoneLink> pheromone;
    if (core::sharedPheromone(spec.controller)) {
        pheromone.emplace(node, stateSubscriber, eventPublisher, spec.map);
        if (!pheromone->ready()) {
            spdlog::error("{}", node.lastError());
            return app::kExitFailure;
        }
    }

    std::uint64_t seq = body ? body->seq : 0;
    const auto publishBeacon = [&](long long tick) {
        msg::Beacon beacon = beaconOf(self, robot, tick, ++seq, dds::wallClockNs());
        beacons.write(beacon, beacon.stamp_ns());
    };
    // Until tick 0 begins, beacon where we stand, twice a second: neighbours and the monitor discover and
    // match us while the swarm is still assembling (not during the first ticks), and nobody takes us for
    // dead (the monitor's beacon deadline is 1 s). At the tick rate, these beacons alone saturated two
    // cores at 200 agents while discovery was still under way (docs/dds.md, Scale).
    const auto beforeStart = [&] {
        return control->state() == msg::RunState::WAITING ||
               (control->state() == msg::RunState::RUNNING && dds::wallClockNs() < control->start_ns());
    };
    while (timeLeft() && beforeStart()) {
        publishBeacon(0);
        const long long next = dds::wallClockNs() + kAssemblyBeaconPeriodNs;
        app::sleepUntil(control->state() == msg::RunState::RUNNING
                            ? std::min<long long>(next, control->start_ns())
                            : next);
        pollState();
    }
    if (!timeLeft() || control->state() == msg::RunState::STOPPED) {
        return app::kExitOk;
    }

    const app::RunClock clock{control->start_ns(), control->tick_ns()};
    core::Perception perception(self, spec.robot, spec.noise, spec.link, spec.partitions, spec.tickMs);
    std::vector<core::Beacon> delivered;
    BeaconCounters counters;
    BeaconIntake intake(
        self,
        dds::BeaconCheck::forRun(spec.map.width(), spec.map.height(), spec.robot.speedCellsPerTick,
                                 static_cast<std::uint32_t>(spec.agents)),
        perception, roster, refusals, counters);
    std::vector<core::Perceived> perceived;
    long long tick = firstTick(clock.tickAt(dds::wallClockNs()));
    long long lastTelemetryTick = 0;
    const long long startTick = tick;
    bool monitorHeard = false;  // the monitor has matched our telemetry once (it may leave at the end)
    const long long rejoinTicks =
        static_cast<long long>(options_.rejoinAfterSeconds.value_or(0) * 1e9) / control->tick_ns();

    while (timeLeft()) {
        app::sleepUntil(clock.tickStartNs(tick));
        if (!timeLeft()) {
            break;
        }
        pollState();
        if (control->state() == msg::RunState::STOPPED) {
            break;
        }
        const auto& failed = control->failed_agents();
        if (std::find(failed.begin(), failed.end(), self) != failed.end()) {
            spdlog::info("agent {}: failed by the scenario at tick {}; silent until the run ends", self,
                         tick);
            // Silent, but the participant stays: when a participant left in the middle of a run, Fast DDS
            // 2.9.1 once aborted a surviving agent (assertion in PDP::check_remote_participant_liveliness).
            while (timeLeft() && control->state() != msg::RunState::STOPPED) {
                stateArrives.waitFor(kStateWaitNs);
                pollState();
            }
            break;
        }
        // Any map change updates our copy; only one within d_max releases a converged robot.
        const auto changes = area.takeChanges();
        const bool areaChangedNearby = std::any_of(changes.begin(), changes.end(), [&](const auto& rect) {
            return dds::distanceToRect(robot.position(), rect) <= spec.robot.perceptionCells;
        });
        if (!changes.empty()) {
            spec.map = area.grid();
            boundary = core::BoundaryField(spec.map);
        }

        // Hear: every beacon taken goes to the perception, which applies the partition and the scenario's
        // link model (drawn from our own stream, as in swarm sim) and holds it for its latency.
        const long long nowNs = dds::wallClockNs();
        beacons.takeAll([&](const msg::Beacon& b, const fdds::SampleInfo& info) {
            intake.take(b, dds::senderOf(info), tick, robot.position(), rng);
        });
        perception.perceive(robot.position(), static_cast<int>(tick), rng, perceived, &delivered);
        for (const core::Beacon& b : delivered) {
            counters.delivered(b, tick, nowNs);
        }

        // Decide and move, through the actuator's delay; a BAPS robot reads the field as the world last
        // stepped it (through the tick before, when the world keeps time) and lays its deposit where it
        // moved.
        if (pheromone) {
            pheromone->take(state);
        }
        robot.move(robot.decide(perceived, spec.map, boundary,
                                areaChangedNearby || core::anyHeals(spec.partitions, static_cast<int>(tick)),
                                rng, pheromone ? &pheromone->field() : nullptr));
        if (pheromone) {
            pheromone->deposit(self, tick, robot.position());
        }

        publishBeacon(tick);
        if (bodyFile) {
            const BodyState now{control->run_id(),
                                tick,
                                robot.position().x(),
                                robot.position().y(),
                                robot.lastMove().x(),
                                robot.lastMove().y(),
                                seq,
                                distanceBefore + robot.distanceMoved(),
                                options_.network.participantId.value_or(-1)};
            if (auto kept = bodyFile->write(now); !kept) {
                spdlog::error("{}", kept.error());
                return app::kExitFailure;
            }
        }

        if (!beacons.moveTo(robot.position(), dds::wallClockNs())) {
            spdlog::error("{}", node.lastError());
            return app::kExitFailure;
        }
        if (tick - lastTelemetryTick >= kTelemetryEveryTicks) {
            lastTelemetryTick = tick;
            msg::Telemetry t =
                telemetryOf({self, tick, distanceBefore + robot.distanceMoved(), perception.heldCount(),
                             perception.freshInRange(robot.position(), static_cast<int>(tick))},
                            counters, refusals);
            telemetryWriter->write(&t);
        }
        // The monitor is the telemetry's only reader: never matched by then, it cannot hear this robot at
        // all.
        if (options_.rejoinAfterSeconds && !monitorHeard) {
            monitorHeard = dds::matchedReaders(telemetryWriter) > 0;
            if (!monitorHeard && tick >= startTick + rejoinTicks) {
                return kNotJoined;
            }
        }
        const NextTick next = nextTick(tick, clock.tickAt(dds::wallClockNs()));
        counters.overruns += next.skipped;
        tick = next.tick;
    }
    if (bodyFile) {
        bodyFile->remove();  // an agent that ends, rather than dies, leaves no robot to take back
    }
    return app::kExitOk;
}

}  // namespace swarm::agent
