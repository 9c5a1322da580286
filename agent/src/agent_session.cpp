#include "swarm/agent/agent_session.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>

#include "swarm/agent/body.hpp"
#include "swarm/agent/hosted_robot.hpp"
#include "swarm/agent/join_step.hpp"
#include "swarm/agent/tick_schedule.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/session_clock.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/beacon_deadline.hpp"
#include "swarm/dds/node_key.hpp"
#include "swarm/dds/rediscovery.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/dds_process/run_scenario.hpp"

namespace swarm::agent {

using core::Vec2;

namespace {

// How long a wait for the world's state may last before the stop flag is looked at again.
constexpr long long kStateWaitNs = 100'000'000;
// What AgentRun::run returns when the world's state did not come within --rejoin-after.
constexpr int kNotJoined = -1;

/// What tells this process's joins from any other's: its host, its pid and when it asks.
std::string processToken(long long nowNs) {
    return app::hostName() + ":" + std::to_string(getpid()) + ":" + std::to_string(nowNs);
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

/// Robot `self`'s pheromone deposit of `tick`, laid where it moved, `at`.
msg::PheromoneDeposit depositOf(std::uint32_t self, long long tick, const core::Vec2& at) {
    msg::PheromoneDeposit d;
    d.agent_id(self);
    d.tick(static_cast<std::uint32_t>(tick));
    d.x(at.x());
    d.y(at.y());
    return d;
}

using app::Stop;
using app::stopWith;

/// One participant's life with its robots: join, take the robots, beacon until tick 0, then tick. Each step
/// that can end it returns the exit code (or kNotJoined) to end with.
class AgentRun {
  public:
    /// `attempt`: 1 for the process's first participant, k for its k-th (it joined again k - 1 times).
    AgentRun(const AgentOptions& options, const AgentPortsMaker& makePorts, app::SessionClock& clock,
             long long deadlineNs, int attempt)
        : options_(options),
          clock_(clock),
          makePorts_(makePorts),
          deadlineNs_(deadlineNs),
          patience_(options.rejoinAfterSeconds
                        ? std::optional<RejoinPatience>(RejoinPatience{*options.rejoinAfterSeconds, attempt})
                        : std::nullopt) {}

    int run() {
        for (const auto step :
             {&AgentRun::connect, &AgentRun::join, &AgentRun::takeRobots, &AgentRun::awaitStart}) {
            if (const Stop stop = (this->*step)()) {
                return *stop;
            }
        }
        const int status = runTicks();
        if (status == app::kExitOk) {
            for (auto& r : robots_) {
                r->release();  // an agent that ends, rather than dies, leaves no robot to take back
            }
        }
        return status;
    }

    /// The robots the world gave this participant so far.
    std::vector<std::uint32_t> robotIds() const {
        std::vector<std::uint32_t> ids;
        for (const auto& r : robots_) {
            if (r->joining().id()) {
                ids.push_back(*r->joining().id());
            }
        }
        return ids;
    }

  private:
    bool timeLeft() const { return !clock_.stopRequested() && clock_.nowNs() < deadlineNs_; }
    void pollState() {
        const std::vector<msg::Assignment> believed =
            state_->take(ports_->takeState(), control_, area_, roster_);
        for (auto& r : robots_) {
            r->joining().assigned(believed);
        }
        for (const msg::Assignment& a : believed) {
            joinedAtNs_.try_emplace(a.agent_id(), clock_.nowNs());
        }
    }
    bool runWaiting() const { return control_->state() == msg::RunState::WAITING; }

    /// The ports of a participant of the agent's on `network`.
    core::Result<std::unique_ptr<AgentPorts>> portsOn(const dds::NetworkOptions& network) const {
        const std::string name = options_.ids.empty() ? "agent-" + std::to_string(getpid())
                                                      : "agent-" + std::to_string(options_.ids.front());
        return makePorts_(network, name);
    }

    /// The network options of our participants.
    dds::NetworkOptions network() const {
        dds::NetworkOptions network = options_.network;
        if (network.mailboxes != dds::Mailboxes::None) {
            network.mailboxes = dds::Mailboxes::PostAndOwn;  // emptied at each tick (runTicks)
        }
        return network;
    }

    /// Hears and speaks through `ports` from now on; the ports before them, if any, go with their
    /// participant and its robots' endpoints.
    void adopt(std::unique_ptr<AgentPorts> ports) {
        if (state_) {
            state_->readFrom(ports->presence());
        } else {
            state_.emplace(ports->presence(), processRefusals_, "agent", dds::runIdentity(options_.network));
        }
        ports_ = std::move(ports);
    }

    Stop connect() {
        auto made = portsOn(network());
        if (!made) {
            return stopWith(app::kExitFailure, made.error());
        }
        adopt(std::move(made).value());
        return std::nullopt;
    }

    /// Announces each robot (asking for an id where it has none) and waits for the world's answers, the run
    /// control and the whole map. A robot's join request carries a token of its own: the world's book
    /// holds one robot per join, and several joins may come from one participant.
    Stop join() {
        const std::string token = processToken(clock_.nowNs());
        const std::size_t count =
            options_.ids.empty() ? static_cast<std::size_t>(options_.robots) : options_.ids.size();
        for (std::size_t i = 0; i < count; ++i) {
            const auto id = options_.ids.empty() ? std::nullopt : std::optional(options_.ids[i]);
            robots_.push_back(std::make_unique<HostedRobot>(token + ":" + std::to_string(i), id,
                                                            clock_.nowNs(), patience_));
            msg::JoinRequest request = robots_.back()->joining().request();
            ports_->sendJoin(request);
        }
        for (;;) {
            pollState();
            const JoinStep::State joined = joinedState();
            if (joined == JoinStep::State::Ready) {
                return std::nullopt;
            }
            if (joined == JoinStep::State::RunOver || !timeLeft()) {
                return app::kExitOk;
            }
            if (joined == JoinStep::State::GiveUp) {
                spdlog::warn("agent: the world's id, run control or map has not come");
                return kNotJoined;
            }
            ports_->waitForState(kStateWaitNs);
        }
    }

    /// The process's join: over once any robot's is, given up once any robot's is, ready once all are.
    JoinStep::State joinedState() const {
        bool allReady = true;
        for (const auto& r : robots_) {
            const JoinStep::State s =
                r->joining().state(control_, area_.complete(), clock_.nowNs(), ports_->presence().count());
            if (s == JoinStep::State::RunOver || s == JoinStep::State::GiveUp) {
                return s;
            }
            allReady = allReady && s == JoinStep::State::Ready;
        }
        return allReady ? JoinStep::State::Ready : JoinStep::State::Waiting;
    }

    /// The run's scenario and every robot: where its last process left it (its body file) or its start, its
    /// controller; the beacon writers and readers for all of them and, for BAPS, the shared field.
    Stop takeRobots() {
        auto parsed = app::scenarioOfRun(*control_);
        if (!parsed) {
            return stopWith(app::kExitFailure, parsed.error());
        }
        spec_ = std::move(parsed).value();
        spec_.map = area_.grid();
        if (spec_.map.insideCount() == 0) {
            // Bad data from the world: no robot could start anywhere (core::loadPgm refuses such a file).
            return stopWith(app::kExitFailure, "the world's map has no inside cell: nothing to cover");
        }
        boundary_.emplace(spec_.map);
        area_.takeChanges();
        for (auto& r : robots_) {
            if (const Stop stop = takeRobot(*r)) {
                return stop;
            }
        }
        spdlog::info("agent {}: joined run {} ({} agents, tick {} ms){}", robots_.front()->id(),
                     control_->run_id(), spec_.agents, app::nsToMs(control_->tick_ns()),
                     robots_.size() > 1
                         ? fmt::format(" with {} robots: {}", robots_.size(), fmt::join(robotIds(), ", "))
                         : "");
        return robotEndpoints();
    }

    /// The beacon writers and readers of every robot on the participant in use and, for BAPS, the shared
    /// field (a field opened again is assembled again from the world's tiles); the monitor's watch begins.
    Stop robotEndpoints() {
        ports_->openBeacons(spec_.robot.perceptionCells, robots_.size());
        if (const Stop stop = followRobots()) {
            return stop;
        }
        if (patience_) {
            monitorWatch_.emplace(clock_.nowNs(), patience_->ns(spec_.agents));
        }
        if (core::sharedPheromone(spec_.controller)) {
            if (auto opened = ports_->openPheromone(); !opened) {
                return stopWith(app::kExitFailure, opened.error());
            }
            pheromone_.emplace(spec_.map);
        }
        return std::nullopt;
    }

    Stop takeRobot(HostedRobot& r) {
        const std::uint32_t self = *r.joining().id();
        const std::string bodyPath = options_.bodyDir.empty() ? "" : bodyPathOf(options_.bodyDir, self);
        const std::optional<BodyState> body =
            bodyPath.empty() ? std::nullopt : bodyToTakeBack(bodyPath, control_->run_id(), self);
        std::optional<BodyFile> bodyFile;
        if (!bodyPath.empty()) {
            auto opened = BodyFile::open(bodyPath);
            if (!opened) {
                return stopWith(app::kExitFailure, opened.error());
            }
            bodyFile.emplace(std::move(opened).value());
        }
        r.take(spec_, body, std::move(bodyFile), roster_, clock_.nowNs());
        return std::nullopt;
    }

    /// The beacon writers and readers for where the robots stand now.
    Stop followRobots() {
        std::vector<Vec2> positions;
        for (const auto& r : robots_) {
            positions.push_back(r->position());
        }
        if (auto followed = ports_->followRobots(positions, clock_.nowNs()); !followed) {
            return stopWith(app::kExitFailure, followed.error());
        }
        return std::nullopt;
    }

    /// Takes the beacons heard before tick 0 (each robot keeps them for its first tick) and, while the run
    /// waits, tells the world each time one of its robots hears one more of the robots that start within its
    /// d_max: the world starts the clock once every robot hears all of its own (docs/dds.md, Assembly).
    /// So it does each time the monitor comes to match both our telemetry and our beacons, or stops: with
    /// --await-monitor the world starts only once the monitor hears every robot.
    void hearStartNeighbours() {
        const std::vector<KeptBeacon> taken = ports_->takeBeacons();
        const bool heardByMonitor = monitorMatchesBoth();
        const bool monitorNews = heardByMonitor != heardByMonitorSaid_;
        heardByMonitorSaid_ = heardByMonitor;
        for (auto& r : robots_) {
            if ((r->hearBeforeStart(taken) || monitorNews) && runWaiting()) {
                msg::JoinRequest report =
                    r->joining().request(static_cast<std::int32_t>(r->startNeighbours()),
                                         r->startNeighboursHeard(), heardByMonitor);
                ports_->sendJoin(report);
            }
        }
    }

    /// The monitor is the only reader of the telemetry and of the every-beacon topic.
    bool monitorMatchesBoth() const {
        const MonitorMatch match = ports_->monitorMatch();
        return match.telemetry && match.beacons;
    }

    /// With --rejoin-after, whether to join again as a new participant because a start neighbour of one of
    /// its robots joined but has not been heard: a lost handshake (StartHearing::deafTo).
    bool deafToAStartNeighbour() const {
        if (!patience_ || !runWaiting()) {
            return false;
        }
        const long long patienceNs = patience_->ns(spec_.agents);
        for (const auto& r : robots_) {
            const std::vector<std::uint32_t> deaf =
                r->hearing().deafTo(joinedAtNs_, clock_.nowNs(), r->listeningSinceNs(), patienceNs);
            if (!deaf.empty()) {
                spdlog::warn(
                    "agent {}: robot {} starts within d_max and joined {:.0f} s ago or more, but it has not "
                    "been heard",
                    r->id(), deaf.front(), app::nsToMs(patienceNs) / 1000.0);
                return true;
            }
        }
        return false;
    }

    void beaconAll(long long tick) {
        if (movingSilently()) {
            return;
        }
        const long long nowNs = clock_.nowNs();
        for (std::size_t slot = 0; slot < robots_.size(); ++slot) {
            if (!robots_[slot]->failed()) {
                msg::Beacon b = robots_[slot]->beacon(tick, nowNs);
                b.node(nodeKey_);
                ports_->sendBeacon(slot, b);
            }
        }
    }

    /// Until tick 0 begins, beacons where the robots stand, at the assembly period
    /// (dds::beacon_deadline.hpp): neighbours and the monitor discover and match them while the swarm is
    /// still assembling, not during the first ticks.
    Stop awaitStart() {
        const auto beforeStart = [&] {
            return runWaiting() ||
                   (control_->state() == msg::RunState::RUNNING && clock_.nowNs() < control_->start_ns());
        };
        while (timeLeft() && beforeStart()) {
            beaconAll(0);
            hearStartNeighbours();
            if (deafToAStartNeighbour()) {
                return kNotJoined;
            }
            if (const Stop stop = watchTheMonitor()) {
                return stop;
            }
            const long long next = clock_.nowNs() + dds::kAssemblyBeaconPeriodNs;
            clock_.sleepUntil(control_->state() == msg::RunState::RUNNING
                                  ? std::min<long long>(next, control_->start_ns())
                                  : next);
            pollState();
        }
        if (!timeLeft() || control_->state() == msg::RunState::STOPPED) {
            return app::kExitOk;
        }
        return std::nullopt;
    }

    /// Tick after tick on the run's clock until the run stops, the scenario fails every robot or time is up.
    int runTicks() {
        const app::RunClock clock{control_->start_ns(), control_->tick_ns()};
        long long tick = firstTick(clock.tickAt(clock_.nowNs()));
        for (auto& r : robots_) {
            r->takeKept(tick);
        }
        const long long phaseNs = tickPhaseNs(robots_.front()->id(), clock.tickNs);
        while (timeLeft()) {
            clock_.sleepUntil(clock.tickStartNs(tick) + phaseNs);
            if (!timeLeft()) {
                break;
            }
            // With mailboxes, what the neighbours sent since the last tick arrives now, with no wake-up of
            // its own.
            ports_->takeMailboxes();
            pollState();
            if (control_->state() == msg::RunState::STOPPED) {
                break;
            }
            if (allFailedByScenario(tick)) {
                waitForTheEnd();
                break;
            }
            if (const Stop stop = step(tick)) {
                return *stop;
            }
            if (const Stop stop = moveParticipantIfDue()) {
                return *stop;
            }
            const NextTick next = nextTick(tick, clock.tickAt(clock_.nowNs() - phaseNs));
            for (auto& r : robots_) {
                r->counters().overruns += next.skipped;
            }
            tick = next.tick;
        }
        return app::kExitOk;
    }

    /// Marks the robots the scenario has failed by now; true when none is left to run.
    bool allFailedByScenario(long long tick) {
        const auto& failed = control_->failed_agents();
        bool anyLeft = false;
        for (auto& r : robots_) {
            if (!r->failed() && std::find(failed.begin(), failed.end(), r->id()) != failed.end()) {
                spdlog::info("agent {}: failed by the scenario at tick {}; silent until the run ends",
                             r->id(), tick);
                r->fail();
            }
            anyLeft = anyLeft || !r->failed();
        }
        return !anyLeft;
    }

    /// Silent, but the participant stays: when a participant left in the middle of a run, Fast DDS 2.9.1
    /// once aborted a surviving agent (assertion in PDP::check_remote_participant_liveliness).
    void waitForTheEnd() {
        while (timeLeft() && control_->state() != msg::RunState::STOPPED) {
            ports_->waitForState(kStateWaitNs);
            pollState();
        }
    }

    /// One tick: the map's changes; every robot hears the beacons taken once and decides and moves; then
    /// each beacons (so that no robot decides on a sibling's beacon of this tick, as in swarm sim); then
    /// bodies, readers and telemetry.
    Stop step(long long tick) {
        const std::vector<core::Cell> changes = area_.takeChanges();
        if (!changes.empty()) {
            spec_.map = area_.grid();
            boundary_.emplace(spec_.map);
        }
        const std::vector<KeptBeacon> taken = ports_->takeBeacons();
        const long long nowNs = clock_.nowNs();
        // A BAPS robot reads the field as the world last stepped it (through the tick before, when the world
        // keeps time) and lays its deposit where it moved.
        if (pheromone_) {
            state_->takePheromone(ports_->takePheromoneTiles(), *pheromone_);
        }
        const RobotWorld world{spec_, *boundary_};
        for (auto& r : robots_) {
            if (r->failed()) {
                continue;
            }
            r->hear(taken, tick, nowNs);
            if (onDiscoveryServers()) {
                noteWhoIsHeard(*r);
            }
            if (auto moved =
                    r->decideAndMove(tick, world, changes, pheromone_ ? &pheromone_->field() : nullptr);
                !moved) {
                return stopWith(app::kExitFailure, moved.error());
            }
            if (pheromone_) {
                ports_->sendDeposit(depositOf(r->id(), tick, r->position()));
            }
        }
        beaconAll(tick);
        return report(tick);
    }

    /// Each robot's body, the writers and readers for where they stand now, telemetry every
    /// kTelemetryEveryTicks, and whether the monitor ever heard the process.
    Stop report(long long tick) {
        const int participantId = options_.network.participantId.value_or(-1);
        for (auto& r : robots_) {
            if (r->failed()) {
                continue;
            }
            if (auto kept = r->keep(tick, control_->run_id(), participantId); !kept) {
                return stopWith(app::kExitFailure, kept.error());
            }
            if (movingSilently()) {
                continue;
            }
            // The process's own refusals (state samples) go out once, with its first robot's.
            if (auto t = r->telemetry(tick, r == robots_.front() ? &processRefusals_ : nullptr)) {
                t->node(options_.node);
                ports_->sendTelemetry(*t);
            }
        }
        if (const Stop stop = followRobots()) {
            return stop;
        }
        return watchTheMonitor();
    }

    bool onDiscoveryServers() const { return !options_.network.discoveryServers.empty(); }

    /// What robot `r`'s last perceive() tells of its neighbours: one silenced while surely in reach (not one
    /// the scenario failed: it is silent by design) is waited for; every beacon delivered is heard.
    void noteWhoIsHeard(const HostedRobot& r) {
        const auto& failed = control_->failed_agents();
        for (const std::uint32_t id : r.silencedInReach()) {
            if (std::find(failed.begin(), failed.end(), id) == failed.end()) {
                silentInReach_.insert(id);
            }
        }
        for (const core::Beacon& b : r.delivered()) {
            silentInReach_.erase(b.from);
            rediscovery_.heard(b.from);
        }
    }

    /// Once a tick, after every robot's noteWhoIsHeard(): a neighbour waited for is lost to the rediscovery
    /// rule once its participant has left our discovery too, a server's dispose (a cut with no server on it
    /// leaves the participants known, and calls for nothing).
    void loseTheDisposed(long long nowNs) {
        for (auto it = silentInReach_.begin(); it != silentInReach_.end();) {
            const std::optional<dds::SenderKey> holder = roster_.holderOf(*it);
            if (holder && !ports_->presence().isHere(*holder)) {
                rediscovery_.lost(*it, nowNs);
                it = silentInReach_.erase(it);
            } else {
                ++it;
            }
        }
    }

    /// On discovery servers: the move to a new participant the rediscovery rule calls for, step by step
    /// (ParticipantMove), between ticks.
    Stop moveParticipantIfDue() {
        using Step = ParticipantMove::Step;
        const long long now = clock_.nowNs();
        if (!move_) {
            if (!onDiscoveryServers()) {
                return std::nullopt;
            }
            loseTheDisposed(now);
            if (rediscovery_.due(now)) {
                startMove(now);
            }
            return std::nullopt;
        }
        const dds::SenderKey inUse = ports_->key();
        switch (move_->observe(now, next_ && next_->controlWaiting(), ports_->presence().isHere(movedFrom_),
                               allRobotsAssignedTo(inUse))) {
            case Step::Wait:
                return std::nullopt;
            case Step::GiveUp:
                spdlog::warn(
                    "agent {}: the new participant has not heard the world in {:.0f} s; keeping the one "
                    "it has",
                    robots_.front()->id(), app::nsToSeconds(ParticipantMove::kHearWorldWaitNs));
                next_.reset();
                move_.reset();
                return std::nullopt;
            case Step::DropOld:
                return dropOldParticipant();
            case Step::AskAgain:
                for (auto& r : robots_) {
                    msg::JoinRequest request = r->joining().request();
                    ports_->sendJoin(request);
                }
                return std::nullopt;
            case Step::Done:
                spdlog::info(
                    "agent {}: the world gave its robots to participant {}; they beacon again after {:.0f} "
                    "ms "
                    "of silence",
                    robots_.front()->id(), dds::hexOf(inUse), app::nsToMs(now - move_->silentSinceNs()));
                move_.reset();
                return std::nullopt;
        }
        return std::nullopt;
    }

    /// A new participant beside the one in use, with a participant id of Fast DDS's choosing (the same id
    /// would make the same GUID prefix, which the servers and peers take for the participant that is still
    /// there). One that cannot be made (a server whose node died does not resolve until the orchestrator
    /// starts it elsewhere) leaves the old one in place.
    void startMove(long long now) {
        spdlog::warn(
            "agent {}: neighbours silent while surely in reach, and disposed of by a discovery server, have "
            "not "
            "been heard for {:.0f} s; making its participant again, which the servers tell everything they "
            "know",
            robots_.front()->id(), app::nsToSeconds(dds::kRediscoveryWaitNs));
        dds::NetworkOptions beside = network();
        beside.participantId.reset();
        auto made = portsOn(beside);
        if (!made) {
            spdlog::warn("agent {}: the new participant could not be made ({}); keeping the one it has",
                         robots_.front()->id(), made.error());
            return;
        }
        next_ = std::move(made).value();
        movedFrom_ = ports_->key();
        move_.emplace(now);
    }

    /// The participant made beside takes over: the robots' endpoints go with the old one and are made on it.
    Stop dropOldParticipant() {
        pheromone_.reset();
        adopt(std::move(next_));
        return robotEndpoints();
    }

    bool allRobotsAssignedTo(const dds::SenderKey& participant) const {
        return std::all_of(robots_.begin(), robots_.end(),
                           [&](const auto& r) { return roster_.holderOf(r->id()) == participant; });
    }

    /// From the old participant's deletion until the world gives the new one the robots (ParticipantMove).
    bool movingSilently() const { return move_ && move_->silent(); }

    /// With --rejoin-after: a writer made again, or a new participant, for a monitor that has not matched
    /// our telemetry and beacons in time (MonitorWatch).
    Stop watchTheMonitor() {
        using Verdict = MonitorWatch::Verdict;
        if (!monitorWatch_) {
            return std::nullopt;
        }
        const MonitorMatch match = ports_->monitorMatch();
        switch (monitorWatch_->observe(clock_.nowNs(), match.telemetry, match.beacons)) {
            case Verdict::Wait:
            case Verdict::Heard:
                return std::nullopt;
            case Verdict::MakeTelemetryAgain:
                return madeAgain("telemetry", ports_->makeTelemetryWriterAgain());
            case Verdict::MakeBeaconsAgain:
                return madeAgain("every-beacon", ports_->makeEveryBeaconWriterAgain());
            case Verdict::JoinAgain:
                spdlog::warn("agent {}: the monitor has matched neither its telemetry nor its beacons",
                             robots_.front()->id());
                return kNotJoined;
        }
        return std::nullopt;
    }

    /// The `what` writer, which the monitor had not matched, made again (`made`).
    Stop madeAgain(const char* what, const core::Status& made) {
        spdlog::warn("agent {}: the monitor has matched one of its writers but not its {} writer: made again",
                     robots_.front()->id(), what);
        if (!made) {
            return stopWith(app::kExitFailure, made.error());
        }
        return std::nullopt;
    }

    const AgentOptions& options_;
    app::SessionClock& clock_;
    const AgentPortsMaker& makePorts_;
    const std::uint32_t nodeKey_ = dds::nodeKey(options_.node);  ///< its beacons carry the node's key
    long long deadlineNs_;
    std::optional<RejoinPatience>
        patience_;                       ///< with --rejoin-after: when to join again as a new participant
    std::unique_ptr<AgentPorts> ports_;  ///< the participant in use

    std::optional<msg::RunControl> control_;
    dds::Roster roster_;  ///< who the world let in, and as which robot
    dds::AreaAssembler area_;
    dds::Refusals processRefusals_;  ///< state samples refused, reported in the first robot's telemetry
    std::optional<dds::StateIntake> state_;

    config::ScenarioSpec spec_;
    std::optional<core::BoundaryField> boundary_;
    std::vector<std::unique_ptr<HostedRobot>> robots_;  ///< in the order of options_.ids
    std::optional<dds::PheromoneAssembler> pheromone_;  ///< BAPS: the world's field, as its tiles tell it

    std::map<std::uint32_t, long long> joinedAtNs_;  ///< robots the world let in, and when we learned it
    std::optional<MonitorWatch> monitorWatch_;       ///< with --rejoin-after, from the robots' taking on
    bool heardByMonitorSaid_ = false;                ///< what our last join report told the world

    dds::RediscoveryRule rediscovery_;     ///< on discovery servers: when to make the participant again
    std::optional<ParticipantMove> move_;  ///< the move to a new participant under way
    std::unique_ptr<AgentPorts> next_;  ///< the participant made beside the one in use, until it takes over
    dds::SenderKey movedFrom_{};        ///< the participant the robots move away from
    std::set<std::uint32_t> silentInReach_;  ///< neighbours silenced while surely in reach, not heard since
};

/// The participant id to run as: the spare when the last process of any of `ids` died with the primary one.
std::optional<int> participantIdFor(const AgentOptions& options) {
    for (const std::uint32_t id : options.ids) {
        // Unreadable bodies are reported, and replaced, once the run is known (takeRobot).
        const auto predecessor = BodyFile::load(bodyPathOf(options.bodyDir, id));
        const std::optional<int> chosen =
            participantIdAfter(predecessor ? predecessor.value() : std::nullopt,
                               options.network.participantId, options.spareParticipantId);
        if (chosen != options.network.participantId) {
            return chosen;
        }
    }
    return options.network.participantId;
}

}  // namespace

std::string bodyPathOf(const std::string& bodyDir, std::uint32_t id) {
    return (std::filesystem::path(bodyDir) / ("agent-" + std::to_string(id) + ".body")).string();
}

int runAgentSession(AgentOptions options, const AgentPortsMaker& makePorts, app::SessionClock& clock) {
    if (!options.bodyDir.empty()) {
        const std::optional<int> chosen = participantIdFor(options);
        if (chosen != options.network.participantId) {
            spdlog::info("agent: its last process died as participant id {}; this one takes the spare id {}",
                         *options.network.participantId, *chosen);
        }
        options.network.participantId = chosen;
    }
    const long long deadlineNs = clock.nowNs() + static_cast<long long>(options.maxSeconds * 1e9);
    for (int attempt = 1;; ++attempt) {
        AgentRun run(options, makePorts, clock, deadlineNs, attempt);
        const int status = run.run();
        if (status != kNotJoined) {
            return status;
        }
        if (options.ids.empty()) {
            // Joining again, it asks for the robots it had: a join for any robot while every one is held is
            // refused, and the robot would wait for a process that never came back (seen in the secured
            // container swarm, whose agents start without --id).
            const std::vector<std::uint32_t> had = run.robotIds();
            if (had.size() == static_cast<std::size_t>(options.robots)) {
                options.ids = had;
            }
        }
        spdlog::warn("agent: joining again as a new participant (attempt {}; --rejoin-after {:.0f} s)",
                     attempt, *options.rejoinAfterSeconds);
    }
}

}  // namespace swarm::agent
