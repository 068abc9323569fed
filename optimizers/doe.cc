#include "optimizers/doe.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>

namespace interlock::optimizers {
namespace {

void RequireNonEmpty(const DesignSpace& space, const char* what) {
  space.Validate();
  if (space.Dimension() == 0) {
    throw std::invalid_argument(fmt::format("{}: the design space has no variables", what));
  }
}

// The values one variable takes in a full-factorial grid.
std::vector<double> GridValues(const DesignVariable& v, int levels) {
  const auto fail = [&v, levels](const std::string& rule) {
    throw std::invalid_argument(
        fmt::format("FullFactorial: levels for '{}' is {}; {}", v.name, levels, rule));
  };
  std::vector<double> values;
  switch (v.kind) {
    case VariableKind::kContinuous: {
      if (levels < 1) fail("a continuous variable needs at least 1");
      if (levels == 1) return {0.5 * (v.lower + v.upper)};
      const double step = (v.upper - v.lower) / (levels - 1);
      for (int i = 0; i < levels; ++i) values.push_back(v.lower + i * step);
      // The last value is the bound itself, not lower + (levels-1)*step with its rounding.
      values.back() = v.upper;
      return values;
    }
    case VariableKind::kInteger: {
      const std::size_t count = v.LevelCount();
      if (levels < 0) fail("an integer variable takes 0 (every whole number) or more");
      if (static_cast<std::size_t>(levels) > count) {
        fail(fmt::format("an integer variable in [{}, {}] has only {} whole numbers", v.lower,
                         v.upper, count));
      }
      if (count > kMaxGridPoints && levels == 0) {
        fail(fmt::format("every whole number in [{}, {}] is more than {} values", v.lower, v.upper,
                         kMaxGridPoints));
      }
      if (levels == 0 || static_cast<std::size_t>(levels) == count) {
        for (std::size_t i = 0; i < count; ++i) values.push_back(v.lower + static_cast<double>(i));
        return values;
      }
      if (levels == 1) return {std::floor(0.5 * (v.lower + v.upper))};
      // Spacing >= 1 between the unrounded values keeps the rounded ones distinct.
      const double step = (v.upper - v.lower) / (levels - 1);
      for (int i = 0; i < levels; ++i) values.push_back(std::round(v.lower + i * step));
      values.back() = v.upper;
      return values;
    }
    case VariableKind::kCategorical: {
      const std::size_t count = v.choices.size();
      if (levels != 0 && static_cast<std::size_t>(levels) != count) {
        fail(fmt::format("a categorical variable takes 0 or its {} choices", count));
      }
      for (std::size_t i = 0; i < count; ++i) values.push_back(static_cast<double>(i));
      return values;
    }
  }
  return values;
}

// Uniform double in [0, 1) from the top 53 bits: exact, and the same on every platform.
double UnitUniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, bound) by rejection (no modulo bias), the same on every platform.
std::uint64_t UniformBelow(std::mt19937_64& rng, std::uint64_t bound) {
  // Values at or above `limit` would make the low residues more likely; draw again.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t r;
  do {
    r = rng();
  } while (r >= limit);
  return r % bound;
}

}  // namespace

DesignPoints FullFactorial(const DesignSpace& space, const std::vector<int>& levels) {
  RequireNonEmpty(space, "FullFactorial");
  if (levels.size() != space.Dimension()) {
    throw std::invalid_argument(
        fmt::format("FullFactorial: levels has {} entries, the design space {} variables",
                    levels.size(), space.Dimension()));
  }
  std::vector<std::vector<double>> axes;
  std::size_t total = 1;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    axes.push_back(GridValues(space.variables[i], levels[i]));
    if (total > kMaxGridPoints / axes.back().size()) {
      throw std::invalid_argument(
          fmt::format("FullFactorial: levels give more than {} points (at variable '{}')",
                      kMaxGridPoints, space.variables[i].name));
    }
    total *= axes.back().size();
  }
  DesignPoints points;
  points.reserve(total);
  // An odometer over the axes, last digit fastest.
  std::vector<std::size_t> digit(axes.size(), 0);
  for (std::size_t p = 0; p < total; ++p) {
    std::vector<double> point(axes.size());
    for (std::size_t i = 0; i < axes.size(); ++i) point[i] = axes[i][digit[i]];
    points.push_back(std::move(point));
    for (std::size_t i = axes.size(); i-- > 0;) {
      if (++digit[i] < axes[i].size()) break;
      digit[i] = 0;
    }
  }
  return points;
}

