#include "swarm/world/join_book.hpp"

#include <gtest/gtest.h>

#include "swarm/dds_process/join_timeout.hpp"

namespace swarm::world {
namespace {

/// A participant's key, distinct per `n`.
dds::SenderKey participant(std::uint8_t n) {
    dds::SenderKey key{};
    key.fill(n);
    return key;
}

/// Robot id of an answer that must be a grant.
std::uint32_t grantedId(const JoinBook::Answer& answer) {
    EXPECT_TRUE(std::holds_alternative<Grant>(answer)) << "the join waits";
    return std::holds_alternative<Grant>(answer) ? std::get<Grant>(answer).id : 999u;
}

/// A book, with participants 1..9 on the domain.
class JoinBookTest : public ::testing::Test {
  protected:
    JoinBookTest() {
        for (std::uint8_t n = 1; n < 10; ++n) {
            presence.arrived(participant(n));
        }
    }
    dds::Presence presence;
    JoinBook book;
};

TEST_F(JoinBookTest, AgentsWithoutAnIdGetTheLowestFreeOne) {
    EXPECT_EQ(grantedId(book.ask(1, "a", participant(1), presence)), 1u);
    EXPECT_EQ(grantedId(book.ask(-1, "b", participant(2), presence)), 0u);
    EXPECT_EQ(grantedId(book.ask(-1, "c", participant(3), presence)), 2u);
    EXPECT_EQ(book.joinedCount(), 3u);
}

TEST_F(JoinBookTest, AJoinForNoRobotInParticularIsRefusedWhenEveryRobotOfTheRunIsHeld) {
    EXPECT_EQ(grantedId(book.ask(-1, "a", participant(1), presence, 2)), 0u);
    EXPECT_EQ(grantedId(book.ask(1, "b", participant(2), presence, 2)), 1u);
    const JoinBook::Answer extra = book.ask(-1, "stranger", participant(3), presence, 2);
    ASSERT_TRUE(std::holds_alternative<NoneFree>(extra)) << "it would have been robot 2 of a run of 2";
    EXPECT_EQ(std::get<NoneFree>(extra).robots, 2u);
    EXPECT_EQ(book.joinedCount(), 2u);
    EXPECT_EQ(book.waitingCount(), 0u);
    EXPECT_EQ(grantedId(book.ask(-1, "a", participant(1), presence, 2)), 0u)
        << "asking again is no new robot";
    EXPECT_EQ(grantedId(book.ask(-1, "c", participant(3), presence)), 2u)
        << "while the run takes as many as join, there is no count to keep to";
}

TEST_F(JoinBookTest, ARobotsHolderTellsHowManyOfItsStartNeighboursItHearsAndNobodyElseCan) {
    grantedId(book.ask(-1, "a", participant(1), presence));
    grantedId(book.ask(-1, "b", participant(2), presence));
    EXPECT_EQ(book.readyCount(false), 0u);
    EXPECT_EQ(book.notReady(false), "0 (start not known yet), 1 (start not known yet)");
    EXPECT_TRUE(book.update("a", participant(1), {3, 3}));
    EXPECT_TRUE(book.update("b", participant(2), {4, 1}));
    EXPECT_FALSE(book.update("b", participant(3), {4, 4})) << "a replayed token is a join, not a report";
    EXPECT_FALSE(book.update("c", participant(3), {0, 0})) << "nobody's robot";
    EXPECT_EQ(book.readyCount(false), 1u);
    EXPECT_EQ(book.notReady(false), "1 (hears 1 of 4)");
    EXPECT_TRUE(book.update("b", participant(2), {4, 4}));
    EXPECT_EQ(book.readyCount(false), 2u);
    EXPECT_EQ(book.notReady(false), "");
}

TEST_F(JoinBookTest, AwaitingTheMonitorARobotIsReadyOnceItAlsoSaysTheMonitorHearsIt) {
    grantedId(book.ask(-1, "a", participant(1), presence));
    grantedId(book.ask(-1, "b", participant(2), presence));
    book.update("a", participant(1), {3, 3, true});
    book.update("b", participant(2), {2, 2, false});
    EXPECT_EQ(book.readyCount(false), 2u) << "without --await-monitor the monitor is not waited for";
    EXPECT_EQ(book.readyCount(true), 1u);
    EXPECT_EQ(book.notReady(true), "1 (not heard by the monitor)");
    book.update("b", participant(2), {2, 1, true});
    EXPECT_EQ(book.notReady(true), "1 (hears 1 of 2)") << "its neighbours are said first";
    book.update("b", participant(2), {2, 2, true});
    EXPECT_EQ(book.readyCount(true), 2u);
}

TEST_F(JoinBookTest, ARobotTakenOverByANewProcessHearsNothingUntilThatOneSays) {
    grantedId(book.ask(0, "a", participant(1), presence));
    book.update("a", participant(1), {2, 2});
    presence.left(participant(1));
    EXPECT_EQ(grantedId(book.ask(0, "a2", participant(2), presence)), 0u);
    EXPECT_EQ(book.readyCount(false), 0u);
    EXPECT_FALSE(book.update("a", participant(1), {2, 2})) << "the process that held it has gone";
}

TEST_F(JoinBookTest, OnlyTheParticipantThatJoinedAsARobotSpeaksForIt) {
    grantedId(book.ask(-1, "a", participant(1), presence));
    EXPECT_EQ(book.speaksFor(0, participant(1)), std::nullopt);
    EXPECT_EQ(book.speaksFor(0, participant(2)), dds::SampleFault::Impersonation);
    EXPECT_EQ(book.speaksFor(1, participant(1)), dds::SampleFault::UnknownId);
}

TEST_F(JoinBookTest, AnAgentThatAsksAgainGetsTheIdItWasGiven) {
    EXPECT_EQ(grantedId(book.ask(-1, "host:10:1", participant(1), presence)), 0u);
    EXPECT_EQ(grantedId(book.ask(-1, "host:11:1", participant(2), presence)), 1u);
    EXPECT_EQ(grantedId(book.ask(-1, "host:10:1", participant(1), presence)), 0u);
    EXPECT_EQ(book.joinedCount(), 2u);
}

TEST_F(JoinBookTest, AnIdHeldByAParticipantStillOnTheDomainCannotBeTakenOver) {
    EXPECT_EQ(grantedId(book.ask(3, "robot", participant(1), presence)), 3u);
    const JoinBook::Answer claim = book.ask(3, "intruder", participant(2), presence);
    ASSERT_TRUE(std::holds_alternative<Held>(claim));
    EXPECT_EQ(std::get<Held>(claim).id, 3u);
    EXPECT_EQ(std::get<Held>(claim).holder, participant(1));
    const JoinBook::Answer replay = book.ask(-1, "robot", participant(2), presence);
    EXPECT_TRUE(std::holds_alternative<Held>(replay))
        << "the holder's token, replayed by another participant";
    EXPECT_EQ(book.waitingCount(), 2u);
    EXPECT_TRUE(book.grantFreed(presence).empty());
    ASSERT_EQ(book.granted().size(), 1u);
    EXPECT_EQ(book.granted()[0].participant, participant(1)) << "robot 3 is still the first one's";
}

TEST_F(JoinBookTest, AWaitingJoinIsGrantedOnceTheHolderHasLeft) {
    book.ask(3, "killed", participant(1), presence);
    EXPECT_TRUE(std::holds_alternative<Held>(book.ask(3, "restarted", participant(2), presence)));
    EXPECT_TRUE(std::holds_alternative<Held>(book.ask(3, "third", participant(4), presence)));
    presence.left(participant(1));
    const std::vector<Grant> freed = book.grantFreed(presence);
    ASSERT_EQ(freed.size(), 1u) << "the first to ask; the other waits on the new holder";
    EXPECT_EQ(freed[0].id, 3u);
    EXPECT_EQ(freed[0].token, "restarted");
    EXPECT_EQ(freed[0].participant, participant(2));
    EXPECT_EQ(book.waitingCount(), 1u);
    EXPECT_EQ(book.joinedCount(), 1u);
    EXPECT_EQ(grantedId(book.ask(-1, "restarted", participant(2), presence)), 3u);
}

TEST(JoinBook, AHolderThatWasNeverSeenOnTheDomainDoesNotHoldItsId) {
    JoinBook book;
    dds::Presence presence;
    presence.arrived(participant(2));
    book.ask(3, "gone-before-it-was-seen", participant(1), presence);
    EXPECT_EQ(grantedId(book.ask(3, "restarted", participant(2), presence)), 3u);
    EXPECT_EQ(book.joinedCount(), 1u);
}

TEST_F(JoinBookTest, ARequestThatAsksAgainWhileWaitingWaitsOnce) {
    book.ask(3, "a", participant(1), presence);
    book.ask(3, "b", participant(2), presence);
    book.ask(3, "b", participant(2), presence);
    EXPECT_EQ(book.waitingCount(), 1u);
}

TEST_F(JoinBookTest, ARestoredBookAnswersAsTheOneItWasSavedFrom) {
    JoinBook before;
    before.ask(-1, "p", participant(1), presence);
    before.ask(5, "q", participant(2), presence);
    JoinBook after(before.granted());
    EXPECT_EQ(grantedId(after.ask(-1, "q", participant(2), presence)), 5u)
        << "a join the world answered before it died";
    EXPECT_EQ(grantedId(after.ask(-1, "r", participant(3), presence)), 1u) << "0 and 5 are taken";
    EXPECT_EQ(after.missing(3), (std::vector<std::uint32_t>{2}));
    EXPECT_TRUE(std::holds_alternative<Held>(after.ask(5, "s", participant(4), presence)))
        << "the restored holder of 5 is still here";
}

TEST_F(JoinBookTest, MissingListsTheExpectedIdsThatHaveNotJoined) {
    book.ask(0, "a", participant(1), presence);
    book.ask(3, "b", participant(2), presence);
    book.ask(7, "c", participant(3),
             presence);  // beyond the expected count: joined, but not one of the expected
    EXPECT_EQ(book.missing(5), (std::vector<std::uint32_t>{1, 2, 4}));
    EXPECT_TRUE(book.missing(1).empty());
}

TEST(JoinBook, TheJoinTimeoutGrowsWithTheSwarm) {
    EXPECT_DOUBLE_EQ(app::defaultJoinTimeoutSeconds(0), 20.0);
    EXPECT_GT(app::defaultJoinTimeoutSeconds(300), app::defaultJoinTimeoutSeconds(100));
}

TEST(JoinBook, ListIdsNamesTheFirstFewAndCountsTheRest) {
    EXPECT_EQ(listIds({}), "");
    EXPECT_EQ(listIds({3, 17, 42}), "3, 17, 42");
    EXPECT_EQ(listIds({1, 2, 3, 4}, 2), "1, 2 and 2 more");
}

}  // namespace
}  // namespace swarm::world
