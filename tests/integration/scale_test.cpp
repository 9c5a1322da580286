// A hundred agent processes on one host, as `swarm run` starts them for a user who gives only --agents:
// every agent joins, beacons reach the neighbours in range, and nothing is left behind. Behaviour only:
// the times are the benchmark's (bench/distributed_scale.sh), never asserted here.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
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

/// `robots` robots, ten to a process, on a disc of about 283 cells a robot (the density of the hundred-agent
/// run, drawn as bench/distributed_scale.sh --density constant draws it), 150 ticks on `domain` (and the
/// next, if the processes need it); returns the run's summary.json.
std::string sharedProcessesAtConstantDensity(const fs::path& dir, int robots, int domain) {
    const int side = 2 * static_cast<int>(std::lround(std::sqrt(283.0 * robots / M_PI))) + 4;
    if (!savedDisc(side, dir / "disc.pgm")) {
        return "cannot save the disc map in " + dir.string();
    }
    const std::string scenario =
        std::regex_replace(readAll(kSource + "/bench/scale.textproto"), std::regex("map: \"[^\"]*\""),
                           "map: \"" + (dir / "disc.pgm").string() + "\"");
    std::ofstream(dir / "scale.textproto") << scenario;
    const pid_t pid =
        spawnSwarm({"run", (dir / "scale.textproto").string(), "--agents", std::to_string(robots),
                    "--robots-per-process", "10", "--domain", std::to_string(domain), "--max-ticks", "150",
                    "--out", (dir / "run").string(), "--quiet", "--max-seconds", "240"},
                   dir / "swarm.log");
    if (waitFor(pid, 300s) != 0) {
        return "swarm run failed: " + readAll(dir / "swarm.log");
    }
    return readAll(dir / "run" / "summary.json");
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
    EXPECT_NE(out.find("(udp with mailboxes, discovery server (auto: 50+ agents))"), std::string::npos)
        << out;
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_NE(summary.find("\"mailboxes\": true"), std::string::npos) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 100) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "all_joined_seconds"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.99) << summary;
    EXPECT_NE(summary.find("\"dds_chosen_by\": \"auto\""), std::string::npos) << summary;
    EXPECT_NE(readAll(dir / "run" / "events.log").find("all_joined agents=100"), std::string::npos);
    EXPECT_TRUE(processesWith({"--domain 86"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}

// Robots sharing processes (docs/design-shared-processes.md): 400 robots in 40 processes hear 99 % of
// their neighbours in range.
TEST(SwarmScale, FourHundredRobotsInFortyProcessesAtConstantDensityJoinAndHearTheirNeighbours) {
    const fs::path dir = scratch("scale-shared-400");
    const std::string summary = sharedProcessesAtConstantDensity(dir, 400, 96);
    EXPECT_EQ(jsonNumber(summary, "alive"), 400) << summary;
    EXPECT_EQ(jsonNumber(summary, "agent_processes"), 40) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "all_joined_seconds"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.99) << summary;
    EXPECT_TRUE(processesWith({"--domain 96"}).empty());
}

// 1,000 robots in 100 processes: every robot joins and stays heard to the end, and its neighbours hear it.
// 99 % delivered is the benchmark's to show (bench/distributed_scale.sh --density constant
// --robots-per-process 10 1000: 99.3 to 99.5 % in the runs since c6849e5, 98.4 to 99.5 % before, when more
// of the agents' ticks were skipped; docs/dds.md); this test holds the line a little below it.
TEST(SwarmScale, AThousandRobotsInAHundredProcessesAtConstantDensityJoinAndStayHeard) {
    const fs::path dir = scratch("scale-shared-1000");
    // Domains 98 and 99: a hundred processes, their spare participant ids and the rest span two.
    const std::string summary = sharedProcessesAtConstantDensity(dir, 1000, 98);
    EXPECT_EQ(jsonNumber(summary, "alive"), 1000) << summary;
    EXPECT_EQ(jsonNumber(summary, "agent_processes"), 100) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "all_joined_seconds"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.98) << summary;
    EXPECT_EQ(readAll(dir / "run" / "events.log").find(" lost agent="), std::string::npos)
        << "no robot taken for lost, not even for a moment";
    EXPECT_TRUE(processesWith({"--domain 98"}).empty());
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
