#include "swarm/monitor/monitor_session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/progress.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/convergence.hpp"
#include "swarm/core/metrics.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/beacon_deadline.hpp"
#include "swarm/dds/rediscovery.hpp"
#include "swarm/dds/sample_file.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds_process/run_scenario.hpp"
#include "swarm/monitor/checkpoint.hpp"
#include "swarm/monitor/node_links.hpp"
#include "swarm/monitor/robot_tracks.hpp"
#include "swarm/monitor/run_summary.hpp"
#include "swarm/record/run_journal.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/render/render.hpp"
#include "swarm/web/dashboard.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::monitor {

namespace {

constexpr long long kPollNs = 20'000'000;
/// Whether the run `control` describes is over at `nowNs`: the world stopped it, or its clock has passed
/// max_ticks (the world stops then).
/// How long after the run's last tick a monitor waits for the world's STOPPED before it ends by its clock.
constexpr long long kStopGraceNs = 5'000'000'000;

bool runIsOver(const msg::RunControl& control, long long nowNs) {
    if (control.state() == msg::RunState::STOPPED) {
        return true;
    }
    return control.state() == msg::RunState::RUNNING &&
           app::RunClock{control.start_ns(), control.tick_ns()}.tickAt(nowNs) >
               static_cast<long long>(control.max_ticks());
}

/// The run control and telemetry a dead monitor had taken (checkpoint.hpp); nothing for a new record.
struct SavedSamples {
    std::optional<msg::RunControl> control;
    std::map<std::uint32_t, msg::Telemetry> telemetry;
};

core::Result<SavedSamples> loadSavedSamples(const std::string& dir) {
    SavedSamples saved;
    auto controls = dds::loadSamples<msg::RunControlPubSubType>(savedControlPath(dir));
    if (!controls) {
        return core::Error{controls.error()};
    }
    if (!controls.value().empty()) {
        saved.control = controls.value().back();
    }
    auto telemetry = dds::loadSamples<msg::TelemetryPubSubType>(savedTelemetryPath(dir));
    if (!telemetry) {
        return core::Error{telemetry.error()};
    }
    for (const msg::Telemetry& t : telemetry.value()) {
        saved.telemetry[t.agent_id()] = t;
    }
    return saved;
}

core::Status saveTelemetry(const std::map<std::uint32_t, msg::Telemetry>& telemetry, const std::string& dir) {
    std::vector<msg::Telemetry> all;
    for (const auto& [id, t] : telemetry) {
        all.push_back(t);
    }
    return dds::saveSamples<msg::TelemetryPubSubType>(all, savedTelemetryPath(dir));
}

using app::Stop;
using app::stopWith;

/// One monitor's life: the parts (RobotTracks, ConvergenceJudge, summarizeRun, the journal) wired to its
/// ports. Each step that can end the run returns the exit code to end it with.
class Session {
  public:
    Session(const MonitorOptions& options, const MonitorPortsMaker& makePorts, app::SessionClock& clock)
        : options_(options), makePorts_(makePorts), clock_(clock) {}

    int run() {
        if (const Stop stop = start()) {
            return *stop;
        }
        while (!clock_.stopRequested() && clock_.nowNs() < deadlineNs_ && !ended_) {
            const long long now = clock_.nowNs();
            if (const Stop stop = poll(now)) {
                return *stop;
            }
            clock_.sleepUntil(now + kPollNs);
        }
        return finish();
    }

