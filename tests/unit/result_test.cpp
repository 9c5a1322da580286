#include "swarm/core/result.hpp"

#include <gtest/gtest.h>

using swarm::core::Error;
using swarm::core::Result;
using swarm::core::Status;

TEST(Result, HoldsAValueOrTheErrorThatSaysWhy) {
    const Result<int> three = 3;
    ASSERT_TRUE(three);
    EXPECT_EQ(three.value(), 3);
    const Result<int> none = Error{"maps/x.pgm: cannot open the map file"};
    EXPECT_FALSE(none);
    EXPECT_EQ(none.error(), "maps/x.pgm: cannot open the map file");
}

TEST(Result, AStatusIsDoneOrTheErrorThatStoppedIt) {
    const Status done;
    EXPECT_TRUE(done);
    EXPECT_TRUE(done.error().empty());
    const Status failed = Error{"run/summary.json: write failed"};
    EXPECT_FALSE(failed);
    EXPECT_EQ(failed.error(), "run/summary.json: write failed");
}

TEST(ResultDeathTest, TheValueOfAFailedResultEndsTheProgramSayingTheErrorItIgnored) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");  // re-executes the binary: safe under the sanitizers too
    const Result<int> none = Error{"no such robot"};
    EXPECT_DEATH(static_cast<void>(none.value()),
                 "the value of a failed result was used; its error: no such robot");
}
