#include "swarm/monitor/monitor_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/progress.hpp"
#include "swarm/app/run_scenario.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/metrics.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/link_settings.hpp"
#include "swarm/dds/sample_file.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/monitor/checkpoint.hpp"
#include "swarm/record/run_journal.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/render/render.hpp"
#include "swarm/web/dashboard.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::monitor {

namespace fdds = eprosima::fastdds::dds;
using core::Vec2;

namespace {

constexpr long long kPollNs = 20'000'000;
constexpr long long kDeadlineSilenceNs = 900'000'000;  // the beacon deadline (1 s) less a poll or two

struct Track {
    Vec2 pos = Vec2::Zero();  // the newest beacon's, or the record's last frame's after a restart
    bool converged = false;
    bool alive = true;
    std::uint64_t seq = 0;
    long long stampNs = 0;  // the newest beacon's send stamp
    long long lastHeardNs = 0;
    double distance = 0.0;  // integrated from beacons
    fdds::InstanceHandle_t instance;
};

/// Collects deadline misses from the middleware thread; the main loop drains them.
class DeadlineListener : public fdds::DataReaderListener {
  public:
    void on_requested_deadline_missed(fdds::DataReader*,
                                      const fdds::RequestedDeadlineMissedStatus& status) override {
        std::lock_guard<std::mutex> lock(mutex_);
        missed_.push_back(status.last_instance_handle);
    }
    std::vector<fdds::InstanceHandle_t> drain() {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<fdds::InstanceHandle_t> out;
        out.swap(missed_);
        return out;
    }

  private:
    std::mutex mutex_;
    std::vector<fdds::InstanceHandle_t> missed_;
};

double percentile(std::vector<double> values, double q) {
    if (values.empty()) {
        return 0.0;
    }
    const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    return values[k];
}

}  // namespace

namespace {

/// The beacon loss the agents have measured so far (sequence gaps over heard + lost).
double measuredLoss(const std::map<std::uint32_t, msg::Telemetry>& telemetry) {
    std::uint64_t received = 0;
    std::uint64_t lost = 0;
    for (const auto& [id, t] : telemetry) {
        received += t.beacons_received();
        lost += t.beacons_lost();
    }
    return received + lost > 0 ? static_cast<double>(lost) / static_cast<double>(received + lost) : 0.0;
}

/// The robots of a record's last frame, as a restarted monitor starts from them: where they were, heard
/// `nowNs` (so that one still silent is reported lost after the usual silence). A robot's first beacon
/// after the gap adds the straight chord from there to its distance.
std::map<std::uint32_t, Track> tracksFromFrame(const record::Frame& frame, long long nowNs) {
    std::map<std::uint32_t, Track> tracks;
    for (const record::RobotState& r : frame.robots) {
        Track& t = tracks[r.id];
        t.pos = r.pos;
        t.alive = r.alive;
        t.converged = r.converged;
        t.lastHeardNs = nowNs;
    }
    return tracks;
}

/// Whether the run `control` describes is over at `nowNs`: the world stopped it, or its clock has passed
/// max_ticks (the world stops then).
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

}  // namespace

