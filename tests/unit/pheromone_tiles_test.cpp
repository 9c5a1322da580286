#include "swarm/dds/pheromone_tiles.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "swarm/world/pheromone_keeper.hpp"

using swarm::core::AreaGrid;
using swarm::core::Cell;
using swarm::core::PheromoneField;
using swarm::core::PheromoneParams;
using swarm::core::Vec2;
using swarm::dds::PheromoneAssembler;
using swarm::dds::SampleFault;
using swarm::dds::TileOutcome;
using swarm::world::PheromoneKeeper;

namespace {

/// Every cell of `a` and `b` equal to float precision (tiles carry floats).
void expectSameField(const PheromoneField& a, const PheromoneField& b) {
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    for (int r = 0; r < a.height(); ++r) {
        for (int c = 0; c < a.width(); ++c) {
            ASSERT_NEAR(a.at({r, c}), b.at({r, c}), 1e-6 * std::max(1.0, a.at({r, c}))) << r << ", " << c;
        }
    }
}

}  // namespace

TEST(PheromoneTiles, OnlyTilesHoldingPheromoneGoOutAndTheCopyIsTheField) {
    const AreaGrid area(70, 40, 1);  // 3 x 2 tiles of 32 cells, the last column and row smaller
    PheromoneField field(area);
    field.deposit({5.5, 5.5}, 1.0, area);
    field.deposit({68.5, 38.5}, 2.0, area);
    std::vector<bool> sent;
    auto tiles = swarm::dds::cutPheromoneTiles(field, 7, sent);
    ASSERT_EQ(tiles.size(), 2u);  // the first tile and the last; the four between hold none
    EXPECT_EQ(tiles[0].tile_id(), 0u);
    EXPECT_EQ(tiles[1].tile_id(), 5u);
    EXPECT_EQ(tiles[1].cols(), 6u);
    EXPECT_EQ(tiles[1].rows(), 8u);
    EXPECT_EQ(tiles[1].tick(), 7u);
    PheromoneAssembler copy(area);
    for (const auto& t : tiles) {
        EXPECT_EQ(copy.apply(t), TileOutcome::Applied);
    }
    expectSameField(copy.field(), field);
    EXPECT_EQ(copy.newestTick(), 7u);
}

TEST(PheromoneTiles, ATileThatLostItAllGoesOutOnceAsZerosAndOlderTilesAreIgnored) {
    const AreaGrid area(40, 40, 1);
    PheromoneField field(area);
    field.deposit({35.5, 35.5}, 1.0, area);
    std::vector<bool> sent;
    PheromoneAssembler copy(area);
    const auto first = swarm::dds::cutPheromoneTiles(field, 1, sent);
    ASSERT_EQ(first.size(), 1u);
    copy.apply(first[0]);
    PheromoneField empty(area);
    const auto cleared = swarm::dds::cutPheromoneTiles(empty, 2, sent);
    ASSERT_EQ(cleared.size(), 1u);
    EXPECT_EQ(copy.apply(cleared[0]), TileOutcome::Applied);
    EXPECT_DOUBLE_EQ(copy.field().total(), 0.0);
    EXPECT_TRUE(swarm::dds::cutPheromoneTiles(empty, 3, sent).empty());
    EXPECT_EQ(copy.apply(first[0]), TileOutcome::Stale);  // tick 1 after tick 2: late, not applied
    EXPECT_DOUBLE_EQ(copy.field().total(), 0.0);
}

TEST(PheromoneTiles, ATileThatDoesNotFitTheMapIsRefused) {
    const AreaGrid area(40, 40, 1);
    PheromoneField field(area);
    field.deposit({1.5, 1.5}, 1.0, area);
    std::vector<bool> sent;
    const auto good = swarm::dds::cutPheromoneTiles(field, 1, sent).front();
    PheromoneAssembler copy(area);
    auto wrongSize = good;
    wrongSize.map_width(41);
    auto wrongPlace = good;
    wrongPlace.origin_col(8);
    auto short_ = good;
    short_.levels().pop_back();
    auto negative = good;
    negative.levels()[3] = -1.0F;
    auto noSuchTile = good;
    noSuchTile.tile_id(4);
    for (const auto& bad : {wrongSize, wrongPlace, short_, negative, noSuchTile}) {
        EXPECT_EQ(copy.apply(bad), TileOutcome::Malformed);
    }
    EXPECT_DOUBLE_EQ(copy.field().total(), 0.0);
    EXPECT_EQ(copy.apply(good), TileOutcome::Applied);
}

TEST(PheromoneKeeper, DepositsOfATickAreLaidBeforeItsStepAsTheSimulatorLaysThem) {
    const AreaGrid area(20, 20, 1);
    const PheromoneParams params{1.0, 0.05, 0.2};
    PheromoneKeeper keeper(area, params);
    PheromoneField direct(area);
    const std::vector<std::vector<Vec2>> ticks = {
        {{3.5, 3.5}, {10.2, 4.9}}, {{3.9, 3.1}}, {{15.5, 15.5}, {4.5, 3.5}}};
    for (std::size_t t = 0; t < ticks.size(); ++t) {
        const long long tick = static_cast<long long>(t) + 1;
        for (std::size_t robot = 0; robot < ticks[t].size(); ++robot) {
            EXPECT_EQ(keeper.offer(static_cast<std::uint32_t>(robot), tick, ticks[t][robot], tick),
                      std::nullopt);
            direct.deposit(ticks[t][robot], params.depositPerTick, area);
        }
        direct.step(params, area);
        EXPECT_TRUE(keeper.stepThrough(tick, area));
        EXPECT_FALSE(keeper.stepThrough(tick, area));  // nothing left to step
        expectSameField(keeper.field(), direct);
    }
    EXPECT_EQ(keeper.lateDeposits(), 0u);
}

TEST(PheromoneKeeper, ALateDepositIsLaidAtTheNextStepAndCountedAndBadOnesAreRefused) {
    const AreaGrid area(20, 20, 1);
    PheromoneKeeper keeper(area, PheromoneParams{});
    keeper.stepThrough(5, area);
    EXPECT_EQ(keeper.offer(0, 4, {2.5, 2.5}, 6), std::nullopt);          // its tick stepped already: late
    EXPECT_EQ(keeper.offer(0, 4, {2.5, 2.5}, 6), SampleFault::BadTick);  // the same tick again
    EXPECT_EQ(keeper.offer(1, 7, {2.5, 2.5}, 6), SampleFault::BadTick);  // a tick the run has not reached
    EXPECT_EQ(keeper.offer(2, 5 - PheromoneKeeper::kLateTicks, {2.5, 2.5}, 6), SampleFault::BadTick);
    EXPECT_EQ(keeper.offer(3, 6, {std::nan(""), 2.5}, 6), SampleFault::NotFinite);
    EXPECT_EQ(keeper.offer(3, 6, {2.5, 25.0}, 6), SampleFault::OffMap);
    EXPECT_TRUE(keeper.stepThrough(6, area));
    EXPECT_EQ(keeper.lateDeposits(), 1u);
    EXPECT_GT(keeper.field().at({2, 2}), 0.0);
}
