#include "swarm/world/world_app.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <thread>

#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/run_scenario.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/dynamics.hpp"
#include "swarm/core/file.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/link_settings.hpp"
#include "swarm/dds/pheromone_tiles.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/schedule/schedule.hpp"
#include "swarm/world/join_book.hpp"
#include "swarm/world/pheromone_keeper.hpp"
#include "swarm/world/world_state.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::world {

namespace fdds = eprosima::fastdds::dds;

namespace {
constexpr long long kPollNs = 10'000'000;
constexpr long long kLingerNs = 1'000'000'000;  // time for reliable samples to reach everyone before exit
// A resumed world speaks only once every process has dropped the world before it (its lease, and a
// second of slack): until then they take it for a stranger and refuse what it says (WorldSource).
constexpr long long kPredecessorGoneNs = (dds::kLeaseSeconds + 1) * 1'000'000'000LL;

/// Robots the scenario has failed so far, in id order.
std::vector<std::uint32_t> failedIds(const std::vector<bool>& alive) {
    std::vector<std::uint32_t> failed;
    for (std::uint32_t i = 0; i < alive.size(); ++i) {
        if (!alive[i]) {
            failed.push_back(i);
        }
    }
    return failed;
}

/// Answers the join requests that came since the last call, and the waiting ones whose id has been freed
/// since: an assignment for each join granted; a refusal counted (and logged once per sender) for a join
/// as an id the run does not have (`idLimit`: the run's count, none while it takes as many as join) or as
/// one that a participant still on the domain holds. True when any join was granted.
bool answerJoins(fdds::DataReader* requests, fdds::DataWriter* assignments, const dds::Presence& presence,
                 std::optional<int> idLimit, JoinBook& book, dds::Refusals& refusals) {
    std::vector<Grant> granted = book.grantFreed(presence);
    for (const Grant& g : granted) {
        spdlog::info("world: robot {}'s holder has left the domain; participant {} is robot {} now", g.id,
                     dds::hexOf(g.participant), g.id);
    }
    dds::takeAll<msg::JoinRequest>(requests, [&](const msg::JoinRequest& j, const fdds::SampleInfo& info) {
        const dds::SenderKey from = dds::senderOf(info);
        if (idLimit && j.requested_id() >= *idLimit) {
            if (refusals.count(dds::SampleFault::UnknownId, from)) {
                spdlog::warn("world: refused a join as robot {} of a run of {} from participant {} (counted)",
                             j.requested_id(), *idLimit, dds::hexOf(from));
            }
            return;
        }
        const JoinBook::Answer answer = book.ask(j.requested_id(), j.token(), from, presence);
        if (const auto* held = std::get_if<Held>(&answer)) {
            if (refusals.count(dds::SampleFault::Impersonation, from)) {
                spdlog::warn(
                    "world: robot {} is held by participant {}, which is still on the domain; the join of "
                    "participant {} waits until that one has left (counted)",
                    held->id, dds::hexOf(held->holder), dds::hexOf(from));
            }
            return;
        }
        granted.push_back(std::get<Grant>(answer));
    });
    for (const Grant& g : granted) {
        msg::Assignment a;
        a.token(g.token);
        a.agent_id(g.id);
        a.participant(g.participant);  // only this participant's beacons speak for the id
        assignments->write(&a);
    }
    return !granted.empty();
}

/// A BAPS run's shared pheromone field over DDS: the robots' deposits in, from the participants that joined
/// as them, and the field's tiles out, each time the PheromoneKeeper has stepped it.
class PheromoneService {
  public:
    PheromoneService(dds::Node& node, fdds::Publisher* publisher, fdds::Subscriber* subscriber,
                     const core::AreaGrid& area, const core::PheromoneParams& params)
        : keeper_(area, params),
          deposits_(node.reader(subscriber,
                                node.topic<msg::PheromoneDepositPubSubType>(dds::kPheromoneDepositTopic),
                                dds::kEventReaderProfile)),
          tiles_(node.writer(publisher, node.topic<msg::PheromoneTilePubSubType>(dds::kPheromoneTileTopic),
                             dds::kStateWriterProfile)) {}

    bool ready() const { return deposits_ != nullptr && tiles_ != nullptr; }

