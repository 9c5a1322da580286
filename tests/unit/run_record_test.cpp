#include "swarm/record/run_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/rng.hpp"
#include "swarm/record/run_journal.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm;

TEST(RunRecord, ARunDirectoryReadsBackWithEveryFrameAndAreaVersion) {
    auto spec =
        config::loadScenario(test::sourcePath("scenarios/paper/p05.textproto"));  // the area grows 3 times
    ASSERT_TRUE(spec) << spec.error();
    const record::RunRecord run = sim::runScenario(spec.value(), {.recordSeries = true});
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
    ASSERT_TRUE(
        record::writeRunDirectory(sim::runScenario(spec.value(), {.recordSeries = true}), dir.string()));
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

// Found by bench/fuzz.sh (run_record): "agents": 6.1e14 was cast to int (undefined behaviour), and a
// summary without r_cov or tick_ms was read as 8 cells and 100 ms without a word.
TEST(RunRecord, ASummaryWithCountsOutOfRangeOrFieldsMissingIsRefusedByName) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(spec);
    const auto dir = test::scratchDir("bad-summary");
    ASSERT_TRUE(
        record::writeRunDirectory(sim::runScenario(spec.value(), {.recordSeries = true}), dir.string()));
    std::ifstream in(dir / "summary.json");
    const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto readWith = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        std::ofstream(dir / "summary.json") << text;
        return record::readRunDirectory(dir.string());
    };
    const auto huge = readWith("\"agents\": 47", "\"agents\": 6.1192e+14");
    ASSERT_FALSE(huge);
    EXPECT_NE(huge.error().find("\"agents\" = 611920000000000.000000 is not allowed"), std::string::npos)
        << huge.error();
    const auto fraction = readWith("\"agents\": 47", "\"agents\": 4.5");
    ASSERT_FALSE(fraction);
    const auto noRCov = readWith("\"r_cov\"", "\"r_cov_gone\"");
    ASSERT_FALSE(noRCov);
    EXPECT_NE(noRCov.error().find("summary.json: \"r_cov\" is missing"), std::string::npos) << noRCov.error();
    const auto noCoverage = readWith("\"coverage_rate\"", "\"coverage_gone\"");
    ASSERT_FALSE(noCoverage) << "the bench reads its figures from here: a missing one is not a 0";
    EXPECT_NE(noCoverage.error().find("\"coverage_rate\" is missing"), std::string::npos)
        << noCoverage.error();
    const auto noConvergence = readWith("\"convergence_tick\"", "\"convergence_gone\"");
    ASSERT_FALSE(noConvergence);
    EXPECT_NE(noConvergence.error().find("\"convergence_tick\" is missing"), std::string::npos);
    const auto negativeTick = readWith("\"convergence_tick\": ", "\"convergence_tick\": -");
    ASSERT_FALSE(negativeTick);
    EXPECT_TRUE(readWith("\"agents\": 47", "\"agents\": 47")) << "the unchanged summary still reads";
}

TEST(RunRecord, TheSummaryReadsBackWithItsFinalFiguresAndANullConvergenceIsNone) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(spec);
    const record::RunRecord run = sim::runScenario(spec.value(), {.recordSeries = true});
    ASSERT_TRUE(run.summary.convergenceTick);
    const auto dir = test::scratchDir("figures");
    ASSERT_TRUE(record::writeRunDirectory(run, dir.string()));
    const auto back = record::readRunDirectory(dir.string());
    ASSERT_TRUE(back) << back.error();
    const record::RunSummary& s = back.value().summary;
    EXPECT_EQ(s.alive, run.summary.alive);
    EXPECT_EQ(s.convergenceTick, run.summary.convergenceTick);
    EXPECT_DOUBLE_EQ(s.final.coverageRate, run.summary.final.coverageRate);
    EXPECT_DOUBLE_EQ(s.final.entropy, run.summary.final.entropy);
    EXPECT_DOUBLE_EQ(s.final.entropyNormalized, run.summary.final.entropyNormalized);
    EXPECT_DOUBLE_EQ(s.totalDistance, run.summary.totalDistance);

    record::RunRecord unconverged = run;
    unconverged.summary.convergenceTick.reset();
    const auto other = test::scratchDir("unconverged");
    ASSERT_TRUE(record::writeRunDirectory(unconverged, other.string()));
    const auto again = record::readRunDirectory(other.string());
    ASSERT_TRUE(again) << again.error();
    EXPECT_FALSE(again.value().summary.convergenceTick);
}

namespace {

/// The records' number format by its definition, with printf and strtod: the shortest %g form, from 6
/// significant digits up, that reads back as v.
std::string shortestGeneralFromSixDigits(double v) {
    char text[40];
    for (int precision = 6; precision <= 17; ++precision) {
        std::snprintf(text, sizeof text, "%.*g", precision, v);
        if (std::strtod(text, nullptr) == v) {
            break;
        }
    }
    return text;
}

}  // namespace

TEST(RunRecord, NumbersAreWrittenInTheShortestGeneralFormFromSixDigitsThatReadsBack) {
    // Positions as runs make them, and numbers at the edges of the format: whole numbers, short decimals,
    // powers of two (where the gap between doubles changes), the very small and the very large.
    std::vector<double> values{0.0,     -0.0,      1.0,   100.0, 123456.0, 1234567.0,
                               1e21,    0.1,       0.25,  1e-7,  5e-324,   1.7976931348623157e308,
                               123.456, 2.0 / 3.0, -7.125};
    for (int e = -60; e <= 60; ++e) {
        values.push_back(std::ldexp(1.0, e));
        values.push_back(std::nextafter(std::ldexp(1.0, e), 0.0));
    }
    core::Rng rng(5, 0);
    for (int i = 0; i < 20000; ++i) {
        values.push_back(rng.uniform(-10, 4106));
        values.push_back(std::round(rng.uniform(0, 4096) * 1000) / 1000);
    }
    record::RunRecord run;
    for (std::size_t i = 0; i + 1 < values.size(); i += 2) {
        run.finalPositions.push_back({static_cast<std::uint32_t>(i), {values[i], values[i + 1]}});
    }
    const auto dir = test::scratchDir("numbers");
    ASSERT_TRUE(record::writeRunEnd(run, dir.string()));
    std::ifstream in(dir / "final_positions.csv");
    std::string line;
    std::getline(in, line);  // header
    for (const record::RobotPosition& p : run.finalPositions) {
        ASSERT_TRUE(std::getline(in, line));
        EXPECT_EQ(line, std::to_string(p.id) + ',' + shortestGeneralFromSixDigits(p.pos.x()) + ',' +
                            shortestGeneralFromSixDigits(p.pos.y()));
    }
}
