#include "swarm/core/noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace swarm::core;

TEST(ActuatorDelay, WholeTickDelayShiftsCommands) {
    ActuatorDelay delay(1.0);
    EXPECT_EQ(delay.execute({1, 0}), Vec2::Zero());
    EXPECT_EQ(delay.execute({0, 1}), Vec2(1, 0));
    EXPECT_EQ(delay.execute({-1, 0}), Vec2(0, 1));
}

TEST(ActuatorDelay, FractionalDelayBlendsTheTwoCommandsItSpans) {
    ActuatorDelay delay(1.5);
    EXPECT_EQ(delay.execute({1, 0}), Vec2::Zero());
    EXPECT_EQ(delay.execute({0, 1}), Vec2(0.5, 0));     // half of tick-1's command
    EXPECT_EQ(delay.execute({-1, 0}), Vec2(0.5, 0.5));  // half of each of ticks 1 and 2
}

TEST(ActuatorDelay, ZeroDelayPassesCommandsThrough) {
    ActuatorDelay delay(0.0);
    EXPECT_EQ(delay.execute({0.3, 0.4}), Vec2(0.3, 0.4));
}

TEST(RangeNoise, KeepsTheBearingAndHasTheConfiguredSpread) {
    Rng rng(2, 0);
    const Vec2 self(10, 10), other(16, 18);  // range 10
    double sum = 0, sumSq = 0;
    const int n = 50000;
    for (int i = 0; i < n; ++i) {
        const Vec2 seen = perturbRange(self, other, 1.0, rng);
        const Vec2 offset = seen - self;
        ASSERT_NEAR(offset.normalized().dot(Vec2(0.6, 0.8)), 1.0, 1e-9);
        sum += offset.norm();
        sumSq += offset.norm() * offset.norm();
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, 10.0, 0.02);
    EXPECT_NEAR(std::sqrt(sumSq / n - mean * mean), 1.0, 0.02);
    EXPECT_EQ(perturbRange(self, other, 0.0, rng), other);
}
