#include "swarm/core/dynamics.hpp"

#include <algorithm>

namespace swarm::core {
namespace {
constexpr Cell kFourNeighbours[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
}

std::vector<bool> exteriorMask(const AreaGrid& grid) {
    std::vector<bool> exterior(static_cast<std::size_t>(grid.width()) * grid.height(), false);
    std::vector<Cell> stack;
    const auto seed = [&](Cell cell) {
        if (!grid.inside(cell) && !exterior[grid.index(cell)]) {
            exterior[grid.index(cell)] = true;
            stack.push_back(cell);
        }
    };
    for (int c = 0; c < grid.width(); ++c) {
        seed({0, c});
        seed({grid.height() - 1, c});
    }
    for (int r = 0; r < grid.height(); ++r) {
        seed({r, 0});
        seed({r, grid.width() - 1});
    }
    while (!stack.empty()) {
        const Cell cell = stack.back();
        stack.pop_back();
        for (const Cell d : kFourNeighbours) {
            const Cell next{cell.row + d.row, cell.col + d.col};
            if (grid.contains(next)) {
                seed(next);
            }
        }
    }
    return exterior;
}

std::vector<Cell> spreadArea(AreaGrid& grid, double growProbability, double shrinkProbability, Rng& rng) {
    const std::vector<bool> exterior = exteriorMask(grid);
    const AreaGrid before = grid;
    std::vector<Cell> changed;
    for (int r = 0; r < grid.height(); ++r) {
        for (int c = 0; c < grid.width(); ++c) {
            const Cell cell{r, c};
            if (exterior[grid.index(cell)]) {
                AreaGrid::Level neighbourLevel = 0;
                for (const Cell d : kFourNeighbours) {
                    neighbourLevel = std::max(neighbourLevel, before.level({r + d.row, c + d.col}));
                }
                if (neighbourLevel > 0 && growProbability > 0 && rng.bernoulli(growProbability)) {
                    grid.setLevel(cell, neighbourLevel);
                    changed.push_back(cell);
                }
            } else if (before.inside(cell) && shrinkProbability > 0) {
                bool touchesExterior = false;
                for (const Cell d : kFourNeighbours) {
                    const Cell n{r + d.row, c + d.col};
                    touchesExterior = touchesExterior || !before.contains(n) || exterior[before.index(n)];
                }
                if (touchesExterior && rng.bernoulli(shrinkProbability)) {
                    grid.setLevel(cell, 0);
                    changed.push_back(cell);
                }
            }
        }
    }
    return changed;
}

}  // namespace swarm::core