int MonitorApp::run() {
    const long long startNs = dds::wallClockNs();
    const long long deadlineNs = startNs + static_cast<long long>(options_.maxSeconds * 1e9);
    // A monitor that continues a dead one's record continues its figures too (checkpoint.hpp).
    Checkpoint checkpoint;
    checkpoint.bootNs = startNs;
    std::optional<Checkpoint> resumed;
    SavedSamples saved;
    if (options_.resume) {
        auto loaded = loadCheckpoint(checkpointPath(options_.outDir));
        if (!loaded) {
            spdlog::error("{}", loaded.error());
            return app::kExitBadInput;
        }
        resumed = loaded.value();
        checkpoint = resumed.value_or(checkpoint);
        ++checkpoint.restarts;
        auto samples = loadSavedSamples(options_.outDir);
        if (!samples) {
            spdlog::error("{}", samples.error());
            return app::kExitBadInput;
        }
        saved = std::move(samples).value();
    }
    const long long bootNs = checkpoint.bootNs;
    // Declared before the Node: readers use it until the Node has deleted them.
    DeadlineListener deadlines;
    auto created = dds::Node::create(options_.network, "monitor");
    if (!created) {
        spdlog::error("{}", created.error());
        return app::kExitFailure;
    }
    dds::Node& node = *created.value();
    auto* stateSubscriber = node.subscriber();
    auto* beaconSubscriber = node.subscriber();
    fdds::DataReader* controlReader =
        node.reader(stateSubscriber, node.topic<msg::RunControlPubSubType>(dds::kRunControlTopic),
                    dds::kStateReaderProfile);
    fdds::DataReader* tileReader = node.reader(
        stateSubscriber, node.topic<msg::AreaTilePubSubType>(dds::kAreaTileTopic), dds::kStateReaderProfile);
    fdds::DataReader* telemetryReader =
        node.reader(stateSubscriber, node.topic<msg::TelemetryPubSubType>(dds::kTelemetryTopic),
                    dds::kEventReaderProfile);
    fdds::DataReader* assignmentReader =
        node.reader(stateSubscriber, node.topic<msg::AssignmentPubSubType>(dds::kAssignmentTopic),
                    dds::kStateReaderProfile);
    if (!controlReader || !tileReader || !telemetryReader || !assignmentReader) {
        spdlog::error("{}", node.lastError());
        return app::kExitFailure;
    }

    record::RunRecord run;
    std::optional<record::RunJournal> journal;  // the run directory, written as the run goes
    // The progress line is drawn on a terminal only; events are printed above it (or alone, in a log).
    app::ProgressLine progress("swarm run", options_.progress);
    // Every event goes to events.log; on the terminal, the initial joins would only be noise.
    const auto event = [&](long long tick, const std::string& what, bool show = true) {
        const long long now = dds::wallClockNs();
        std::ostringstream line;
        line << "wall_ns=" << now << " t_s=" << app::nsToSeconds(now - bootNs) << " tick=" << tick << " "
             << what;
        if (journal) {
            (void)journal->appendEvent(line.str());  // a failed write shows at the next sample's flush
        }
        if (options_.progress && show) {
            progress.print("  " + line.str());
        }
    };

    // A restarted monitor starts from what its predecessor had taken: the world may be gone.
    std::optional<msg::RunControl> control = saved.control;
    std::optional<msg::RunControl> controlSaved = saved.control;
    dds::AreaAssembler area;
    std::map<std::uint32_t, Track> tracks;
    std::map<std::uint32_t, msg::Telemetry> telemetry = saved.telemetry;
    bool telemetryUnsaved = false;  // taken since monitor.telemetry was last written (agents send 1 Hz)
    // The dashboard (with --web) serves from its own thread what this loop puts in its state.
    std::unique_ptr<web::DashboardState> dashboardState;
    std::unique_ptr<web::DashboardServer> dashboard;
    std::vector<double> agesMs;
    std::uint64_t beaconsAtMonitor = 0;
    std::uint64_t inRangeExpected = 0;
    std::uint64_t inRangeHeard = 0;
    std::optional<config::ScenarioSpec> spec;
    std::vector<fdds::DataReader*> beaconReaders;
    std::optional<dds::BeaconCheck> beaconCheck;  // made with the beacon readers, once the map is known
    dds::Roster roster;                           // who the world let in, and as which robot
    dds::Refusals refusals;                       // every sample refused here, for summary.json
    dds::StateIntake state(controlReader, tileReader, assignmentReader, node.presence(), refusals, "monitor");
    std::optional<double> allJoinedSeconds = checkpoint.allJoinedSeconds;
    run.summary.convergenceTick = checkpoint.convergenceTick;
    beaconsAtMonitor = checkpoint.beaconsAtMonitor;
    inRangeExpected = checkpoint.inRangeExpected;
    inRangeHeard = checkpoint.inRangeHeard;
    double distanceBeforeRestart = 0.0;  // the record's total distance when this monitor took over
    long long sampledTick = -1;
    std::uint32_t mapVersionSeen = 0;
    bool ended = false;
    int ticksMissingAtEnd = 0;  // a monitor started after the run's end has none of its last ticks

    while (!app::stopRequested() && dds::wallClockNs() < deadlineNs && !ended) {
        const long long now = dds::wallClockNs();
        const int worldRestartsBefore = state.worldRestarts();
        state.take(control, area, roster);
        if (state.worldRestarts() != worldRestartsBefore) {
            event(std::max(0LL, sampledTick), "world restarted");
        }
        if (control && control != controlSaved) {
            if (auto kept = dds::saveSamples<msg::RunControlPubSubType>({*control},
                                                                        savedControlPath(options_.outDir));
                !kept) {
                spdlog::error("{}", kept.error());
                return app::kExitFailure;
            }
            controlSaved = control;
        }
        if (!spec && control) {
            auto parsed = app::scenarioOfRun(*control);
            if (!parsed) {
                spdlog::error("{}", parsed.error());
                return app::kExitFailure;
            }
            spec = std::move(parsed).value();
            if (resumed && resumed->runId != control->run_id()) {
                spdlog::error("{} holds the record of run {}; the world on this domain runs {}",
                              options_.outDir, resumed->runId, control->run_id());
                return app::kExitBadInput;
            }
            checkpoint.runId = control->run_id();
            auto opened = options_.resume ? record::RunJournal::resume(options_.outDir, run)
                                          : record::RunJournal::create(options_.outDir);
            if (!opened) {
                spdlog::error("{}", opened.error());
                return options_.resume ? 2 : 1;
            }
            journal.emplace(std::move(opened).value());
            if (!run.series.empty() && !run.frames.empty()) {
                sampledTick = run.series.back().tick;
                distanceBeforeRestart = run.series.back().totalDistance;
                tracks = tracksFromFrame(run.frames.back(), now);
                mapVersionSeen = static_cast<std::uint32_t>(run.areas.empty() ? 0 : run.areas.back().version);
            }
            if (options_.resume) {
                const bool ticking = control->state() == msg::RunState::RUNNING && now >= control->start_ns();
                event(ticking ? app::RunClock{control->start_ns(), control->tick_ns()}.tickAt(now) : 0,
                      "monitor restarted restarts=" + std::to_string(checkpoint.restarts) +
                          " record_until_tick=" + std::to_string(sampledTick));
                if (runIsOver(*control, now)) {
                    // Its predecessor died after the run's end: what is left to do is the summary, with
                    // the ticks after its last sample (to max_ticks, or to now if that is earlier) missing.
                    const long long endTick = std::min<long long>(
                        control->max_ticks(),
                        app::RunClock{control->start_ns(), control->tick_ns()}.tickAt(now));
                    ticksMissingAtEnd = static_cast<int>(std::max(0LL, endTick - std::max(0LL, sampledTick)));
                    event(sampledTick, "run over before this monitor started ticks_missing_at_end=" +
                                           std::to_string(ticksMissingAtEnd));
                    ended = true;
                }
            } else {
                event(0, "run id=" + control->run_id() + " agents=" + std::to_string(control->agents()));
            }
            if (options_.webPort) {
                dashboardState = std::make_unique<web::DashboardState>(spec->name, spec->rCovCells);
                if (!run.areas.empty()) {  // a restarted monitor's record has the map already
                    dashboardState->setMap(run.areas.back().grid, run.areas.back().version);
                }
                auto server = web::DashboardServer::start(*dashboardState, options_.webAddress,
                                                          *options_.webPort, web::defaultWebDir());
                if (!server) {
                    spdlog::error("{}", server.error());
                    return app::kExitFailure;
                }
                dashboard = std::move(server).value();
                std::printf("monitor: dashboard at %s\n", dashboard->url().c_str());
                std::fflush(stdout);
            }
        }
        const app::RunClock clock{control ? control->start_ns() : 0, control ? control->tick_ns() : 1};
        const bool running = control && control->state() == msg::RunState::RUNNING;
        // Agents move and beacon at the start of each tick; half a tick later every beacon of tick t has
        // arrived, so that is when the state after tick t is sampled (as swarm sim samples after a tick).
        const long long sampleTick = running ? clock.tickAt(now - clock.tickNs / 2) : -1;
        const long long tick = std::max(0LL, sampleTick);
        if (area.version() != mapVersionSeen) {
            mapVersionSeen = area.version();
            event(tick, "map version=" + std::to_string(mapVersionSeen) +
                            " area_cells=" + std::to_string(area.grid().insideCount()));
        }

        // One beacon reader per map cell (and the ring of cells around the map), made once the map size
        // is known.
        if (beaconReaders.empty() && spec && area.complete()) {
            beaconCheck = dds::BeaconCheck::forRun(area.grid().width(), area.grid().height(),
                                                   spec->robot.speedCellsPerTick,
                                                   static_cast<std::uint32_t>(spec->agents));
            const auto [maxX, maxY] =
                dds::beaconCell(area.grid().width(), area.grid().height(), spec->robot.perceptionCells);
            for (int cy = -1; cy <= maxY; ++cy) {
                for (int cx = -1; cx <= maxX; ++cx) {
                    fdds::DataReader* r = node.reader(
                        beaconSubscriber, node.topic<msg::BeaconPubSubType>(dds::beaconTopic(cx, cy)),
                        dds::kBeaconReaderProfile, &deadlines);
                    if (r == nullptr) {
                        spdlog::error("{}", node.lastError());
                        return app::kExitFailure;
                    }
                    beaconReaders.push_back(r);
                }
            }
        }
        for (fdds::DataReader* beaconReader : beaconReaders) {
            dds::readNew<msg::Beacon>(beaconReader, [&](const msg::Beacon& b, const fdds::SampleInfo& info) {
                const dds::SenderKey sender = dds::senderOf(info);
                if (const auto fault =
                        beaconCheck->check({b.agent_id(), b.x(), b.y(), b.vx(), b.vy(), b.tick()}, sender,
                                           roster, std::max(0LL, running ? clock.tickAt(now) : 0))) {
                    if (refusals.count(*fault, sender)) {
                        spdlog::warn(
                            "monitor: refused a beacon for robot {} from participant {}: {} (counted)",
                            b.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
                    }
                    return;
                }
                auto [it, fresh] = tracks.try_emplace(b.agent_id());
                Track& t = it->second;
                if (!fresh && b.stamp_ns() <= t.stampNs) {
                    return;  // a beacon we have, from the other cell of the robot's handover (docs/dds.md)
                }
                t.stampNs = b.stamp_ns();
                ++beaconsAtMonitor;
                agesMs.push_back(app::nsToMs(info.reception_timestamp.to_ns() - b.stamp_ns()));
                const Vec2 pos(b.x(), b.y());
                if (fresh) {
                    event(tick, "join agent=" + std::to_string(b.agent_id()) + (tick > 0 ? " late=1" : ""),
                          tick > 0);
                } else {
                    // A beacon carries its own last move; over a gap, the straight chord is our best guess.
                    t.distance += b.seq() == t.seq + 1 ? Vec2(b.vx(), b.vy()).norm() : (pos - t.pos).norm();
                    if (!t.alive) {
                        event(tick, "rejoin agent=" + std::to_string(b.agent_id()));
                    }
                }
                t.pos = pos;
                t.converged = b.converged();
                t.seq = b.seq();
                t.lastHeardNs = now;
                t.alive = true;
                t.instance = info.instance_handle;
            });
        }
        dds::takeAll<msg::Telemetry>(telemetryReader, [&](const msg::Telemetry& t,
                                                          const fdds::SampleInfo& info) {
            if (!spec) {
                return;  // whose ids are the run's is not known yet; telemetry is sent again each second
            }
            const dds::SenderKey sender = dds::senderOf(info);
            const auto fault =
                std::isfinite(t.distance()) && std::isfinite(t.beacon_age_sum_ms())
                    ? roster.admit(t.agent_id(), sender, static_cast<std::uint32_t>(spec->agents))
                    : dds::SampleFault::NotFinite;
            if (fault) {
                if (refusals.count(*fault, sender)) {
                    spdlog::warn("monitor: refused telemetry for robot {} from participant {}: {} (counted)",
                                 t.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
                }
                return;
            }
            telemetry[t.agent_id()] = t;
            telemetryUnsaved = true;
            // Ground truth for delivery: who the monitor sees within d_max of this agent right now.
            const auto self = tracks.find(t.agent_id());
            // Counted from 5 s after every agent was heard: the delivery of a settled swarm, not of
            // discovery still under way (discovery has its own figure, all_joined_seconds).
            const bool settled = allJoinedSeconds && app::nsToSeconds(now - bootNs) > *allJoinedSeconds + 5.0;
            if (spec && self != tracks.end() && running && settled) {
                std::uint64_t expected = 0;
                for (const auto& [id, other] : tracks) {
                    expected += id != t.agent_id() && other.alive &&
                                (other.pos - self->second.pos).norm() <= spec->robot.perceptionCells;
                }
                inRangeExpected += expected;
                inRangeHeard += std::min<std::uint64_t>(t.in_range_fresh(), expected);
            }
        });
        // Robots the scenario fails are gone at once, without waiting for their deadline.
        if (control) {
            for (const std::uint32_t id : control->failed_agents()) {
                if (auto it = tracks.find(id); it != tracks.end() && it->second.alive) {
                    it->second.alive = false;
                    event(tick, "lost agent=" + std::to_string(id) + " reason=failed_by_scenario");
                }
            }
        }
        // A robot that moved to another cell also misses the deadline on its old cell's reader, so a
        // miss only counts when the robot is silent on every reader.
        for (const auto& handle : deadlines.drain()) {
            for (auto& [id, t] : tracks) {
                if (t.alive && t.instance == handle && now - t.lastHeardNs > kDeadlineSilenceNs) {
                    t.alive = false;
                    event(tick, "lost agent=" + std::to_string(id) + " reason=deadline");
                }
            }
        }
        for (auto& [id, t] : tracks) {
            if (t.alive && now - t.lastHeardNs > static_cast<long long>(options_.lostAfterMs * 1e6)) {
                t.alive = false;
                event(tick, "lost agent=" + std::to_string(id) + " reason=silent");
            }
        }
        if (spec && !allJoinedSeconds && static_cast<int>(tracks.size()) >= spec->agents) {
            allJoinedSeconds = app::nsToSeconds(now - bootNs);
            event(tick, "all_joined agents=" + std::to_string(tracks.size()));
        }

        // One sample per run tick, on the latest state of every alive agent.
        if (running && area.complete() && sampleTick > sampledTick) {
            for (const core::Partition& p : spec->partitions) {
                if (sampledTick < p.startTick && tick >= p.startTick) {
                    event(p.startTick, "partition cut agents=" + std::to_string(p.group.size()) +
                                           " until_tick=" + std::to_string(p.endTick));
                }
                if (sampledTick < p.endTick && tick >= p.endTick) {
                    event(p.endTick, "partition healed agents=" + std::to_string(p.group.size()));
                }
            }
            sampledTick = tick;
            std::vector<Vec2> positions;
            int converged = 0;
            double distance = distanceBeforeRestart;
            for (const auto& [id, t] : tracks) {
                distance += t.distance;
                if (t.alive) {
                    positions.push_back(t.pos);
                    converged += t.converged ? 1 : 0;
                }
            }
            record::TickSample sample{static_cast<int>(tick),
                                      core::measurePlacement(area.grid(), positions, spec->rCovCells),
                                      distance,
                                      converged,
                                      static_cast<int>(positions.size()),
                                      static_cast<int>(area.version())};
            run.series.push_back(sample);
            record::Frame frame{static_cast<int>(tick), {}};
            for (const auto& [id, t] : tracks) {
                frame.robots.push_back({id, t.pos, t.alive, t.converged});
            }
            if (run.areas.empty() || run.areas.back().version != static_cast<int>(area.version())) {
                run.areas.push_back({static_cast<int>(tick), static_cast<int>(area.version()), area.grid()});
                if (auto r = journal->appendArea(run.areas.back()); !r) {
                    spdlog::error("{}", r.error());
                    return app::kExitFailure;
                }
                if (dashboardState) {
                    dashboardState->setMap(area.grid(), static_cast<int>(area.version()));
                }
            }
            if (dashboardState) {
                dashboardState->setFrame(frame, sample, measuredLoss(telemetry));
            }
            run.frames.push_back(std::move(frame));
            const bool allHere = static_cast<int>(tracks.size()) >= spec->agents;
            const bool swarmConverged = allHere && !positions.empty() &&
                                        converged == static_cast<int>(positions.size()) &&
                                        // Agents apply a change the tick after the world made it,
                                        // so converged flags only count from then.
                                        tick > control->last_change_tick();
            if (!swarmConverged) {
                run.summary.convergenceTick.reset();
            } else if (!run.summary.convergenceTick) {
                run.summary.convergenceTick = static_cast<int>(tick);
                event(tick, "converged alive=" + std::to_string(positions.size()));
            }
            ended = (run.summary.convergenceTick && spec->stopAtConvergence) || tick >= spec->maxTicks;
            // The frame, then its metrics row (RunJournal::appendFrame), then the checkpoint that matches.
            auto recorded = journal->appendFrame(run.frames.back());
            if (recorded) {
                recorded = journal->appendSample(sample);
            }
            if (recorded) {
                recorded = journal->flush();
            }
            if (!recorded) {
                spdlog::error("{}", recorded.error());
                return app::kExitFailure;
            }
            checkpoint.allJoinedSeconds = allJoinedSeconds;
            checkpoint.worldRestarts = (resumed ? resumed->worldRestarts : 0) + state.worldRestarts();
            checkpoint.convergenceTick = run.summary.convergenceTick;
            checkpoint.beaconsAtMonitor = beaconsAtMonitor;
            checkpoint.inRangeExpected = inRangeExpected;
            checkpoint.inRangeHeard = inRangeHeard;
            for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
                checkpoint.refusedAtMonitor[k] = (resumed ? resumed->refusedAtMonitor[k] : 0) +
                                                 refusals.of(static_cast<dds::SampleFault>(k));
            }
            if (auto kept = saveCheckpoint(checkpoint, checkpointPath(options_.outDir)); !kept) {
                spdlog::error("{}", kept.error());
                return app::kExitFailure;
            }
            if (telemetryUnsaved) {
                if (auto kept = saveTelemetry(telemetry, options_.outDir); !kept) {
                    spdlog::error("{}", kept.error());
                    return app::kExitFailure;
                }
                telemetryUnsaved = false;
            }
            char detail[160];
            std::snprintf(detail, sizeof detail,
                          "tick %lld  agents %zu alive / %d  converged %d  coverage %.2f %%  map v%u", tick,
                          positions.size(), spec->agents, converged, 100.0 * sample.placement.coverageRate,
                          area.version());
            progress.update(static_cast<double>(tick), spec->maxTicks, detail);
        }
        if (control && control->state() == msg::RunState::STOPPED) {
            // Also before tick 0: a world that gave up on a swarm that did not assemble ends the run.
            event(tick, "world stopped the run");
            ended = true;
        }
        app::sleepUntil(now + kPollNs);
    }
    if (!spec || run.series.empty()) {
        spdlog::warn("monitor: stopped before the run started; no summary written");
        return app::kExitNothingRecorded;
    }

    record::RunSummary& s = run.summary;
    s.scenario = spec->name;
    s.mode = "distributed";
    s.controller = core::controllerName(spec->controller);
    s.controllerParameters = spec->controllerParameters;
    s.seed = spec->seed;
    s.agents = spec->agents;
    s.rCovCells = spec->rCovCells;
    s.tickMs = app::nsToMs(control->tick_ns());
    s.ticks = run.series.back().tick;
    s.totalDistance = run.series.back().totalDistance;
    s.final = run.series.back().placement;
    s.alive = run.series.back().alive;
    record::NetworkSummary net;
    net.transport = dds::transportName(options_.network.transport);
    net.discovery = options_.network.discoveryServer ? "server" : "simple";
    net.ddsChosenBy = options_.ddsChosenBy;
    net.security = options_.network.securityDir ? "dds-security" : "none";
    double ageSumMs = 0.0;
    std::uint64_t ages = 0;
    for (const auto& [id, t] : telemetry) {
        ageSumMs += t.beacon_age_sum_ms();
        ages += t.beacon_ages();
        net.beaconsReceivedByAgents += t.beacons_received();
        net.beaconsLostByAgents += t.beacons_lost();
        net.loopOverruns += t.loop_overruns();
        for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
            net.rejectedByAgents[dds::faultName(static_cast<dds::SampleFault>(k))] += t.samples_rejected()[k];
        }
    }
    for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
        const auto fault = static_cast<dds::SampleFault>(k);
        net.rejectedAtMonitor[dds::faultName(fault)] = checkpoint.refusedAtMonitor[k];
        net.rejectedByAgents.try_emplace(dds::faultName(fault), 0);
        net.rejectedAtWorld[dds::faultName(fault)] = control->rejected_at_world()[k];
    }
    const double heardOrLost = static_cast<double>(net.beaconsReceivedByAgents + net.beaconsLostByAgents);
    net.agentLossRate = heardOrLost > 0 ? static_cast<double>(net.beaconsLostByAgents) / heardOrLost : 0.0;
    net.beaconsAtMonitor = beaconsAtMonitor;
    net.agentBeaconAgeMeanMs = ages > 0 ? ageSumMs / static_cast<double>(ages) : 0.0;
    s.link = dds::fromMessage(control->link());
    s.kernel = options_.kernel;
    s.partitions = record::partitionEffects(run.series, spec->partitions);
    // Over the beacons this monitor received: a restarted one has not seen its predecessors' ages.
    net.beaconAgeP50Ms = percentile(agesMs, 0.50);
    net.beaconAgeP99Ms = percentile(agesMs, 0.99);
    net.allJoinedSeconds = allJoinedSeconds;
    if (inRangeExpected > 0) {
        net.inRangeDelivery = static_cast<double>(inRangeHeard) / static_cast<double>(inRangeExpected);
    }
    s.network = net;
    s.continuity = record::RecordContinuity{checkpoint.restarts, checkpoint.worldRestarts,
                                            record::ticksMissing(run.series) + ticksMissingAtEnd};
    for (const auto& [id, t] : tracks) {
        if (t.alive) {
            run.finalPositions.push_back({id, t.pos});
        }
    }
    event(s.ticks, std::string("end ") + (s.convergenceTick ? "converged" : "not_converged"));
    auto written = journal->flush();
    if (written) {
        written = record::writeRunEnd(run, options_.outDir);
    }
    if (!written) {
        spdlog::error("{}", written.error());
        return app::kExitFailure;
    }
    std::error_code ec;
    for (const std::string& kept : {checkpointPath(options_.outDir), savedControlPath(options_.outDir),
                                    savedTelemetryPath(options_.outDir)}) {
        std::filesystem::remove(kept, ec);  // the summary holds it all now
    }
    if (auto drawn = render::writeRunPictures(run, options_.outDir); !drawn) {
        spdlog::error("{}", drawn.error());
        return app::kExitFailure;
    }
    progress.finish();
    if (options_.progress) {
        std::printf("monitor: %s at tick %d; coverage %.2f %%, %d of %d agents alive; wrote %s\n",
                    s.convergenceTick ? "converged" : "ended", s.ticks, 100.0 * s.final.coverageRate, s.alive,
                    s.agents, options_.outDir.c_str());
    }
    return app::kExitOk;
}

}  // namespace swarm::monitor
