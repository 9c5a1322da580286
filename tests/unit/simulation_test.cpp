#include "swarm/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "swarm/config/scenario.hpp"
#include "test_support.hpp"

using namespace swarm;

namespace {
config::ScenarioSpec load(const std::string& scenario, const config::Overrides& o = {}) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/" + scenario + ".textproto"), o);
    EXPECT_TRUE(spec) << spec.error();
    return std::move(spec).value();
}
}  // namespace

TEST(Simulation, SameSeedGivesBitIdenticalRuns) {
    config::ScenarioSpec spec = load("star_noisy");  // noise on: drops, range noise, delay
    spec.maxTicks = 300;
    const auto a = sim::runScenario(spec, {.recordSeries = true});
    const auto b = sim::runScenario(spec, {.recordSeries = true});
    ASSERT_EQ(a.finalPositions.size(), b.finalPositions.size());
    for (std::size_t i = 0; i < a.finalPositions.size(); ++i) {
        EXPECT_EQ(a.finalPositions[i].pos.x(), b.finalPositions[i].pos.x());
        EXPECT_EQ(a.finalPositions[i].pos.y(), b.finalPositions[i].pos.y());
    }
    EXPECT_EQ(record::summaryJson(a.summary), record::summaryJson(b.summary));
    ASSERT_EQ(a.series.size(), b.series.size());
    EXPECT_EQ(record::metricsCsvRow(a.series.back()), record::metricsCsvRow(b.series.back()));
}

TEST(Simulation, SampledMetricsAndPositionsAreTheExactOnesAtTheSampledTicks) {
    config::ScenarioSpec spec = load("star_noisy");
    spec.maxTicks = 200;
    const auto every = sim::runScenario(spec, {.recordSeries = true});
    const auto sampled = sim::runScenario(spec, {.recordSeries = true, .sampleEveryTicks = 7});
    ASSERT_GT(every.series.size(), sampled.series.size());
    const auto at = [&](int tick) {
        return std::find_if(every.series.begin(), every.series.end(),
                            [&](const record::TickSample& t) { return t.tick == tick; });
    };
    for (std::size_t k = 0; k < sampled.series.size(); ++k) {
        const record::TickSample& s = sampled.series[k];
        const bool last = k + 1 == sampled.series.size();
        EXPECT_TRUE(s.tick % 7 == 0 || last) << "tick " << s.tick;
        const auto exact = at(s.tick);
        ASSERT_NE(exact, every.series.end()) << "tick " << s.tick;
        EXPECT_EQ(record::metricsCsvRow(s), record::metricsCsvRow(*exact));
        const auto frame = static_cast<std::size_t>(exact - every.series.begin());
        ASSERT_EQ(sampled.frames[k].robots.size(), every.frames[frame].robots.size());
        for (std::size_t i = 0; i < sampled.frames[k].robots.size(); ++i) {
            EXPECT_EQ(sampled.frames[k].robots[i].pos, every.frames[frame].robots[i].pos);
        }
    }
    EXPECT_EQ(sampled.series.back().tick, every.series.back().tick);  // the last tick is always kept
    EXPECT_EQ(sampled.summary.sampleEveryTicks, 7);
    EXPECT_EQ(sampled.summary.final.coverageRate, every.summary.final.coverageRate);
    EXPECT_EQ(sampled.summary.final.entropy, every.summary.final.entropy);
}

TEST(Simulation, TheDefaultSamplingRecordsEveryTickUpToTwoThousandRobots) {
    EXPECT_EQ(sim::defaultSampleEveryTicks(47), 1);
    EXPECT_EQ(sim::defaultSampleEveryTicks(1999), 1);
    EXPECT_EQ(sim::defaultSampleEveryTicks(5000), 5);
    EXPECT_EQ(sim::defaultSampleEveryTicks(10000), 10);
    EXPECT_EQ(sim::defaultSampleEveryTicks(100000), 10);
}

