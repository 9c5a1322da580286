#include "swarm/record/run_record.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "swarm/config/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm;

TEST(RunRecord, ARunDirectoryReadsBackWithEveryFrameAndAreaVersion) {
    auto spec =
        config::loadScenario(test::sourcePath("scenarios/paper/p05.textproto"));  // the area grows 3 times
    ASSERT_TRUE(spec) << spec.error();
    const record::RunRecord run = sim::runScenario(spec.value(), true);
    const auto dir = test::scratchDir("run");
    ASSERT_TRUE(record::writeRunDirectory(run, dir.string()));
    EXPECT_EQ(std::filesystem::file_size(dir / "positions.bin"),
              run.frames.size() * run.frames.front().robots.size() * record::kPositionRecordBytes);

    const auto back = record::readRunDirectory(dir.string());
    ASSERT_TRUE(back) << back.error();
    const record::RunRecord& r = back.value();
    EXPECT_EQ(r.summary.scenario, "p05-star");
    EXPECT_DOUBLE_EQ(r.summary.rCovCells, run.summary.rCovCells);
    ASSERT_EQ(r.series.size(), run.series.size());
    EXPECT_NEAR(r.series.back().placement.coverageRate, run.series.back().placement.coverageRate, 1e-9);
    ASSERT_EQ(r.frames.size(), run.frames.size());
    const auto& last = run.frames.back();
    ASSERT_EQ(r.frames.back().robots.size(), last.robots.size());
    for (std::size_t i = 0; i < last.robots.size(); ++i) {
        EXPECT_EQ(r.frames.back().robots[i].id, last.robots[i].id);
        EXPECT_NEAR(r.frames.back().robots[i].pos.x(), last.robots[i].pos.x(), 1e-4);  // stored as float
        EXPECT_NEAR(r.frames.back().robots[i].pos.y(), last.robots[i].pos.y(), 1e-4);
        EXPECT_EQ(r.frames.back().robots[i].converged, last.robots[i].converged);
    }
    ASSERT_EQ(r.areas.size(), 4U);
    EXPECT_EQ(r.areas[3].tick, 150);
    EXPECT_EQ(r.areas[3].grid.insideCount(), run.areas[3].grid.insideCount());
}

TEST(RunRecord, ATruncatedPositionsFileIsReportedByName) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(spec);
    const auto dir = test::scratchDir("cut");
    ASSERT_TRUE(record::writeRunDirectory(sim::runScenario(spec.value(), true), dir.string()));
    std::filesystem::resize_file(dir / "positions.bin", 30);
    const auto back = record::readRunDirectory(dir.string());
    ASSERT_FALSE(back);
    EXPECT_NE(back.error().find("positions.bin: 30 bytes is not a whole number of 20-byte records"),
              std::string::npos)
        << back.error();
    const auto missing = record::readRunDirectory((dir / "nothing").string());
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("is " + (dir / "nothing").string() + " a run directory?"),
              std::string::npos)
        << missing.error();
}