  private:
    /// A resumed record's checkpoint and samples, and the ports.
    Stop start() {
        const long long startNs = clock_.nowNs();
        deadlineNs_ = startNs + static_cast<long long>(options_.maxSeconds * 1e9);
        figures_.bootNs = startNs;
        if (options_.resume) {
            // A monitor that continues a dead one's record continues its figures too (checkpoint.hpp).
            auto loaded = loadCheckpoint(checkpointPath(options_.outDir));
            if (!loaded) {
                return stopWith(app::kExitBadInput, loaded.error());
            }
            resumed_ = loaded.value();
            figures_ = resumed_.value_or(figures_);
            ++figures_.restarts;
            auto samples = loadSavedSamples(options_.outDir);
            if (!samples) {
                return stopWith(app::kExitBadInput, samples.error());
            }
            // It starts from what its predecessor had taken: the world may be gone.
            control_ = samples.value().control;
            controlSaved_ = control_;
            telemetry_ = std::move(samples).value().telemetry;
            for (const auto& [id, t] : telemetry_) {
                nodeLinks_.place(id, t.node());
            }
            nodeLinks_.resume(figures_.betweenNodes);
        }
        judge_ = core::ConvergenceJudge(core::ChangeSeen::NextTick, figures_.convergenceTick);
        return connect();
    }

    Stop connect() {
        auto made = makePorts_(options_.network);
        if (!made) {
            return stopWith(app::kExitFailure, made.error());
        }
        adopt(std::move(made).value());
        return std::nullopt;
    }

    /// Hears through `ports` from now on; the ports before them, if any, go.
    void adopt(std::unique_ptr<MonitorPorts> ports) {
        if (state_) {
            state_->readFrom(ports->presence());
        } else {
            state_.emplace(ports->presence(), refusals_, "monitor", dds::runIdentity(options_.network));
        }
        ports_ = std::move(ports);
    }

    /// With discovery servers: a new participant when robots lost to silence are not heard again
    /// (RediscoveryRule); until it hears them, no verdict on the swarm (RobotTracks::listenAgain).
    void renewParticipantIfDue(long long now, long long tick) {
        if (options_.network.discoveryServers.empty()) {
            return;
        }
        const std::size_t unheard = rediscovery_.waiting();
        if (!rediscovery_.due(now)) {
            return;
        }
        spdlog::warn(
            "monitor: {} robots lost {:.0f} s ago or more are not heard again; making the participant again, "
            "which the discovery servers tell everything they know",
            unheard, app::nsToSeconds(dds::kRediscoveryWaitNs));
        // Made beside the old one, which keeps its participant id and ports until the new one exists: so
        // with an id of Fast DDS's choosing, and the GUID prefix that goes with it (the same id would make
        // the same prefix, which the servers and peers take for the participant that just left). One that
        // cannot be made (a server whose node died does not resolve until the orchestrator starts it
        // elsewhere) leaves the old one in place, and the monitor goes on as it was.
        dds::NetworkOptions network = options_.network;
        network.participantId.reset();
        auto made = makePorts_(network);
        if (!made) {
            spdlog::warn("monitor: the new participant could not be made ({}); keeping the one it has",
                         made.error());
            event(tick, "participant not made again robots_unheard=" + std::to_string(unheard));
            return;
        }
        adopt(std::move(made).value());
        event(tick, "participant made again robots_unheard=" + std::to_string(unheard));
        tracks_.listenAgain(now);
    }