    /// Takes the deposits that came, refusing (and counting) those of a participant that is not the
    /// robot's or that the keeper refuses; steps the field through every tick that is half over by `nowNs`
    /// (its deposits are in by then, and the tiles reach the agents before the next tick) and publishes it.
    void serve(const app::RunClock& clock, long long nowNs, const core::AreaGrid& area, const JoinBook& joins,
               dds::Refusals& refusals) {
        const long long tick = clock.tickAt(nowNs);
        dds::takeAll<msg::PheromoneDeposit>(
            deposits_, [&](const msg::PheromoneDeposit& d, const fdds::SampleInfo& info) {
                const dds::SenderKey from = dds::senderOf(info);
                auto fault = joins.speaksFor(d.agent_id(), from);
                if (!fault) {
                    fault = keeper_.offer(d.agent_id(), d.tick(), {d.x(), d.y()}, tick);
                }
                if (fault && refusals.count(*fault, from)) {
                    spdlog::warn(
                        "world: refused a pheromone deposit for robot {} from participant {}: {} (counted)",
                        d.agent_id(), dds::hexOf(from), dds::faultName(*fault));
                }
            });
        const long long halfOver = clock.tickAt(nowNs - clock.tickNs / 2);
        if (keeper_.stepThrough(halfOver, area)) {
            for (auto& t :
                 dds::cutPheromoneTiles(keeper_.field(), static_cast<std::uint32_t>(halfOver), sent_)) {
                tiles_->write(&t);
            }
        }
    }

    std::uint64_t lateDeposits() const { return keeper_.lateDeposits(); }

  private:
    PheromoneKeeper keeper_;
    fdds::DataReader* deposits_;
    fdds::DataWriter* tiles_;
    std::vector<bool> sent_;  // which tiles last went out holding pheromone
};

/// The state a resumed world starts from, or nullopt for a new run (a state of another run, or of one that
/// is over, is left to be replaced). Fails on a state file that cannot be read.
core::Result<std::optional<WorldState>> stateToResume(const std::string& path, std::uint64_t digest,
                                                      const config::ScenarioSpec& spec, bool settles,
                                                      double joinTimeoutSeconds) {
    if (path.empty()) {
        return std::optional<WorldState>();
    }
    auto loaded = loadWorldState(path);
    if (!loaded || !loaded.value()) {
        return loaded;
    }
    const WorldState& state = *loaded.value();
    if (!state.resumableBy(digest, spec.seed, settles ? std::nullopt : std::optional<int>(spec.agents),
                           dds::wallClockNs(), static_cast<long long>(joinTimeoutSeconds * 1e9))) {
        spdlog::info("world: {} is of another run, or of one that is over: a new run starts", path);
        return std::optional<WorldState>();
    }
    return loaded;
}
}  // namespace

