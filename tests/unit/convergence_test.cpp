// The one convergence rule of swarm sim and the monitor (swarm::core::ConvergenceJudge).
#include "swarm/core/convergence.hpp"

#include <gtest/gtest.h>

using swarm::core::ChangeSeen;
using swarm::core::ConvergenceJudge;

TEST(ConvergenceJudge, TheFirstTickOfTheConvergedStretchCountsAndAMovingRobotEndsIt) {
    ConvergenceJudge judge(ChangeSeen::NextTick);
    EXPECT_FALSE(judge.judge(11, 2, 2, false, 10)) << "not every robot has been heard";
    EXPECT_TRUE(judge.judge(12, 2, 2, true, 10));
    EXPECT_FALSE(judge.judge(13, 2, 2, true, 10)) << "said once";
    EXPECT_EQ(judge.tick(), 12);
    EXPECT_FALSE(judge.judge(14, 2, 1, true, 10));
    EXPECT_FALSE(judge.tick()) << "a robot moving again ends the stretch";
    EXPECT_TRUE(judge.judge(15, 2, 2, true, 10));
    EXPECT_EQ(judge.tick(), 15);
    EXPECT_FALSE(ConvergenceJudge(ChangeSeen::SameTick).judge(1, 0, 0, true, -1))
        << "no robot alive is not converged";
    EXPECT_EQ(ConvergenceJudge(ChangeSeen::NextTick, 40).tick(), 40)
        << "a restarted monitor keeps its predecessor's";
}

TEST(ConvergenceJudge, TheLastChangeCountsFromTheTickTheRobotsActOnIt) {
    // swarm sim applies the change of tick 10 before its robots decide in tick 10; a distributed run's agents
    // learn it from the world's sample of tick 10 and act on it in tick 11. The monitor's sample of tick 10
    // still shows robots that had not seen it.
    ConvergenceJudge simulator(ChangeSeen::SameTick);
    ConvergenceJudge monitor(ChangeSeen::NextTick);
    EXPECT_FALSE(simulator.judge(9, 3, 3, true, 10));
    EXPECT_TRUE(simulator.judge(10, 3, 3, true, 10));
    EXPECT_FALSE(monitor.judge(10, 3, 3, true, 10));
    EXPECT_TRUE(monitor.judge(11, 3, 3, true, 10));
    EXPECT_EQ(simulator.tick(), 10);
    EXPECT_EQ(monitor.tick(), 11);
}
