// Designs of experiments over a DesignSpace: full-factorial grids and Latin hypercube samples.
//
// A design is a list of points, each a std::vector<double> with one coordinate per variable
// (a categorical variable holds its choice index). The designs only propose points: running
// them (replicates, threads, MPI ranks, the store's cache) is the caller's business, which is
// why they are plain data and not a callback loop.
//
// Latin hypercube samples are deterministic for a seed on every platform: std::mt19937_64's
// output sequence is fixed by the C++ standard, and the mapping from its integers to uniform
// doubles and to permutations is done here rather than by std::uniform_*_distribution, whose
// algorithms differ between standard libraries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "optimizers/design_space.h"

namespace interlock::optimizers {

using DesignPoints = std::vector<std::vector<double>>;

// Largest design FullFactorial builds; a grid beyond this is almost certainly a typo in the
// levels and would exhaust memory before a run starts.
inline constexpr std::size_t kMaxGridPoints = 10'000'000;

// Full-factorial grid. `levels` has one entry per variable:
//  - continuous: number of equally spaced values from lower to upper inclusive (>= 1; 1 takes
//    the middle of the range);
//  - integer: 0 takes every whole number in [lower, upper]; 1..LevelCount() takes that many
//    values equally spaced from lower to upper, rounded to whole numbers (all distinct);
//  - categorical: 0 or choices.size(); either takes every choice.
// Points are in row-major order: the last variable varies fastest. Throws
// std::invalid_argument naming the variable for a bad level count, or when the grid would
// exceed kMaxGridPoints.
DesignPoints FullFactorial(const DesignSpace& space, const std::vector<int>& levels);

// The same with `continuous_levels` values for every continuous variable and every level of
// each integer and categorical variable.
DesignPoints FullFactorial(const DesignSpace& space, int continuous_levels);

struct LatinHypercubeOptions {
  int points = 10;         // number of samples n (>= 1)
  std::uint64_t seed = 1;  // seeds std::mt19937_64; the same seed gives the same design
  // true: each sample sits at the centre of its cell ((k + 0.5)/n in the unit cube) instead of
  // a uniform position within it; only the permutations are random.
  bool centered = false;

  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// Latin hypercube sample: along every variable the unit interval is cut into n equal bins and
// each bin holds exactly one sample (in the unit cube, before DesignSpace::FromUnit maps it;
// for a continuous variable that is also true of [lower, upper] cut into n equal bins). Discrete
// variables take the level whose cell contains the sample, so each level is drawn about
// n/levels times.
DesignPoints LatinHypercube(const DesignSpace& space, const LatinHypercubeOptions& options);

// A space-filling subset of `candidates`: `count` of them chosen greedily by the maximin rule in
// the unit cube (DesignSpace::ToUnit) — first the candidate nearest the cube's centre, then
// each time the candidate whose distance to the nearest one already chosen is largest (ties:
// the earlier candidate) — in the order chosen (Johnson, Moore & Ylvisaker 1990 define the
// maximin criterion; this is its usual greedy construction). For a design restricted to a
// feasible region: draw a Latin hypercube larger than needed, keep its feasible points, and
// thin them with this. Fewer candidates than `count`: all of them, in that order.
DesignPoints MaximinSubset(const DesignSpace& space, const DesignPoints& candidates, int count);

}  // namespace interlock::optimizers
