// A hundred agent processes on one host, as `swarm run` starts them for a user who gives only --agents:
// every agent joins, beacons reach the neighbours in range, and nothing is left behind. Behaviour only:
// the times are the benchmark's (bench/distributed_scale.sh), never asserted here.
#include <gtest/gtest.h>

#include "test_processes.hpp"

using namespace swarm_test;

TEST(SwarmScale, AHundredAgentProcessesJoinConvergeAndLeaveNothingBehind) {
    const fs::path dir = scratch("scale-100");
    const auto shmBefore = sharedMemoryFiles();
    // Domains 86 and 87: a hundred agents, their spare participant ids and the rest span two.
    const pid_t pid =
        spawnSwarm({"run", kSource + "/bench/scale.textproto", "--agents", "100", "--domain", "86",
                    "--max-ticks", "150", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "240"},
                   dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 300s), 0) << readAll(dir / "swarm.log");
    const std::string out = readAll(dir / "swarm.log");
    EXPECT_NE(out.find("(udp, discovery server (auto: 50+ agents))"), std::string::npos) << out;
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 100) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "all_joined_seconds"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.99) << summary;
    EXPECT_NE(summary.find("\"dds_chosen_by\": \"auto\""), std::string::npos) << summary;
    EXPECT_NE(readAll(dir / "run" / "events.log").find("all_joined agents=100"), std::string::npos);
    EXPECT_TRUE(processesWith({"--domain 86"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}
