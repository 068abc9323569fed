// Statistics of replicate runs of one design point (the same gradation built with different
// seeds): the mean is what a noisy search should minimize, the standard error says how far
// apart two designs must be before the search can tell them apart, which sizes xtol and the
// number of replicates (see the noise notes in nlopt_search.h).
//
// Two passes over the values (mean first, then squared deviations) rather than a running sum
// of squares, which loses every digit when the spread is small beside the mean, as replicate
// rut depths are.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>

namespace interlock::optimizers {

// Arithmetic mean. Throws std::invalid_argument for no values.
inline double Mean(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("Mean: no values");
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// Sample standard deviation, sqrt(sum (x - mean)^2 / (n - 1)) (Bessel's correction: the
// replicates estimate the spread of all possible seeds). Throws std::invalid_argument for fewer
// than two values, where it is not defined.
inline double SampleStandardDeviation(std::span<const double> values) {
  if (values.size() < 2) {
    throw std::invalid_argument(
        fmt::format("SampleStandardDeviation: needs at least 2 values, got {}", values.size()));
  }
  const double mean = Mean(values);
  double sum_squares = 0.0;
  for (double v : values) sum_squares += (v - mean) * (v - mean);
  return std::sqrt(sum_squares / static_cast<double>(values.size() - 1));
}

// Standard error of the mean, s / sqrt(n). Throws std::invalid_argument for fewer than two
// values.
inline double StandardError(std::span<const double> values) {
  return SampleStandardDeviation(values) / std::sqrt(static_cast<double>(values.size()));
}

struct ReplicateStats {
  std::size_t count = 0;
  double mean = 0.0;
  // NaN when count is 1: one replicate says nothing about the spread.
  double standard_deviation = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();
};

// All three at once. Throws std::invalid_argument for no values; one value gives NaN spread.
inline ReplicateStats SummarizeReplicates(std::span<const double> values) {
  ReplicateStats stats;
  stats.count = values.size();
  stats.mean = Mean(values);
  if (values.size() >= 2) {
    stats.standard_deviation = SampleStandardDeviation(values);
    stats.standard_error = stats.standard_deviation / std::sqrt(static_cast<double>(stats.count));
  }
  return stats;
}

}  // namespace interlock::optimizers
