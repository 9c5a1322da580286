#pragma once
/// Pictures of a run, drawn with cairo into PNG files: the swarm on its map (the paper's Figures 11-16)
/// and line or error-bar plots of figures over time or over conditions (Figures 18 and 20, bench tables).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::render {

struct RobotMark {
    std::uint32_t id = 0;
    core::Vec2 pos = core::Vec2::Zero();  ///< cells, as on the grid
    bool alive = true;
    bool converged = false;
};

/// The swarm on its map at one moment.
struct Scene {
    const core::AreaGrid* grid = nullptr;
    std::vector<RobotMark> robots;
    double rCovCells = 8.0;  ///< radius of each robot's coverage disc
    std::string caption;     ///< drawn at the top left, e.g. "tick 80  coverage 90.7 %"
};

/// Pictures of maps up to this many cells a side give every cell whole pixels; larger maps are drawn this
/// many pixels a side.
inline constexpr int kMostPictureSide = 2048;
/// Past this many robots a scene is drawn by density: the coverage discs as one tint (as dark as that many
/// translucent discs over each pixel), robots as solid dots of a few pixels, no ids.
inline constexpr std::size_t kMostRobotsDrawnOneByOne = 2000;

/// Pixels per cell: whole pixels, so that the longer side of `grid` is about `targetPixels` and at least
/// one pixel per cell, for maps up to kMostPictureSide cells a side; below one for larger maps, which are
/// drawn kMostPictureSide pixels a side.
double pixelsPerCellFor(const core::AreaGrid& grid, int targetPixels = 800);

/// Draws `scene` at `pixelsPerCell` into a PNG of (width x height) x pixelsPerCell pixels: outside and
/// obstacle cells dark grey, area cells lighter the lower their density level, boundary points of the
/// area (Definition 5) in orange, each robot's coverage disc translucent blue, each robot a dot (green when
/// converged) with its id when there is room, failed robots a red cross; past kMostRobotsDrawnOneByOne
/// robots by density (see there). Fails with a message naming the file.
core::Status writeScenePng(const Scene& scene, const std::string& path, double pixelsPerCell);

struct Series {
    std::string name;
    std::vector<double> x;
    std::vector<double> y;
    std::vector<double> yLow;  ///< with yHigh: an error bar at each point
    std::vector<double> yHigh;
    bool points = false;  ///< points instead of a line (for categories on the x axis)
};

struct Plot {
    std::string title;
    std::string xLabel;
    std::string yLabel;
    std::vector<Series> series;
    std::optional<double> yMin;  ///< default: from the data
    std::optional<double> yMax;
    std::vector<std::string> xTickLabels;  ///< when set: one label at each x = 0, 1, 2...
};

/// Draws `plot` with axes, ticks and a legend into a PNG of width x height pixels.
core::Status writePlotPng(const Plot& plot, const std::string& path, int width = 900, int height = 500);

/// The scene of `record` at its frame nearest `tick` (with the area of that tick), captioned with the
/// scenario, the tick and the coverage.
Scene sceneAt(const record::RunRecord& record, int tick);

/// The pictures of a run directory: snapshot_start.png, snapshot_middle.png, snapshot_end.png (the swarm
/// at the first, middle and last recorded tick, like the paper's Figures 11-16 a/b/c), coverage.png
/// (coverage over time, Figure 18) and distance.png (total distance over time, Figure 20). Needs the
/// record's frames, areas and series; draws on up to `threads` threads. Fails with a message naming the file.
core::Status writeRunPictures(const record::RunRecord& record, const std::string& dir, int threads = 1);

/// record::writeRunDirectory and writeRunPictures together, their files and pictures written on up to
/// `threads` threads at once. Fails with the first failure's message (naming its file).
core::Status writeRunDirectoryAndPictures(const record::RunRecord& record, const std::string& dir,
                                          int threads);

}  // namespace swarm::render
