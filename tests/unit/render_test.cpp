#include "swarm/render/render.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm;

namespace {

struct Pixel {
    int r, g, b;
};

/// The PNG at `path`, read back with cairo; `width`/`height` are set from it.
class Png {
  public:
    explicit Png(const std::string& path) : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
    ~Png() { cairo_surface_destroy(surface_); }
    Png(const Png&) = delete;
    Png& operator=(const Png&) = delete;
    bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
    int width() const { return cairo_image_surface_get_width(surface_); }
    int height() const { return cairo_image_surface_get_height(surface_); }
    Pixel at(int x, int y) const {
        const unsigned char* row =
            cairo_image_surface_get_data(surface_) + y * cairo_image_surface_get_stride(surface_);
        const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
        return {static_cast<int>((v >> 16U) & 0xFFU), static_cast<int>((v >> 8U) & 0xFFU),
                static_cast<int>(v & 0xFFU)};
    }

  private:
    cairo_surface_t* surface_;
};

TEST(Render, AKnownPlacementGivesAPngOfTheMapSizeWithEachRobotWhereItStands) {
    const core::AreaGrid grid = test::gridWithRect(50, 40, 0, 0, 39, 49);
    render::Scene scene{&grid, {}, 3.0, ""};
    scene.robots = {{0, core::Vec2(10.5, 20.5), true, false},
                    {1, core::Vec2(40.5, 30.5), true, true},
                    {2, core::Vec2(30.5, 10.5), false, false}};
    const std::string path = (test::scratchDir("png") / "scene.png").string();
    ASSERT_TRUE(render::writeScenePng(scene, path, 4));

    const Png png(path);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 200);
    EXPECT_EQ(png.height(), 160);
    const Pixel moving = png.at(42, 82);  // robot 0: a blue dot
    EXPECT_GT(moving.b, 150);
    EXPECT_LT(moving.r, 60);
    const Pixel settled = png.at(162, 122);  // robot 1, converged: green
    EXPECT_GT(settled.g, 120);
    EXPECT_LT(settled.r, 60);
    const Pixel failed = png.at(122, 42);  // robot 2, failed: a red cross through its position
    EXPECT_GT(failed.r, 180);
    EXPECT_LT(failed.g, 60);
    const Pixel empty = png.at(100, 120);  // far from every robot: the bare area, light grey
    EXPECT_GT(empty.r, 220);
    EXPECT_EQ(empty.r, empty.b);
    const Pixel disc = png.at(42, 90);  // 2 cells below robot 0: inside its coverage disc, tinted blue
    EXPECT_LT(disc.r, empty.r);
    EXPECT_GT(disc.b, disc.r);
}

TEST(Render, ADenseSwarmIsDrawnByDensityWithEachRobotStillADot) {
    const core::AreaGrid grid = test::gridWithRect(300, 300, 0, 0, 299, 299);
    render::Scene scene{&grid, {}, 4.0, ""};
    // 2,500 robots 5 cells apart, but none in the square [200, 260) x [200, 260): a hole in the coverage.
    for (int row = 0; row < 60; ++row) {
        for (int col = 0; col < 60; ++col) {
            const core::Vec2 at(2.5 + 5 * col, 2.5 + 5 * row);
            if (!(at.x() >= 200 && at.x() < 260 && at.y() >= 200 && at.y() < 260)) {
                scene.robots.push_back({static_cast<std::uint32_t>(scene.robots.size()), at, true, true});
            }
        }
    }
    ASSERT_GT(scene.robots.size(), render::kMostRobotsDrawnOneByOne);
    scene.robots.front().alive = false;
    const std::string path = (test::scratchDir("dense") / "scene.png").string();
    ASSERT_TRUE(render::writeScenePng(scene, path, 2));

    const Png png(path);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 600);
    const Pixel robot = png.at(2 * 52, 2 * 52);  // the robot at (52.5, 52.5): a green dot
    EXPECT_GT(robot.g, 120);
    EXPECT_LT(robot.r, 60);
    const Pixel between = png.at(2 * 55, 2 * 55);  // between four robots: under their discs, tinted blue
    EXPECT_GT(between.b, between.r + 20);
    const Pixel hole = png.at(2 * 230, 2 * 230);  // in the hole: the bare area
    EXPECT_GT(hole.r, 220);
    EXPECT_EQ(hole.r, hole.b);
    const Pixel failed = png.at(2 * 2 + 2, 2 * 2 + 2);  // robot 0 failed: its cross, red
    EXPECT_GT(failed.r, 180);
    EXPECT_LT(failed.g, 60);
}

TEST(Render, APictureCairoCannotMakeFailsNamingTheFileAndWritesNothing) {
    // 50 cells at 1000 pixels each is wider than cairo's 32,767-pixel limit: it gives an error surface
    // without pixels, which was drawn on in vain and then reported as "out of memory".
    const core::AreaGrid grid = test::gridWithRect(50, 40, 0, 0, 39, 49);
    const render::Scene scene{&grid, {{0, core::Vec2(10.5, 20.5), true, false}}, 3.0, ""};
    const std::string path = (test::scratchDir("png-too-large") / "scene.png").string();
    const core::Status drawn = render::writeScenePng(scene, path, 1000);
    ASSERT_FALSE(drawn);
    EXPECT_NE(drawn.error().find(path + ": cannot draw a 50000 x 40000 picture"), std::string::npos)
        << drawn.error();
    EXPECT_FALSE(std::filesystem::exists(path));

    render::Series coverage;
    coverage.x = {0, 1};
    coverage.y = {0.1, 0.2};
    render::Plot plot;
    plot.series.push_back(coverage);
    const core::Status plotted = render::writePlotPng(plot, path, 40000, 300);
    ASSERT_FALSE(plotted);
    EXPECT_NE(plotted.error().find(path + ": cannot draw a 40000 x 300 picture"), std::string::npos)
        << plotted.error();
}

TEST(Render, MapsLargerThanAPictureAreScaledDownToIt) {
    EXPECT_EQ(render::pixelsPerCellFor(core::AreaGrid(100, 80, 1)), 8.0);
    EXPECT_EQ(render::pixelsPerCellFor(core::AreaGrid(1000, 1000, 1)), 1.0);
    EXPECT_EQ(render::pixelsPerCellFor(core::AreaGrid(4096, 4096, 1)) * 4096, render::kMostPictureSide);
}

TEST(Render, EveryRunDirectoryPictureIsWrittenFromASimulatedRun) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(spec) << spec.error();
    const record::RunRecord run = sim::runScenario(spec.value(), {.recordSeries = true});
    const auto dir = test::scratchDir("run");
    ASSERT_TRUE(render::writeRunPictures(run, dir.string()));
    for (const char* name : {"snapshot_start.png", "snapshot_middle.png", "snapshot_end.png"}) {
        const Png png((dir / name).string());
        ASSERT_TRUE(png.ok()) << name;
        EXPECT_EQ(png.width(), 800) << name;  // 100 x 100 cells at 8 pixels per cell
    }
    for (const char* name : {"coverage.png", "distance.png"}) {
        const Png png((dir / name).string());
        ASSERT_TRUE(png.ok()) << name;
        EXPECT_EQ(png.width(), 900) << name;
    }
}

TEST(Render, ARecordWithoutPositionsIsRefusedWithTheDirectoryNamed) {
    const auto drawn = render::writeRunPictures(record::RunRecord{}, "/tmp/nowhere");
    ASSERT_FALSE(drawn);
    EXPECT_NE(drawn.error().find("/tmp/nowhere"), std::string::npos) << drawn.error();
}

}  // namespace
