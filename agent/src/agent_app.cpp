#include "swarm/agent/agent_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <unordered_map>

#include "swarm/agent/body.hpp"
#include "swarm/app/process.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/dvf.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/link_settings.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

namespace fdds = eprosima::fastdds::dds;
using core::Vec2;

namespace {

// How long a wait for the world's state may last before the stop flag is looked at again.
constexpr long long kStateWaitNs = 100'000'000;
constexpr long long kLossWindowTicks = 10;
constexpr long long kAssemblyBeaconPeriodNs = 500'000'000;
constexpr long long kReleaseSlackNs = 20'000'000;
constexpr long long kHandoverNs = 1'000'000'000;

/// The latest beacon of each neighbour, as this robot heard it.
struct Heard {
    Vec2 pos;
    std::uint64_t seq = 0;
    long long tick = 0;  // our tick when it arrived
};

struct Counters {
    std::uint64_t received = 0;
    double ageSumMs = 0.0;   // latency the received beacons had when used
    std::uint64_t lost = 0;  // sequence gaps
    std::uint32_t overruns = 0;
};

/// How many readers `writer` is matched with now (0 when the middleware cannot say).
int matchedReaders(fdds::DataWriter* writer) {
    fdds::PublicationMatchedStatus status;
    return writer->get_publication_matched_status(status) ==
                   eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK
               ? status.current_count
               : 0;
}

std::string processToken() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    return std::string(host) + ":" + std::to_string(getpid()) + ":" + std::to_string(dds::wallClockNs());
}

/// This robot's starting point: the world's placement for ids within the scenario's count (the same
/// positions the simulator uses), a random inside point from the robot's own stream beyond it.
Vec2 startPosition(const config::ScenarioSpec& spec, std::uint32_t id) {
    if (id < static_cast<std::uint32_t>(spec.agents)) {
        core::Rng worldRng(spec.seed, sim::kWorldStream);
        return sim::initialPositions(spec, worldRng)[id];
    }
    core::Rng rng(spec.seed, id);
    const auto cells = spec.map.insideCells();
    const core::Cell c = cells[rng.below(cells.size())];
    return {c.col + rng.uniform01(), c.row + rng.uniform01()};
}

/// The agent's beacon endpoints: a writer on the topic of the cell it stands in, readers on the topics
/// of that cell and the eight around it. Moving to another cell replaces only what changed.
///
/// The writer of the cell just left stays, carrying the same beacons, until the new writer has been
/// matched by a reader other than our own (the monitor reads every cell) and kHandoverNs have passed:
/// the monitor and the neighbours learn of the new writer through discovery, which took more than a
/// second under load, and meanwhile they took a robot that had only moved for a silent one (docs/dds.md).
class BeaconLinks {
  public:
    BeaconLinks(dds::Node& node, double cellSize)
        : node_(node), cellSize_(cellSize), publisher_(node.publisher()), subscriber_(node.subscriber()) {}

    /// Follows the robot to `pos`; false (node.lastError() says why) if an endpoint could not be made.
    bool moveTo(const Vec2& pos, long long nowNs) {
        const auto cell = dds::beaconCell(pos.x(), pos.y(), cellSize_);
        if (writer_ != nullptr && cell == cell_) {
            return true;
        }
        if (leaving_ != nullptr && cell == leavingCell_) {
            // Back into the cell just left (a robot on a cell border): its writer is matched already.
            std::swap(writer_, leaving_);
            std::swap(cell_, leavingCell_);
        } else {
            if (leaving_ != nullptr) {
                node_.remove(publisher_, leaving_);
            }
            leaving_ = writer_;
            leavingCell_ = cell_;
            cell_ = cell;
            writer_ = node_.writer(publisher_, topic(dds::beaconTopic(cell.first, cell.second)),
                                   dds::kBeaconWriterProfile);
        }
        leftAtNs_ = nowNs;
        const std::vector<std::string> wanted = dds::neighbourhoodBeaconTopics(cell_.first, cell_.second);
        for (auto it = readers_.begin(); it != readers_.end();) {
            if (std::find(wanted.begin(), wanted.end(), it->first) == wanted.end()) {
                node_.remove(subscriber_, it->second);
                it = readers_.erase(it);
            } else {
                ++it;
            }
        }
        for (const std::string& name : wanted) {
            if (readers_.count(name) == 0) {
                fdds::DataReader* reader =
                    node_.reader(subscriber_, topic(name), dds::kNeighbourBeaconReaderProfile);
                if (reader == nullptr) {
                    return false;
                }
                readers_[name] = reader;
            }
        }
        return writer_ != nullptr;
    }

