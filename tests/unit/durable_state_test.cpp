// The files processes keep so that a restarted one resumes: the world's state and a robot's body.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "swarm/agent/body.hpp"
#include "swarm/world/world_state.hpp"
#include "test_support.hpp"

using namespace swarm;

namespace {

world::WorldState runningState() {
    world::WorldState s;
    s.runId = "run-d5-1";
    s.scenarioDigest = world::digestOf("name: \"x\"");
    s.seed = 4;
    s.agents = 12;
    s.startNs = 1'000'000'000'000LL;
    s.savedNs = s.startNs;
    s.tickNs = 100'000'000;
    s.maxTicks = 400;  // over at start + 40 s
    s.joins = {{"host:10:77", 0, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}}, {"host:11:78", 5, {0xff, 0xa0}}};
    return s;
}

}  // namespace

TEST(WorldState, ReadsBackWhatWasSaved) {
    const auto dir = test::scratchDir("world-state");
    const std::string path = (dir / "sub" / "world.state").string();
    ASSERT_TRUE(world::saveWorldState(runningState(), path));
    const auto back = world::loadWorldState(path);
    ASSERT_TRUE(back) << back.error();
    ASSERT_TRUE(back.value().has_value());
    const world::WorldState& s = *back.value();
    EXPECT_EQ(s.runId, "run-d5-1");
    EXPECT_EQ(s.scenarioDigest, runningState().scenarioDigest);
    EXPECT_EQ(s.startNs, runningState().startNs);
    EXPECT_EQ(s.maxTicks, 400);
    ASSERT_EQ(s.joins.size(), 2u);
    EXPECT_EQ(s.joins[1].token, "host:11:78");
    EXPECT_EQ(s.joins[1].id, 5u);
    EXPECT_EQ(s.joins[0].participant, runningState().joins[0].participant);
    EXPECT_EQ(s.joins[1].participant, runningState().joins[1].participant);
}

TEST(WorldState, ATokenALineCannotHoldIsNotWritten) {
    const auto dir = test::scratchDir("world-state-token");
    world::WorldState s = runningState();
    s.joins.push_back({"evil\nrun_id other", 3, {}});
    const std::string path = (dir / "world.state").string();
    ASSERT_TRUE(world::saveWorldState(s, path));
    const auto back = world::loadWorldState(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value()->runId, "run-d5-1");
    EXPECT_EQ(back.value()->joins.size(), 2u);
}

