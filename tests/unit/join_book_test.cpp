#include "swarm/world/join_book.hpp"

#include <gtest/gtest.h>

namespace swarm::world {
namespace {

TEST(JoinBook, AgentsWithoutAnIdGetTheLowestFreeOne) {
    JoinBook book;
    EXPECT_EQ(book.join(1, "a"), 1u);
    EXPECT_EQ(book.join(-1, "b"), 0u);
    EXPECT_EQ(book.join(-1, "c"), 2u);
    EXPECT_EQ(book.joinedCount(), 3u);
}

TEST(JoinBook, AnAgentThatAsksAgainGetsTheIdItWasGiven) {
    JoinBook book;
    EXPECT_EQ(book.join(-1, "host:10:1"), 0u);
    EXPECT_EQ(book.join(-1, "host:11:1"), 1u);
    EXPECT_EQ(book.join(-1, "host:10:1"), 0u);
    EXPECT_EQ(book.joinedCount(), 2u);
}

TEST(JoinBook, ARestoredBookAnswersAsTheOneItWasSavedFrom) {
    JoinBook before;
    before.join(-1, "p");
    before.join(5, "q");
    JoinBook after(before.idsByToken());
    EXPECT_EQ(after.join(-1, "q"), 5u) << "a join the world answered before it died";
    EXPECT_EQ(after.join(-1, "r"), 1u) << "0 and 5 are taken";
    EXPECT_EQ(after.missing(3), (std::vector<std::uint32_t>{2}));
}

TEST(JoinBook, MissingListsTheExpectedIdsThatHaveNotJoined) {
    JoinBook book;
    book.join(0, "a");
    book.join(3, "b");
    book.join(7, "c");  // beyond the expected count: joined, but not one of the expected
    EXPECT_EQ(book.missing(5), (std::vector<std::uint32_t>{1, 2, 4}));
    EXPECT_TRUE(book.missing(1).empty());
}

TEST(JoinBook, ARepeatedRequestForTheSameIdCountsOnce) {
    JoinBook book;
    book.join(4, "a");
    book.join(4, "b");
    EXPECT_EQ(book.joinedCount(), 1u);
}

TEST(JoinBook, TheJoinTimeoutGrowsWithTheSwarm) {
    EXPECT_DOUBLE_EQ(defaultJoinTimeoutSeconds(0), 20.0);
    EXPECT_GT(defaultJoinTimeoutSeconds(300), defaultJoinTimeoutSeconds(100));
}

TEST(JoinBook, ListIdsNamesTheFirstFewAndCountsTheRest) {
    EXPECT_EQ(listIds({}), "");
    EXPECT_EQ(listIds({3, 17, 42}), "3, 17, 42");
    EXPECT_EQ(listIds({1, 2, 3, 4}, 2), "1, 2 and 2 more");
}

}  // namespace
}  // namespace swarm::world
