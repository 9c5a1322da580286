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
#include "swarm/agent/start_hearing.hpp"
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

using app::Stop;
using app::stopWith;

/// One participant's life as one robot: join, take the robot, beacon until tick 0, then tick. Each step
/// that can end it returns the exit code (or kNotJoined) to end with.
class AgentRun {
  public:
    /// `attempt`: 1 for the process's first participant, k for its k-th (it joined again k - 1 times).
    AgentRun(const AgentOptions& options, long long deadlineNs, int notJoined, int attempt)
        : options_(options),
          deadlineNs_(deadlineNs),
          notJoined_(notJoined),
          patience_(options.rejoinAfterSeconds
                        ? std::optional<RejoinPatience>(RejoinPatience{*options.rejoinAfterSeconds, attempt})
                        : std::nullopt) {}

    int run() {
        for (const auto step :
             {&AgentRun::connect, &AgentRun::join, &AgentRun::takeRobot, &AgentRun::awaitStart}) {
            if (const Stop stop = (this->*step)()) {
                return *stop;
            }
        }
        const int status = runTicks();
        if (status == app::kExitOk && bodyFile_) {
            bodyFile_->remove();  // an agent that ends, rather than dies, leaves no robot to take back
        }
        return status;
    }

    /// The robot the world gave this participant, once it has.
    std::optional<std::uint32_t> robotId() const { return joining_ ? joining_->id() : std::nullopt; }

  private:
    bool timeLeft() const { return !app::stopRequested() && dds::wallClockNs() < deadlineNs_; }
    void pollState() {
        const std::vector<msg::Assignment> believed = state_->take(control_, area_, roster_);
        joining_->assigned(believed);
        for (const msg::Assignment& a : believed) {
            joinedAtNs_.try_emplace(a.agent_id(), dds::wallClockNs());
        }
    }

    /// The participant, its state readers and its join and telemetry writers.
    Stop connect() {
        const std::string name =
            options_.id ? "agent-" + std::to_string(*options_.id) : "agent-" + std::to_string(getpid());
        auto created = dds::Node::create(options_.network, name);
        if (!created) {
            return stopWith(app::kExitFailure, created.error());
        }
        node_ = std::move(created).value();
        stateSubscriber_ = node_->subscriber();
        eventPublisher_ = node_->publisher();
        dds::EndpointBatch made;
        controlReader_ = made(node_->readerOn<msg::RunControlPubSubType>(
            stateSubscriber_, dds::kRunControlTopic, dds::kStateReaderProfile));
        tileReader_ = made(node_->readerOn<msg::AreaTilePubSubType>(stateSubscriber_, dds::kAreaTileTopic,
                                                                    dds::kStateReaderProfile));
        assignmentReader_ = made(node_->readerOn<msg::AssignmentPubSubType>(
            stateSubscriber_, dds::kAssignmentTopic, dds::kStateReaderProfile));
        joinWriter_ = made(node_->writerOn<msg::JoinRequestPubSubType>(
            eventPublisher_, dds::kJoinRequestTopic, dds::kStateWriterProfile));
        telemetryWriter_ = made(node_->writerOn<msg::TelemetryPubSubType>(
            eventPublisher_, dds::kTelemetryTopic, dds::kEventWriterProfile));
        if (!made.status()) {
            return stopWith(app::kExitFailure, made.status().error());
        }
        state_.emplace(controlReader_, tileReader_, assignmentReader_, node_->presence(), refusals_, "agent",
                       dds::runIdentity(options_.network));
        stateArrives_.emplace(std::vector<fdds::DataReader*>{controlReader_, tileReader_, assignmentReader_});
        return std::nullopt;
    }