    /// One pass of the loop at `now`: the world's state, beacons, telemetry, liveness, and a sample once a
    /// run tick.
    Stop poll(long long now) {
        if (const Stop stop = takeState(now)) {
            return stop;
        }
        const app::RunClock clock{control_ ? control_->start_ns() : 0, control_ ? control_->tick_ns() : 1};
        const bool running = control_ && control_->state() == msg::RunState::RUNNING;
        // Agents move and beacon in the first 40 % of each tick (agent::tickPhaseNs); half a tick later every
        // beacon of tick t has arrived, so that is when the state after tick t is sampled (as swarm sim
        // samples after a tick).
        const long long sampleTick = running ? clock.tickAt(now - clock.tickNs / 2) : -1;
        const long long tick = std::max(0LL, sampleTick);
        if (area_.version() != mapVersionSeen_) {
            mapVersionSeen_ = area_.version();
            event(tick, "map version=" + std::to_string(mapVersionSeen_) +
                            " area_cells=" + std::to_string(area_.grid().insideCount()));
        }
        if (!beaconCheck_ && spec_ && area_.complete()) {
            const core::AreaGrid& grid = area_.grid();
            beaconCheck_ =
                dds::BeaconCheck::forRun(grid.width(), grid.height(), spec_->robot.speedCellsPerTick,
                                         static_cast<std::uint32_t>(spec_->agents));
        }
        if (beaconCheck_) {
            takeBeacons(now, tick, std::max(0LL, running ? clock.tickAt(now) : 0));
        }
        takeTelemetry(now, running);
        checkLiveness(now, tick);
        renewParticipantIfDue(now, tick);
        if (running && area_.complete() && sampleTick > sampledTick_) {
            if (const Stop stop = sample(tick)) {
                return stop;
            }
        }
        if (control_ && control_->state() == msg::RunState::STOPPED) {
            // Also before tick 0: a world that gave up on a swarm that did not assemble ends the run.
            event(tick, "world stopped the run");
            ended_ = true;
        } else if (running && runIsOver(*control_, now - kStopGraceNs)) {
            // Its last tick is long past and no STOPPED came: a restarted monitor that cannot hear the world
            // waited for it until swarm run killed it.
            ticksMissingAtEnd_ = static_cast<int>(
                std::max(0LL, static_cast<long long>(control_->max_ticks()) - std::max(0LL, sampledTick_)));
            event(tick, "run over by the clock, the world's stop not heard ticks_missing_at_end=" +
                            std::to_string(ticksMissingAtEnd_));
            worldsEndUnheard_ = true;
            ended_ = true;
        }
        return std::nullopt;
    }

    /// Run control, area tiles and assignments from the run's world; the control kept for a successor.
    Stop takeState(long long now) {
        const int worldRestartsBefore = state_->worldRestarts();
        state_->take(ports_->takeState(), control_, area_, roster_);
        if (state_->worldRestarts() != worldRestartsBefore) {
            event(std::max(0LL, sampledTick_), "world restarted");
        }
        if (control_ && control_ != controlSaved_) {
            if (auto kept = dds::saveSamples<msg::RunControlPubSubType>({*control_},
                                                                        savedControlPath(options_.outDir));
                !kept) {
                return stopWith(app::kExitFailure, kept.error());
            }
            controlSaved_ = control_;
        }
        return !spec_ && control_ ? onRunKnown(now) : std::nullopt;
    }

    /// The first run control: the scenario, the record opened (or resumed), the dashboard started.
    Stop onRunKnown(long long now) {
        auto parsed = app::scenarioOfRun(*control_);
        if (!parsed) {
            return stopWith(app::kExitFailure, parsed.error());
        }
        spec_ = std::move(parsed).value();
        if (resumed_ && resumed_->runId != control_->run_id()) {
            return stopWith(app::kExitBadInput, options_.outDir + " holds the record of run " +
                                                    resumed_->runId + "; the world on this domain runs " +
                                                    control_->run_id());
        }
        figures_.runId = control_->run_id();
        auto opened = options_.resume ? record::RunJournal::resume(options_.outDir, run_)
                                      : record::RunJournal::create(options_.outDir);
        if (!opened) {
            return stopWith(options_.resume ? app::kExitBadInput : app::kExitFailure, opened.error());
        }
        journal_.emplace(std::move(opened).value());
        if (!run_.series.empty() && !run_.frames.empty()) {
            sampledTick_ = run_.series.back().tick;
            resumedAtTick_ = sampledTick_;
            distanceBeforeRestart_ = run_.series.back().totalDistance;
            tracks_.resumeFrom(run_.frames.back(), now);
            mapVersionSeen_ = static_cast<std::uint32_t>(run_.areas.empty() ? 0 : run_.areas.back().version);
        }
        if (options_.resume) {
            noteResume(now);
        } else {
            event(0, "run id=" + control_->run_id() + " agents=" + std::to_string(control_->agents()));
        }
        return options_.webPort ? startDashboard() : std::nullopt;
    }

