#include "swarm/record/run_journal.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "swarm/config/scenario.hpp"
#include "swarm/monitor/checkpoint.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm;

namespace {

record::RunRecord p05Run() {
    auto spec = config::loadScenario(test::sourcePath("scenarios/paper/p05.textproto"));  // 3 area changes
    EXPECT_TRUE(spec) << spec.error();
    return sim::runScenario(spec.value(), {.recordSeries = true});
}

/// A journal of the first `ticks` samples of `run`, as a monitor writes it (frame, then row).
void journalUntil(const record::RunRecord& run, std::size_t ticks, const std::filesystem::path& dir) {
    auto journal = record::RunJournal::create(dir.string());
    ASSERT_TRUE(journal) << journal.error();
    std::size_t nextArea = 0;
    for (std::size_t k = 0; k < ticks; ++k) {
        while (nextArea < run.areas.size() && run.areas[nextArea].tick <= run.series[k].tick) {
            ASSERT_TRUE(journal.value().appendArea(run.areas[nextArea++]));
        }
        ASSERT_TRUE(journal.value().appendFrame(run.frames[k]));
        ASSERT_TRUE(journal.value().appendSample(run.series[k]));
        ASSERT_TRUE(journal.value().appendEvent("tick=" + std::to_string(run.series[k].tick)));
    }
    ASSERT_TRUE(journal.value().flush());
}

void appendBytes(const std::filesystem::path& file, const std::string& bytes) {
    std::ofstream out(file, std::ios::app | std::ios::binary);
    out << bytes;
}

}  // namespace

TEST(RunJournal, AResumedRecordHoldsEveryWholeSampleAndDropsWhatAKillCutOff) {
    const record::RunRecord run = p05Run();
    ASSERT_GT(run.series.size(), 160U);
    ASSERT_EQ(run.frames.size(), run.series.size());
    const auto dir = test::scratchDir("journal-cut");
    journalUntil(run, 160, dir);
    // The kill came while the next tick was being written: half its frame, half a row, half an event.
    appendBytes(dir / "positions.bin", std::string(record::kPositionRecordBytes * 3 + 7, '\x01'));
    appendBytes(dir / "metrics.csv", "160,0.3");
    appendBytes(dir / "events.log", "tick=1");

    record::RunRecord prefix;
    auto journal = record::RunJournal::resume(dir.string(), prefix);
    ASSERT_TRUE(journal) << journal.error();
    ASSERT_EQ(prefix.series.size(), 160U);
    EXPECT_EQ(prefix.series.back().tick, run.series[159].tick);
    ASSERT_EQ(prefix.frames.size(), 160U);
    EXPECT_EQ(prefix.frames.back().robots.size(), run.frames[159].robots.size());
    ASSERT_EQ(prefix.areas.size(), 4U);  // the last change is at tick 150
    EXPECT_EQ(prefix.areas[3].grid.insideCount(), run.areas[3].grid.insideCount());
    ASSERT_EQ(prefix.events.size(), 160U);
    EXPECT_EQ(prefix.events.back(), "tick=" + std::to_string(run.series[159].tick));

    // Appending goes on from there, and the whole reads back as one record.
    ASSERT_TRUE(journal.value().appendFrame(run.frames[160]));
    ASSERT_TRUE(journal.value().appendSample(run.series[160]));
    ASSERT_TRUE(journal.value().flush());
    ASSERT_TRUE(record::writeRunEnd(run, dir.string()));
    const auto back = record::readRunDirectory(dir.string());
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().series.size(), 161U);
    EXPECT_EQ(back.value().frames.size(), 161U);
    EXPECT_NEAR(back.value().series.back().placement.coverageRate, run.series[160].placement.coverageRate,
                1e-12);
}

TEST(RunJournal, ResumingWhereNoRecordIsStartsAnEmptyOne) {
    const auto dir = test::scratchDir("journal-none");
    record::RunRecord prefix;
    prefix.events = {"left over"};
    auto journal = record::RunJournal::resume(dir.string(), prefix);
    ASSERT_TRUE(journal) << journal.error();
    EXPECT_TRUE(prefix.series.empty());
    EXPECT_TRUE(prefix.events.empty());
    EXPECT_TRUE(std::filesystem::exists(dir / "metrics.csv"));
}