    /// Announces itself (asking for an id when it has none) and waits for the world's answer, the run
    /// control and the whole map.
    Stop join() {
        joining_.emplace(processToken(), options_.id, dds::wallClockNs(), patience_);
        msg::JoinRequest request = joining_->request();
        joinWriter_->write(&request);
        for (;;) {
            pollState();
            const JoinStep::State joined =
                joining_->state(control_, area_.complete(), dds::wallClockNs(), node_->presence().count());
            if (joined == JoinStep::State::Ready) {
                return std::nullopt;
            }
            if (joined == JoinStep::State::RunOver || !timeLeft()) {
                return app::kExitOk;
            }
            if (joined == JoinStep::State::GiveUp) {
                spdlog::warn("agent: the world's id, run control or map has not come");
                return notJoined_;
            }
            stateArrives_->waitFor(kStateWaitNs);
        }
    }

    /// The run's scenario and this robot: where its last process left it (its body file) or its start,
    /// its controller, its beacon links and, for BAPS, the shared field.
    Stop takeRobot() {
        auto parsed = app::scenarioOfRun(*control_);
        if (!parsed) {
            return stopWith(app::kExitFailure, parsed.error());
        }
        spec_ = std::move(parsed).value();
        spec_.map = area_.grid();
        self_ = *joining_->id();
        spdlog::info("agent {}: joined run {} ({} agents, tick {} ms)", self_, control_->run_id(),
                     spec_.agents, app::nsToMs(control_->tick_ns()));
        const std::optional<BodyState> body =
            options_.bodyPath.empty() ? std::nullopt
                                      : bodyToTakeBack(options_.bodyPath, control_->run_id(), self_);
        if (!options_.bodyPath.empty()) {
            auto opened = BodyFile::open(options_.bodyPath);
            if (!opened) {
                return stopWith(app::kExitFailure, opened.error());
            }
            bodyFile_.emplace(std::move(opened).value());
        }
        boundary_.emplace(spec_.map);
        robot_.emplace(self_, body ? Vec2(body->x, body->y) : startPosition(spec_, self_), spec_.robot,
                       core::makeController(spec_.controller, spec_.robot), spec_.noise.actuatorDelayTicks,
                       body ? Vec2(body->vx, body->vy) : Vec2::Zero());
        distanceBefore_ = body ? body->distance : 0.0;  // moved by this robot's earlier process
        seq_ = body ? body->seq : 0;
        rng_.emplace(spec_.seed, self_);
        area_.takeChanges();
        perception_.emplace(self_, spec_.robot, spec_.noise, spec_.link, spec_.partitions, spec_.tickMs);
        intake_.emplace(
            self_,
            dds::BeaconCheck::forRun(spec_.map.width(), spec_.map.height(), spec_.robot.speedCellsPerTick,
                                     static_cast<std::uint32_t>(spec_.agents)),
            *perception_, roster_, refusals_, counters_);
        hearing_.emplace(self_, robot_->position(), startPositions(spec_), spec_.robot.perceptionCells);
        listeningSinceNs_ = dds::wallClockNs();
        beacons_.emplace(*node_, spec_.robot.perceptionCells);
        if (auto followed = beacons_->moveTo(robot_->position(), dds::wallClockNs()); !followed) {
            return stopWith(app::kExitFailure, followed.error());
        }
        if (core::sharedPheromone(spec_.controller)) {
            auto opened = PheromoneLink::open(*node_, stateSubscriber_, eventPublisher_, spec_.map);
            if (!opened) {
                return stopWith(app::kExitFailure, opened.error());
            }
            pheromone_.emplace(std::move(opened).value());
        }
        return std::nullopt;
    }

    void publishBeacon(long long tick) {
        msg::Beacon beacon = beaconOf(self_, *robot_, tick, ++seq_, dds::wallClockNs());
        beacons_->write(beacon, beacon.stamp_ns());
    }

