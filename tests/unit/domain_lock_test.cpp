#include "swarm/launch/domain_lock.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "swarm/dds/node.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using swarm::launch::DomainLease;

TEST(DomainLease, TwoRunsNeverHoldTheSameDomainAndALeaseEndsWithItsFiles) {
    const fs::path dir = swarm::test::scratchDir("domain-locks");
    {
        DomainLease first(dir.string());
        ASSERT_TRUE(first.lock(40, 2));
        EXPECT_EQ(first.first(), 40);
        EXPECT_TRUE(fs::exists(dir / "40.lock"));
        EXPECT_TRUE(fs::exists(dir / "41.lock"));

        DomainLease overlapping(dir.string());
        EXPECT_FALSE(overlapping.lock(39, 2)) << "40 is held";
        EXPECT_FALSE(fs::exists(dir / "39.lock")) << "all or none: 39, locked first, was let go";
        ASSERT_TRUE(overlapping.lock(42, 2));
    }
    EXPECT_TRUE(fs::is_empty(dir)) << "no lock file outlives its run";
    DomainLease again(dir.string());
    EXPECT_TRUE(again.lock(40, 2)) << "free again";
}

TEST(DomainLease, AnyFreeSkipsHeldIdsAndStaysWithinTheDomainRange) {
    const fs::path dir = swarm::test::scratchDir("domain-locks-free");
    DomainLease held(dir.string());
    ASSERT_TRUE(held.lock(10, 1));
    DomainLease next(dir.string());
    ASSERT_TRUE(next.lockAnyFree(1, 9)) << "the search starts at 1 + 9 = 10";
    EXPECT_EQ(next.first(), 11);

    DomainLease edge(dir.string());
    EXPECT_FALSE(edge.lock(swarm::dds::kMaxDomainId, 2)) << "past the last domain id";
    ASSERT_TRUE(edge.lockAnyFree(2, swarm::dds::kMaxDomainId - 2));
    EXPECT_LE(edge.first() + 1, swarm::dds::kMaxDomainId);
}
