// GaussianProcess: Gaussian-process regression of a noisy scalar objective over the unit cube,
// the surrogate model of SurrogateSearch (surrogate_search.h).
//
// Model (Rasmussen & Williams 2006, "Gaussian Processes for Machine Learning", R&W below):
//   y_i = m + f(x_i) + e_i,  f ~ GP(0, k),  e_i ~ N(0, s_n^2) independent,
// with
//  - a constant mean m, estimated by generalized least squares for the current kernel (R&W
//    §2.7, eq. 2.42 with a vague prior on m); the prediction carries m's uncertainty (eq. 2.42's
//    variance term), so that the variance does not shrink to zero far from the data;
//  - an anisotropic (ARD) Matérn-5/2 kernel,
//      k(x, x') = s_f^2 (1 + sqrt(5) r + 5 r^2 / 3) exp(-sqrt(5) r),
//      r^2 = sum_j (x_j - x'_j)^2 / l_j^2,
//    R&W eq. 4.17 with the ARD metric M = diag(l)^-2 of eqs. 5.1-5.2 (one length scale l_j
//    per input). Matérn-5/2 rather than the squared exponential (R&W eq. 4.9) because the
//    squared exponential is infinitely differentiable, a smoothness a DEM response does not
//    have; with few points it then over-extrapolates and under-states the uncertainty (R&W
//    §4.2.1 quotes Stein 1999 on this). Matérn-5/2 is twice differentiable, the usual choice
//    in Bayesian optimization (Snoek, Larochelle & Adams 2012);
//  - a nugget s_n^2 for the measurement noise (R&W eq. 2.20), estimated with the rest.
//
// Inputs are points of the unit cube [0, 1]^d (the caller maps its DesignSpace with ToUnit), so
// that the length-scale bounds below mean the same for every study. Outputs are standardized
// inside (subtract their mean, divide by their standard deviation) so that the bounds of the
// signal and noise variances are relative to the spread of the data; every value this class
// returns is in the caller's units again.
//
// Hyperparameters theta = (log l_1..log l_d, log s_f^2, log s_n^2) (standardized units) are
// fitted by maximizing the log marginal likelihood (R&W eq. 2.30)
//   log p(y | X, theta) = -1/2 y^T K_y^-1 y - 1/2 log|K_y| - n/2 log 2 pi,  K_y = K + s_n^2 I
// with NLopt's LN_BOBYQA, started from a few fixed points (FitOptions), within the box:
//   l_j     in [0.02, 10]  (below a fiftieth of the range, 50 points cannot resolve a feature;
//                           above ten times it, the function is linear along x_j);
//   s_f^2   in [0.01, 100] (the standardized data have variance 1);
//   s_n^2   in [1e-6, 1]   (a millionth of the data's variance keeps K_y well conditioned even
//                           for noise-free data; the whole variance: the data are all noise).
// The fit is a pure function of the data and the options (no random starts, no warm start from
// an earlier fit), so that replaying the same evaluations gives the same model bit for bit.
//
// Linear algebra with Eigen: one Cholesky factorization K_y = L L^T per fit (R&W Algorithm 2.1);
// when it fails (a matrix that rounding made indefinite), jitter of 1e-10, 1e-9, ... 1e-4 times
// the mean diagonal is added until it succeeds.
#pragma once

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace interlock::optimizers {

// The hyperparameters of the kernel and the noise, in standardized units (see the header).
struct GpHyperparameters {
  std::vector<double> log_length_scales;  // log l_j, one per input dimension
  double log_signal_variance = 0.0;       // log s_f^2
  double log_noise_variance = std::log(1e-2);  // log s_n^2
};

struct GpFitOptions {
  // Largest number of likelihood evaluations of each local fit (> 0).
  int max_evaluations_per_start = 300;
  // Starts of the fits (log-hyperparameters as above); each a length scale for every input,
  // a signal variance and a noise variance. The best likelihood over the starts wins.
  // Default: (l, s_f^2, s_n^2) = (0.3, 1, 1e-2), (1, 1, 0.1), (0.1, 1, 1e-4): a moderately
  // wiggly, a smooth and noisy, and a wiggly near-interpolating model, which between them
  // cover the shapes of the likelihood that a few dozen points show.
  struct Start {
    double length_scale;
    double signal_variance;
    double noise_variance;
  };
  std::vector<Start> starts = {{0.3, 1.0, 1e-2}, {1.0, 1.0, 0.1}, {0.1, 1.0, 1e-4}};
};

// Bounds of the hyperparameters (see the header), natural units.
inline constexpr double kGpMinLengthScale = 0.02;
inline constexpr double kGpMaxLengthScale = 10.0;
inline constexpr double kGpMinSignalVariance = 0.01;
inline constexpr double kGpMaxSignalVariance = 100.0;
inline constexpr double kGpMinNoiseVariance = 1e-6;
inline constexpr double kGpMaxNoiseVariance = 1.0;

// The posterior of the latent function f (plus the mean m) at one point.
struct GpPrediction {
  double mean = 0.0;      // E[m + f(x) | data] [output unit]
  double variance = 0.0;  // Var[m + f(x) | data], without the noise [output unit^2]
};

class GaussianProcess {
 public:
  GaussianProcess();
  ~GaussianProcess();
  GaussianProcess(const GaussianProcess&);
  GaussianProcess& operator=(const GaussianProcess&);
  GaussianProcess(GaussianProcess&&) noexcept;
  GaussianProcess& operator=(GaussianProcess&&) noexcept;

  // Fits the hyperparameters by maximum likelihood, then conditions on the data. `points` are
  // in the unit cube (all of one dimension >= 1), `values` finite, one per point; at least one
  // point. Repeated points (replicates) are welcome: the nugget is what they estimate. Throws
  // std::invalid_argument for mismatched sizes, a point outside [0, 1]^d or a non-finite value.
  void Fit(const std::vector<std::vector<double>>& points, const std::vector<double>& values,
           const GpFitOptions& options = {});

  // Conditions on the data with the given hyperparameters (no likelihood search): for tests,
  // and for the kriging believer, which adds fantasy points under the same hyperparameters.
  void Condition(const std::vector<std::vector<double>>& points, const std::vector<double>& values,
                 const GpHyperparameters& hyperparameters);

  // Adds one observation under the current hyperparameters and the current standardization of
  // the outputs, and conditions on it (the kriging believer's fantasy points: the model stays
  // the same model, only better informed). Requires fitted().
  void AddObservation(const std::vector<double>& point, double value);

  bool fitted() const;
  std::size_t size() const;       // number of data points
  std::size_t dimension() const;  // input dimension
  const GpHyperparameters& hyperparameters() const;
  // The log marginal likelihood (R&W eq. 2.30) of the standardized data at the current
  // hyperparameters.
  double log_marginal_likelihood() const;
  // The noise variance s_n^2 in the caller's output units.
  double noise_variance() const;
  // The data as given (unit-cube points, values in the caller's units).
  const std::vector<std::vector<double>>& points() const;
  const std::vector<double>& values() const;

  // Posterior at `x` (unit cube, dimension()), R&W eqs. 2.25-2.26 with the mean term of
  // eq. 2.42. Requires fitted().
  GpPrediction Predict(const std::vector<double>& x) const;

  // Opaque: defined in gaussian_process.cc (public only so that its helpers there can name it).
  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace interlock::optimizers