    /// Takes the beacons heard before tick 0 (kept for the first tick) and, while the run waits, tells the
    /// world each time one more of the robots that start within d_max has been heard: the world starts the
    /// clock once every robot hears all of its own (docs/dds.md, Assembly).
    void hearStartNeighbours() {
        beacons_->takeAll([&](const msg::Beacon& b, const fdds::SampleInfo& info) {
            if (intake_->screen(b, dds::senderOf(info), 0) == Heard::Believed) {
                hearing_->heard(b, dds::senderOf(info));
            }
        });
        if (control_->state() == msg::RunState::WAITING &&
            reportedHeard_ != static_cast<std::int64_t>(hearing_->neighboursHeard())) {
            reportedHeard_ = hearing_->neighboursHeard();
            msg::JoinRequest report = joining_->request(static_cast<std::int32_t>(hearing_->neighbours()),
                                                        hearing_->neighboursHeard());
            joinWriter_->write(&report);
        }
    }

    /// With --rejoin-after, whether to join again as a new participant because a start neighbour that joined
    /// has not been heard: a lost handshake (StartHearing::deafTo).
    bool deafToAStartNeighbour() const {
        if (!patience_ || control_->state() != msg::RunState::WAITING) {
            return false;
        }
        const long long patienceNs = patience_->ns(spec_.agents);
        const std::vector<std::uint32_t> deaf =
            hearing_->deafTo(joinedAtNs_, dds::wallClockNs(), listeningSinceNs_, patienceNs);
        if (deaf.empty()) {
            return false;
        }
        spdlog::warn(
            "agent {}: robot {} starts within d_max and joined {:.0f} s ago or more, but it has not "
            "been heard",
            self_, deaf.front(), app::nsToMs(patienceNs) / 1000.0);
        return true;
    }

    /// Until tick 0 begins, beacons where it stands, twice a second: neighbours and the monitor discover
    /// and match it while the swarm is still assembling (not during the first ticks), and nobody takes it
    /// for dead (the monitor's beacon deadline is 1 s). At the tick rate, these beacons alone saturated two
    /// cores at 200 agents while discovery was still under way (docs/dds.md, Scale).
    Stop awaitStart() {
        const auto beforeStart = [&] {
            return control_->state() == msg::RunState::WAITING ||
                   (control_->state() == msg::RunState::RUNNING && dds::wallClockNs() < control_->start_ns());
        };
        while (timeLeft() && beforeStart()) {
            publishBeacon(0);
            hearStartNeighbours();
            if (deafToAStartNeighbour()) {
                return notJoined_;
            }
            const long long next = dds::wallClockNs() + kAssemblyBeaconPeriodNs;
            app::sleepUntil(control_->state() == msg::RunState::RUNNING
                                ? std::min<long long>(next, control_->start_ns())
                                : next);
            pollState();
        }
        if (!timeLeft() || control_->state() == msg::RunState::STOPPED) {
            return app::kExitOk;
        }
        return std::nullopt;
    }

    /// Tick after tick on the run's clock until the run stops, the scenario fails this robot or time is up.
    int runTicks() {
        const app::RunClock clock{control_->start_ns(), control_->tick_ns()};
        long long tick = firstTick(clock.tickAt(dds::wallClockNs()));
        for (const KeptBeacon& k : hearing_->takeKept()) {
            intake_->take(k.beacon, k.sender, tick, robot_->position(), *rng_);
        }
        lastTelemetryTick_ = 0;
        giveUpTick_ = patience_ ? tick + patience_->ns(spec_.agents) / control_->tick_ns() : 0;
        while (timeLeft()) {
            app::sleepUntil(clock.tickStartNs(tick));
            if (!timeLeft()) {
                break;
            }
            pollState();
            if (control_->state() == msg::RunState::STOPPED) {
                break;
            }
            if (failedByScenario(tick)) {
                waitForTheEnd();
                break;
            }
            if (const Stop stop = step(tick)) {
                return *stop;
            }
            const NextTick next = nextTick(tick, clock.tickAt(dds::wallClockNs()));
            counters_.overruns += next.skipped;
            tick = next.tick;
        }
        return app::kExitOk;
    }