    /// A restarted monitor says so; if its predecessor died after the run's end, what is left to do is the
    /// summary, with the ticks after its last sample (to max_ticks, or to now if earlier) missing.
    void noteResume(long long now) {
        const app::RunClock clock{control_->start_ns(), control_->tick_ns()};
        const bool ticking = control_->state() == msg::RunState::RUNNING && now >= control_->start_ns();
        event(ticking ? clock.tickAt(now) : 0,
              "monitor restarted restarts=" + std::to_string(figures_.restarts) +
                  " record_until_tick=" + std::to_string(sampledTick_));
        if (runIsOver(*control_, now)) {
            const long long endTick = std::min<long long>(control_->max_ticks(), clock.tickAt(now));
            ticksMissingAtEnd_ = static_cast<int>(std::max(0LL, endTick - std::max(0LL, sampledTick_)));
            event(sampledTick_, "run over before this monitor started ticks_missing_at_end=" +
                                    std::to_string(ticksMissingAtEnd_));
            ended_ = true;
        }
    }

    Stop startDashboard() {
        dashboardState_ = std::make_unique<web::DashboardState>(spec_->name, spec_->rCovCells);
        if (!run_.areas.empty()) {  // a restarted monitor's record has the map already
            dashboardState_->setMap(run_.areas.back().grid, run_.areas.back().version);
        }
        auto server = web::DashboardServer::start(*dashboardState_, options_.webAddress, *options_.webPort,
                                                  web::defaultWebDir());
        if (!server) {
            return stopWith(app::kExitFailure, server.error());
        }
        dashboard_ = std::move(server).value();
        app::tellf("monitor: dashboard at %s\n", dashboard_->url().c_str());
        return std::nullopt;
    }

