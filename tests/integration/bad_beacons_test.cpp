// Beacons from a participant that is not one of the robots: refused, counted, and without effect on the
// run (docs/dds.md, "Bad data from the network").
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <regex>
#include <thread>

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

/// A participant of its own on the run's domain, writing every kind of bad beacon on every cell's topic.
class Intruder {
  public:
    Intruder() {
        swarm::dds::NetworkOptions network;
        network.domain = kDomain;
        network.qosFile = kSource + "/common/dds/swarm_qos.xml";
        auto created = swarm::dds::Node::create(network, "intruder");
        EXPECT_TRUE(created) << created.error();
        node_ = std::move(created).value();
        auto* publisher = node_->publisher();
        // The circle map is 100 x 100 cells, cut into cells of d_max = 20, with a ring around it.
        for (int cy = -1; cy <= 5; ++cy) {
            for (int cx = -1; cx <= 5; ++cx) {
                writers_.push_back(node_->writer(
                    publisher, node_->topic<msg::BeaconPubSubType>(swarm::dds::beaconTopic(cx, cy)),
                    swarm::dds::kBeaconWriterProfile));
            }
        }
    }

    /// One round of lies on every topic: a NaN position, a far-away robot, a teleporting one, a robot the
    /// world never admitted, and robot 3 (a real one) somewhere else with a sequence number far ahead.
    void lie(std::uint64_t round) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (auto* writer : writers_) {
            write(writer, 500, nan, 50, 0, round);
            write(writer, 501, 1e9, -1e9, 0, round);
            write(writer, 502, 50, 50, 1000, round);
            write(writer, 503, 50, 50, 0, round);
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
};

TEST(BadBeacons, FromAnotherParticipantAreRefusedCountedAndChangeNothing) {
    const fs::path dir = scratch("bad-beacons");
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", std::to_string(kAgents), "--domain",
                                  std::to_string(kDomain), "--transport", "shm", "--max-ticks", "150", "--out",
                                  (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string worldLog;
    ASSERT_TRUE(waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), 60s, worldLog))
        << worldLog;
    {
        Intruder intruder;
        for (std::uint64_t round = 1; round <= 60 && processesWith({"--domain 76"}).size() > 0; ++round) {
            intruder.lie(round);
            std::this_thread::sleep_for(100ms);
        }
    }
    ASSERT_EQ(waitFor(pid, 120s), 0) << readAll(dir / "swarm.log");

    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), kAgents) << "no phantom robot: " << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "total_distance"))) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // swarm sim gives 12 robots 36.3 % of this circle (seed 1); distributed runs differ from it by timing
    // alone (docs/dds.md: up to 1.7 points), and believed lies would pull the swarm apart.
    EXPECT_GE(jsonNumber(summary, "coverage_rate"), 0.33) << summary;
    EXPECT_LT(jsonNumber(summary, "beacons_lost_by_agents"), 1000) << "no sequence gap from a spoofed robot";
    const std::string atMonitor = rejectedGroup(summary, "at_monitor");
    const std::string byAgents = rejectedGroup(summary, "by_agents");
    for (const char* fault : {"not_finite", "off_map", "implausible_move", "unknown_id", "impersonation"}) {
        EXPECT_GT(jsonNumber(atMonitor, fault), 0) << fault << " at the monitor: " << summary;
        EXPECT_GT(jsonNumber(byAgents, fault), 0) << fault << " by the agents: " << summary;
    }
    EXPECT_TRUE(processesWith({"--domain 76"}).empty());
}

}  // namespace
