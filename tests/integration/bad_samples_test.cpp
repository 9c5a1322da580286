// Samples from a participant that is neither the world nor one of the robots: bad beacons, a stop, a map
// with nothing in it, telemetry in a robot's name, an assignment and a join for ids the run does not
// have. All refused, counted, and without effect on the run (docs/dds.md, "Bad data from the network").
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <regex>
#include <thread>

#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"
#include "test_processes.hpp"

namespace {

using namespace swarm_test;
using namespace std::chrono_literals;
namespace msg = swarm::msg;

constexpr int kDomain = 76;
constexpr int kAgents = 12;

/// The counts of one `"rejected": {"at_monitor": {...}, "by_agents": {...}}` group of summary.json.
std::string rejectedGroup(const std::string& summary, const std::string& group) {
    std::smatch m;
    const std::regex pattern("\"" + group + "\": \\{[^}]*\\}");
    return std::regex_search(summary, m, pattern) ? m.str() : std::string();
}

/// A participant of its own on the run's domain, writing every kind of bad beacon on every cell's topic
/// (the agents read them) and on the topic of all beacons (the monitor reads it).
class Intruder {
  public:
    explicit Intruder(int domain = kDomain) {
        swarm::dds::NetworkOptions network;
        network.domain = domain;
        network.qosFile = kSource + "/common/dds/swarm_qos.xml";
        auto created = swarm::dds::Node::create(network, "intruder");
        EXPECT_TRUE(created) << created.error();
        node_ = std::move(created).value();
        auto* publisher = node_->publisher();
        swarm::dds::EndpointBatch made;
        // The circle map is 100 x 100 cells, cut into cells of d_max = 20, with a ring around it.
        for (int cy = -1; cy <= 5; ++cy) {
            for (int cx = -1; cx <= 5; ++cx) {
                writers_.push_back(made(node_->writerOn<msg::BeaconPubSubType>(
                    publisher, swarm::dds::beaconTopic(cx, cy), swarm::dds::kBeaconWriterProfile)));
            }
        }
        writers_.push_back(made(node_->writerOn<msg::BeaconPubSubType>(
            publisher, swarm::dds::kAllBeaconsTopic, swarm::dds::kBeaconWriterProfile)));
        controlWriter_ = made(node_->writerOn<msg::RunControlPubSubType>(
            publisher, swarm::dds::kRunControlTopic, swarm::dds::kStateWriterProfile));
        tileWriter_ = made(node_->writerOn<msg::AreaTilePubSubType>(publisher, swarm::dds::kAreaTileTopic,
                                                                    swarm::dds::kStateWriterProfile));
        assignmentWriter_ = made(node_->writerOn<msg::AssignmentPubSubType>(
            publisher, swarm::dds::kAssignmentTopic, swarm::dds::kStateWriterProfile));
        joinWriter_ = made(node_->writerOn<msg::JoinRequestPubSubType>(
            publisher, swarm::dds::kJoinRequestTopic, swarm::dds::kStateWriterProfile));
        telemetryWriter_ = made(node_->writerOn<msg::TelemetryPubSubType>(
            publisher, swarm::dds::kTelemetryTopic, swarm::dds::kEventWriterProfile));
        EXPECT_TRUE(made.status()) << made.status().error();
    }

