#include "swarm/config/scenario.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace swarm;

namespace {
// A scenario "file" beside scenarios/, so that "../maps/..." resolves to the built-in maps.
const std::string kPath = test::sourcePath("scenarios/inline.textproto");

core::Result<config::ScenarioSpec> parse(const std::string& text, const config::Overrides& o = {}) {
    return config::parseScenario(text, kPath, o);
}
bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}
}  // namespace

TEST(Scenario, UnsetFieldsTakeTheTableOneDefaults) {
    const auto spec = parse("map: \"../maps/circle.pgm\"\nagents: 10\n");
    ASSERT_TRUE(spec) << spec.error();
    const config::ScenarioSpec& s = spec.value();
    EXPECT_EQ(s.agents, 10);
    EXPECT_DOUBLE_EQ(s.robot.speedCellsPerTick, 0.2);
    EXPECT_DOUBLE_EQ(s.robot.perceptionCells, 20);
    ASSERT_TRUE(std::holds_alternative<swarm::core::DvfParams>(s.controller));
    const auto& dvf = std::get<swarm::core::DvfParams>(s.controller);
    EXPECT_DOUBLE_EQ(dvf.forceBase, 0.6);
    EXPECT_DOUBLE_EQ(dvf.epsilonCells, 0.5);
    EXPECT_DOUBLE_EQ(dvf.densityLambda, 5);
    EXPECT_DOUBLE_EQ(s.rCovCells, 8);
    EXPECT_DOUBLE_EQ(s.tickMs, 100);
    EXPECT_EQ(s.map.width(), 100);
    EXPECT_EQ(s.name, "inline");
}

TEST(Scenario, OverridesReplaceTheFileValues) {
    config::Overrides o;
    o.agents = 5;
    o.seed = 99;
    o.rCovCells = 3.5;
    o.maxTicks = 42;
    o.mapPath = test::sourcePath("maps/star.pgm");
    const auto spec = parse("map: \"../maps/circle.pgm\"\nagents: 10\nseed: 1\n", o);
    ASSERT_TRUE(spec) << spec.error();
    EXPECT_EQ(spec.value().agents, 5);
    EXPECT_EQ(spec.value().seed, 99u);
    EXPECT_DOUBLE_EQ(spec.value().rCovCells, 3.5);
    EXPECT_EQ(spec.value().maxTicks, 42);
    EXPECT_EQ(spec.value().map.insideCount(), 2600);
}

TEST(Scenario, ActuatorDelayIsConvertedFromMillisecondsWithTheTickLength) {
    const auto spec =
        parse("map: \"../maps/circle.pgm\"\nagents: 3\ntick_ms: 100\nnoise { actuator_delay_ms: 150 }\n");
    ASSERT_TRUE(spec) << spec.error();
    EXPECT_DOUBLE_EQ(spec.value().noise.actuatorDelayTicks, 1.5);
}

TEST(Scenario, SyntaxErrorReportsFileLineAndColumn) {
    const auto spec = parse("agents: 10\nmap: \"../maps/circle.pgm\"\ndvf { speed: 0.2\n");
    ASSERT_FALSE(spec);
    EXPECT_TRUE(contains(spec.error(), kPath + ":4:")) << spec.error();
}

TEST(Scenario, UnknownFieldIsASyntaxErrorNamingTheField) {
    const auto spec = parse("agents: 10\nspeedy: 3\n");
    ASSERT_FALSE(spec);
    EXPECT_TRUE(contains(spec.error(), kPath + ":2:")) << spec.error();
    EXPECT_TRUE(contains(spec.error(), "no field named \"speedy\"")) << spec.error();
}

TEST(Scenario, NegativeSpeedSaysWhereWhatAndWhatIsAllowed) {
    const auto spec = parse("map: \"../maps/circle.pgm\"\nagents: 10\ndvf {\n  speed: -1\n}\n");
    ASSERT_FALSE(spec);
    EXPECT_TRUE(contains(spec.error(), kPath + ":4:3: dvf.speed = -1 is not allowed")) << spec.error();
    EXPECT_TRUE(contains(spec.error(), "(0, 10]")) << spec.error();
}

TEST(Scenario, TheRobotsSpeedAndRangeAreTheirOwnAndOlderScenariosSetThemInDvf) {
    const std::string head = "map: \"../maps/circle.pgm\"\nagents: 10\n";
    const auto own = parse(head + "robot {\n  speed: 0.5\n  perception_range: 12\n}\n");
    ASSERT_TRUE(own) << own.error();
    EXPECT_DOUBLE_EQ(own.value().robot.speedCellsPerTick, 0.5);
    EXPECT_DOUBLE_EQ(own.value().robot.perceptionCells, 12);

    const auto older = parse(head + "dvf {\n  speed: 0.3\n  d_max: 15\n  epsilon: 0.4\n}\n");
    ASSERT_TRUE(older) << older.error();
    EXPECT_DOUBLE_EQ(older.value().robot.speedCellsPerTick, 0.3);
    EXPECT_DOUBLE_EQ(older.value().robot.perceptionCells, 15);
    EXPECT_DOUBLE_EQ(std::get<core::DvfParams>(older.value().controller).epsilonCells, 0.4);

    const auto chosen = parse(head + "controller {\n  dvf {\n    epsilon: 0.7\n    d_max: 9\n  }\n}\n");
    ASSERT_TRUE(chosen) << chosen.error();
    EXPECT_DOUBLE_EQ(std::get<core::DvfParams>(chosen.value().controller).epsilonCells, 0.7);
    EXPECT_DOUBLE_EQ(chosen.value().robot.perceptionCells, 9);
}

