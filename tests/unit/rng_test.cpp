#include "swarm/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using swarm::core::Rng;

TEST(Rng, SameSeedAndStreamGiveTheSameNumbers) {
    Rng a(42, 7), b(42, 7);
    for (int i = 0; i < 100; ++i) {
        EXPECT_EQ(a.nextU64(), b.nextU64());
    }
}

TEST(Rng, DifferentStreamsOfOneSeedDiffer) {
    Rng a(42, 0), b(42, 1);
    int equal = 0;
    for (int i = 0; i < 100; ++i) {
        equal += a.nextU64() == b.nextU64() ? 1 : 0;
    }
    EXPECT_EQ(equal, 0);
}

TEST(Rng, UniformStaysInItsRangeAndHasTheRightMean) {
    Rng rng(1, 0);
    double sum = 0;
    for (int i = 0; i < 100000; ++i) {
        const double u = rng.uniform01();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
    }
    EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
    Rng rng(3, 0);
    double sum = 0, sumSq = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double x = rng.normal();
        sum += x;
        sumSq += x * x;
    }
    EXPECT_NEAR(sum / n, 0.0, 0.01);
    EXPECT_NEAR(sumSq / n, 1.0, 0.02);
}

TEST(Rng, BelowCoversEveryValueAndNothingElse) {
    Rng rng(5, 0);
    int counts[7] = {};
    for (int i = 0; i < 70000; ++i) {
        const auto v = rng.below(7);
        ASSERT_LT(v, 7u);
        ++counts[v];
    }
    for (const int c : counts) {
        EXPECT_NEAR(c, 10000, 500);
    }
}