    /// What took the run over before samples were checked (issue 12): a STOPPED run control, every area
    /// tile again as the next map version with nothing inside, robot 3 given to this participant, a join
    /// as robot 500 and one as robot 3 (a live robot's id), and telemetry for robot 3 (a NaN distance)
    /// and robot 4.
    void takeOver(std::uint32_t mapVersion) {
        msg::RunControl stop;
        stop.state(msg::RunState::STOPPED);
        controlWriter_->write(&stop);
        for (msg::AreaTile& tile : swarm::dds::cutTiles(swarm::core::AreaGrid(100, 100, 0), mapVersion)) {
            tileWriter_->write(&tile);
        }
        msg::Assignment assignment;
        assignment.token("intruder");
        assignment.agent_id(3);
        assignment.participant(swarm::dds::SenderKey{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9});
        assignmentWriter_->write(&assignment);
        msg::JoinRequest join;
        join.token("intruder");
        join.requested_id(500);
        joinWriter_->write(&join);
        join.token("intruder-as-3");
        join.requested_id(3);
        joinWriter_->write(&join);
        join.token("intruder-as-anyone");  // every robot is held by then: it was given robot 12 once
        join.requested_id(-1);
        joinWriter_->write(&join);
        msg::Telemetry telemetry;
        telemetry.agent_id(3);
        telemetry.distance(std::numeric_limits<double>::quiet_NaN());
        telemetryWriter_->write(&telemetry);
        telemetry.agent_id(4);
        telemetry.distance(1.0);
        telemetry.beacons_lost(1'000'000'000ULL);
        telemetryWriter_->write(&telemetry);
    }

    /// What a participant that speaks before the world would have it say: the run RUNNING with no scenario,
    /// and an area with nothing inside.
    void speakAsTheWorld() {
        msg::RunControl running;
        running.run_id("intruder-run");
        running.state(msg::RunState::RUNNING);
        running.tick_ns(100'000'000);
        running.start_ns(wallNs());
        controlWriter_->write(&running);
        for (msg::AreaTile& tile : swarm::dds::cutTiles(swarm::core::AreaGrid(100, 100, 0), 0)) {
            tileWriter_->write(&tile);
        }
    }
    void stopTheRun() {
        msg::RunControl stop;
        stop.run_id("intruder-run");
        stop.state(msg::RunState::STOPPED);
        controlWriter_->write(&stop);
    }

    /// One round of lies on every topic: a NaN position, a far-away robot, a teleporting one, a robot the
    /// world never admitted, robot 12 (the one its join for any robot would have been given), and robot 3
    /// (a real one) somewhere else with a sequence number far ahead.
    void lie(std::uint64_t round) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (auto* writer : writers_) {
            write(writer, 500, nan, 50, 0, round);
            write(writer, 501, 1e9, -1e9, 0, round);
            write(writer, 502, 50, 50, 1000, round);
            write(writer, 503, 50, 50, 0, round);
            write(writer, static_cast<std::uint32_t>(kAgents), 50, 50, 0, round);
            write(writer, 3, 10, 90, 0, 10'000'000'000ULL + round);
        }
    }

  private:
    static void write(eprosima::fastdds::dds::DataWriter* writer, std::uint32_t id, double x, double y,
                      double vx, std::uint64_t seq) {
        msg::Beacon b;
        b.agent_id(id);
        b.seq(seq);
        b.stamp_ns(wallNs());
        b.x(x);
        b.y(y);
        b.vx(vx);
        writer->write(&b);
    }

    std::unique_ptr<swarm::dds::Node> node_;
    std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
    eprosima::fastdds::dds::DataWriter* controlWriter_ = nullptr;
    eprosima::fastdds::dds::DataWriter* tileWriter_ = nullptr;
    eprosima::fastdds::dds::DataWriter* assignmentWriter_ = nullptr;
    eprosima::fastdds::dds::DataWriter* joinWriter_ = nullptr;
    eprosima::fastdds::dds::DataWriter* telemetryWriter_ = nullptr;
};

TEST(BadSamples, FromAnotherParticipantAreRefusedCountedAndChangeNothing) {
    const fs::path dir = scratch("bad-samples");
    std::string worldLog;
    const pid_t pid = startCircleRun(dir, kAgents, kDomain, "shm", worldLog);
    ASSERT_GT(pid, 0) << worldLog;
    {
        Intruder intruder;
        for (std::uint64_t round = 1; round <= 60 && processesWith({"--domain 76"}).size() > 0; ++round) {
            intruder.lie(round);
            if (round % 10 == 1) {
                intruder.takeOver(static_cast<std::uint32_t>(round / 10 + 1));
            }
            std::this_thread::sleep_for(100ms);
        }
    }
    ASSERT_EQ(waitFor(pid, 120s), 0) << readAll(dir / "swarm.log");

    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), kAgents)
        << "no phantom robot, and robot 3 not taken over by the intruder's join: " << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "total_distance"))) << summary;
    // Converged: the intruder's STOPPED, sent from before tick 0 on, would have ended the run at once.
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // Undisturbed, 12 robots cover 36.32 % of this circle in swarm sim (seed 1) and 36.31 % in swarm run;
    // with the intruder, the run must end within a point of that (issue 12). Believed lies pulled it to
    // 17.7 % before beacons were checked, and a believed STOPPED left it at its starting 34.7 %.
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.01) << summary;
    EXPECT_LT(jsonNumber(summary, "beacons_lost_by_agents"), 1000) << "no sequence gap from a spoofed robot";
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_EQ(events.find("map version=1"), std::string::npos)
        << "the intruder's empty map was not taken: " << events;
    const std::string atMonitor = rejectedGroup(summary, "at_monitor");
    const std::string byAgents = rejectedGroup(summary, "by_agents");
    for (const char* fault :
         {"not_finite", "off_map", "implausible_move", "unknown_id", "impersonation", "foreign_state"}) {
        EXPECT_GT(jsonNumber(atMonitor, fault), 0) << fault << " at the monitor: " << summary;
        EXPECT_GT(jsonNumber(byAgents, fault), 0) << fault << " by the agents: " << summary;
    }
    const std::string atWorld = rejectedGroup(summary, "at_world");
    EXPECT_GT(jsonNumber(atWorld, "unknown_id"), 0) << "the join as robot 500: " << summary;
    EXPECT_EQ(readAll(dir / "run" / "events.log").find("join agent=12"), std::string::npos)
        << "the intruder's join for any robot, every one held, made no thirteenth robot";
    EXPECT_GT(jsonNumber(atWorld, "impersonation"), 0) << "the join as live robot 3: " << summary;
    EXPECT_NE(readAll(dir / "run" / "logs" / "world.log").find("robot 3 is held by participant"),
              std::string::npos);
    EXPECT_EQ(jsonNumber(atMonitor, "bad_tile"), 0)
        << "foreign tiles are refused before their shape is looked at";
    EXPECT_TRUE(processesWith({"--domain 76"}).empty());
}