    void write(msg::Beacon& beacon, long long nowNs) {
        writer_->write(&beacon);
        if (leaving_ == nullptr) {
            return;
        }
        leaving_->write(&beacon);
        if (nowNs - leftAtNs_ >= kHandoverNs && matchedBeyondOurselves(writer_)) {
            node_.remove(publisher_, leaving_);
            leaving_ = nullptr;
        }
    }

    template <typename Visit>
    void takeAll(Visit&& visit) {
        for (auto& [name, reader] : readers_) {
            dds::takeAll<msg::Beacon>(reader, visit);
        }
    }

  private:
    fdds::Topic* topic(const std::string& name) { return node_.topic<msg::BeaconPubSubType>(name); }

    /// Our own reader of our own cell always matches our writer; anything more is someone else.
    static bool matchedBeyondOurselves(fdds::DataWriter* writer) { return matchedReaders(writer) >= 2; }

    dds::Node& node_;
    double cellSize_;
    fdds::Publisher* publisher_;
    fdds::Subscriber* subscriber_;
    std::pair<int, int> cell_{0, 0};
    fdds::DataWriter* writer_ = nullptr;
    std::pair<int, int> leavingCell_{0, 0};
    fdds::DataWriter* leaving_ = nullptr;  // the writer of the cell just left, until the handover is done
    long long leftAtNs_ = 0;
    std::map<std::string, fdds::DataReader*> readers_;
};

}  // namespace