    bool failedByScenario(long long tick) const {
        const auto& failed = control_->failed_agents();
        if (std::find(failed.begin(), failed.end(), self_) == failed.end()) {
            return false;
        }
        spdlog::info("agent {}: failed by the scenario at tick {}; silent until the run ends", self_, tick);
        return true;
    }

    /// Silent, but the participant stays: when a participant left in the middle of a run, Fast DDS 2.9.1
    /// once aborted a surviving agent (assertion in PDP::check_remote_participant_liveliness).
    void waitForTheEnd() {
        while (timeLeft() && control_->state() != msg::RunState::STOPPED) {
            stateArrives_->waitFor(kStateWaitNs);
            pollState();
        }
    }

    /// One tick: the map's changes, hear, decide and move, then beacon, body, telemetry.
    Stop step(long long tick) {
        // Any map change updates our copy; only one within d_max releases a converged robot.
        const auto changes = area_.takeChanges();
        const bool areaChangedNearby = std::any_of(changes.begin(), changes.end(), [&](const auto& rect) {
            return dds::distanceToRect(robot_->position(), rect) <= spec_.robot.perceptionCells;
        });
        if (!changes.empty()) {
            spec_.map = area_.grid();
            boundary_.emplace(spec_.map);
        }
        // Hear: every beacon taken goes to the perception, which applies the partition and the scenario's
        // link model (drawn from our own stream, as in swarm sim) and holds it for its latency.
        const long long nowNs = dds::wallClockNs();
        beacons_->takeAll([&](const msg::Beacon& b, const fdds::SampleInfo& info) {
            intake_->take(b, dds::senderOf(info), tick, robot_->position(), *rng_);
        });
        perception_->perceive(robot_->position(), static_cast<int>(tick), *rng_, perceived_, &delivered_);
        for (const core::Beacon& b : delivered_) {
            counters_.delivered(b, tick, nowNs);
        }
        // Decide and move, through the actuator's delay; a BAPS robot reads the field as the world last
        // stepped it (through the tick before, when the world keeps time) and lays its deposit where it
        // moved.
        if (pheromone_) {
            pheromone_->take(*state_);
        }
        robot_->move(
            robot_->decide(perceived_, spec_.map, *boundary_,
                           areaChangedNearby || core::anyHeals(spec_.partitions, static_cast<int>(tick)),
                           *rng_, pheromone_ ? &pheromone_->field() : nullptr),
            spec_.map);
        if (const auto fault = core::positionFault(self_, robot_->position(), spec_.map)) {
            return stopWith(app::kExitFailure, "agent " + std::to_string(self_) + ": tick " +
                                                   std::to_string(tick) + ": " + *fault + "; it stops");
        }
        if (pheromone_) {
            pheromone_->deposit(self_, tick, robot_->position());
        }
        publishBeacon(tick);
        return report(tick);
    }

    /// The body file, the beacon links for the new position, telemetry every kTelemetryEveryTicks, and
    /// whether the monitor ever heard it.
    Stop report(long long tick) {
        const double distance = distanceBefore_ + robot_->distanceMoved();
        if (bodyFile_) {
            const BodyState now{control_->run_id(),
                                tick,
                                robot_->position().x(),
                                robot_->position().y(),
                                robot_->lastMove().x(),
                                robot_->lastMove().y(),
                                seq_,
                                distance,
                                options_.network.participantId.value_or(-1)};
            if (auto kept = bodyFile_->write(now); !kept) {
                return stopWith(app::kExitFailure, kept.error());
            }
        }
        if (auto followed = beacons_->moveTo(robot_->position(), dds::wallClockNs()); !followed) {
            return stopWith(app::kExitFailure, followed.error());
        }
        if (tick - lastTelemetryTick_ >= kTelemetryEveryTicks) {
            lastTelemetryTick_ = tick;
            msg::Telemetry t =
                telemetryOf({self_, tick, distance, perception_->heldCount(),
                             perception_->freshInRange(robot_->position(), static_cast<int>(tick))},
                            counters_, refusals_);
            telemetryWriter_->write(&t);
        }
        // The monitor is the telemetry's only reader: never matched by then, it cannot hear this robot at
        // all.
        if (patience_ && !monitorHeard_) {
            monitorHeard_ = dds::matchedReaders(telemetryWriter_) > 0;
            if (!monitorHeard_ && tick >= giveUpTick_) {
                spdlog::warn("agent {}: the monitor has not matched its telemetry", self_);
                return notJoined_;
            }
        }
        return std::nullopt;
    }