TEST(Simulation, DifferentSeedsGiveDifferentRuns) {
    config::ScenarioSpec spec = load("circle");
    spec.seed = 1;
    const auto a = sim::runScenario(spec, {});
    spec.seed = 2;
    const auto b = sim::runScenario(spec, {});
    EXPECT_NE(a.finalPositions[0].pos, b.finalPositions[0].pos);
}

TEST(Simulation, FortySevenRobotsCoverTheCircleAndConverge) {
    // Benchmark No. 1. Over seeds 1..30 the coverage is 89.8 % +- 0.6 % (docs/results/table3.md);
    // 85 % leaves a margin of eight standard deviations.
    for (std::uint64_t seed : {1, 2, 3}) {
        config::ScenarioSpec spec = load("circle");
        spec.seed = seed;
        const auto run = sim::runScenario(spec, {});
        EXPECT_GE(run.summary.final.coverageRate, 0.85) << "seed " << seed;
        ASSERT_TRUE(run.summary.convergenceTick.has_value()) << "seed " << seed;
        EXPECT_LT(*run.summary.convergenceTick, spec.maxTicks);
        EXPECT_EQ(run.summary.final.robotsPerLevel[0], 0) << "a robot ended outside the area";
        EXPECT_GT(run.summary.final.entropyNormalized, 0.95);
    }
}

TEST(Simulation, RobotsSpreadFromAConcentratedStart) {
    config::ScenarioSpec spec = load("paper/p15");
    const sim::Simulation start(spec);
    const auto before = start.measure();
    const auto run = sim::runScenario(spec, {});
    EXPECT_GT(run.summary.final.nearestNeighbourMean, 2.0 * before.nearestNeighbourMean);
    EXPECT_GT(run.summary.final.coverageRate, before.coverageRate);
}

TEST(Simulation, ADiscReachingFarPastTheMapStartsEveryRobotOnTheMapAndTheRunEndsWithoutAFault) {
    // A disc of 1000 cells around the circle map's corner: most of it is beyond the map, and 1000 tries can
    // all miss the area. Such a robot once started where its last try fell, hundreds of cells off the map.
    config::Overrides small;
    small.agents = 40;
    small.maxTicks = 5;
    config::ScenarioSpec spec = load("circle", small);
    spec.placement.kind = config::Placement::Kind::Concentrated;
    spec.placement.radiusCells = 1000;
    spec.placement.centre = core::Vec2(0.5, 0.5);
    const sim::Simulation start(spec);
    for (const core::Robot& r : start.robots()) {
        EXPECT_EQ(core::positionFault(r.id(), r.position(), spec.map), std::nullopt);
    }
    const auto run = sim::runScenario(spec, {});
    EXPECT_EQ(run.fault, std::nullopt);
    EXPECT_EQ(run.summary.ticks, 5);
}

TEST(Simulation, LoneRobotThatNeverMovesConvergesAfterQTicks) {
    config::ScenarioSpec spec = load("circle");
    spec.agents = 1;
    spec.placement.kind = config::Placement::Kind::Explicit;
    spec.placement.positions = {{50, 50}};  // 45 cells from the edge: no force within d_max
    const auto run = sim::runScenario(spec, {});
    ASSERT_TRUE(run.summary.convergenceTick.has_value());
    EXPECT_EQ(*run.summary.convergenceTick, std::get<swarm::core::DvfParams>(spec.controller).historyMoves);
    EXPECT_DOUBLE_EQ(run.summary.totalDistance, 0.0);
}

TEST(Simulation, FailedRobotsLeaveTheSwarmAtTheirTick) {
    config::ScenarioSpec spec = load("circle");
    spec.failures = {{5, 3, {}}, {8, 0, {0, 1}}};
    sim::Simulation sim(spec);
    for (int t = 0; t < 4; ++t)
        sim.step();
    EXPECT_EQ(sim.aliveCount(), 47);
    sim.step();
    EXPECT_EQ(sim.aliveCount(), 44);
    for (int t = 0; t < 3; ++t)
        sim.step();
    EXPECT_FALSE(sim.alive(0));
    EXPECT_FALSE(sim.alive(1));
    EXPECT_LE(sim.aliveCount(), 42);
    EXPECT_GE(sim.aliveCount(), 42);
}

