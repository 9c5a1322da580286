#include "swarm/dds/rediscovery.hpp"

#include <gtest/gtest.h>

namespace {

using swarm::dds::RediscoveryRule;

constexpr long long kSecond = 1'000'000'000;

TEST(RediscoveryRule, RobotsLostAndNotHeardAgainCallForOneNewParticipant) {
    RediscoveryRule rule(5 * kSecond);
    rule.lost(3, 10 * kSecond);
    rule.lost(4, 11 * kSecond);
    EXPECT_FALSE(rule.due(14 * kSecond));
    rule.heard(3);
    EXPECT_EQ(rule.waiting(), 1u);
    EXPECT_TRUE(rule.due(15 * kSecond)) << "5 s after the first loss, robot 4 still unheard";
    EXPECT_FALSE(rule.due(30 * kSecond)) << "robot 4 called for one new participant, not more";
    rule.lost(5, 31 * kSecond);
    EXPECT_TRUE(rule.due(36 * kSecond)) << "a new loss is a new call";
}

TEST(RediscoveryRule, RobotsThatComeBackCallForNothing) {
    RediscoveryRule rule(5 * kSecond);
    rule.lost(3, 10 * kSecond);
    rule.heard(3);
    EXPECT_FALSE(rule.due(60 * kSecond));
}

}  // namespace
