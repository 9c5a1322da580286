#include "swarm/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "swarm/core/parallel.hpp"
#include "swarm/core/spatial_index.hpp"

namespace swarm::core {
namespace {

// Coverage is measured in bands of rows, each with its own scratch, so that bands can go to different
// threads and the scratch stays a band's size however large the map.
constexpr int kBandRows = 64;

/// floor(v) as an int, without a call into libm (x86-64's baseline has no rounding instruction, and this
/// runs for every row of every disc). Positions far off the grid are clamped first: they cover nothing.
int floorToInt(double v) {
    const double bounded = std::clamp(v, -1e9, 1e9);
    const auto truncated = static_cast<int>(bounded);
    return truncated - (static_cast<double>(truncated) > bounded ? 1 : 0);
}

/// Which cells of the band its robots cover, each credited to its nearest robot.
struct BandScratch {
    // Squared distance to the nearest covering robot so far, per cell, rounded to float as the measure has
    // always kept it (which robot owns a cell at a near tie depends on it); compared in double.
    std::vector<float> bestSq;
    std::vector<int> owner;             // that robot, or -1
    std::vector<double> columnCentres;  // c + 0.5 for each column c
};

/// The rows a robot's disc of radius rCov reaches, clamped to the grid (empty when first > last).
struct RowSpan {
    int first = 0;
    int last = -1;
};

RowSpan rowsReached(const AreaGrid& grid, const Vec2& p, double rCov) {
    return {std::max(0, floorToInt(p.y() - rCov)), std::min(grid.height() - 1, floorToInt(p.y() + rCov))};
}

/// For each band, the robots whose disc reaches it, in increasing index order (a counting sort).
struct BandMembers {
    std::vector<std::uint32_t> start;  // band b's robots are items[start[b] .. start[b + 1])
    std::vector<std::uint32_t> items;
};

BandMembers robotsByBand(const AreaGrid& grid, std::span<const Vec2> robots, double rCov, int bands) {
    BandMembers members;
    members.start.assign(static_cast<std::size_t>(bands) + 1, 0);
    const auto eachBand = [&](std::size_t i, const auto& visit) {
        const RowSpan rows = rowsReached(grid, robots[i], rCov);
        for (int b = rows.first / kBandRows; rows.first <= rows.last && b <= rows.last / kBandRows; ++b) {
            visit(b);
        }
    };
    for (std::size_t i = 0; i < robots.size(); ++i) {
        eachBand(i, [&](int b) { ++members.start[b + 1]; });
    }
    for (std::size_t b = 1; b < members.start.size(); ++b) {
        members.start[b] += members.start[b - 1];
    }
    members.items.resize(members.start.back());
    std::vector<std::uint32_t> fill(members.start.begin(), members.start.end() - 1);
    for (std::size_t i = 0; i < robots.size(); ++i) {
        eachBand(i, [&](int b) { members.items[fill[b]++] = static_cast<std::uint32_t>(i); });
    }
    return members;
}

/// A disc's row: the column centres, the disc's centre column px, and (in cells squared) the row's squared
/// distance from the centre and the squared radius.
struct DiscRow {
    const double* centres;
    double px;
    double dySq;
    double rSq;
};

/// Gives robot `robot` each cell of columns [c0, c1] of the row that lies within the disc and nearer than
/// every disc so far (the first of equals keeps the cell). The squared distance is kept rounded to float, as
/// the measure has always kept it: which robot owns a cell at a near tie depends on it. Callers pass the
/// disc's bounding box: testing the radius per cell is cheaper than finding the row's exact span first (a
/// square root and a few tests per row, for rows of a dozen cells).
void claimRowCells(const DiscRow& row, int c0, int c1, int robot, float* bestSq, int* owner) {
    int c = c0;
#if defined(__SSE2__)
    // Four cells at a time, the same operations in the same order as the loop below (so the same bits), the
    // distances in two pairs of doubles: a third of the scalar loop's time, which the compiler would not
    // vectorise (double distances, float bests, int owners).
    const __m128d px = _mm_set1_pd(row.px);
    const __m128d dySq = _mm_set1_pd(row.dySq);
    const __m128d rSq = _mm_set1_pd(row.rSq);
    const __m128i robots = _mm_set1_epi32(robot);
    for (; c + 3 <= c1; c += 4) {
        const __m128d dxLow = _mm_sub_pd(_mm_loadu_pd(row.centres + c), px);
        const __m128d dxHigh = _mm_sub_pd(_mm_loadu_pd(row.centres + c + 2), px);
        const __m128d dSqLow = _mm_add_pd(_mm_mul_pd(dxLow, dxLow), dySq);
        const __m128d dSqHigh = _mm_add_pd(_mm_mul_pd(dxHigh, dxHigh), dySq);
        const __m128 best = _mm_loadu_ps(bestSq + c);
        const __m128d nearerLow =
            _mm_and_pd(_mm_cmple_pd(dSqLow, rSq), _mm_cmplt_pd(dSqLow, _mm_cvtps_pd(best)));
        const __m128d nearerHigh = _mm_and_pd(_mm_cmple_pd(dSqHigh, rSq),
                                              _mm_cmplt_pd(dSqHigh, _mm_cvtps_pd(_mm_movehl_ps(best, best))));
        // The four 64-bit lane masks as four 32-bit ones, for the floats and the owners.
        const __m128 nearer =
            _mm_shuffle_ps(_mm_castpd_ps(nearerLow), _mm_castpd_ps(nearerHigh), _MM_SHUFFLE(2, 0, 2, 0));
        const __m128 rounded = _mm_movelh_ps(_mm_cvtpd_ps(dSqLow), _mm_cvtpd_ps(dSqHigh));
        _mm_storeu_ps(bestSq + c, _mm_or_ps(_mm_and_ps(nearer, rounded), _mm_andnot_ps(nearer, best)));
        const __m128i nearerMask = _mm_castps_si128(nearer);
        auto* owners = reinterpret_cast<__m128i*>(owner + c);
        _mm_storeu_si128(owners, _mm_or_si128(_mm_and_si128(nearerMask, robots),
                                              _mm_andnot_si128(nearerMask, _mm_loadu_si128(owners))));
    }
#endif
    for (; c <= c1; ++c) {
        const double dx = row.centres[c] - row.px;
        const double dSq = dx * dx + row.dySq;
        const bool nearer = (dSq <= row.rSq) & (dSq < bestSq[c]);
        bestSq[c] = nearer ? static_cast<float>(dSq) : bestSq[c];
        owner[c] = nearer ? robot : owner[c];
    }
}

/// Credits each inside cell of band `band` within r_cov of a robot to its nearest robot (the first of equals
/// in index order), adding to share[robot] and to `covered`.
void measureBand(const AreaGrid& grid, std::span<const Vec2> robots, double rCov, const BandMembers& members,
                 int band, BandScratch& scratch, std::vector<int>& share, int& covered) {
    const int top = band * kBandRows;
    const int bottom = std::min(grid.height(), top + kBandRows);
    const auto cells = static_cast<std::size_t>(bottom - top) * grid.width();
    // A cell outside the area starts nearer than any robot can be, so that the hot loop needs no level test.
    scratch.bestSq.resize(cells);
    const AreaGrid::Level* bandLevels = grid.levels().data() + grid.index({top, 0});
    for (std::size_t k = 0; k < cells; ++k) {
        scratch.bestSq[k] = bandLevels[k] > 0 ? std::numeric_limits<float>::infinity() : -1.0F;
    }
    scratch.owner.assign(cells, -1);
    const double rSq = rCov * rCov;
    for (std::uint32_t k = members.start[band]; k < members.start[band + 1]; ++k) {
        const std::uint32_t i = members.items[k];
        const Vec2& p = robots[i];
        const RowSpan rows = rowsReached(grid, p, rCov);
        const int c0 = std::max(0, floorToInt(p.x() - rCov));
        const int c1 = std::min(grid.width() - 1, floorToInt(p.x() + rCov));
        for (int r = std::max(rows.first, top); r <= std::min(rows.last, bottom - 1); ++r) {
            const double dy = r + 0.5 - p.y();
            const std::size_t rowStart = static_cast<std::size_t>(r - top) * grid.width();
            claimRowCells({scratch.columnCentres.data(), p.x(), dy * dy, rSq}, c0, c1, static_cast<int>(i),
                          scratch.bestSq.data() + rowStart, scratch.owner.data() + rowStart);
        }
    }
    int coveredHere = 0;  // counted apart: `covered` shares a cache line with the other threads' counts
    for (const int o : scratch.owner) {
        if (o >= 0) {
            ++share[o];
            ++coveredHere;
        }
    }
    covered += coveredHere;
}

void measureCoverage(const AreaGrid& grid, std::span<const Vec2> robots, double rCov, int threads,
                     PlacementMetrics& out) {
    // Each inside cell within r_cov of a robot is covered, and credited to its nearest robot (C_i).
    const int bands = (grid.height() + kBandRows - 1) / kBandRows;
    const BandMembers members = robotsByBand(grid, robots, rCov, bands);
    const int workers = std::max(1, std::min(threads, bands));
    std::vector<std::vector<int>> shares(workers, std::vector<int>(robots.size(), 0));
    std::vector<int> covered(workers, 0);
    parallelFor(workers, static_cast<std::size_t>(bands),
                [&](std::size_t begin, std::size_t end, int worker) {
                    BandScratch scratch;
                    scratch.columnCentres.resize(static_cast<std::size_t>(grid.width()));
                    for (int c = 0; c < grid.width(); ++c) {
                        scratch.columnCentres[c] = c + 0.5;
                    }
                    for (std::size_t b = begin; b < end; ++b) {
                        measureBand(grid, robots, rCov, members, static_cast<int>(b), scratch, shares[worker],
                                    covered[worker]);
                    }
                });
    // Whole numbers summed: the same whatever the split.
    std::vector<int>& share = shares.front();
    for (int w = 1; w < workers; ++w) {
        for (std::size_t i = 0; i < share.size(); ++i) {
            share[i] += shares[w][i];
        }
        covered.front() += covered[w];
    }
    out.coveredCells = covered.front();
    out.areaCells = grid.insideCount();
    out.coverageRate = out.areaCells > 0 ? static_cast<double>(out.coveredCells) / out.areaCells : 0.0;
    if (out.coveredCells > 0) {
        for (const int s : share) {
            if (s > 0) {
                const double beta = static_cast<double>(s) / out.coveredCells;  // Eq. 17
                out.entropy += beta * std::log(1.0 / beta);                     // Eq. 16
            }
        }
    }
    out.entropyNormalized =
        robots.size() > 1 ? out.entropy / std::log(static_cast<double>(robots.size())) : 0.0;
}

void measureSpacing(std::span<const Vec2> robots, int threads, PlacementMetrics& out) {
    if (robots.size() < 2) {
        return;
    }
    const SpatialIndex index = SpatialIndex::over(robots);
    std::vector<double> nearest(robots.size());
    parallelFor(threads, robots.size(), [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t i = begin; i < end; ++i) {
            nearest[i] = std::sqrt(index.nearestOtherSquared(static_cast<std::uint32_t>(i)));
        }
    });
    // Summed in index order, so that the sums do not depend on the threads.
    double sum = 0.0;
    double sumSq = 0.0;
    for (const double d : nearest) {
        sum += d;
        sumSq += d * d;
    }
    const double n = static_cast<double>(robots.size());
    out.nearestNeighbourMean = sum / n;
    const double variance = std::max(0.0, sumSq / n - out.nearestNeighbourMean * out.nearestNeighbourMean);
    out.nearestNeighbourCv =
        out.nearestNeighbourMean > 0 ? std::sqrt(variance) / out.nearestNeighbourMean : 0.0;
}

}  // namespace

PlacementMetrics measurePlacement(const AreaGrid& grid, std::span<const Vec2> robots, double rCovCells,
                                  int threads) {
    PlacementMetrics out;
    measureCoverage(grid, robots, rCovCells, threads, out);
    measureSpacing(robots, threads, out);
    out.robotsPerLevel.assign(static_cast<std::size_t>(grid.maxLevel()) + 1, 0);
    for (const Vec2& p : robots) {
        const auto level = grid.levelAt(p);
        if (level >= out.robotsPerLevel.size()) {
            out.robotsPerLevel.resize(level + 1, 0);
        }
        ++out.robotsPerLevel[level];
    }
    return out;
}

}  // namespace swarm::core
