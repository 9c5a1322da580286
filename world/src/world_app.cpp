#include "swarm/world/world_app.hpp"

#include <spdlog/spdlog.h>

#include "swarm/app/process.hpp"
#include "swarm/core/dynamics.hpp"
#include "swarm/core/file.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/link_settings.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm/world/join_book.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::world {

namespace fdds = eprosima::fastdds::dds;

namespace {
constexpr long long kPollNs = 10'000'000;
constexpr long long kLingerNs = 1'000'000'000;  // time for reliable samples to reach everyone before exit
}  // namespace

int WorldApp::run() {
    auto loaded = config::loadScenario(options_.scenarioPath, options_.overrides);
    if (!loaded) {
        spdlog::error("{}", loaded.error());
        return 2;
    }
    const auto scenarioText = core::readInputFile(options_.scenarioPath, "the scenario file");
    if (!scenarioText) {
        spdlog::error("{}", scenarioText.error());
        return 2;
    }
    const long long bootNs = dds::wallClockNs();
    const long long deadlineNs = bootNs + static_cast<long long>(options_.maxSeconds * 1e9);

    auto created = dds::Node::create(options_.network, "world");
    if (!created) {
        spdlog::error("{}", created.error());
        return 1;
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
        return 1;
    }

    // The world's random stream advances exactly as in the simulator: placement first, then each
    // scheduled change in tick order, so the area evolves identically in both.
    config::ScenarioSpec spec = std::move(loaded).value();
    core::AreaGrid area = spec.map;
    core::Rng worldRng(spec.seed, sim::kWorldStream);
    std::uint32_t mapVersion = 0;
    for (auto& tile : dds::cutTiles(area, mapVersion)) {
        tileWriter->write(&tile);
    }

    msg::RunControl control;
    control.run_key(0);
    control.run_id(options_.runId.empty() ? "run-d" + std::to_string(options_.network.domain) + "-" +
                                                std::to_string(bootNs / 1'000'000)
                                          : options_.runId);
    control.scenario_text(scenarioText.value());
    control.agents(static_cast<std::uint32_t>(spec.agents));
    control.seed(spec.seed);
    control.tick_ns(static_cast<long long>(spec.tickMs * 1e6));
    control.max_ticks(static_cast<std::uint32_t>(spec.maxTicks));
    control.r_cov(spec.rCovCells);
    control.link(dds::toMessage(spec.link));
    control.last_change_tick(spec.lastScheduledChangeTick());
    control.state(msg::RunState::WAITING);
    const bool settles = options_.joinSettleSeconds.has_value();
    if (settles) {
        spdlog::info(
            "world: run {} on domain {}: as many agents as join (start {:.1f} s after the last "
            "join), {} area cells",
            control.run_id(), options_.network.domain, *options_.joinSettleSeconds, area.insideCount());
    } else {
        controlWriter->write(&control);
        spdlog::info("world: run {} on domain {}: {} agents expected, {} area cells", control.run_id(),
                     options_.network.domain, spec.agents, area.insideCount());
    }

    JoinBook joins;
    dds::Refusals refusals;  // join requests for ids the run does not have
    long long lastJoinNs = 0;
    std::vector<bool> alive;  // the scenario's failures, once the run has started
    long long appliedTick = 0;
    const double joinTimeoutSeconds =
        options_.joinTimeoutSeconds.value_or(defaultJoinTimeoutSeconds(spec.agents));
    int status = 0;
    while (!app::stopRequested() && dds::wallClockNs() < deadlineNs) {
        dds::takeAll<msg::JoinRequest>(
            joinReader, [&](const msg::JoinRequest& j, const fdds::SampleInfo& info) {
                if (!settles && j.requested_id() >= spec.agents) {
                    if (refusals.count(dds::SampleFault::UnknownId, dds::senderOf(info))) {
                        spdlog::warn(
                            "world: refused a join as robot {} of a run of {} from participant {} (counted)",
                            j.requested_id(), spec.agents, dds::hexOf(dds::senderOf(info)));
                    }
                    return;
                }
                lastJoinNs = dds::wallClockNs();
                msg::Assignment a;
                a.token(j.token());
                a.agent_id(joins.join(j.requested_id()));
                a.participant(dds::senderOf(info));  // only this participant's beacons speak for the id
                assignmentWriter->write(&a);
            });
        const long long now = dds::wallClockNs();
        if (control.state() == msg::RunState::WAITING && !settles &&
            static_cast<int>(joins.joinedCount()) < spec.agents &&
            now - bootNs > static_cast<long long>(joinTimeoutSeconds * 1e9)) {
            // A run with fewer robots than asked for is not the run that was asked for: give up at once.
            const auto missing = joins.missing(spec.agents);
            spdlog::error(
                "world: only {} of {} agents joined within the join timeout of {:.0f} s; not joined: {}",
                joins.joinedCount(), spec.agents, joinTimeoutSeconds, listIds(missing));
            status = 1;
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
            sim::initialPositions(spec, worldRng);
            alive.assign(static_cast<std::size_t>(spec.agents), true);
            const double startDelaySeconds = options_.startDelaySeconds.value_or(1.0 + 0.05 * spec.agents);
            control.start_ns(now + static_cast<long long>(startDelaySeconds * 1e9));
            control.state(msg::RunState::RUNNING);
            controlWriter->write(&control);
            spdlog::info("world: {} of {} agents joined; tick 0 in {:.1f} s", joins.joinedCount(),
                         spec.agents, startDelaySeconds);
        }
        if (control.state() == msg::RunState::RUNNING) {
            const app::RunClock clock{control.start_ns(), control.tick_ns()};
            const long long tick = clock.tickAt(now);
            bool controlChanged = false;
            for (long long t = appliedTick + 1; t <= tick; ++t) {
                appliedTick = t;
                const sim::ScheduledChanges changes =
                    sim::applyScheduledChanges(spec, static_cast<int>(t), area, alive, worldRng);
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
                std::vector<std::uint32_t> failed;
                for (std::uint32_t i = 0; i < alive.size(); ++i) {
                    if (!alive[i]) {
                        failed.push_back(i);
                    }
                }
                control.failed_agents(failed);
                controlWriter->write(&control);
                spdlog::info("world: tick {}: {} robots failed so far", tick, control.failed_agents().size());
            }
            if (tick >= static_cast<long long>(spec.maxTicks)) {
                break;
            }
        }
        app::sleepUntil(now + kPollNs);
    }
    control.state(msg::RunState::STOPPED);
    controlWriter->write(&control);
    const long long lingerUntil = dds::wallClockNs() + kLingerNs;
    while (dds::wallClockNs() < lingerUntil) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    spdlog::info("world: run {} stopped", control.run_id());
    return status;
}

}  // namespace swarm::world