TEST(WorldState, OnlyTheSameScenarioAndSeedResumeARunThatCouldStillBeGoing) {
    const world::WorldState s = runningState();
    const long long during = s.startNs + 10'000'000'000LL;
    const long long after = s.startNs + 41'000'000'000LL;
    const long long timeout = 20'000'000'000LL;
    EXPECT_TRUE(s.resumableBy(s.scenarioDigest, 4, 12, during, timeout));
    EXPECT_TRUE(s.resumableBy(s.scenarioDigest, 4, std::nullopt, during, timeout)) << "--join-settle";
    EXPECT_FALSE(s.resumableBy(s.scenarioDigest, 4, 12, after, timeout)) << "over";
    EXPECT_FALSE(s.resumableBy(s.scenarioDigest + 1, 4, 12, during, timeout)) << "another scenario";
    EXPECT_FALSE(s.resumableBy(s.scenarioDigest, 5, 12, during, timeout)) << "another seed";
    EXPECT_FALSE(s.resumableBy(s.scenarioDigest, 4, 13, during, timeout)) << "another count";
    world::WorldState assembling = s;
    assembling.startNs = 0;
    EXPECT_TRUE(assembling.resumableBy(s.scenarioDigest, 4, 12, s.savedNs + 5'000'000'000LL, timeout));
    EXPECT_FALSE(assembling.resumableBy(s.scenarioDigest, 4, 12, s.savedNs + 25'000'000'000LL, timeout))
        << "a world would have given up on that swarm";
}

TEST(WorldState, AMalformedStateIsAnErrorNamingTheLine) {
    const auto dir = test::scratchDir("world-state-bad");
    const std::string path = (dir / "world.state").string();
    std::ofstream(path) << "swarm-world-state 1\nrun_id r\nagents many\n";
    const auto bad = world::loadWorldState(path);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("world.state:3: not a line of a world state: agents many"), std::string::npos)
        << bad.error();
    EXPECT_FALSE(world::loadWorldState((dir / "none").string()).value().has_value());
    std::ofstream(path) << "swarm-world-state 1\nrun_id r\njoined 3 host:1:2 not-a-participant\n";
    const auto noParticipant = world::loadWorldState(path);
    ASSERT_FALSE(noParticipant);
    EXPECT_NE(noParticipant.error().find("world.state:3:"), std::string::npos) << noParticipant.error();
}

TEST(RobotBody, TheLastRecordWrittenIsTheOneReadBack) {
    const auto dir = test::scratchDir("body");
    const std::string path = (dir / "agent-5.body").string();
    auto file = agent::BodyFile::open(path);
    ASSERT_TRUE(file) << file.error();
    ASSERT_TRUE(file.value().write({"a-much-longer-run-id-than-the-next", 9, 1.5, 2.5, 0.1, 0.2, 19, 3.0}));
    ASSERT_TRUE(file.value().write({"run-1", 10, 47.711202252775742, 20.25, -0.3, 0.4, 20, 3.5, 7}));
    const auto back = agent::BodyFile::load(path);
    ASSERT_TRUE(back) << back.error();
    ASSERT_TRUE(back.value().has_value());
    const agent::BodyState& b = *back.value();
    EXPECT_EQ(b.runId, "run-1");
    EXPECT_EQ(b.tick, 10);
    EXPECT_EQ(b.x, 47.711202252775742);
    EXPECT_EQ(b.vx, -0.3);
    EXPECT_EQ(b.seq, 20U);
    EXPECT_EQ(b.distance, 3.5);
    EXPECT_EQ(b.participantId, 7);
    // Every number reads back as itself, whatever its digits.
    ASSERT_TRUE(file.value().write(
        {"run-1", 1LL << 40, 1.0 / 3.0, 0.1 + 0.2, -1e-9, 123456.789e3, ~std::uint64_t{0}, 1e300, -1}));
    const agent::BodyState c = *agent::BodyFile::load(path).value();
    EXPECT_EQ(c.tick, 1LL << 40);
    EXPECT_EQ(c.x, 1.0 / 3.0);
    EXPECT_EQ(c.y, 0.1 + 0.2);
    EXPECT_EQ(c.vx, -1e-9);
    EXPECT_EQ(c.vy, 123456.789e3);
    EXPECT_EQ(c.seq, ~std::uint64_t{0});
    EXPECT_EQ(c.distance, 1e300);
    EXPECT_EQ(c.participantId, -1);
    file.value().remove();
    EXPECT_FALSE(agent::BodyFile::load(path).value().has_value());
}

TEST(RobotBody, AFileThatIsNotABodyIsAnError) {
    const auto dir = test::scratchDir("body-bad");
    const std::string path = (dir / "agent-5.body").string();
    std::ofstream(path) << "swarm-agent-body 2\nbody run-1 ten\n";
    const auto bad = agent::BodyFile::load(path);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("agent-5.body:2: not a line of a robot's body record: body run-1 ten"),
              std::string::npos)
        << bad.error();
}

TEST(RobotBody, AProcessWhosePredecessorDiedWithItsParticipantIdTakesTheSpareOne) {
    agent::BodyState died;
    died.runId = "run-1";
    died.participantId = 7;
    EXPECT_EQ(agent::participantIdAfter(died, 7, 40), 40);
    died.participantId = 40;  // the spare's process died in its turn: back to the first, long free by then
    EXPECT_EQ(agent::participantIdAfter(died, 7, 40), 7);
    EXPECT_EQ(agent::participantIdAfter(std::nullopt, 7, 40), 7);  // no predecessor
    died.participantId = 7;
    EXPECT_EQ(agent::participantIdAfter(died, 7, std::nullopt), 7);              // no spare given
    EXPECT_EQ(agent::participantIdAfter(died, std::nullopt, 40), std::nullopt);  // automatic ids
}
