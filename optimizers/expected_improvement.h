// Expected improvement criteria for minimizing a noisy objective with a GaussianProcess.
//
// Expected improvement (EI; Jones, Schonlau & Welch 1998, J. Global Optim. 13:455, eq. 15):
// with the posterior mean mu(x), the posterior standard deviation s(x) of the latent function
// and an incumbent value T,
//   EI(x) = (T - mu) Phi(z) + s phi(z),  z = (T - mu) / s,
// the expected amount by which f(x) falls below T. Jones et al. take T as the lowest observed
// value, which noise makes meaningless: the lowest of n noisy values is biased low by about the
// noise's standard deviation times sqrt(2 log n), so EI then chases lucky draws. Both criteria
// here take T from the posterior mean instead.
//
//  - kAugmentedExpectedImprovement (the default; Huang, Allen, Notz & Zeng 2006, "Global
//    optimization of stochastic black-box systems via sequential kriging meta-models",
//    J. Global Optim. 34:441): the incumbent is the "effective best solution" x**, the evaluated
//    point minimizing mu(x) + c s(x) with c = 1 (their recommended value: a point the model is
//    both low and sure about), T = mu(x**); and EI is multiplied by
//      1 - sigma_e / sqrt(s^2(x) + sigma_e^2),
//    sigma_e the noise standard deviation, which goes to zero where s(x) is small beside the
//    noise: another replicate there would teach little. This is what makes AEI spread a small
//    budget instead of re-sampling the incumbent.
//  - kExpectedImprovement: plain EI with the plug-in incumbent T = min over evaluated points of
//    mu(x) (the "EI with plug-in" of Picheny, Wagner & Ginsbourger 2013, Struct. Multidisc.
//    Optim. 48:607). For noise-free data it is Jones et al.'s EI.
#pragma once

#include <string_view>
#include <vector>

#include "optimizers/gaussian_process.h"

namespace interlock::optimizers {

enum class Acquisition { kAugmentedExpectedImprovement, kExpectedImprovement };

// "augmented_ei", "ei".
const char* AcquisitionName(Acquisition acquisition);
// The acquisition called `name`; throws std::invalid_argument listing the names otherwise.
Acquisition AcquisitionFromName(std::string_view name);

// Jones et al.'s EI for minimization at a point with posterior `mean` and standard deviation
// `sd` (>= 0) below `incumbent`. With sd == 0 it is max(incumbent - mean, 0).
double ExpectedImprovement(double mean, double sd, double incumbent);

// Huang et al.'s augmented EI: ExpectedImprovement times 1 - noise_sd / sqrt(sd^2 + noise_sd^2)
// (1 for noise_sd == 0; 0 for sd == 0 < noise_sd).
double AugmentedExpectedImprovement(double mean, double sd, double incumbent, double noise_sd);

// A criterion bound to one fitted model: computes the incumbent once from the model's data
// points, then evaluates the acquisition anywhere in the unit cube.
class ExpectedImprovementCriterion {
 public:
  // `model` must be fitted and outlive the criterion.
  ExpectedImprovementCriterion(const GaussianProcess& model, Acquisition acquisition);

  double incumbent() const { return incumbent_; }
  // The evaluated point (unit cube) that gave the incumbent.
  const std::vector<double>& incumbent_point() const { return incumbent_point_; }
  // The acquisition at `unit_point` (>= 0).
  double operator()(const std::vector<double>& unit_point) const;

 private:
  const GaussianProcess* model_;
  Acquisition acquisition_;
  double incumbent_ = 0.0;
  std::vector<double> incumbent_point_;
  double noise_sd_ = 0.0;
};

}  // namespace interlock::optimizers
