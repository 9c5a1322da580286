#pragma once
/// The paper's published numbers (Kuang et al., Symmetry 2025), to print beside ours.

#include <array>
#include <string_view>

namespace swarm::bench {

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

/// One method's figures on one problem of Table 8.
struct PaperMethodCell {
    double coveragePercent;
    double uniformity;
    double distance;
    double time;
};
/// Table 8's methods, in its column order.
inline constexpr std::array<std::string_view, 5> kTable8Methods = {"BAPS", "K-means-DCC", "VFA", "OAVFA",
                                                                   "DVF"};
/// Table 8's problems.
inline constexpr std::array<int, 6> kTable8Problems = {1, 2, 4, 5, 6, 19};
/// Rows: kTable8Problems; columns: kTable8Methods.
extern const std::array<std::array<PaperMethodCell, 5>, 6> kPaperTable8;

}  // namespace swarm::bench
