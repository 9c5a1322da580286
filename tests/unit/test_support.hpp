#pragma once
// Small helpers shared by the unit tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "swarm/core/area_grid.hpp"

namespace swarm::test {

inline std::string sourcePath(const std::string& relative) {
    return (std::filesystem::path(SWARM_SOURCE_DIR) / relative).string();
}

/// A fresh, empty folder under the system temp folder, private to the running test (ctest runs
/// tests in parallel processes).
inline std::filesystem::path scratchDir(const std::string& name) {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("swarm-test-" + std::string(test->test_suite_name()) + "." + test->name() + "-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// A width x height grid with the rectangle [c0, c1] x [r0, r1] (inclusive, in cells) at `level`.
inline core::AreaGrid gridWithRect(int width, int height, int r0, int c0, int r1, int c1,
                                   core::AreaGrid::Level level = 1) {
    core::AreaGrid grid(width, height);
    for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
            grid.setLevel({r, c}, level);
        }
    }
    return grid;
}

}  // namespace swarm::test
