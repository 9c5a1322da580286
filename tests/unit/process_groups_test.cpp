// Robots sharing agent processes: which robots go together (schedule::groupsByStart) and which beacon
// topics a process of several robots reads (agent::beaconTopicsToRead).
#include "swarm/schedule/process_groups.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "swarm/agent/beacon_links.hpp"
#include "swarm/core/rng.hpp"
#include "swarm/dds/topics.hpp"

namespace {

using swarm::core::Vec2;

std::vector<Vec2> scattered(int count, double sideCells, std::uint64_t seed) {
    swarm::core::Rng rng(seed, 0);
    std::vector<Vec2> starts;
    for (int i = 0; i < count; ++i) {
        starts.emplace_back(rng.uniform(0.0, sideCells), rng.uniform(0.0, sideCells));
    }
    return starts;
}

/// The beacon topics processes of `groups` read between them, summed over the processes.
std::size_t topicsRead(const std::vector<std::vector<std::uint32_t>>& groups, const std::vector<Vec2>& starts,
                       double cellSize) {
    std::size_t total = 0;
    for (const auto& group : groups) {
        std::vector<Vec2> at;
        for (const std::uint32_t id : group) {
            at.push_back(starts[id]);
        }
        total += swarm::agent::beaconTopicsToRead(at, cellSize).size();
    }
    return total;
}

TEST(ProcessGroups, EveryRobotIsInExactlyOneGroupOfTheSizeAskedTheLastOneSmaller) {
    const std::vector<Vec2> starts = scattered(103, 400.0, 1);
    const auto groups = swarm::schedule::groupsByStart(starts, 10);
    ASSERT_EQ(groups.size(), 11u);
    std::set<std::uint32_t> seen;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        EXPECT_EQ(groups[g].size(), g + 1 < groups.size() ? 10u : 3u);
        EXPECT_TRUE(std::is_sorted(groups[g].begin(), groups[g].end()));
        seen.insert(groups[g].begin(), groups[g].end());
    }
    EXPECT_EQ(seen.size(), 103u);
    EXPECT_EQ(*seen.rbegin(), 102u);
    EXPECT_EQ(swarm::schedule::groupsByStart(starts, 1).size(), 103u);
}

TEST(ProcessGroups, RobotsGroupedByWhereTheyStartReadFarFewerCellsThanRobotsGroupedById) {
    // 1,000 robots on a 700 x 700 map (cells of 20): 10 to a process.
    const std::vector<Vec2> starts = scattered(1000, 700.0, 2);
    std::vector<std::vector<std::uint32_t>> byId;
    for (std::uint32_t id = 0; id < 1000; ++id) {
        if (id % 10 == 0) {
            byId.emplace_back();
        }
        byId.back().push_back(id);
    }
    const std::size_t nearby = topicsRead(swarm::schedule::groupsByStart(starts, 10), starts, 20.0);
    const std::size_t anywhere = topicsRead(byId, starts, 20.0);
    EXPECT_LT(nearby * 2, anywhere) << nearby << " topics read, against " << anywhere << " by id";
}

TEST(BeaconTopicsToRead, AProcessReadsEachCellItsRobotsNeedOnce) {
    // Two robots in the same cell, one in the next: the 3 x 3 around (1, 1) and around (2, 1), 12 cells.
    const std::vector<Vec2> at = {Vec2(25.0, 25.0), Vec2(30.0, 35.0), Vec2(45.0, 25.0)};
    const std::vector<std::string> topics = swarm::agent::beaconTopicsToRead(at, 20.0);
    EXPECT_EQ(topics.size(), 12u);
    EXPECT_TRUE(std::is_sorted(topics.begin(), topics.end()));
    for (const std::string& t : swarm::dds::neighbourhoodBeaconTopics(2, 1)) {
        EXPECT_TRUE(std::binary_search(topics.begin(), topics.end(), t)) << t;
    }
    EXPECT_EQ(swarm::agent::beaconTopicsToRead(std::vector<Vec2>{Vec2(25.0, 25.0)}, 20.0), [] {
        auto one = swarm::dds::neighbourhoodBeaconTopics(1, 1);
        std::sort(one.begin(), one.end());
        return one;
    }());
}

}  // namespace