DesignPoints FullFactorial(const DesignSpace& space, int continuous_levels) {
  std::vector<int> levels;
  for (const DesignVariable& v : space.variables) {
    levels.push_back(v.kind == VariableKind::kContinuous ? continuous_levels : 0);
  }
  return FullFactorial(space, levels);
}

void LatinHypercubeOptions::Validate() const {
  if (points < 1) {
    throw std::invalid_argument(
        fmt::format("LatinHypercubeOptions: points ({}) must be at least 1", points));
  }
}

DesignPoints LatinHypercube(const DesignSpace& space, const LatinHypercubeOptions& options) {
  options.Validate();
  RequireNonEmpty(space, "LatinHypercube");
  const std::size_t n = static_cast<std::size_t>(options.points);
  const std::size_t dimension = space.Dimension();
  std::mt19937_64 rng(options.seed);

  std::vector<std::vector<double>> unit(n, std::vector<double>(dimension));
  std::vector<std::size_t> permutation(n);
  for (std::size_t j = 0; j < dimension; ++j) {
    for (std::size_t i = 0; i < n; ++i) permutation[i] = i;
    // Fisher–Yates shuffle.
    for (std::size_t i = n; i > 1; --i) {
      std::swap(permutation[i - 1], permutation[UniformBelow(rng, i)]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double offset = options.centered ? 0.5 : UnitUniform(rng);
      double u = (static_cast<double>(permutation[i]) + offset) / static_cast<double>(n);
      // Rounding of (k + offset)/n must not push a sample into the next bin.
      const double bin_top = static_cast<double>(permutation[i] + 1) / static_cast<double>(n);
      if (u >= bin_top) u = std::nextafter(bin_top, 0.0);
      unit[i][j] = u;
    }
  }
  DesignPoints points;
  points.reserve(n);
  for (const std::vector<double>& u : unit) points.push_back(space.FromUnit(u));
  return points;
}

DesignPoints MaximinSubset(const DesignSpace& space, const DesignPoints& candidates, int count) {
  if (count < 0) throw std::invalid_argument("MaximinSubset: count must be >= 0");
  const std::size_t n = candidates.size();
  if (n <= static_cast<std::size_t>(count)) return candidates;
  std::vector<std::vector<double>> unit;
  unit.reserve(n);
  for (const std::vector<double>& x : candidates) unit.push_back(space.ToUnit(x));
  auto squared_distance = [](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) d += (a[j] - b[j]) * (a[j] - b[j]);
    return d;
  };
  // nearest[i]: squared distance from candidate i to the nearest chosen one (the centre at first).
  std::vector<double> nearest(n);
  for (std::size_t i = 0; i < n; ++i) {
    nearest[i] = squared_distance(unit[i], std::vector<double>(unit[i].size(), 0.5));
  }
  std::vector<bool> taken(n, false);
  DesignPoints chosen;
  for (int k = 0; k < count; ++k) {
    std::size_t pick = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (taken[i]) continue;
      const bool better = pick == n || (k == 0 ? nearest[i] < nearest[pick] : nearest[i] > nearest[pick]);
      if (better) pick = i;
    }
    taken[pick] = true;
    chosen.push_back(candidates[pick]);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = squared_distance(unit[i], unit[pick]);
      nearest[i] = k == 0 ? d : std::min(nearest[i], d);
    }
  }
  return chosen;
}

}  // namespace interlock::optimizers