TEST(RunJournal, AMetricsRowThatIsNotOneStopsTheResumeWithTheLineNamed) {
    const auto dir = test::scratchDir("journal-bad");
    journalUntil(p05Run(), 3, dir);
    appendBytes(dir / "metrics.csv", "not,a,row\n");
    record::RunRecord prefix;
    const auto journal = record::RunJournal::resume(dir.string(), prefix);
    ASSERT_FALSE(journal);
    EXPECT_NE(journal.error().find("metrics.csv:5: not a metrics row"), std::string::npos) << journal.error();
}

TEST(RunJournal, TicksWithoutASampleAreCounted) {
    std::vector<record::TickSample> series(4);
    series[0].tick = 0;
    series[1].tick = 1;
    series[2].tick = 7;  // 2..6 missing
    series[3].tick = 8;
    EXPECT_EQ(record::ticksMissing(series), 5);
    EXPECT_EQ(record::ticksMissing({}), 0);
}

TEST(MonitorCheckpoint, ReadsBackWhatWasSaved) {
    const auto dir = test::scratchDir("checkpoint");
    monitor::Checkpoint c;
    c.runId = "run-d5-42";
    c.bootNs = 1797463775820467177LL;
    c.restarts = 2;
    c.allJoinedSeconds = 3.25;
    c.convergenceTick = 81;
    c.beaconsAtMonitor = 12345;
    c.inRangeExpected = 900;
    c.inRangeHeard = 899;
    c.refusedAtMonitor[static_cast<int>(dds::SampleFault::ForeignState)] = 108;
    c.betweenNodes[{"node-2", "node-1"}] = {40, 39};
    c.betweenNodes[{"node-1", "node-1"}] = {50, 50};
    const std::string path = monitor::checkpointPath(dir.string());
    ASSERT_TRUE(monitor::saveCheckpoint(c, path));
    const auto back = monitor::loadCheckpoint(path);
    ASSERT_TRUE(back) << back.error();
    ASSERT_TRUE(back.value().has_value());
    const monitor::Checkpoint& b = *back.value();
    EXPECT_EQ(b.runId, c.runId);
    EXPECT_EQ(b.bootNs, c.bootNs);
    EXPECT_EQ(b.restarts, 2);
    EXPECT_EQ(b.allJoinedSeconds, 3.25);
    EXPECT_EQ(b.convergenceTick, 81);
    EXPECT_EQ(b.beaconsAtMonitor, 12345U);
    EXPECT_EQ(b.inRangeHeard, 899U);
    EXPECT_EQ(b.refusedAtMonitor, c.refusedAtMonitor);
    ASSERT_EQ(b.betweenNodes.size(), 2u);
    EXPECT_EQ(b.betweenNodes.at({"node-2", "node-1"}).expected, 40u);
    EXPECT_EQ(b.betweenNodes.at({"node-2", "node-1"}).heard, 39u);
    EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(MonitorCheckpoint, NoneIsNothingAndAMalformedOneIsAnErrorNamingTheLine) {
    const auto dir = test::scratchDir("checkpoint-bad");
    const std::string path = monitor::checkpointPath(dir.string());
    const auto none = monitor::loadCheckpoint(path);
    ASSERT_TRUE(none);
    EXPECT_FALSE(none.value().has_value());
    std::ofstream(path) << "swarm-monitor-checkpoint 1\nrun_id r\nrestarts lots\n";
    const auto bad = monitor::loadCheckpoint(path);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("monitor.state:3: not a line of a monitor checkpoint: restarts lots"),
              std::string::npos)
        << bad.error();
    for (const char* line :
         {"between_nodes node-1 node-2 5 6", "between_nodes no/de node-2 5 4", "between_nodes node-1 5 4"}) {
        std::ofstream(path) << "swarm-monitor-checkpoint 1\nrun_id r\n" << line << "\n";
        EXPECT_FALSE(monitor::loadCheckpoint(path)) << line << ": more heard than expected, or no node name";
    }
}
