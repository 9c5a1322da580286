#include "swarm/world/world_session.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/dynamics.hpp"
#include "swarm/core/file.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/link_settings.hpp"
#include "swarm/dds/pheromone_tiles.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/dds_process/join_timeout.hpp"
#include "swarm/schedule/schedule.hpp"
#include "swarm/world/join_book.hpp"
#include "swarm/world/pheromone_keeper.hpp"
#include "swarm/world/world_parts.hpp"
#include "swarm/world/world_state.hpp"

namespace swarm::world {

namespace {
constexpr long long kPollNs = 10'000'000;
constexpr long long kLingerNs = 1'000'000'000;  // time for reliable samples to reach everyone before exit
// A resumed world speaks only once every process has dropped the world before it (its lease, and a
// second of slack): until then they take it for a stranger and refuse what it says (WorldSource).
constexpr long long kPredecessorGoneNs = (dds::kLeaseSeconds + 1) * 1'000'000'000LL;

/// One join request: a grant, or a refusal counted (and logged once per sender) for a join as an id the run
/// does not have (`idLimit`: the run's count, none while it takes as many as join), for no id in particular
/// when all of them are held, or as one that a participant still on the domain holds; or nothing to answer,
/// for a robot it knows telling how many of its start neighbours it hears.
std::optional<Grant> answerJoin(const HeardJoin& heard, const dds::Presence& presence,
                                std::optional<int> idLimit, JoinBook& book, dds::Refusals& refusals) {
    const msg::JoinRequest& j = heard.message;
    const dds::SenderKey& from = heard.from;
    const StartHearingReport hearing{j.start_neighbours(), j.start_neighbours_heard(), j.heard_by_monitor()};
    if (book.update(j.token(), from, hearing)) {
        return std::nullopt;
    }
    if (idLimit && j.requested_id() >= *idLimit) {
        if (refusals.count(dds::SampleFault::UnknownId, from)) {
            spdlog::warn("world: refused a join as robot {} of a run of {} from participant {} (counted)",
                         j.requested_id(), *idLimit, dds::hexOf(from));
        }
        return std::nullopt;
    }
    const JoinBook::Answer answer =
        book.ask(j.requested_id(), j.token(), from, presence,
                 idLimit ? std::optional<std::uint32_t>(static_cast<std::uint32_t>(*idLimit)) : std::nullopt);
    if (const auto* full = std::get_if<NoneFree>(&answer)) {
        if (refusals.count(dds::SampleFault::UnknownId, from)) {
            spdlog::warn(
                "world: refused a join for no robot in particular from participant {}: all {} robots of the "
                "run are held (counted)",
                dds::hexOf(from), full->robots);
        }
        return std::nullopt;
    }
    if (const auto* held = std::get_if<Held>(&answer)) {
        if (refusals.count(dds::SampleFault::Impersonation, from)) {
            spdlog::warn(
                "world: robot {} is held by participant {}, which is still on the domain; the join of "
                "participant {} waits until that one has left (counted)",
                held->id, dds::hexOf(held->holder), dds::hexOf(from));
        }
        return std::nullopt;
    }
    book.update(j.token(), from, hearing);
    return std::get<Grant>(answer);
}

/// Answers the join requests that came since the last call (answerJoin), and the waiting ones whose id has
/// been freed since: an assignment for each join granted. True when any join was granted.
bool answerJoins(WorldPorts& ports, std::optional<int> idLimit, JoinBook& book, dds::Refusals& refusals) {
    std::vector<Grant> granted = book.grantFreed(ports.presence());
    for (const Grant& g : granted) {
        spdlog::info("world: robot {}'s holder has left the domain; participant {} is robot {} now", g.id,
                     dds::hexOf(g.participant), g.id);
    }
    for (const HeardJoin& heard : ports.takeJoins()) {
        if (auto grant = answerJoin(heard, ports.presence(), idLimit, book, refusals)) {
            granted.push_back(*grant);
        }
    }
    for (const Grant& g : granted) {
        msg::Assignment a;
        a.token(g.token);
        a.agent_id(g.id);
        a.participant(g.participant);  // only this participant's beacons speak for the id
        ports.sendAssignment(a);
    }
    return !granted.empty();
}

/// A BAPS run's shared pheromone field: the robots' deposits in, from the participants that joined as them,
/// and the field's tiles out, each time the PheromoneKeeper has stepped it.
class PheromoneService {
  public:
    PheromoneService(const core::AreaGrid& area, const core::PheromoneParams& params)
        : keeper_(area, params) {}

