#include "optimizers/expected_improvement.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace interlock::optimizers {

const char* AcquisitionName(Acquisition acquisition) {
  switch (acquisition) {
    case Acquisition::kAugmentedExpectedImprovement:
      return "augmented_ei";
    case Acquisition::kExpectedImprovement:
      return "ei";
  }
  return "?";
}

Acquisition AcquisitionFromName(std::string_view name) {
  if (name == "augmented_ei") return Acquisition::kAugmentedExpectedImprovement;
  if (name == "ei") return Acquisition::kExpectedImprovement;
  throw std::invalid_argument(fmt::format(
      "acquisition '{}' is not known; use \"augmented_ei\" or \"ei\"", std::string(name)));
}

double ExpectedImprovement(double mean, double sd, double incumbent) {
  const double gap = incumbent - mean;
  // Below this the normal terms are rounding noise beside the gap.
  if (!(sd > 1e-12 * (1.0 + std::abs(gap)))) return std::max(gap, 0.0);
  const double z = gap / sd;
  const double cdf = 0.5 * std::erfc(-z / std::numbers::sqrt2);
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
  // The closed form can round a hair below zero far below the incumbent.
  return std::max(0.0, gap * cdf + sd * pdf);
}

double AugmentedExpectedImprovement(double mean, double sd, double incumbent, double noise_sd) {
  const double ei = ExpectedImprovement(mean, sd, incumbent);
  if (!(noise_sd > 0.0)) return ei;
  const double total = std::sqrt(sd * sd + noise_sd * noise_sd);
  return ei * (1.0 - noise_sd / total);
}

ExpectedImprovementCriterion::ExpectedImprovementCriterion(const GaussianProcess& model,
                                                           Acquisition acquisition)
    : model_(&model), acquisition_(acquisition) {
  if (!model.fitted()) throw std::logic_error("ExpectedImprovementCriterion: model not fitted");
  noise_sd_ = std::sqrt(model.noise_variance());
  // Huang et al.'s c = 1 for AEI; c = 0 (the posterior mean alone) for the plug-in EI.
  const double c = acquisition == Acquisition::kAugmentedExpectedImprovement ? 1.0 : 0.0;
  double best_score = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& point : model.points()) {
    const GpPrediction p = model.Predict(point);
    const double score = p.mean + c * std::sqrt(p.variance);
    // Strictly less: the earliest point wins ties, for determinism.
    if (score < best_score) {
      best_score = score;
      incumbent_ = p.mean;
      incumbent_point_ = point;
    }
  }
}

double ExpectedImprovementCriterion::operator()(const std::vector<double>& unit_point) const {
  const GpPrediction p = model_->Predict(unit_point);
  const double sd = std::sqrt(p.variance);
  if (acquisition_ == Acquisition::kAugmentedExpectedImprovement) {
    return AugmentedExpectedImprovement(p.mean, sd, incumbent_, noise_sd_);
  }
  return ExpectedImprovement(p.mean, sd, incumbent_);
}

}  // namespace interlock::optimizers