TEST(Scenario, TwoDifferentSpeedsOrTwoControllersAreRejected) {
    const std::string head = "map: \"../maps/circle.pgm\"\nagents: 10\n";
    const auto twoSpeeds = parse(head + "robot {\n  speed: 0.5\n}\ndvf {\n  speed: 0.3\n}\n");
    ASSERT_FALSE(twoSpeeds);
    EXPECT_TRUE(
        contains(twoSpeeds.error(), ":7:3: dvf.speed = 0.3 is not allowed: robot.speed = 0.5 says otherwise"))
        << twoSpeeds.error();
    const auto sameSpeed = parse(head + "robot {\n  speed: 0.5\n}\ndvf {\n  speed: 0.5\n}\n");
    EXPECT_TRUE(sameSpeed) << sameSpeed.error();

    const auto badRange = parse(head + "robot {\n  perception_range: 0\n}\n");
    ASSERT_FALSE(badRange);
    EXPECT_TRUE(contains(badRange.error(), ":4:3: robot.perception_range = 0 is not allowed"))
        << badRange.error();

    const auto both = parse(head + "dvf { }\ncontroller {\n  dvf { }\n}\n");
    ASSERT_FALSE(both);
    EXPECT_TRUE(contains(both.error(), "dvf { } and controller { } are both set")) << both.error();
}

TEST(Scenario, ZeroAgentsAndMissingAgentsAreRejected) {
    const auto zero = parse("map: \"../maps/circle.pgm\"\nagents: 0\n");
    ASSERT_FALSE(zero);
    EXPECT_TRUE(contains(zero.error(), ":2:1: agents = 0 is not allowed")) << zero.error();
    const auto missing = parse("map: \"../maps/circle.pgm\"\n");
    ASSERT_FALSE(missing);
    EXPECT_TRUE(contains(missing.error(), "agents is missing")) << missing.error();
}

TEST(Scenario, MissingMapFieldAndMissingMapFileAreRejected) {
    const auto noField = parse("agents: 3\n");
    ASSERT_FALSE(noField);
    EXPECT_TRUE(contains(noField.error(), "map is missing")) << noField.error();
    const auto noFile = parse("agents: 3\nmap: \"../maps/nope.pgm\"\n");
    ASSERT_FALSE(noFile);
    EXPECT_TRUE(contains(noFile.error(), "nope.pgm: cannot open")) << noFile.error();
}

TEST(Scenario, EveryBadValueIsReportedAtOnce) {
    const auto spec =
        parse("map: \"../maps/circle.pgm\"\nagents: 3\ndvf { a: 1.5 lambda: 0.5 }\nr_cov: -2\n");
    ASSERT_FALSE(spec);
    EXPECT_TRUE(contains(spec.error(), "dvf.a = 1.5")) << spec.error();
    EXPECT_TRUE(contains(spec.error(), "dvf.lambda = 0.5")) << spec.error();
    EXPECT_TRUE(contains(spec.error(), "r_cov = -2")) << spec.error();
}

TEST(Scenario, ValuesBeyondTheirRangeOrNotFiniteAreRefusedWhereTheyStand) {
    // Each ran before: radius 2147483648 for over 20 s on both cores, radius inf to a coverage of 0.00 %.
    const std::string head = "map: \"../maps/circle.pgm\"\nagents: 5\n";
    const auto huge = parse(head + "placement { kind: CONCENTRATED radius: 2147483648 }\n");
    ASSERT_FALSE(huge);
    EXPECT_TRUE(contains(huge.error(), kPath + ":3:32: placement.radius = 2147483648 is not allowed: the "
                                               "concentration radius must be in (0, 1000] cells"))
        << huge.error();
    for (const char* bad : {"inf", "-inf", "nan"}) {
        const auto refused = parse(head + "placement { kind: CONCENTRATED radius: " + bad + " }\n");
        EXPECT_FALSE(refused) << bad;
    }
    const auto infinite = parse(head + "dvf { lambda: inf epsilon: nan }\nlink { range_cells: 1e300 }\n");
    ASSERT_FALSE(infinite);
    EXPECT_TRUE(contains(infinite.error(),
                         ":3:7: dvf.lambda = inf is not allowed: the density constant lambda "
                         "(Eq. 12) must be in (1, 1000000]"))
        << infinite.error();
    EXPECT_TRUE(contains(infinite.error(), ":3:19: dvf.epsilon = nan is not allowed")) << infinite.error();
    EXPECT_TRUE(contains(infinite.error(), ":4:8: link.range_cells = 1e+300 is not allowed"))
        << infinite.error();
    const auto counts =
        parse(head + "dynamics { steps_per_event: 4000000000 }\nfailure { tick: 3 count: 9 }\n");
    ASSERT_FALSE(counts);
    EXPECT_TRUE(contains(counts.error(),
                         "dynamics.steps_per_event = 4000000000 is not allowed: the spreading "
                         "steps per event must be in 0..1000"))
        << counts.error();
    EXPECT_TRUE(
        contains(counts.error(), "failure.count = 9 is not allowed: the robots failed must be in 0..5"))
        << counts.error();
    // Found by bench/fuzz.sh: each in range, together a delay of 1e299 ticks.
    const auto delay = parse(head + "tick_ms: 1001e-300\nnoise { actuator_delay_ms: 100 }\n");
    ASSERT_FALSE(delay);
    EXPECT_TRUE(contains(delay.error(),
                         "tick_ms = 1.001e-297 is not allowed: a tick's length must be in [1, 60000] ms"))
        << delay.error();
    const auto slow = parse(head + "tick_ms: 10\nnoise { actuator_delay_ms: 1500 }\n");
    ASSERT_FALSE(slow);
    EXPECT_TRUE(contains(slow.error(),
                         "noise.actuator_delay_ms = 1500 is not allowed: the actuator delay must be at "
                         "most 100 ticks (1000 ms at tick_ms 10)"))
        << slow.error();
}