int AgentApp::run() {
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
        return 1;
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
        return 1;
    }

    // Announce ourselves (and ask for an id when we have none); the world answers with an assignment.
    msg::JoinRequest join;
    join.token(processToken());
    join.requested_id(options_.id ? static_cast<std::int32_t>(*options_.id) : -1);
    joinWriter->write(&join);

    std::optional<msg::RunControl> control;
    std::optional<std::uint32_t> id = options_.id;
    dds::Roster roster;  // who the world let in, and as which robot
    dds::AreaAssembler area;
    dds::Refusals refusals;  // every sample refused, reported in telemetry
    dds::StateIntake state(controlReader, tileReader, assignmentReader, node.departures(), refusals, "agent");
    const auto pollState = [&] {
        for (const msg::Assignment& a : state.take(control, area, roster)) {
            if (a.token() == join.token()) {
                id = a.agent_id();
            }
        }
    };
    dds::DataWait stateArrives({controlReader, tileReader, assignmentReader});
    while (timeLeft() && !(control && area.complete() && id)) {
        pollState();
        if (control && control->state() == msg::RunState::STOPPED) {
            return 0;
        }
        if (dds::wallClockNs() > giveUpNs) {
            return kNotJoined;
        }
        stateArrives.waitFor(kStateWaitNs);
    }
    if (!timeLeft()) {
        return 0;
    }

    auto parsed = config::parseScenario(control->scenario_text(), "run_control:" + control->run_id(), {},
                                        config::MapSource::External);
    if (!parsed) {
        spdlog::error("the world's scenario does not parse: {}", parsed.error());
        return 1;
    }
    config::ScenarioSpec spec = std::move(parsed).value();
    spec.map = area.grid();
    spec.seed = control->seed();
    spec.agents = static_cast<int>(control->agents());
    spec.link = dds::fromMessage(control->link());  // the world's, with the command line's overrides
    const std::uint32_t self = *id;
    spdlog::info("agent {}: joined run {} ({} agents, tick {} ms)", self, control->run_id(), spec.agents,
                 app::nsToMs(control->tick_ns()));

    // A robot of this run whose process died is taken back where its last beacon put it.
    std::optional<BodyState> body;
    if (!options_.bodyPath.empty()) {
        // The file is this process's own, not the user's: one it cannot read (an older format, a leftover of
        // another run) is replaced, not obeyed.
        auto loaded = BodyFile::load(options_.bodyPath);
        if (!loaded) {
            spdlog::warn("agent {}: {}; the robot starts afresh", self, loaded.error());
        } else if (loaded.value() && loaded.value()->runId == control->run_id()) {
            body = loaded.value();
            spdlog::info(
                "agent {}: takes its robot back at ({:.2f}, {:.2f}), where its beacon of tick {} put it",
                self, body->x, body->y, body->tick);
        }
    }
    std::optional<BodyFile> bodyFile;
    if (!options_.bodyPath.empty()) {
        auto opened = BodyFile::open(options_.bodyPath);
        if (!opened) {
            spdlog::error("{}", opened.error());
            return 1;
        }
        bodyFile.emplace(std::move(opened).value());
    }

    const core::ForceLaw law(spec.dvf);
    core::BoundaryField boundary(spec.map);
    core::DvfRobot robot(self, body ? Vec2(body->x, body->y) : startPosition(spec, self), spec.dvf);
    const double distanceBefore = body ? body->distance : 0.0;  // moved by this robot's earlier process
    core::Rng rng(spec.seed, self);
    core::ActuatorDelay actuator(spec.noise.actuatorDelayTicks);
    const double sigma = spec.noise.rangeNoiseFactor * spec.dvf.perceptionCells;
    area.takeChanges();

    BeaconLinks beacons(node, spec.dvf.perceptionCells);
    if (!beacons.moveTo(robot.position(), dds::wallClockNs())) {
        spdlog::error("{}", node.lastError());
        return 1;
    }

    std::uint64_t seq = body ? body->seq : 0;
    Vec2 lastMove = body ? Vec2(body->vx, body->vy) : Vec2::Zero();
    const auto publishBeacon = [&](long long tick) {
        msg::Beacon beacon;
        beacon.agent_id(self);
        beacon.seq(++seq);
        beacon.stamp_ns(dds::wallClockNs());
        beacon.tick(static_cast<std::uint32_t>(tick));
        beacon.x(robot.position().x());
        beacon.y(robot.position().y());
        beacon.vx(lastMove.x());
        beacon.vy(lastMove.y());
        beacon.d_alpha(robot.dAlpha());
        beacon.converged(robot.converged());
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
        return 0;
    }

    const app::RunClock clock{control->start_ns(), control->tick_ns()};
    std::map<std::uint32_t, Heard> heard;
    std::unordered_map<std::uint32_t, core::Link> links;  // one per sender, with its burst state
    struct NewestBeacon {
        dds::SenderKey sender;
        std::uint64_t seq;
    };
    std::unordered_map<std::uint32_t, NewestBeacon> newestTaken;  // per robot id
    const dds::BeaconCheck beaconCheck =
        dds::BeaconCheck::forRun(spec.map.width(), spec.map.height(), spec.dvf.speedCellsPerTick,
                                 static_cast<std::uint32_t>(spec.agents));
    struct InFlight {
        msg::Beacon beacon;
        long long releaseNs;
    };
    std::vector<InFlight> inFlight;
    Counters counters;
    std::vector<core::Perceived> perceived;
    long long tick = std::max<long long>(1, clock.tickAt(dds::wallClockNs()) + 1);
    long long lastTelemetryTick = 0;
    const long long firstTick = tick;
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
            return dds::distanceToRect(robot.position(), rect) <= spec.dvf.perceptionCells;
        });
        if (!changes.empty()) {
            spec.map = area.grid();
            boundary = core::BoundaryField(spec.map);
        }

        // Hear: the latest beacon of every neighbour. The scenario's link model (drawn from our own
        // stream, as in swarm sim) may lose a beacon, which leaves the older one in place, or hold it
        // back for its latency.
        const long long nowNs = dds::wallClockNs();
        const auto hear = [&](const msg::Beacon& b) {
            ++counters.received;
            counters.ageSumMs += app::nsToMs(nowNs - b.stamp_ns());
            auto [it, fresh] = heard.try_emplace(b.agent_id());
            if (!fresh && b.seq() <= it->second.seq) {
                return;  // older than what we hold
            }
            // A gap right after hearing the sender is loss; a long silence is the sender having been
            // out of our partitions (or out of the run), not loss.
            if (!fresh && b.seq() > it->second.seq + 1 && tick - it->second.tick <= kLossWindowTicks) {
                counters.lost += b.seq() - it->second.seq - 1;
            }
            it->second = {Vec2(b.x(), b.y()), b.seq(), tick};
        };
        beacons.takeAll([&](const msg::Beacon& b, const fdds::SampleInfo& info) {
            if (b.agent_id() == self) {
                return;  // our own participant's writer
            }
            const dds::SenderKey sender = dds::senderOf(info);
            if (const auto fault =
                    beaconCheck.check({b.agent_id(), b.x(), b.y(), b.vx(), b.vy()}, sender, roster)) {
                if (refusals.count(*fault, sender)) {
                    spdlog::warn("agent {}: refused a beacon for robot {} from participant {}: {} (counted)",
                                 self, b.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
                }
                return;
            }
            if (auto [newest, first] = newestTaken.try_emplace(b.agent_id(), NewestBeacon{sender, b.seq()});
                !first) {
                // A restarted robot is a new participant whose sequence starts again.
                if (newest->second.sender == sender && b.seq() <= newest->second.seq) {
                    return;  // the same beacon again, from the other cell of a neighbour's handover
                }
                newest->second = {sender, b.seq()};
            }
            if (core::anyCuts(spec.partitions, static_cast<int>(tick), b.agent_id(), self)) {
                return;  // a scenario partition stands between us
            }
            if (spec.link.any()) {
                const double distance = (Vec2(b.x(), b.y()) - robot.position()).norm();
                const auto sent = links[b.agent_id()].transmit(distance, spec.link, rng);
                if (!sent.delivered) {
                    return;
                }
                if (sent.delayMs > 0) {
                    // A beacon of tick k carries the state swarm sim shows at the start of tick k + 1, so
                    // that is when its latency starts, as in the simulator.
                    inFlight.push_back({b, clock.tickStartNs(static_cast<long long>(b.tick()) + 1) +
                                               static_cast<long long>(sent.delayMs * 1e6)});
                    return;
                }
            }
            hear(b);
        });
        std::size_t kept = 0;
        // Due at this tick's start means usable now; the slack absorbs the few ms our wake-up is late.
        for (const InFlight& f : inFlight) {
            if (f.releaseNs <= nowNs + kReleaseSlackNs) {
                hear(f.beacon);
            } else {
                inFlight[kept++] = f;
            }
        }
        inFlight.resize(kept);
        perceived.clear();
        for (auto it = heard.begin(); it != heard.end();) {
            if (tick - it->second.tick > std::max(1, spec.noise.staleTicks)) {
                it = heard.erase(it);  // silent for too long: gone (failed, or out of range)
                continue;
            }
            const Vec2 seen =
                sigma > 0 ? core::perturbRange(robot.position(), it->second.pos, sigma, rng) : it->second.pos;
            if ((seen - robot.position()).norm() <= spec.dvf.perceptionCells) {
                perceived.push_back({it->first, seen});
            }
            ++it;
        }

        // Decide and move (Eq. 11), through the actuator's delay.
        const Vec2 heading =
            robot.decide(perceived, spec.map, boundary, law,
                         areaChangedNearby || core::anyHeals(spec.partitions, static_cast<int>(tick)), rng);
        lastMove = spec.dvf.speedCellsPerTick * actuator.execute(heading);
        robot.move(lastMove);

        publishBeacon(tick);
        if (bodyFile) {
            const BodyState now{control->run_id(),
                                tick,
                                robot.position().x(),
                                robot.position().y(),
                                lastMove.x(),
                                lastMove.y(),
                                seq,
                                distanceBefore + robot.distanceMoved()};
            if (auto kept = bodyFile->write(now); !kept) {
                spdlog::error("{}", kept.error());
                return 1;
            }
        }

        if (!beacons.moveTo(robot.position(), dds::wallClockNs())) {
            spdlog::error("{}", node.lastError());
            return 1;
        }
        if (tick - lastTelemetryTick >= 10) {
            lastTelemetryTick = tick;
            msg::Telemetry t;
            t.agent_id(self);
            t.tick(static_cast<std::uint32_t>(tick));
            t.distance(distanceBefore + robot.distanceMoved());
            t.neighbours_heard(static_cast<std::uint32_t>(heard.size()));
            std::uint32_t fresh = 0;
            for (const auto& [other, h] : heard) {
                fresh += tick - h.tick <= 1 && (h.pos - robot.position()).norm() <= spec.dvf.perceptionCells
                             ? 1
                             : 0;
            }
            t.in_range_fresh(fresh);
            t.beacons_received(counters.received);
            t.beacons_lost(counters.lost);
            t.loop_overruns(counters.overruns);
            t.beacon_age_sum_ms(counters.ageSumMs);
            t.beacon_ages(counters.received);
            t.samples_rejected(refusals.byFault());
            telemetryWriter->write(&t);
        }
        // The monitor is the telemetry's only reader: never matched by then, it cannot hear this robot at
        // all.
        if (options_.rejoinAfterSeconds && !monitorHeard) {
            monitorHeard = matchedReaders(telemetryWriter) > 0;
            if (!monitorHeard && tick >= firstTick + rejoinTicks) {
                return kNotJoined;
            }
        }
        // The next tick; ticks whose start has already passed are skipped and counted.
        const long long due = clock.tickAt(dds::wallClockNs()) + 1;
        if (due > tick + 1) {
            counters.overruns += static_cast<std::uint32_t>(due - tick - 1);
        }
        tick = std::max(tick + 1, due);
    }
    if (bodyFile) {
        bodyFile->remove();  // an agent that ends, rather than dies, leaves no robot to take back
    }
    return 0;
}

}  // namespace swarm::agent
