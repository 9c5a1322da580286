#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "swarm/app/exit_code.hpp"
#include "swarm/bench/stats.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/config/data_dir.hpp"
#include "swarm/dds_process/network_flags.hpp"
#include "swarm/netlab/kernel_impairment.hpp"
#include "swarm/record/run_record.hpp"
#include "test_support.hpp"

using namespace swarm;

namespace {
std::string readAll(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}
}  // namespace

TEST(CliSim, WritesTheRunDirectory) {
    const auto dir = test::scratchDir("cli-sim");
    cli::SimOptions options;
    options.scenario = test::sourcePath("scenarios/circle.textproto");
    options.overrides.agents = 12;
    options.outDir = (dir / "run").string();
    ASSERT_EQ(cli::runSim(options), app::kExitOk);
    const std::string summary = readAll(dir / "run" / "summary.json");
    for (const char* key : {"\"coverage_rate\"", "\"entropy\"", "\"entropy_normalized\"",
                            "\"total_distance\"", "\"convergence_tick\"", "\"agents\": 12", "\"r_cov\": 8"}) {
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    }
    const std::string positions = readAll(dir / "run" / "final_positions.csv");
    EXPECT_EQ(positions.substr(0, 7), "id,x,y\n");
    EXPECT_EQ(std::count(positions.begin(), positions.end(), '\n'), 13);
    const std::string metrics = readAll(dir / "run" / "metrics.csv");
    EXPECT_EQ(metrics.rfind("tick,coverage_rate,", 0), 0u);
}

TEST(CliReplay, ARecordedRunIsDrawnAgainExactlyFromItsRecord) {
    const auto dir = test::scratchDir("cli-replay");
    cli::SimOptions sim;
    sim.scenario = test::sourcePath("scenarios/paper/p05.textproto");  // a growing area: four map versions
    sim.outDir = (dir / "run").string();
    ASSERT_EQ(cli::runSim(sim), app::kExitOk);
    cli::ReplayOptions replay;
    replay.runDir = (dir / "run").string();
    replay.png = true;
    replay.outDir = (dir / "again").string();
    ASSERT_EQ(cli::runReplay(replay), app::kExitOk);
    // Positions go through float in positions.bin; the pictures are the same, pixel for pixel.
    for (const char* name :
         {"snapshot_start.png", "snapshot_middle.png", "snapshot_end.png", "coverage.png", "distance.png"}) {
        EXPECT_EQ(readAll(dir / "again" / name), readAll(dir / "run" / name)) << name;
    }
    replay.runDir = (dir / "missing").string();
    EXPECT_EQ(cli::runReplay(replay), app::kExitBadInput);
}

TEST(CliSim, OneAndTwoThreadsWriteTheSameRecordByteForByte) {
    // Enough robots on a map of several metric bands, with range noise, drops and a delay, so that every
    // part that runs on threads (decisions, coverage bands, nearest neighbours, pictures) does.
    const auto dir = test::scratchDir("cli-threads");
    const auto runWith = [&](int threads) {
        cli::SimOptions options;
        options.scenario = test::sourcePath("scenarios/star_noisy.textproto");
        options.overrides.mapPath = test::sourcePath("maps/circle_large.pgm");
        options.overrides.agents = 400;
        options.overrides.maxTicks = 120;
        options.threads = threads;
        options.outDir = (dir / ("threads" + std::to_string(threads))).string();
        EXPECT_EQ(cli::runSim(options), app::kExitOk);
        return std::filesystem::path(*options.outDir);
    };
    const auto one = runWith(1);
    const auto two = runWith(2);
    for (const char* name : {"summary.json", "final_positions.csv", "metrics.csv", "positions.bin",
                             "snapshot_middle.png", "coverage.png"}) {
        const std::string written = readAll(one / name);
        EXPECT_FALSE(written.empty()) << name;
        EXPECT_EQ(readAll(two / name), written) << name;
    }
}

TEST(CliSim, ASampledRecordSaysSoAndEndsAtTheLastTick) {
    const auto dir = test::scratchDir("cli-sampled");
    cli::SimOptions options;
    options.scenario = test::sourcePath("scenarios/circle.textproto");
    options.sampleEveryTicks = 25;
    options.outDir = (dir / "run").string();
    ASSERT_EQ(cli::runSim(options), app::kExitOk);
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_NE(summary.find("\"sample_every_ticks\": 25"), std::string::npos) << summary;
    const auto back = record::readRunDirectory((dir / "run").string());
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().summary.sampleEveryTicks, 25);
    ASSERT_GE(back.value().series.size(), 2u);
    EXPECT_EQ(back.value().series.back().tick, back.value().summary.ticks);
    for (std::size_t k = 0; k + 1 < back.value().series.size(); ++k) {
        EXPECT_EQ(back.value().series[k].tick, 25 * static_cast<int>(k));
    }
}

TEST(CliSim, BuiltInScenarioNamesResolve) {
    EXPECT_EQ(config::resolveScenarioPath("paper/p01"),
              (std::filesystem::path(config::dataDir()) / "scenarios/paper/p01.textproto").string());
}