    const AgentOptions& options_;
    long long deadlineNs_;
    int notJoined_;
    std::optional<RejoinPatience>
        patience_;  ///< with --rejoin-after: when to join again as a new participant
    std::unique_ptr<dds::Node> node_;
    fdds::Subscriber* stateSubscriber_ = nullptr;
    fdds::Publisher* eventPublisher_ = nullptr;
    fdds::DataReader* controlReader_ = nullptr;
    fdds::DataReader* tileReader_ = nullptr;
    fdds::DataReader* assignmentReader_ = nullptr;
    fdds::DataWriter* joinWriter_ = nullptr;
    fdds::DataWriter* telemetryWriter_ = nullptr;
    std::optional<dds::DataWait> stateArrives_;

    std::optional<JoinStep> joining_;
    std::optional<msg::RunControl> control_;
    dds::Roster roster_;  ///< who the world let in, and as which robot
    dds::AreaAssembler area_;
    dds::Refusals refusals_;  ///< every sample refused, reported in telemetry
    std::optional<dds::StateIntake> state_;

    config::ScenarioSpec spec_;
    std::uint32_t self_ = 0;
    std::optional<BodyFile> bodyFile_;
    std::optional<core::BoundaryField> boundary_;
    std::optional<core::Robot> robot_;
    double distanceBefore_ = 0.0;
    std::uint64_t seq_ = 0;
    std::optional<core::Rng> rng_;
    std::optional<BeaconLinks> beacons_;
    std::optional<PheromoneLink> pheromone_;

    BeaconCounters counters_;
    std::optional<core::Perception> perception_;
    std::optional<BeaconIntake> intake_;
    std::optional<StartHearing> hearing_;
    std::int64_t reportedHeard_ = -1;                ///< start neighbours heard as last told to the world
    std::map<std::uint32_t, long long> joinedAtNs_;  ///< robots the world let in, and when we learned it
    long long listeningSinceNs_ = 0;                 ///< when our robot began to beacon and listen
    std::vector<core::Perceived> perceived_;
    std::vector<core::Beacon> delivered_;
    long long lastTelemetryTick_ = 0;
    long long giveUpTick_ = 0;   ///< the tick by which the monitor must have matched our telemetry
    bool monitorHeard_ = false;  ///< the monitor has matched our telemetry once (it may leave at the end)
};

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
        const int status = runOnce(deadlineNs, attempt);
        if (status != kNotJoined) {
            return status;
        }
        spdlog::warn("agent: joining again as a new participant (attempt {}; --rejoin-after {:.0f} s)",
                     attempt, *options_.rejoinAfterSeconds);
    }
}

int AgentApp::runOnce(long long deadlineNs, int attempt) {
    AgentRun run(options_, deadlineNs, kNotJoined, attempt);
    const int status = run.run();
    if (status == kNotJoined && !options_.id && run.robotId()) {
        // Joining again, it asks for the robot it had: a join for any robot while every one is held is
        // refused, and the robot would wait for a process that never came back (seen in the secured
        // container swarm, whose agents start without --id).
        options_.id = run.robotId();
    }
    return status;
}

}  // namespace swarm::agent
