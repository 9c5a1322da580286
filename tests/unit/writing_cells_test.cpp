// Which cells a process writes its robots' beacons on, and when a robot that changed cell stops writing on
// the one it left (agent::WritingCells, docs/dds.md "Traffic that scales with neighbours").
#include <gtest/gtest.h>

#include "swarm/agent/beacon_links.hpp"

namespace {

using swarm::agent::Cell;
using swarm::agent::WritingCells;

constexpr long long kSecond = 1'000'000'000;

TEST(WritingCells, ARobotWritesOnItsCellAndRobotsInOneCellShareIt) {
    WritingCells cells(3);
    cells.place(0, {2, 3});
    cells.place(1, {2, 3});
    cells.place(2, {4, 3});
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{2, 3}}));
    EXPECT_EQ(cells.cells(), (std::set<Cell>{{2, 3}, {4, 3}})) << "one writer per cell, not per robot";
}

TEST(WritingCells, TheCellLeftIsWrittenUntilTheNewWriterHasBeenQuietForTheHandover) {
    WritingCells cells(1);
    cells.place(0, {2, 3});
    cells.observe({2, 3}, 4, 0);
    cells.place(0, {3, 3});
    cells.observe({3, 3}, 1, 10 * kSecond);  // made: only our own reader
    cells.settle(10 * kSecond + kSecond / 2);
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{3, 3}, {2, 3}}));
    cells.observe({3, 3}, 3, 10 * kSecond + 8 * kSecond / 10);  // two neighbours matched it
    cells.settle(11 * kSecond + kSecond / 2);
    EXPECT_EQ(cells.cellsOf(0).size(), 2u) << "0.7 s since the last match: discovery may still be going on";
    cells.settle(11 * kSecond + 8 * kSecond / 10);
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{3, 3}}));
    EXPECT_EQ(cells.cells(), (std::set<Cell>{{3, 3}}));
}

TEST(WritingCells, IntoACellWhereASiblingWritesTheHandoverEndsAtOnce) {
    WritingCells cells(2);
    cells.place(0, {2, 3});
    cells.place(1, {3, 3});
    cells.observe({2, 3}, 5, 0);
    cells.observe({3, 3}, 6, 0);
    cells.place(0, {3, 3});
    cells.settle(20 * kSecond);
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{3, 3}})) << "its writer was discovered long ago";
    EXPECT_EQ(cells.cells(), (std::set<Cell>{{3, 3}}));
}

TEST(WritingCells, BackIntoTheCellJustLeftItsWriterIsTheRobotsAgain) {
    WritingCells cells(1);
    cells.place(0, {2, 3});
    cells.observe({2, 3}, 4, 0);
    cells.place(0, {3, 3});
    cells.observe({3, 3}, 1, 5 * kSecond);
    cells.place(0, {2, 3});  // a robot on the border, stepping back
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{2, 3}, {3, 3}}));
    cells.settle(5 * kSecond + 1);
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{2, 3}})) << "the old writer is matched and quiet";
}

TEST(WritingCells, AThirdCellBeforeTheHandoverEndedDropsTheFirst) {
    WritingCells cells(1);
    cells.place(0, {1, 1});
    cells.place(0, {2, 1});
    cells.place(0, {3, 1});
    EXPECT_EQ(cells.cellsOf(0), (std::vector<Cell>{{3, 1}, {2, 1}}));
    EXPECT_EQ(cells.cells(), (std::set<Cell>{{2, 1}, {3, 1}}));
}

}  // namespace