TEST(CliSim, BadScenarioExitsTwoAndWritesNothing) {
    const auto dir = test::scratchDir("cli-bad");
    std::ofstream(dir / "bad.textproto") << "map: \"../maps/none.pgm\"\nagents: 0\n";
    cli::SimOptions options;
    options.scenario = (dir / "bad.textproto").string();
    options.outDir = (dir / "run").string();
    EXPECT_EQ(cli::runSim(options), app::kExitBadInput);
    EXPECT_FALSE(std::filesystem::exists(dir / "run"));
    options.scenario = (dir / "missing.textproto").string();
    EXPECT_EQ(cli::runSim(options), app::kExitBadInput);
}

TEST(KernelImpairment, RulesDropThenQueueOnlyUdpFromTheAgentSubnetInAChainOfTheirOwn) {
    record::KernelImpairment both;
    both.lossProbability = 0.2;
    both.delayMs = 100;
    const std::string rules = netlab::impairmentRules(both, netlab::AgentSource{"172.28.128.0/17"});
    EXPECT_EQ(
        rules,
        "*filter\n"
        ":SWARM-IMPAIR - [0:0]\n"
        "-A SWARM-IMPAIR -s 172.28.128.0/17 -p udp -m statistic --mode random --probability 0.2 -j DROP\n"
        "-A SWARM-IMPAIR -s 172.28.128.0/17 -p udp -j NFQUEUE --queue-num 0\n"
        "-A INPUT -j SWARM-IMPAIR\n"
        "COMMIT\n");

    record::KernelImpairment lossOnly;
    lossOnly.lossProbability = 0.05;
    const std::string loss = netlab::impairmentRules(lossOnly, netlab::AgentSource{"10.77.128.0/17"});
    EXPECT_NE(loss.find("--probability 0.05 -j DROP"), std::string::npos) << loss;
    EXPECT_EQ(loss.find("NFQUEUE"), std::string::npos) << "no delayer, no queue: " << loss;

    record::KernelImpairment jitterOnly;
    jitterOnly.jitterMs = 10;
    const std::string jitter = netlab::impairmentRules(jitterOnly, netlab::AgentSource{"10.77.128.0/17"});
    EXPECT_EQ(jitter.find("DROP"), std::string::npos) << jitter;
    EXPECT_NE(jitter.find("-j NFQUEUE --queue-num 0"), std::string::npos) << jitter;
}

TEST(KernelImpairment, ByMarkTheHostMarksTheUdpItSendsAndImpairsOnlyMarkedUdp) {
    record::KernelImpairment both;
    both.lossProbability = 0.25;
    both.delayMs = 50;
    const std::string rules = netlab::impairmentRules(both, netlab::AgentSource{});
    EXPECT_EQ(rules,
              "*mangle\n"
              ":SWARM-MARK - [0:0]\n"
              "-A SWARM-MARK ! -o lo -p udp -j DSCP --set-dscp 11\n"
              "-A OUTPUT -j SWARM-MARK\n"
              "COMMIT\n"
              "*filter\n"
              ":SWARM-IMPAIR - [0:0]\n"
              "-A SWARM-IMPAIR ! -i lo -m dscp --dscp 11 -p udp -m statistic --mode random --probability "
              "0.25 -j DROP\n"
              "-A SWARM-IMPAIR ! -i lo -m dscp --dscp 11 -p udp -j NFQUEUE --queue-num 0\n"
              "-A INPUT -j SWARM-IMPAIR\n"
              "COMMIT\n");
    EXPECT_EQ(netlab::impairmentRules(both, netlab::AgentSource{"10.0.0.0/8"}).find("mangle"),
              std::string::npos);
}

TEST(KernelImpairment, TheDelayerServesThisNamespaceWithTheConfiguredLaw) {
    record::KernelImpairment k;
    k.delayMs = 100;
    k.jitterMs = 12.5;
    EXPECT_EQ(netlab::delayerCommand("/opt/bin", k, 7),
              (std::vector<std::string>{"/opt/bin/swarm-netdelay", "--queue", "0", "--delay", "100",
                                        "--jitter", "12.5", "--seed", "7"}));
}

TEST(Stats, MeanStdAndStudentConfidenceInterval) {
    const double values[] = {1, 2, 3, 4, 5};
    const bench::Describe d = bench::describe(values);
    EXPECT_DOUBLE_EQ(d.mean, 3.0);
    EXPECT_NEAR(d.sd, 1.5811388, 1e-6);
    EXPECT_NEAR(d.ciHigh - d.mean, 2.776 * 1.5811388 / std::sqrt(5.0), 1e-6);
    EXPECT_NEAR(bench::studentT975(29), 2.045, 1e-9);
    EXPECT_NEAR(bench::studentT975(120), 1.980, 0.002);
}

TEST(NetworkFlags, EachDiscoveryServerFlagTakesOneServerAndLeavesTheScenarioAlone) {
    CLI::App cli;
    swarm::dds::NetworkOptions network;
    std::string scenario;
    app::addNetworkFlags(cli, network);
    cli.add_option("scenario", scenario)->required();
    // As `swarm run` starts the world: the flags before the scenario.
    cli.parse("--discovery-server discovery-0:11811 --discovery-server discovery-1:11811 scenario.textproto",
              false);
    EXPECT_EQ(network.discoveryServers, (std::vector<std::string>{"discovery-0:11811", "discovery-1:11811"}));
    EXPECT_EQ(scenario, "scenario.textproto");
}
