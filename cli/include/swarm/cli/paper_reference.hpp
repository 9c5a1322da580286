#pragma once
/// The paper's published numbers (Kuang et al., Symmetry 2025), to print beside ours.

#include <array>
#include <string_view>

namespace swarm::cli {

struct PaperTable3Row {
    int problem;
    double coveragePercent;
    double ciLow;
    double ciHigh;
    double stdPercent;
    double uniformity;
    double distance;
    double time;
};
extern const std::array<PaperTable3Row, 20> kPaperTable3;

/// One noise condition of Tables 5-7, as the scenario changes it.
struct NoiseCondition {
    std::string_view label;
    double rangeNoiseFactor;
    double dropProbability;
    double actuatorDelayMs;
};
extern const std::array<NoiseCondition, 10> kNoiseConditions;

struct PaperNoiseCell {
    double coveragePercent;
    double uniformity;
    double distance;
};
/// Rows: kNoiseConditions; the problems of Tables 5, 6 and 7.
inline constexpr std::array<int, 3> kNoiseProblems = {3, 5, 20};
extern const std::array<std::array<PaperNoiseCell, 10>, 3> kPaperNoiseTables;

}  // namespace swarm::cli
