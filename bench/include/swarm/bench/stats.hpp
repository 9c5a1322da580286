#pragma once
/// Summary statistics for repeated runs.

#include <span>

namespace swarm::bench {

struct Describe {
    double mean = 0.0;
    double sd = 0.0;     ///< sample standard deviation (n − 1)
    double ciLow = 0.0;  ///< 95 % confidence interval of the mean (Student t)
    double ciHigh = 0.0;
};

/// Mean, standard deviation and 95 % CI of `values`; all zero for an empty span.
Describe describe(std::span<const double> values);

/// The two-sided 95 % Student t quantile for `degreesOfFreedom` >= 1.
double studentT975(int degreesOfFreedom);

}  // namespace swarm::bench
