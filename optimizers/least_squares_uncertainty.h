// How well a weighted least-squares fit determines its parameters, from the Jacobian of the
// model at the best point: the Gauss-Newton approximation of the covariance,
//   Cov(x) = (J^T W J)^-1,  W = diag(1 / sigma_i^2),
// the standard linearized result for measurements with known standard deviations sigma_i
// (Seber & Wild, Nonlinear Regression, 1989, §2.1; Dakota's nonlinear least squares reports the
// same "confidence intervals" from J at the solution; Press et al., Numerical Recipes, §15.6).
// An approximate 95 % interval is x_j ± 1.96 sqrt(Cov_jj).
//
// A parameter the data cannot determine makes J^T W J (near-)singular; inverting it anyway
// gives huge or meaningless numbers. So the matrix is first made unit-free — each column of J
// multiplied by its parameter's scale (the step's scale: the value or the bounds' span), or a
// stiffness of 1e11 Pa/m beside a ratio of 1 would look singular from units alone — and its
// eigenvalues compared: an eigenvalue below `singular_ratio` × the largest is a direction of
// parameter space the targets do not see, and every parameter with a component above
// `null_component` in it is named undetermined. The determined ones get the covariance of the
// fit with the undetermined held where they are (the inverse of their own block).
#pragma once

#include <string>
#include <vector>

namespace interlock::optimizers {

struct UncertaintyOptions {
  double singular_ratio = 1e-8;  // eigenvalue / largest below this: a null direction
  double null_component = 0.1;   // |eigenvector component| above this: that parameter is in it
  double z = 1.959963984540054;  // two-sided 95 % normal quantile
};

struct LeastSquaresUncertainty {
  std::vector<bool> determined;             // per parameter
  std::vector<double> std_dev;              // sqrt(Cov_jj); NaN when undetermined
  std::vector<double> half_width;           // z × std_dev (the ± of the interval); NaN likewise
  std::vector<std::vector<double>> covariance;   // NaN rows/columns for undetermined ones
  std::vector<std::vector<double>> correlation;  // Cov_jk / (s_j s_k); NaN likewise
  std::vector<double> eigenvalues;          // of the scaled J^T W J, ascending
  int rank = 0;                             // eigenvalues above singular_ratio × largest
};

// `jacobian`: one row per target (d model_i / d x_j, in the model's and parameters' units);
// `weights`: 1 / sigma_i^2 per target; `scales`: a positive scale per parameter.
LeastSquaresUncertainty AnalyzeLeastSquares(const std::vector<std::vector<double>>& jacobian,
                                            const std::vector<double>& weights,
                                            const std::vector<double>& scales,
                                            const UncertaintyOptions& options = {});

}  // namespace interlock::optimizers