    /// Takes the deposits that came, refusing (and counting) those of a participant that is not the
    /// robot's or that the keeper refuses; steps the field through every tick that is half over by `nowNs`
    /// (its deposits are in by then, and the tiles reach the agents before the next tick) and publishes it.
    void serve(WorldPorts& ports, const app::RunClock& clock, long long nowNs, const core::AreaGrid& area,
               const JoinBook& joins, dds::Refusals& refusals) {
        const long long tick = clock.tickAt(nowNs);
        for (const HeardDeposit& heard : ports.takeDeposits()) {
            const msg::PheromoneDeposit& d = heard.message;
            auto fault = joins.speaksFor(d.agent_id(), heard.from);
            if (!fault) {
                fault = keeper_.offer(d.agent_id(), d.tick(), {d.x(), d.y()}, tick);
            }
            if (fault && refusals.count(*fault, heard.from)) {
                spdlog::warn(
                    "world: refused a pheromone deposit for robot {} from participant {}: {} (counted)",
                    d.agent_id(), dds::hexOf(heard.from), dds::faultName(*fault));
            }
        }
        const long long halfOver = clock.tickAt(nowNs - clock.tickNs / 2);
        if (keeper_.stepThrough(halfOver, area)) {
            for (auto& t :
                 dds::cutPheromoneTiles(keeper_.field(), static_cast<std::uint32_t>(halfOver), sent_)) {
                ports.sendPheromoneTile(t);
            }
        }
    }

    std::uint64_t lateDeposits() const { return keeper_.lateDeposits(); }

  private:
    PheromoneKeeper keeper_;
    std::vector<bool> sent_;  // which tiles last went out holding pheromone
};

/// The state a resumed world starts from, or nullopt for a new run (a state of another run, or of one that
/// is over, is left to be replaced). Fails on a state file that cannot be read.
core::Result<std::optional<WorldState>> stateToResume(const std::string& path, std::uint64_t digest,
                                                      const config::ScenarioSpec& spec, bool settles,
                                                      double joinTimeoutSeconds, long long nowNs) {
    if (path.empty()) {
        return std::optional<WorldState>();
    }
    auto loaded = loadWorldState(path);
    if (!loaded || !loaded.value()) {
        return loaded;
    }
    const WorldState& state = *loaded.value();
    if (!state.resumableBy(digest, spec.seed, settles ? std::nullopt : std::optional<int>(spec.agents), nowNs,
                           static_cast<long long>(joinTimeoutSeconds * 1e9))) {
        spdlog::info("world: {} is of another run, or of one that is over: a new run starts", path);
        return std::optional<WorldState>();
    }
    return loaded;
}

using app::Stop;
using app::stopWith;

/// One world's life: the scenario, the run control, the joins and the timeline, wired to its ports and run
/// by its clock. Each step that can end the process returns the exit code to end it with.
class Session {
  public:
    Session(const WorldOptions& options, const WorldPortsMaker& makePorts, app::SessionClock& clock)
        : options_(options), makePorts_(makePorts), clock_(clock) {}

    int run() {
        if (const Stop stop = load()) {
            return *stop;
        }
        if (const Stop stop = connect()) {
            return *stop;
        }
        announce();
        const int status = serve();
        stop();
        return status;
    }