TEST(Scenario, ExplicitPlacementNeedsOnePositionPerAgentInsideTheGrid) {
    const auto count = parse(
        "map: \"../maps/circle.pgm\"\nagents: 2\nplacement { kind: EXPLICIT position { x: 50 y: 50 } }\n");
    ASSERT_FALSE(count);
    EXPECT_TRUE(contains(count.error(), "exactly one position per agent")) << count.error();
    const auto outside = parse(
        "map: \"../maps/circle.pgm\"\nagents: 1\nplacement { kind: EXPLICIT position { x: 500 y: 50 } }\n");
    ASSERT_FALSE(outside);
    EXPECT_TRUE(contains(outside.error(), "placement.position")) << outside.error();
}

TEST(Scenario, FailureNeedsEitherACountOrIdsOfExistingAgents) {
    const auto both =
        parse("map: \"../maps/circle.pgm\"\nagents: 4\nfailure { tick: 3 count: 1 agent_id: 2 }\n");
    ASSERT_FALSE(both);
    EXPECT_TRUE(contains(both.error(), "not both")) << both.error();
    const auto badId = parse("map: \"../maps/circle.pgm\"\nagents: 4\nfailure { tick: 3 agent_id: 9 }\n");
    ASSERT_FALSE(badId);
    EXPECT_TRUE(contains(badId.error(), "agent ids are 0..3")) << badId.error();
}

TEST(Scenario, PartitionNeedsAnEndAfterItsStartAndIdsOfExistingAgents) {
    const auto ok = parse(
        "map: \"../maps/circle.pgm\"\nagents: 4\npartition { start_tick: 5 end_tick: 9 agent_id: [3, 1] }\n");
    ASSERT_TRUE(ok) << ok.error();
    ASSERT_EQ(ok.value().partitions.size(), 1U);
    EXPECT_EQ(ok.value().partitions[0].group, (std::vector<std::uint32_t>{1, 3}));
    EXPECT_EQ(ok.value().lastScheduledChangeTick(), 9) << "the heal is a change convergence waits for";
    const auto backwards = parse(
        "map: \"../maps/circle.pgm\"\nagents: 4\npartition { start_tick: 5 end_tick: 5 agent_id: 1 }\n");
    ASSERT_FALSE(backwards);
    EXPECT_TRUE(contains(backwards.error(), "inline.textproto:3:")) << backwards.error();
    EXPECT_TRUE(contains(backwards.error(), "must end after its start_tick (5)")) << backwards.error();
    const auto badId = parse(
        "map: \"../maps/circle.pgm\"\nagents: 4\npartition { start_tick: 1 end_tick: 5 agent_id: 4 }\n");
    ASSERT_FALSE(badId);
    EXPECT_TRUE(contains(badId.error(), "agent ids are 0..3")) << badId.error();
    const auto empty =
        parse("map: \"../maps/circle.pgm\"\nagents: 4\npartition { start_tick: 1 end_tick: 5 }\n");
    ASSERT_FALSE(empty);
    EXPECT_TRUE(contains(empty.error(), "list the agents cut off")) << empty.error();
}

TEST(Scenario, EveryShippedScenarioLoads) {
    for (const char* name : {"circle", "star_noisy", "failures"}) {
        const auto spec =
            config::loadScenario(test::sourcePath(std::string("scenarios/") + name + ".textproto"));
        EXPECT_TRUE(spec) << spec.error();
    }
    for (int p = 1; p <= 20; ++p) {
        char name[64];
        std::snprintf(name, sizeof name, "scenarios/paper/p%02d.textproto", p);
        const auto spec = config::loadScenario(test::sourcePath(name));
        EXPECT_TRUE(spec) << spec.error();
    }
}
