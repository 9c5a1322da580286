#include "swarm/bench/stats.hpp"

#include <array>
#include <cmath>

namespace swarm::bench {

double studentT975(int df) {
    static constexpr std::array<double, 30> kTable = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                                      2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                                      2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                                      2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
    if (df < 1) {
        return 0.0;
    }
    if (df <= 30) {
        return kTable[df - 1];
    }
    // Beyond the table, the normal quantile plus the first Cornish-Fisher correction is within 0.001.
    const double z = 1.959964;
    return z + (z * z * z + z) / (4.0 * df);
}

Describe describe(std::span<const double> values) {
    Describe d;
    const std::size_t n = values.size();
    if (n == 0) {
        return d;
    }
    double sum = 0.0;
    for (const double v : values) {
        sum += v;
    }
    d.mean = sum / static_cast<double>(n);
    double squares = 0.0;
    for (const double v : values) {
        squares += (v - d.mean) * (v - d.mean);
    }
    d.sd = n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : 0.0;
    const double half =
        n > 1 ? studentT975(static_cast<int>(n - 1)) * d.sd / std::sqrt(static_cast<double>(n)) : 0.0;
    d.ciLow = d.mean - half;
    d.ciHigh = d.mean + half;
    return d;
}

}  // namespace swarm::bench