    /// Every new beacon, checked (a refusal counted and logged once per sender and fault), into the tracks.
    void takeBeacons(long long now, long long tick, long long runTick) {
        for (const auto& [b, sender, receivedNs] : ports_->takeBeacons()) {
            if (const auto fault = beaconCheck_->check({b.agent_id(), b.x(), b.y(), b.vx(), b.vy(), b.tick()},
                                                       sender, roster_, runTick)) {
                if (refusals_.count(*fault, sender)) {
                    spdlog::warn("monitor: refused a beacon for robot {} from participant {}: {} (counted)",
                                 b.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
                }
                continue;
            }
            const HeardBeacon heard{b.agent_id(),  {b.x(), b.y()}, {b.vx(), b.vy()},
                                    b.converged(), b.seq(),        b.stamp_ns()};
            const RobotTracks::News news = tracks_.hear(heard, now);
            if (news == RobotTracks::News::Duplicate || news == RobotTracks::News::FromFailed) {
                continue;
            }
            ++figures_.beaconsAtMonitor;
            agesMs_.push_back(app::nsToMs(receivedNs - b.stamp_ns()));
            if (news == RobotTracks::News::Joined) {
                event(tick, "join agent=" + std::to_string(b.agent_id()) + (tick > 0 ? " late=1" : ""),
                      tick > 0);
            } else if (news == RobotTracks::News::Rejoined) {
                rediscovery_.heard(b.agent_id());
                event(tick, "rejoin agent=" + std::to_string(b.agent_id()));
            }
        }
    }

    /// The agents' telemetry, checked, kept; and the delivery ground truth: whom the monitor sees within
    /// range of the agent, against how many fresh neighbours it says it heard.
    void takeTelemetry(long long now, bool running) {
        for (const auto& [t, sender, receivedNs] : ports_->takeTelemetry()) {
            if (!spec_) {
                continue;  // whose ids are the run's is not known yet; telemetry is sent again each second
            }
            const auto fault =
                std::isfinite(t.distance()) && std::isfinite(t.beacon_age_sum_ms()) &&
                        std::all_of(
                            t.by_node().begin(), t.by_node().end(),
                            [](const msg::NodeDelivery& d) { return std::isfinite(d.beacon_age_sum_ms()); })
                    ? roster_.admit(t.agent_id(), sender, static_cast<std::uint32_t>(spec_->agents))
                    : dds::SampleFault::NotFinite;
            if (fault) {
                if (refusals_.count(*fault, sender)) {
                    spdlog::warn("monitor: refused telemetry for robot {} from participant {}: {} (counted)",
                                 t.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
                }
                continue;
            }
            telemetry_[t.agent_id()] = t;
            nodeLinks_.place(t.agent_id(), t.node());
            if (t.tick() >= kSteadyStateFromTick) {
                telemetryAtSteadyState_.try_emplace(t.agent_id(), t);
            }
            telemetryUnsaved_ = true;
            // Counted from 5 s after every agent was heard: the delivery of a settled swarm, not of
            // discovery still under way (discovery has its own figure, all_joined_seconds).
            const bool settled = figures_.allJoinedSeconds &&
                                 app::nsToSeconds(now - figures_.bootNs) > *figures_.allJoinedSeconds + 5.0;
            if (running && settled) {
                // Heard within the last two ticks: what an agent counts as fresh
                // (core::Perception::visitFreshInRange).
                const std::vector<std::uint32_t> inRange =
                    tracks_.inRangeOf(t.agent_id(), spec_->robot.perceptionCells, spec_->partitions,
                                      static_cast<int>(t.tick()), now - 2 * control_->tick_ns());
                figures_.inRangeExpected += inRange.size();
                figures_.inRangeHeard += std::min<std::uint64_t>(t.in_range_fresh(), inRange.size());
                nodeLinks_.count(t.agent_id(), inRange, t.by_node());
            }
        }
    }

    /// Every robot of the run heard, or failed by the scenario before it was: none left to wait for.
    bool everyRobotAccountedFor() const { return static_cast<int>(tracks_.accountedFor()) >= spec_->agents; }

    /// Robots the scenario failed are gone at once; others after a silence of lostAfterMs once the run
    /// ticks, of as many assembly beacons before (dds::silenceDeadlineNs), or, not heard since this monitor's
    /// restart, after the rediscovery allowance. And the moment every robot has been heard.
    void checkLiveness(long long now, long long tick) {
        if (control_) {
            for (const std::uint32_t id : tracks_.fail(control_->failed_agents())) {
                event(tick, "lost agent=" + std::to_string(id) + " reason=failed_by_scenario");
            }
        }
        const long long rediscoveryNs = spec_ ? rediscoveryAllowanceNs(spec_->agents) : 0;
        for (const Silenced& lost : tracks_.silent(now, silenceDeadlineNs(now), rediscoveryNs)) {
            event(tick, "lost agent=" + std::to_string(lost.id) +
                            (lost.sinceRestart ? " reason=unheard_since_restart" : " reason=silent"));
            if (!lost.sinceRestart) {
                rediscovery_.lost(lost.id, now);
            }
        }
        if (spec_ && !figures_.allJoinedSeconds && everyRobotAccountedFor()) {
            figures_.allJoinedSeconds = app::nsToSeconds(now - figures_.bootNs);
            event(tick, "all_joined agents=" + std::to_string(tracks_.accountedFor()));
        }
    }

    long long silenceDeadlineNs(long long now) const {
        const auto lostAfterNs = static_cast<long long>(options_.lostAfterMs * 1e6);
        const bool started = control_ && control_->state() == msg::RunState::RUNNING;
        return dds::silenceDeadlineNs(lostAfterNs, control_ ? control_->tick_ns() : 0,
                                      started ? now - control_->start_ns() : -1);
    }

    /// Delivery between the nodes is judged once a second: every robot has sent one telemetry by then.
    static constexpr long long kNodeWindowTicks = 10;

    /// A pair of nodes whose delivery fell below a half over the last window is a cut between them; one
    /// that is back at 90 % heard again (NodeLinks).
    void reportBetweenNodes(long long tick) {
        for (const NodeLinks::Change& c : nodeLinks_.judge()) {
            char delivery[16];
            std::snprintf(delivery, sizeof delivery, "%.3f", c.delivery);
            event(tick, std::string(c.cut ? "nodes_cut" : "nodes_heard") + " from=" + c.pair.first +
                            " to=" + c.pair.second + " delivery=" + delivery);
        }
    }

    /// The sample of run tick `tick`: partition events, between-node events, metrics on the latest state of
    /// every alive robot, the convergence judged, and the record and checkpoint written.
    Stop sample(long long tick) {
        for (const core::Partition& p : spec_->partitions) {
            if (sampledTick_ < p.startTick && tick >= p.startTick) {
                event(p.startTick, "partition cut agents=" + std::to_string(p.group.size()) +
                                       " until_tick=" + std::to_string(p.endTick));
            }
            if (sampledTick_ < p.endTick && tick >= p.endTick) {
                event(p.endTick, "partition healed agents=" + std::to_string(p.group.size()));
            }
        }
        if (tick / kNodeWindowTicks != sampledTick_ / kNodeWindowTicks) {
            reportBetweenNodes(tick);
        }
        sampledTick_ = tick;
        SwarmSnapshot swarm = tracks_.snapshot(static_cast<int>(tick), distanceBeforeRestart_);
        const record::TickSample sample{
            static_cast<int>(tick),
            core::measurePlacement(area_.grid(), swarm.positions, spec_->rCovCells),
            swarm.totalDistance,
            swarm.converged,
            static_cast<int>(swarm.positions.size()),
            static_cast<int>(area_.version())};
        run_.series.push_back(sample);
        if (run_.areas.empty() || run_.areas.back().version != static_cast<int>(area_.version())) {
            run_.areas.push_back({static_cast<int>(tick), static_cast<int>(area_.version()), area_.grid()});
            if (auto r = journal_->appendArea(run_.areas.back()); !r) {
                return stopWith(app::kExitFailure, r.error());
            }
            if (dashboardState_) {
                dashboardState_->setMap(area_.grid(), static_cast<int>(area_.version()));
            }
        }
        if (dashboardState_) {
            dashboardState_->setFrame(swarm.frame, sample, measuredLoss(telemetry_));
        }
        // After a restart, the robots not heard again yet stand where the record last had them: no verdict
        // on such a swarm, neither converged nor a broken converged stretch. Nor while the run's world is
        // gone: its schedule (area changes, failures) may go on unheard. A world restarted but never heard
        // once let a run end converged, exit 0, without the area changes and failures that world applied
        // (Fast DDS 2.9.1's shared memory after a SIGKILL; docs/dds.md).
        const bool worldGone = state_->worldGone();
        if (worldGone && !worldGoneSaid_) {
            event(tick, "world_gone");
        }
        worldGoneSaid_ = worldGone;
        if (!tracks_.rehearing() && !worldGone &&
            judge_.judge(static_cast<int>(tick), static_cast<int>(swarm.positions.size()), swarm.converged,
                         everyRobotAccountedFor(), control_->last_change_tick())) {
            event(tick, "converged alive=" + std::to_string(swarm.positions.size()));
        }
        ended_ = !worldGone && ((judge_.tick() && spec_->stopAtConvergence) || tick >= spec_->maxTicks);
        run_.frames.push_back(std::move(swarm.frame));
        if (const Stop stop = record(sample)) {
            return stop;
        }
        char detail[160];
        std::snprintf(detail, sizeof detail,
                      "tick %lld  agents %d alive / %d  converged %d  coverage %.2f %%  map v%u", tick,
                      sample.alive, spec_->agents, sample.converged, 100.0 * sample.placement.coverageRate,
                      area_.version());
        progress_.update(static_cast<double>(tick), spec_->maxTicks, detail);
        return std::nullopt;
    }

    /// The frame, then its metrics row (RunJournal::appendFrame), then the checkpoint that matches, and
    /// the telemetry taken since the last.
    Stop record(const record::TickSample& sample) {
        auto recorded = journal_->appendFrame(run_.frames.back());
        if (recorded) {
            recorded = journal_->appendSample(sample);
        }
        if (recorded) {
            recorded = journal_->flush();
        }
        if (!recorded) {
            return stopWith(app::kExitFailure, recorded.error());
        }
        figures_.worldRestarts = (resumed_ ? resumed_->worldRestarts : 0) + state_->worldRestarts();
        figures_.convergenceTick = judge_.tick();
        figures_.betweenNodes = nodeLinks_.total();
        for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
            figures_.refusedAtMonitor[k] = (resumed_ ? resumed_->refusedAtMonitor[k] : 0) +
                                           refusals_.of(static_cast<dds::SampleFault>(k));
        }
        if (auto kept = saveCheckpoint(figures_, checkpointPath(options_.outDir)); !kept) {
            return stopWith(app::kExitFailure, kept.error());
        }
        if (telemetryUnsaved_) {
            if (auto kept = saveTelemetry(telemetry_, options_.outDir); !kept) {
                return stopWith(app::kExitFailure, kept.error());
            }
            telemetryUnsaved_ = false;
        }
        return std::nullopt;
    }

    /// The robots that this monitor's last samples hold where they stood before its restart: those it has not
    /// heard again, if it sampled ticks since (a monitor started after the run's end samples none: its
    /// summary is its predecessor's last sample, said to be, ticks_missing).
    std::vector<std::uint32_t> staleAtTheEnd() const {
        return sampledTick_ > resumedAtTick_ ? tracks_.unheardSinceResume() : std::vector<std::uint32_t>{};
    }

    /// summary.json, final_positions.csv and the pictures; the checkpoint files go (the summary holds it
    /// all now).
    int finish() {
        if (!spec_ || run_.series.empty()) {
            spdlog::warn("monitor: stopped before the run started; no summary written");
            return app::kExitNothingRecorded;
        }
        run_.summary =
            summarizeRun({*spec_, *control_, run_.series, judge_.tick(), telemetry_, telemetryAtSteadyState_,
                          figures_, options_, agesMs_, ticksMissingAtEnd_, staleAtTheEnd(),
                          roster_.speakers(), &nodeLinks_, tracks_.longestSilence()});
        run_.finalPositions = tracks_.alivePositions();
        const record::RunSummary& s = run_.summary;
        event(s.ticks, std::string("end ") + (s.convergenceTick ? "converged" : "not_converged"));
        auto written = journal_->flush();
        if (written) {
            written = record::writeRunEnd(run_, options_.outDir);
        }
        if (!written) {
            return *stopWith(app::kExitFailure, written.error());
        }
        std::error_code ec;
        for (const std::string& kept : {checkpointPath(options_.outDir), savedControlPath(options_.outDir),
                                        savedTelemetryPath(options_.outDir)}) {
            std::filesystem::remove(kept, ec);
        }
        if (auto drawn = render::writeRunPictures(run_, options_.outDir); !drawn) {
            return *stopWith(app::kExitFailure, drawn.error());
        }
        progress_.finish();
        if (options_.progress) {
            app::tellf("monitor: %s; wrote %s\n", endOfRunLine(s).c_str(), options_.outDir.c_str());
        }
        if (const std::optional<std::string> lag = hostLagWarning(s)) {
            spdlog::warn("monitor: {}", *lag);
        }
        if (worldsEndUnheard_) {
            return *stopWith(app::kExitFailure, "the world's stop was not heard " +
                                                    std::to_string(kStopGraceNs / 1'000'000'000) +
                                                    " s after the run's last tick; the record ends at tick " +
                                                    std::to_string(std::max(0LL, sampledTick_)));
        }
        if (!s.continuity->unheardSinceRestart.empty()) {
            // Figures that hold robots at where they stood before the restart are not the run's: say so
            // in the exit status too, not only in the summary.
            return *stopWith(app::kExitFailure,
                             "the run ended before this monitor heard every robot again: " + endOfRunLine(s));
        }
        return app::kExitOk;
    }

    /// Every event goes to events.log; on the terminal (above the progress line), all but the initial
    /// joins, which would only be noise.
    void event(long long tick, const std::string& what, bool show = true) {
        const long long now = clock_.nowNs();
        std::ostringstream line;
        line << "wall_ns=" << now << " t_s=" << app::nsToSeconds(now - figures_.bootNs) << " tick=" << tick
             << " " << what;
        if (journal_) {
            (void)journal_->appendEvent(line.str());  // a failed write shows at the next sample's flush
        }
        if (options_.progress && show) {
            progress_.print("  " + line.str());
        }
    }

    const MonitorOptions& options_;
    const MonitorPortsMaker& makePorts_;
    app::SessionClock& clock_;
    long long deadlineNs_ = 0;
    Checkpoint figures_;                   ///< the run's figures so far, as the checkpoint keeps them
    std::optional<Checkpoint> resumed_;    ///< the dead monitor's, when this one continues its record
    std::unique_ptr<MonitorPorts> ports_;  ///< beacons are taken from them once the map is known
    dds::Refusals refusals_;               ///< every sample refused here, for summary.json
    dds::Roster roster_;                   ///< who the world let in, and as which robot
    std::optional<dds::StateIntake> state_;
    std::optional<dds::BeaconCheck> beaconCheck_;  ///< made once the map is known

    std::optional<msg::RunControl> control_;
    std::optional<msg::RunControl> controlSaved_;
    std::optional<config::ScenarioSpec> spec_;
    dds::AreaAssembler area_;
    std::uint32_t mapVersionSeen_ = 0;
    RobotTracks tracks_;
    dds::RediscoveryRule rediscovery_;
    NodeLinks nodeLinks_;  ///< delivery between the nodes the robots run on
    core::ConvergenceJudge judge_{core::ChangeSeen::NextTick};
    std::map<std::uint32_t, msg::Telemetry> telemetry_;
    std::map<std::uint32_t, msg::Telemetry> telemetryAtSteadyState_;  ///< this monitor's; not checkpointed
    bool telemetryUnsaved_ = false;  ///< taken since monitor.telemetry was last written (agents send 1 Hz)
    std::vector<double> agesMs_;

    record::RunRecord run_;
    std::optional<record::RunJournal> journal_;  ///< the run directory, written as the run goes
    // The progress line is drawn on a terminal only; events are printed above it (or alone, in a log).
    app::ProgressLine progress_{"swarm run", options_.progress};
    // The dashboard (with --web) serves from its own thread what this loop puts in its state.
    std::unique_ptr<web::DashboardState> dashboardState_;
    std::unique_ptr<web::DashboardServer> dashboard_;
    double distanceBeforeRestart_ = 0.0;  ///< the record's total distance when this monitor took over
    long long sampledTick_ = -1;
    long long resumedAtTick_ = -1;  ///< the record's last sampled tick when this monitor took it over
    bool ended_ = false;
    bool worldsEndUnheard_ = false;  ///< ended by its clock, the world's STOPPED never heard
    bool worldGoneSaid_ = false;     ///< "world_gone" logged, and the world not back since
    int ticksMissingAtEnd_ = 0;      ///< a monitor started after the run's end has none of its last ticks
};

}  // namespace

int runMonitorSession(const MonitorOptions& options, const MonitorPortsMaker& makePorts,
                      app::SessionClock& clock) {
    return Session(options, makePorts, clock).run();
}

}  // namespace swarm::monitor