int WorldApp::run() {
    auto loaded = config::loadScenario(options_.scenarioPath, options_.overrides);
    if (!loaded) {
        spdlog::error("{}", loaded.error());
        return app::kExitBadInput;
    }
    const auto scenarioText = core::readInputFile(options_.scenarioPath, "the scenario file");
    if (!scenarioText) {
        spdlog::error("{}", scenarioText.error());
        return app::kExitBadInput;
    }
    const long long bootNs = dds::wallClockNs();
    const long long deadlineNs = bootNs + static_cast<long long>(options_.maxSeconds * 1e9);
    const bool settles = options_.joinSettleSeconds.has_value();
    const double joinTimeoutSeconds =
        options_.joinTimeoutSeconds.value_or(defaultJoinTimeoutSeconds(loaded.value().agents));
    const std::uint64_t digest = digestOf(scenarioText.value());
    const auto resumable =
        stateToResume(options_.statePath, digest, loaded.value(), settles, joinTimeoutSeconds);
    if (!resumable) {
        // The world's own file, not the user's: one it cannot read is replaced by the new run's.
        spdlog::warn("world: {}; a new run starts", resumable.error());
    }
    const std::optional<WorldState> resumed = resumable ? resumable.value() : std::nullopt;

    auto created = dds::Node::create(options_.network, "world");
    if (!created) {
        spdlog::error("{}", created.error());
        return app::kExitFailure;
    }
    dds::Node& node = *created.value();
    auto* statePublisher = node.publisher();
    auto* eventSubscriber = node.subscriber();
    fdds::DataWriter* controlWriter =
        node.writer(statePublisher, node.topic<msg::RunControlPubSubType>(dds::kRunControlTopic),
                    dds::kStateWriterProfile);
    fdds::DataWriter* tileWriter = node.writer(
        statePublisher, node.topic<msg::AreaTilePubSubType>(dds::kAreaTileTopic), dds::kStateWriterProfile);
    fdds::DataWriter* assignmentWriter =
        node.writer(statePublisher, node.topic<msg::AssignmentPubSubType>(dds::kAssignmentTopic),
                    dds::kStateWriterProfile);
    fdds::DataReader* joinReader =
        node.reader(eventSubscriber, node.topic<msg::JoinRequestPubSubType>(dds::kJoinRequestTopic),
                    dds::kStateReaderProfile);
    if (!controlWriter || !tileWriter || !assignmentWriter || !joinReader) {
        spdlog::error("{}", node.lastError());
        return app::kExitFailure;
    }

    // The world's random stream advances exactly as in the simulator: placement first, then each
    // scheduled change in tick order, so the area evolves identically in both.
    config::ScenarioSpec spec = std::move(loaded).value();
    core::AreaGrid area = spec.map;
    core::Rng worldRng(spec.seed, schedule::kWorldStream);
    std::uint32_t mapVersion = 0;

    msg::RunControl control;
    control.run_key(0);
    if (resumed) {
        control.run_id(resumed->runId);
    } else {
        control.run_id(options_.runId.empty() ? "run-d" + std::to_string(options_.network.domain) + "-" +
                                                    std::to_string(bootNs / 1'000'000)
                                              : options_.runId);
    }
    control.scenario_text(scenarioText.value());
    control.agents(static_cast<std::uint32_t>(spec.agents));
    control.seed(spec.seed);
    control.tick_ns(static_cast<long long>(spec.tickMs * 1e6));
    control.max_ticks(static_cast<std::uint32_t>(spec.maxTicks));
    control.r_cov(spec.rCovCells);
    control.link(dds::toMessage(spec.link));
    control.controller(core::controllerName(spec.controller));
    control.last_change_tick(spec.lastScheduledChangeTick());
    control.state(msg::RunState::WAITING);

    std::optional<PheromoneService> pheromone;
    if (const auto params = core::sharedPheromone(spec.controller)) {
        pheromone.emplace(node, statePublisher, eventSubscriber, area, *params);
        if (!pheromone->ready()) {
            spdlog::error("{}", node.lastError());
            return app::kExitFailure;
        }
    }

    JoinBook joins = resumed ? JoinBook(resumed->joins) : JoinBook();
    std::vector<bool> alive;  // the scenario's failures, once the run has started
    long long appliedTick = 0;
    if (resumed) {
        spdlog::info(
            "world: resuming run {} ({} joined{}); speaking in {} s, once every process has dropped "
            "the world before",
            resumed->runId, joins.joinedCount(), resumed->startNs > 0 ? ", running" : "",
            kPredecessorGoneNs / 1'000'000'000);
        const long long speakAt = dds::wallClockNs() + kPredecessorGoneNs;
        while (!app::stopRequested() && dds::wallClockNs() < speakAt) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        if (resumed->startNs > 0) {
            // The area, the failures and the random stream at this tick, replayed as they happened.
            spec.agents = resumed->agents;
            control.agents(static_cast<std::uint32_t>(spec.agents));
            control.start_ns(resumed->startNs);
            control.state(msg::RunState::RUNNING);
            schedule::initialPositions(spec, worldRng);
            alive.assign(static_cast<std::size_t>(spec.agents), true);
            const long long tick =
                app::RunClock{control.start_ns(), control.tick_ns()}.tickAt(dds::wallClockNs());
            for (long long t = 1; t <= tick; ++t) {
                mapVersion +=
                    schedule::applyScheduledChanges(spec, static_cast<int>(t), area, alive, worldRng)
                            .changedCells.empty()
                        ? 0
                        : 1;
            }
            appliedTick = std::max(0LL, tick);
            control.failed_agents(failedIds(alive));
            spdlog::info("world: run {} resumed at tick {}: area version {}, {} robots failed so far",
                         control.run_id(), appliedTick, mapVersion, control.failed_agents().size());
        }
    }
    for (auto& tile : dds::cutTiles(area, mapVersion)) {
        tileWriter->write(&tile);
    }
    WorldState durable{control.run_id(),  digest,        spec.seed,      spec.agents, control.start_ns(), 0,
                       control.tick_ns(), spec.maxTicks, joins.granted()};
    const auto keepState = [&] {
        if (options_.statePath.empty()) {
            return;
        }
        durable.agents = spec.agents;
        durable.startNs = control.start_ns();
        durable.savedNs = dds::wallClockNs();
        durable.joins = joins.granted();
        if (auto saved = saveWorldState(durable, options_.statePath); !saved) {
            spdlog::warn("world: {} (a restarted world could not resume this run)", saved.error());
        }
    };
    keepState();
    if (settles && control.state() == msg::RunState::WAITING) {
        spdlog::info(
            "world: run {} on domain {}: as many agents as join (start {:.1f} s after the last "
            "join), {} area cells",
            control.run_id(), options_.network.domain, *options_.joinSettleSeconds, area.insideCount());
    } else {
        controlWriter->write(&control);
        spdlog::info("world: run {} on domain {}: {} agents expected, {} area cells", control.run_id(),
                     options_.network.domain, spec.agents, area.insideCount());
    }

    dds::Refusals refusals;  // join requests for ids the run does not have, or held by another participant
    std::array<std::uint64_t, dds::kSampleFaultKinds> refusalsPublished{};
    long long refusalsPublishedNs = 0;
    // The world's refusals reach the record through the run control: at most once a second, when they
    // changed (a flood of joins must not become a flood of run controls), and with the last one.
    const auto publishRefusals = [&] {
        const long long now = dds::wallClockNs();
        if (refusals.byFault() == refusalsPublished || now - refusalsPublishedNs < 1'000'000'000LL) {
            return;
        }
        refusalsPublished = refusals.byFault();
        refusalsPublishedNs = now;
        control.rejected_at_world(refusalsPublished);
        controlWriter->write(&control);
    };
    long long lastJoinNs = 0;
    int status = app::kExitOk;
    while (!app::stopRequested() && dds::wallClockNs() < deadlineNs) {
        if (answerJoins(joinReader, assignmentWriter, node.presence(),
                        settles ? std::nullopt : std::optional<int>(spec.agents), joins, refusals)) {
            lastJoinNs = dds::wallClockNs();
            keepState();
        }
        publishRefusals();
        const long long now = dds::wallClockNs();
        if (control.state() == msg::RunState::WAITING && !settles &&
            static_cast<int>(joins.joinedCount()) < spec.agents &&
            now - bootNs > static_cast<long long>(joinTimeoutSeconds * 1e9)) {
            // A run with fewer robots than asked for is not the run that was asked for: give up at once.
            const auto missing = joins.missing(spec.agents);
            spdlog::error(
                "world: only {} of {} agents joined within the join timeout of {:.0f} s; not joined: {}",
                joins.joinedCount(), spec.agents, joinTimeoutSeconds, listIds(missing));
            status = app::kExitFailure;
            break;
        }
        const bool assembled =
            settles ? joins.joinedCount() > 0 &&
                          now - lastJoinNs > static_cast<long long>(*options_.joinSettleSeconds * 1e9)
                    : static_cast<int>(joins.joinedCount()) >= spec.agents;
        if (control.state() == msg::RunState::WAITING && assembled) {
            if (settles) {
                spec.agents = static_cast<int>(joins.joinedCount());
                control.agents(static_cast<std::uint32_t>(spec.agents));
            }
            // As in the simulator: placement draws from the world's stream before any scheduled change.
            schedule::initialPositions(spec, worldRng);
            alive.assign(static_cast<std::size_t>(spec.agents), true);
            const double startDelaySeconds = options_.startDelaySeconds.value_or(1.0 + 0.05 * spec.agents);
            control.start_ns(now + static_cast<long long>(startDelaySeconds * 1e9));
            control.state(msg::RunState::RUNNING);
            controlWriter->write(&control);
            keepState();
            spdlog::info("world: {} of {} agents joined; tick 0 in {:.1f} s", joins.joinedCount(),
                         spec.agents, startDelaySeconds);
        }
        if (control.state() == msg::RunState::RUNNING) {
            const app::RunClock clock{control.start_ns(), control.tick_ns()};
            const long long tick = clock.tickAt(now);
            if (tick > static_cast<long long>(spec.maxTicks)) {
                break;  // tick max_ticks has run, as the simulator runs it: the run is over
            }
            bool controlChanged = false;
            for (long long t = appliedTick + 1; t <= tick; ++t) {
                appliedTick = t;
                const schedule::ScheduledChanges changes =
                    schedule::applyScheduledChanges(spec, static_cast<int>(t), area, alive, worldRng);
                if (!changes.changedCells.empty()) {
                    ++mapVersion;
                    for (auto& tile : dds::cutTiles(area, mapVersion, &changes.changedCells)) {
                        tileWriter->write(&tile);
                    }
                    spdlog::info("world: tick {}: area version {}, {} cells changed, {} area cells", t,
                                 mapVersion, changes.changedCells.size(), area.insideCount());
                }
                controlChanged = controlChanged || changes.failuresApplied;
            }
            if (controlChanged) {
                control.failed_agents(failedIds(alive));
                controlWriter->write(&control);
                spdlog::info("world: tick {}: {} robots failed so far", tick, control.failed_agents().size());
            }
            if (pheromone) {
                pheromone->serve(clock, now, area, joins, refusals);
            }
        }
        app::sleepUntil(now + kPollNs);
    }
    control.state(msg::RunState::STOPPED);
    control.rejected_at_world(refusals.byFault());
    controlWriter->write(&control);
    if (!options_.statePath.empty()) {
        std::error_code ec;
        std::filesystem::remove(options_.statePath, ec);  // the run is over: nothing to resume
    }
    const long long lingerUntil = dds::wallClockNs() + kLingerNs;
    while (dds::wallClockNs() < lingerUntil) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (pheromone && pheromone->lateDeposits() > 0) {
        spdlog::info(
            "world: {} pheromone deposits came after the world had stepped their tick (laid a step late)",
            pheromone->lateDeposits());
    }
    spdlog::info("world: run {} stopped", control.run_id());
    return status;
}

}  // namespace swarm::world