TEST(BadSamples, AParticipantThatSpeaksBeforeTheWorldStartsIsNotTakenForIt) {
    // Without the run's identity, whoever spoke first was the world: an early RUNNING with no scenario made
    // the monitor fail (exit 1, no summary), an early STOPPED ended agents, an early empty area was refused
    // yet its sender taken for the world, and the real world then refused as foreign (issue 28, item 3).
    const int domain = 91;
    const fs::path dir = scratch("speaks-first");
    Intruder intruder(domain);
    intruder.speakAsTheWorld();
    intruder.stopTheRun();
    std::this_thread::sleep_for(1s);
    const pid_t pid =
        spawnSwarm({"run", "circle", "--agents", std::to_string(kAgents), "--domain", std::to_string(domain),
                    "--max-ticks", "150", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                   dir / "swarm.log");
    for (int round = 0; round < 100 && processesWith({"--domain " + std::to_string(domain)}).size() > 0;
         ++round) {
        (round % 2 == 0 ? intruder.speakAsTheWorld() : intruder.stopTheRun());
        std::this_thread::sleep_for(200ms);
    }
    ASSERT_EQ(waitFor(pid, 120s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), kAgents) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.01) << summary;
    EXPECT_GT(jsonNumber(rejectedGroup(summary, "at_monitor"), "foreign_state"), 0) << summary;
    EXPECT_GT(jsonNumber(rejectedGroup(summary, "by_agents"), "foreign_state"), 0) << summary;
    EXPECT_TRUE(processesWith({"--domain " + std::to_string(domain)}).empty());
}

}  // namespace
