#include "swarm/core/pgm.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

using namespace swarm::core;

namespace {
std::string writeFile(const std::string& name, const std::string& content) {
    const auto path = swarm::test::scratchDir("pgm") / name;
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
}
}  // namespace

TEST(Pgm, TextMapWithCommentsLoadsRowMajorWithRowZeroOnTop) {
    const auto path = writeFile("a.pgm", "P2\n# a comment\n3 2\n# another\n2\n0 1 2\n1 1 0\n");
    const auto grid = loadPgm(path);
    ASSERT_TRUE(grid) << grid.error();
    EXPECT_EQ(grid.value().width(), 3);
    EXPECT_EQ(grid.value().height(), 2);
    EXPECT_EQ(grid.value().level({0, 0}), 0);
    EXPECT_EQ(grid.value().level({0, 2}), 2);
    EXPECT_EQ(grid.value().level({1, 0}), 1);
    EXPECT_EQ(grid.value().insideCount(), 4);
}

TEST(Pgm, BinaryMapLoads) {
    const auto path = writeFile("b.pgm", std::string("P5\n2 2\n255\n") + std::string("\x00\x01\x02\xff", 4));
    const auto grid = loadPgm(path);
    ASSERT_TRUE(grid) << grid.error();
    EXPECT_EQ(grid.value().level({1, 1}), 255);
    EXPECT_EQ(grid.value().insideCount(), 3);
}

TEST(Pgm, SavedMapReadsBackIdentically) {
    AreaGrid grid(7, 5);
    grid.setLevel({1, 2}, 1);
    grid.setLevel({4, 6}, 3);
    const auto path = (swarm::test::scratchDir("pgm-save") / "m.pgm").string();
    ASSERT_TRUE(savePgm(grid, path));
    const auto back = loadPgm(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value(), grid);
}

TEST(Pgm, BuiltInMapsAreHundredByHundredWithAnArea) {
    for (const char* name : {"circle", "star", "star_obstacles", "irregular_obstacles", "funnel", "ring",
                             "star_density", "letter_k", "teapot"}) {
        const auto grid = loadPgm(swarm::test::sourcePath(std::string("maps/") + name + ".pgm"));
        ASSERT_TRUE(grid) << grid.error();
        EXPECT_EQ(grid.value().width(), 100) << name;
        EXPECT_EQ(grid.value().height(), 100) << name;
        EXPECT_GT(grid.value().insideCount(), 1000) << name;
    }
    EXPECT_EQ(loadPgm(swarm::test::sourcePath("maps/star_density.pgm")).value().maxLevel(), 2);
}

TEST(Pgm, LargeUserMapIsAccepted) {
    AreaGrid grid(1000, 1000, 1);
    const auto path = (swarm::test::scratchDir("pgm-large") / "big.pgm").string();
    ASSERT_TRUE(savePgm(grid, path));
    const auto back = loadPgm(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().insideCount(), 1000000);
}

TEST(Pgm, BadFilesAreRejectedWithTheReason) {
    EXPECT_NE(loadPgm("/nonexistent/map.pgm").error().find("cannot open"), std::string::npos);
    EXPECT_NE(loadPgm(writeFile("c.pgm", "P3\n1 1\n1\n1\n")).error().find("must start with P2 or P5"),
              std::string::npos);
    EXPECT_NE(loadPgm(writeFile("d.pgm", "P2\n2 2\n1\n1 1 1\n")).error().find("ends after 3 of 4"),
              std::string::npos);
    EXPECT_NE(loadPgm(writeFile("e.pgm", "P2\n1 1\n1\n5\n")).error().find("above maxval"), std::string::npos);
    EXPECT_NE(loadPgm(writeFile("f.pgm", "P2\n2 1\n1\n0 0\n")).error().find("no inside cell"),
              std::string::npos);
    EXPECT_NE(loadPgm(writeFile("g.pgm", "P2\n1 1\n65535\n1\n")).error().find("1..255"), std::string::npos);
    EXPECT_NE(loadPgm(writeFile("h.pgm", "P2\n0 3\n1\n")).error().find("each side must be"),
              std::string::npos);
}