  private:
    /// The scenario, and the state of the run to resume, if any.
    Stop load() {
        auto loaded = config::loadScenario(options_.scenarioPath, options_.overrides);
        if (!loaded) {
            return stopWith(app::kExitBadInput, loaded.error());
        }
        auto text = core::readInputFile(options_.scenarioPath, "the scenario file");
        if (!text) {
            return stopWith(app::kExitBadInput, text.error());
        }
        spec_ = std::move(loaded).value();
        scenarioText_ = std::move(text).value();
        bootNs_ = clock_.nowNs();
        assembly_.expected = spec_.agents;
        assembly_.settleSeconds = options_.joinSettleSeconds;
        assembly_.joinTimeoutSeconds =
            options_.joinTimeoutSeconds.value_or(app::defaultJoinTimeoutSeconds(spec_.agents));
        digest_ = digestOf(scenarioText_);
        const auto resumable = stateToResume(options_.statePath, digest_, spec_, settles(),
                                             assembly_.joinTimeoutSeconds, bootNs_);
        if (!resumable) {
            // The world's own file, not the user's: one it cannot read is replaced by the new run's.
            spdlog::warn("world: {}; a new run starts", resumable.error());
        }
        resumed_ = resumable ? resumable.value() : std::nullopt;
        if (resumed_ && options_.network.runId && resumed_->runId != *options_.network.runId) {
            spdlog::warn("world: {} holds run {}, not run {}; a new run starts", options_.statePath,
                         resumed_->runId, *options_.network.runId);
            resumed_.reset();
        }
        incarnation_ = resumed_ ? resumed_->incarnation + 1 : 0;
        joins_ = resumed_ ? JoinBook(resumed_->joins) : JoinBook();
        timeline_.emplace(spec_);
        control_ = initialControl();
        return std::nullopt;
    }

    bool settles() const { return assembly_.settleSeconds.has_value(); }

    msg::RunControl initialControl() const {
        msg::RunControl control;
        control.run_key(0);
        if (resumed_) {
            control.run_id(resumed_->runId);
        } else {
            control.run_id(options_.network.runId.value_or("run-d" + std::to_string(options_.network.domain) +
                                                           "-" + std::to_string(bootNs_ / 1'000'000)));
        }
        control.scenario_text(scenarioText_);
        control.agents(static_cast<std::uint32_t>(spec_.agents));
        control.seed(spec_.seed);
        control.tick_ns(static_cast<long long>(spec_.tickMs * 1e6));
        control.max_ticks(static_cast<std::uint32_t>(spec_.maxTicks));
        control.r_cov(spec_.rCovCells);
        control.link(dds::toMessage(spec_.link));
        control.controller(core::controllerName(spec_.controller));
        control.last_change_tick(spec_.lastScheduledChangeTick());
        control.state(msg::RunState::WAITING);
        return control;
    }

    /// The ports (the participant, its writers and readers), and the pheromone field of a BAPS run. Told its
    /// run, the world speaks through the participant its incarnation has (dds::worldPrefix), which every
    /// process of the run believes and no other.
    Stop connect() {
        dds::NetworkOptions network = options_.network;
        if (const auto identity = dds::runIdentity(network); identity && identity->worldByParticipant) {
            if (incarnation_ >= dds::kWorldIncarnations) {
                return stopWith(app::kExitFailure, "world: run " + identity->runId + " has had " +
                                                       std::to_string(incarnation_) +
                                                       " worlds already; its processes know no more than " +
                                                       std::to_string(dds::kWorldIncarnations));
            }
            network.guidPrefix = dds::worldPrefix(identity->runId, incarnation_);
        }
        const auto pheromone = core::sharedPheromone(spec_.controller);
        auto made = makePorts_(network, pheromone.has_value());
        if (!made) {
            return stopWith(app::kExitFailure, made.error());
        }
        ports_ = std::move(made).value();
        if (pheromone) {
            pheromone_.emplace(timeline_->area(), *pheromone);
        }
        return std::nullopt;
    }

