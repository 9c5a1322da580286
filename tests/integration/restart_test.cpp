// When a process of a run dies: the launcher's answer and what the record says (docs/dds.md, "When a
// process dies"). Each test on its own DDS domain.
#include <gtest/gtest.h>

#include "swarm/record/run_record.hpp"
#include "test_processes.hpp"

using namespace swarm_test;

namespace {

/// How many times `needle` occurs in `text`.
std::size_t occurrences(const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
        ++n;
    }
    return n;
}

/// `text` without a last line that has no newline yet (a row being written).
std::string wholeLines(const std::string& text) {
    const auto end = text.rfind('\n');
    return end == std::string::npos ? "" : text.substr(0, end + 1);
}

/// Lines of metrics.csv so far.
std::size_t rows(const fs::path& metrics) {
    return occurrences(readAll(metrics), "\n");
}

}  // namespace

TEST(ProcessDeath, AKilledMonitorIsRestartedAndContinuesTheRecordWithTheGapStated) {
    const fs::path dir = scratch("monitor-restart");
    std::string log;
    const pid_t pid = startCircleRun(dir, 12, 78, "shm", log);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (rows(run / "metrics.csv") < 30 && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(50ms);
    }
    const std::string before = wholeLines(readAll(run / "metrics.csv"));
    const auto monitors = processesWith({"swarm-monitor", "--domain 78"});
    ASSERT_EQ(monitors.size(), 1u);
    kill(monitors[0], SIGKILL);

    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    EXPECT_NE(readAll(dir / "swarm.log").find("restarting it"), std::string::npos) << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "monitor_restarts"), 1) << summary;
    EXPECT_GT(jsonNumber(summary, "ticks_missing"), 0) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // The same coverage as the run that was not disturbed (36.31 % with this seed; swarm sim 36.32 %).
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.01) << summary;

    // What the first monitor wrote is kept as it was, and the record reads back whole.
    const std::string after = readAll(run / "metrics.csv");
    EXPECT_EQ(after.substr(0, before.size()), before);
    const auto back = swarm::record::readRunDirectory(run.string());
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().frames.size(), back.value().series.size());
    const std::string events = readAll(run / "events.log");
    EXPECT_EQ(occurrences(events, "monitor restarted restarts=1"), 1u) << events;
    EXPECT_EQ(occurrences(events, " run id="), 1u) << events;
    EXPECT_EQ(occurrences(events, " join agent="), 12u) << events;  // nobody joined twice
    EXPECT_FALSE(fs::exists(run / "monitor.state"));
    EXPECT_TRUE(processesWith({"--domain 78"}).empty());
}
