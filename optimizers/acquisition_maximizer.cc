#include "optimizers/acquisition_maximizer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>
#include <stdexcept>

#include "optimizers/design_space.h"
#include "optimizers/doe.h"

namespace interlock::optimizers {

void AcquisitionMaximizerOptions::Validate() const {
  if (candidates < 0) {
    throw std::invalid_argument(fmt::format(
        "AcquisitionMaximizerOptions.candidates is {}; use 0 (automatic) or more", candidates));
  }
  if (local_starts < 0) {
    throw std::invalid_argument(fmt::format(
        "AcquisitionMaximizerOptions.local_starts is {}; it must be >= 0", local_starts));
  }
  if (local_evaluations <= 0) {
    throw std::invalid_argument(fmt::format(
        "AcquisitionMaximizerOptions.local_evaluations is {}; it must be positive",
        local_evaluations));
  }
}

namespace {

struct LocalContext {
  const std::function<double(const std::vector<double>&)>* criterion = nullptr;
  const std::function<bool(const std::vector<double>&)>* feasible = nullptr;
  std::vector<double> point;  // scratch
  std::vector<double> best_point;
  double best_value = -std::numeric_limits<double>::infinity();
};

// NLopt minimizes: the negative criterion, and +1 (worse than any feasible point's -EI <= 0)
// where the point is infeasible.
double NegativeCriterion(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* ctx = static_cast<LocalContext*>(data);
  ctx->point.assign(x, x + n);
  // BOBYQA stays inside its bounds, but rounding may not.
  for (double& u : ctx->point) u = std::clamp(u, 0.0, 1.0);
  if (*ctx->feasible && !(*ctx->feasible)(ctx->point)) return 1.0;
  const double value = (*ctx->criterion)(ctx->point);
  if (!std::isfinite(value)) return 1.0;
  if (value > ctx->best_value) {
    ctx->best_value = value;
    ctx->best_point = ctx->point;
  }
  return -value;
}

}  // namespace

std::optional<std::vector<double>> MaximizeAcquisition(
    const std::function<double(const std::vector<double>&)>& criterion, std::size_t dimension,
    const std::function<bool(const std::vector<double>&)>& feasible,
    const AcquisitionMaximizerOptions& options) {
  options.Validate();
  if (dimension == 0) throw std::invalid_argument("MaximizeAcquisition: dimension 0");
  DesignSpace cube;
  for (std::size_t j = 0; j < dimension; ++j) {
    DesignVariable v;
    v.name = fmt::format("u{}", j);
    v.lower = 0.0;
    v.upper = 1.0;
    cube.variables.push_back(v);
  }
  LatinHypercubeOptions lhs;
  lhs.points = options.candidates > 0 ? options.candidates : 500 * static_cast<int>(dimension);
  lhs.seed = options.seed;
  const DesignPoints candidates = LatinHypercube(cube, lhs);

  // Global stage.
  std::vector<std::size_t> feasible_index;
  std::vector<double> score;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (feasible && !feasible(candidates[i])) continue;
    const double value = criterion(candidates[i]);
    feasible_index.push_back(i);
    score.push_back(std::isfinite(value) ? std::max(value, 0.0) : 0.0);
  }
  if (feasible_index.empty()) return std::nullopt;
  std::vector<std::size_t> order(feasible_index.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable: equal scores keep the candidates' order.
  std::stable_sort(order.begin(), order.end(),
                   [&score](std::size_t a, std::size_t b) { return score[a] > score[b]; });

  LocalContext ctx;
  ctx.criterion = &criterion;
  ctx.feasible = &feasible;
  ctx.best_point = candidates[feasible_index[order.front()]];
  ctx.best_value = score[order.front()];

  // Local stage: starts at least a cell apart, so that five starts are five basins rather than
  // five neighbours on one peak.
  // (The side of a cube holding one candidate on average.)
  const double min_separation =
      std::pow(static_cast<double>(candidates.size()), -1.0 / static_cast<double>(dimension));
  std::vector<std::vector<double>> starts;
  const auto wanted_starts = static_cast<std::size_t>(options.local_starts);
  for (std::size_t k = 0; k < order.size() && starts.size() < wanted_starts; ++k) {
    const std::vector<double>& c = candidates[feasible_index[order[k]]];
    if (score[order[k]] <= 0.0) break;  // a flat zero criterion gives BOBYQA nothing to climb
    bool distinct = true;
    for (const std::vector<double>& s : starts) {
      double d2 = 0.0;
      for (std::size_t j = 0; j < dimension; ++j) d2 += (c[j] - s[j]) * (c[j] - s[j]);
      if (d2 < min_separation * min_separation) {
        distinct = false;
        break;
      }
    }
    if (distinct) starts.push_back(c);
  }
  const std::vector<double> lower(dimension, 0.0), upper(dimension, 1.0);
  for (std::vector<double> x : starts) {
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(dimension));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(NegativeCriterion, &ctx);
    opt.set_maxeval(options.local_evaluations);
    opt.set_xtol_abs(1e-5);
    opt.set_initial_step(0.5 * min_separation);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
      // ctx holds the best feasible point seen.
    } catch (const std::runtime_error&) {
      // A failed local search leaves the candidates' best.
    }
  }
  return ctx.best_point;
}

}  // namespace interlock::optimizers
