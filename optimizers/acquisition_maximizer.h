// MaximizeAcquisition: the inner optimization of a surrogate search, global then local, over
// the unit cube and restricted to points a caller's pre-run check accepts.
//
// An acquisition such as expected improvement is cheap to evaluate but multimodal (it is zero
// near every evaluated point and peaks between them), so a single local search finds the
// nearest peak, not the best. Here:
//  1. global: a Latin hypercube of `candidates` points (doe.h, a fixed seed) is scored, and the
//     infeasible ones are dropped;
//  2. local: from the `local_starts` best feasible candidates, NLopt's LN_BOBYQA climbs the
//     criterion within the cube, an infeasible point scoring below every feasible one (a
//     penalty, so that BOBYQA's quadratic model steers away from it);
//  3. the best feasible point of all that was scored wins (ties: the one scored first).
// Every point returned has passed `feasible`: a point that a pre-run constraint rules out is
// never proposed. The result depends only on the criterion, the feasibility test and the
// options, so the same inputs give the same point.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace interlock::optimizers {

struct AcquisitionMaximizerOptions {
  // Latin hypercube points scored in the global stage; 0 = 500 per dimension (enough that
  // between the ~50 data points of a typical budget every basin holds several candidates).
  int candidates = 0;
  // Local searches started from the best distinct feasible candidates (>= 0; 0: global only).
  int local_starts = 5;
  // Criterion evaluations of each local search (> 0).
  int local_evaluations = 150;
  // Seed of the candidate Latin hypercube.
  std::uint64_t seed = 1;

  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// Maximizes `criterion` over the points u of [0, 1]^dimension with feasible(u) true (an empty
// `feasible` accepts every point). Returns nullopt when no candidate is feasible. The criterion
// must be finite; it is maximized, and values below 0 count as 0 where ties are broken.
std::optional<std::vector<double>> MaximizeAcquisition(
    const std::function<double(const std::vector<double>&)>& criterion, std::size_t dimension,
    const std::function<bool(const std::vector<double>&)>& feasible,
    const AcquisitionMaximizerOptions& options);

}  // namespace interlock::optimizers