    /// A resumed world waits until every process has dropped the world before it, then replays the area,
    /// the failures and the random stream to the running tick, as they happened.
    void resume() {
        spdlog::info(
            "world: resuming run {} ({} joined{}); speaking in {} s, once every process has dropped "
            "the world before",
            resumed_->runId, joins_.joinedCount(), resumed_->startNs > 0 ? ", running" : "",
            kPredecessorGoneNs / 1'000'000'000);
        clock_.sleepUntil(clock_.nowNs() + kPredecessorGoneNs);
        if (resumed_->startNs <= 0) {
            return;  // it had not started: the joins are what there is to resume
        }
        spec_.agents = resumed_->agents;
        control_.agents(static_cast<std::uint32_t>(spec_.agents));
        control_.start_ns(resumed_->startNs);
        control_.state(msg::RunState::RUNNING);
        timeline_->start();
        timeline_->advanceTo(app::RunClock{control_.start_ns(), control_.tick_ns()}.tickAt(clock_.nowNs()));
        control_.failed_agents(timeline_->failedIds());
        spdlog::info("world: run {} resumed at tick {}: area version {}, {} robots failed so far",
                     control_.run_id(), timeline_->appliedTick(), timeline_->mapVersion(),
                     control_.failed_agents().size());
    }

    /// The area as tiles and, unless the run's size is yet to settle, the run control: both stay for late
    /// joiners (transient local).
    void announce() {
        if (resumed_) {
            resume();
        }
        for (auto& tile : dds::cutTiles(timeline_->area(), timeline_->mapVersion())) {
            ports_->sendTile(tile);
        }
        keepState();
        if (settles() && control_.state() == msg::RunState::WAITING) {
            spdlog::info(
                "world: run {} on domain {}: as many agents as join (start {:.1f} s after the last "
                "join), {} area cells",
                control_.run_id(), options_.network.domain, *assembly_.settleSeconds,
                timeline_->area().insideCount());
        } else {
            ports_->sendControl(control_);
            spdlog::info("world: run {} on domain {}: {} agents expected, {} area cells", control_.run_id(),
                         options_.network.domain, spec_.agents, timeline_->area().insideCount());
        }
    }

    /// What a restarted world needs to resume this run (world_state.hpp), written again as it changes.
    void keepState() {
        if (options_.statePath.empty()) {
            return;
        }
        const WorldState durable{control_.run_id(),   digest_,        spec_.seed,         spec_.agents,
                                 control_.start_ns(), clock_.nowNs(), control_.tick_ns(), spec_.maxTicks,
                                 joins_.granted(),    incarnation_};
        if (auto saved = saveWorldState(durable, options_.statePath); !saved) {
            spdlog::warn("world: {} (a restarted world could not resume this run)", saved.error());
        }
    }

    /// The loop: joins answered, refusals published, the run started when it has assembled, and the
    /// schedule run on its clock until tick max_ticks has run. Returns the exit code.
    int serve() {
        const long long deadlineNs = bootNs_ + static_cast<long long>(options_.maxSeconds * 1e9);
        while (!clock_.stopRequested() && clock_.nowNs() < deadlineNs) {
            // The run's robots are counted from the start, or once a run of as many as join has settled.
            const bool counted = !settles() || control_.state() != msg::RunState::WAITING;
            if (answerJoins(*ports_, counted ? std::optional<int>(spec_.agents) : std::nullopt, joins_,
                            refusals_)) {
                lastJoinNs_ = clock_.nowNs();
                keepState();
            }
            const long long now = clock_.nowNs();
            if (refusalPublisher_.due(refusals_.byFault(), now)) {
                control_.rejected_at_world(refusals_.byFault());
                ports_->sendControl(control_);
            }
            if (control_.state() == msg::RunState::WAITING && assemble(now) == Assembly::GiveUp) {
                return app::kExitFailure;
            }
            if (control_.state() == msg::RunState::RUNNING && !runTick(now)) {
                return app::kExitOk;  // tick max_ticks has run, as the simulator runs it: the run is over
            }
            clock_.sleepUntil(now + kPollNs);
        }
        return app::kExitOk;
    }

    /// While the run waits: starts it once it has assembled, or says why it gives up.
    Assembly assemble(long long now) {
        const int joined = static_cast<int>(joins_.joinedCount());
        const Assembly next = assembly_.decide(
            joined, static_cast<int>(joins_.readyCount(options_.awaitMonitor)), now, bootNs_, lastJoinNs_);
        if (next == Assembly::Start) {
            startRun(now);
        } else if (next == Assembly::GiveUp && joined < spec_.agents) {
            spdlog::error(
                "world: only {} of {} agents joined within the join timeout of {:.0f} s; not joined: {}",
                joined, spec_.agents, assembly_.joinTimeoutSeconds, listIds(joins_.missing(spec_.agents)));
        } else if (next == Assembly::GiveUp) {
            spdlog::error(
                "world: all {} agents joined, but within the join timeout of {:.0f} s these robots did not "
                "hear every robot that starts within their d_max{} (discovery had not completed): {}",
                joined, assembly_.joinTimeoutSeconds,
                options_.awaitMonitor ? ", or the monitor did not hear them" : "",
                joins_.notReady(options_.awaitMonitor));
        } else if (!settles() && joined == spec_.agents && !allJoinedSaid_) {
            allJoinedSaid_ = true;
            spdlog::info(
                "world: all {} agents joined; tick 0 once each robot hears the robots that start within "
                "its d_max{}",
                joined, options_.awaitMonitor ? " and the monitor hears it" : "");
        }
        return next;
    }

    /// Tick 0 a start delay from now (agents beacon meanwhile; discovery settles slower the more
    /// participants there are). A settled run has as many robots as joined.
    void startRun(long long now) {
        if (settles()) {
            spec_.agents = static_cast<int>(joins_.joinedCount());
            control_.agents(static_cast<std::uint32_t>(spec_.agents));
        }
        timeline_->start();
        const double startDelaySeconds = options_.startDelaySeconds.value_or(1.0 + 0.05 * spec_.agents);
        control_.start_ns(now + static_cast<long long>(startDelaySeconds * 1e9));
        control_.state(msg::RunState::RUNNING);
        ports_->sendControl(control_);
        keepState();
        spdlog::info("world: {} of {} agents joined; tick 0 in {:.1f} s", joins_.joinedCount(), spec_.agents,
                     startDelaySeconds);
    }

    /// The schedule through the running tick: changed tiles out, failures in the run control, the
    /// pheromone field served. False once the run is over.
    bool runTick(long long now) {
        const app::RunClock clock{control_.start_ns(), control_.tick_ns()};
        const long long tick = clock.tickAt(now);
        if (tick > static_cast<long long>(spec_.maxTicks)) {
            return false;
        }
        bool failuresChanged = false;
        for (const WorldTimeline::Step& step : timeline_->advanceTo(tick)) {
            if (!step.changedCells.empty()) {
                for (auto& tile :
                     dds::cutTiles(timeline_->area(), timeline_->mapVersion(), &step.changedCells)) {
                    ports_->sendTile(tile);
                }
                spdlog::info("world: tick {}: area version {}, {} cells changed, {} area cells", step.tick,
                             timeline_->mapVersion(), step.changedCells.size(),
                             timeline_->area().insideCount());
            }
            failuresChanged = failuresChanged || step.failuresApplied;
        }
        if (failuresChanged) {
            control_.failed_agents(timeline_->failedIds());
            ports_->sendControl(control_);
            spdlog::info("world: tick {}: {} robots failed so far", tick, control_.failed_agents().size());
        }
        if (pheromone_) {
            pheromone_->serve(*ports_, clock, now, timeline_->area(), joins_, refusals_);
        }
        return true;
    }

    /// STOPPED, with the last refusals, to everyone; nothing left to resume; a second for reliable samples
    /// to reach everyone before the participant goes.
    void stop() {
        control_.state(msg::RunState::STOPPED);
        control_.rejected_at_world(refusals_.byFault());
        ports_->sendControl(control_);
        if (!options_.statePath.empty()) {
            std::error_code ec;
            std::filesystem::remove(options_.statePath, ec);
        }
        clock_.lingerUntil(clock_.nowNs() + kLingerNs);
        if (pheromone_ && pheromone_->lateDeposits() > 0) {
            spdlog::info(
                "world: {} pheromone deposits came after the world had stepped their tick (laid a step late)",
                pheromone_->lateDeposits());
        }
        spdlog::info("world: run {} stopped", control_.run_id());
    }

    const WorldOptions& options_;
    const WorldPortsMaker& makePorts_;
    app::SessionClock& clock_;
    config::ScenarioSpec spec_;
    std::string scenarioText_;
    std::uint64_t digest_ = 0;
    long long bootNs_ = 0;
    AssemblyRule assembly_;
    std::optional<WorldState> resumed_;
    JoinBook joins_;
    std::optional<WorldTimeline> timeline_;  ///< over spec_, once loaded
    msg::RunControl control_;
    long long lastJoinNs_ = 0;
    bool allJoinedSaid_ = false;
    int incarnation_ = 0;  ///< 0: the run's first world; k: its k-th restart (world.state counts them)  ///<
                           ///< "all joined" logged, while the robots were still to hear each other
    dds::Refusals refusals_;  ///< join requests for ids the run does not have, or held by another participant
    RefusalPublisher refusalPublisher_;

    std::unique_ptr<WorldPorts> ports_;
    std::optional<PheromoneService> pheromone_;
};

}  // namespace

int runWorldSession(const WorldOptions& options, const WorldPortsMaker& makePorts, app::SessionClock& clock) {
    return Session(options, makePorts, clock).run();
}

}  // namespace swarm::world
