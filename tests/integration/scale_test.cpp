// A hundred agent processes on one host, as `swarm run` starts them for a user who gives only --agents:
// every agent joins, beacons reach the neighbours in range, and nothing is left behind. Behaviour only:
// the times are the benchmark's (bench/distributed_scale.sh), never asserted here.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <regex>

#include "swarm/core/pgm.hpp"
#include "test_processes.hpp"

using namespace swarm_test;

namespace {

/// A disc `side` cells across, two cells inside the map's edge, saved as a PGM at `path`.
bool savedDisc(int side, const fs::path& path) {
    swarm::core::AreaGrid disc(side, side);
    for (int r = 0; r < side; ++r) {
        for (int c = 0; c < side; ++c) {
            const double dx = c + 0.5 - side / 2.0;
            const double dy = r + 0.5 - side / 2.0;
            disc.setLevel({r, c}, dx * dx + dy * dy <= (side / 2.0 - 2) * (side / 2.0 - 2) ? 1 : 0);
        }
    }
    return static_cast<bool>(swarm::core::savePgm(disc, path.string()));
}

}  // namespace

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

// Robots sharing processes at the density of the hundred-agent run (a disc of about 283 cells a robot):
// 1,000 robots, ten to a process, grouped by where they start (docs/design-shared-processes.md). Every
// robot joins and stays heard to the end, and its neighbours hear it. The goal of 99 % delivered is
// the benchmark's to show (bench/distributed_scale.sh --density constant --robots-per-process 10 1000;
// 98.4 to 99.5 % in the runs measured, docs/dds.md); this test holds the line a little below it.
TEST(SwarmScale, AThousandRobotsInAHundredProcessesAtConstantDensityJoinAndHearTheirNeighbours) {
    const fs::path dir = scratch("scale-shared-1000");
    constexpr int kSide = 604;  // 2 * round(sqrt(283 * 1000 / pi)) + 4, as bench/distributed_scale.sh does
    ASSERT_TRUE(savedDisc(kSide, dir / "disc.pgm"));
    const std::string scenario =
        std::regex_replace(readAll(kSource + "/bench/scale.textproto"), std::regex("map: \"[^\"]*\""),
                           "map: \"" + (dir / "disc.pgm").string() + "\"");
    std::ofstream(dir / "scale.textproto") << scenario;
    // Domains 96 and 97: a hundred processes, their spare participant ids and the rest span two.
    const pid_t pid = spawnSwarm({"run", (dir / "scale.textproto").string(), "--agents", "1000",
                                  "--robots-per-process", "10", "--domain", "96", "--max-ticks", "150",
                                  "--out", (dir / "run").string(), "--quiet", "--max-seconds", "240"},
                                 dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 300s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 1000) << summary;
    EXPECT_EQ(jsonNumber(summary, "agent_processes"), 100) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "all_joined_seconds"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.98) << summary;
    EXPECT_EQ(readAll(dir / "run" / "events.log").find(" lost agent="), std::string::npos)
        << "no robot taken for lost, not even for a moment";
    EXPECT_TRUE(processesWith({"--domain 96"}).empty());
}

// The simulator's largest case (docs/simulator.md): 100,000 robots on a 4096 x 4096 map, with every record
// and picture, within the 4 GB the issue allows, the record sampled, the pictures at their largest size.
TEST(SimulatorScale, AHundredThousandRobotsRecordAndDrawWithinFourGigabytes) {
    const fs::path dir = scratch("sim-100k");
    constexpr int kSide = 4096;
    ASSERT_TRUE(savedDisc(kSide, dir / "disc.pgm"));
    const pid_t pid = spawnSwarm({"sim", "circle", "--map", (dir / "disc.pgm").string(), "--agents", "100000",
                                  "--max-ticks", "20", "--out", (dir / "run").string()},
                                 dir / "sim.log");
    ASSERT_EQ(waitFor(pid, 300s), 0) << readAll(dir / "sim.log");
    rusage children{};
    getrusage(RUSAGE_CHILDREN, &children);  // the only child this test process has reaped
    EXPECT_LT(children.ru_maxrss, 4L * 1024 * 1024) << "peak memory, kB";

    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "agents"), 100000) << summary;
    EXPECT_EQ(jsonNumber(summary, "ticks"), 20) << summary;
    EXPECT_EQ(jsonNumber(summary, "sample_every_ticks"), 10) << summary;
    // Ticks 0, 10 and 20, every robot at each.
    EXPECT_EQ(fs::file_size(dir / "run" / "positions.bin"), 3U * 100000U * 20U);
    const std::string png = readAll(dir / "run" / "snapshot_end.png");
    ASSERT_GT(png.size(), 24U);
    const auto bigEndian = [&](std::size_t at) {
        return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24U) |
               (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16U) |
               (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8U) |
               static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
    };
    EXPECT_EQ(bigEndian(16), 2048U) << "width";  // the IHDR chunk
    EXPECT_EQ(bigEndian(20), 2048U) << "height";
}