TEST(Simulation, APartitionLowersCoverageWhileItLastsAndCoverageRecoversAfterTheHeal) {
    const config::ScenarioSpec cut = load("partition");  // robots 0-9 cut off for ticks 20-200
    ASSERT_EQ(cut.partitions.size(), 1U);
    config::ScenarioSpec whole = cut;
    whole.partitions.clear();
    const record::RunRecord withCut = sim::runScenario(cut, {.recordSeries = true});
    const record::RunRecord without = sim::runScenario(whole, {.recordSeries = true});
    const auto coverageAt = [](const record::RunRecord& r, int tick) {
        return r.series.at(static_cast<std::size_t>(tick)).placement.coverageRate;
    };
    // Identical until the cut, since nothing differs before it.
    EXPECT_DOUBLE_EQ(coverageAt(withCut, 19), coverageAt(without, 19));
    // The two halves overlap while they cannot hear each other.
    EXPECT_LT(coverageAt(withCut, 199), coverageAt(without, 199) - 0.03);
    // After the heal they repel again: the final coverage is that of the uncut swarm, within 3 points.
    EXPECT_NEAR(withCut.summary.final.coverageRate, without.summary.final.coverageRate, 0.03);
    ASSERT_TRUE(withCut.summary.convergenceTick.has_value());
    EXPECT_GT(*withCut.summary.convergenceTick, 200);
    ASSERT_EQ(withCut.summary.partitions.size(), 1U);
    const record::PartitionEffect& effect = withCut.summary.partitions[0];
    EXPECT_DOUBLE_EQ(effect.coverageAtHeal, coverageAt(withCut, 200));
    ASSERT_TRUE(effect.recoveredTick.has_value());
    EXPECT_GT(*effect.recoveredTick, 200);
}

TEST(Simulation, ConvergenceIsOnlyCountedAfterTheLastScheduledChange) {
    config::ScenarioSpec spec = load("paper/p05");  // the area spreads at ticks 50, 100, 150
    const int startCells = spec.map.insideCount();
    sim::Simulation sim(spec);
    while (sim.step()) {
    }
    EXPECT_EQ(sim.areaVersion(), 3);
    EXPECT_GT(sim.area().insideCount(), startCells);
    ASSERT_TRUE(sim.convergenceTick().has_value());
    EXPECT_GE(*sim.convergenceTick(), 150);
}

TEST(Simulation, DensityDivisionDrawsMoreRobotsPerCellIntoTheDenseLevel) {
    config::ScenarioSpec spec = load("paper/p20");
    const auto run = sim::runScenario(spec, {});
    int cells[3] = {0, 0, 0};
    for (const auto level : spec.map.levels()) {
        ++cells[level];
    }
    const auto& perLevel = run.summary.final.robotsPerLevel;
    ASSERT_EQ(perLevel.size(), 3u);
    const double dense = static_cast<double>(perLevel[2]) / cells[2];
    const double sparse = static_cast<double>(perLevel[1]) / cells[1];
    EXPECT_GT(dense, 1.5 * sparse);
}

TEST(Simulation, SeriesHasOneSamplePerTickFromZero) {
    config::ScenarioSpec spec = load("circle");
    const auto run = sim::runScenario(spec, {.recordSeries = true});
    ASSERT_EQ(static_cast<int>(run.series.size()), run.summary.ticks + 1);
    for (std::size_t t = 0; t < run.series.size(); ++t) {
        EXPECT_EQ(run.series[t].tick, static_cast<int>(t));
    }
    EXPECT_DOUBLE_EQ(run.series.front().totalDistance, 0.0);
    EXPECT_DOUBLE_EQ(run.series.back().totalDistance, run.summary.totalDistance);
}
