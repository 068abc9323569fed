#include "optimizers/least_squares_uncertainty.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace interlock::optimizers {

LeastSquaresUncertainty AnalyzeLeastSquares(const std::vector<std::vector<double>>& jacobian,
                                            const std::vector<double>& weights,
                                            const std::vector<double>& scales,
                                            const UncertaintyOptions& options) {
  const std::size_t m = jacobian.size();
  const std::size_t n = scales.size();
  if (weights.size() != m) throw std::invalid_argument("one weight per Jacobian row");
  Eigen::MatrixXd js(m, n);
  for (std::size_t i = 0; i < m; ++i) {
    if (jacobian[i].size() != n) throw std::invalid_argument("one Jacobian column per scale");
    for (std::size_t j = 0; j < n; ++j) js(i, j) = jacobian[i][j] * scales[j];
  }
  const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(weights.data(), m);
  const Eigen::MatrixXd h = js.transpose() * w.asDiagonal() * js;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  LeastSquaresUncertainty out;
  out.determined.assign(n, true);
  out.std_dev.assign(n, nan);
  out.half_width.assign(n, nan);
  out.covariance.assign(n, std::vector<double>(n, nan));
  out.correlation.assign(n, std::vector<double>(n, nan));
  if (n == 0) return out;

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(h);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double largest = values.maxCoeff();
  for (std::size_t k = 0; k < n; ++k) {
    out.eigenvalues.push_back(values(static_cast<Eigen::Index>(k)));
    const bool null = !(largest > 0.0) || !std::isfinite(largest) ||
                      values(static_cast<Eigen::Index>(k)) <= options.singular_ratio * largest;
    if (!null) {
      ++out.rank;
      continue;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double component = eigen.eigenvectors()(static_cast<Eigen::Index>(j),
                                                    static_cast<Eigen::Index>(k));
      if (std::abs(component) > options.null_component) out.determined[j] = false;
    }
  }

  std::vector<Eigen::Index> kept;
  for (std::size_t j = 0; j < n; ++j) {
    if (out.determined[j]) kept.push_back(static_cast<Eigen::Index>(j));
  }
  if (kept.empty()) return out;
  const auto size = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd block(size, size);
  for (Eigen::Index a = 0; a < size; ++a) {
    for (Eigen::Index b = 0; b < size; ++b) block(a, b) = h(kept[a], kept[b]);
  }
  const Eigen::MatrixXd inverse = block.inverse();
  for (Eigen::Index a = 0; a < size; ++a) {
    const auto j = static_cast<std::size_t>(kept[a]);
    for (Eigen::Index b = 0; b < size; ++b) {
      const auto k = static_cast<std::size_t>(kept[b]);
      out.covariance[j][k] = inverse(a, b) * scales[j] * scales[k];
      out.correlation[j][k] = inverse(a, b) / std::sqrt(inverse(a, a) * inverse(b, b));
    }
    out.std_dev[j] = std::sqrt(out.covariance[j][j]);
    out.half_width[j] = options.z * out.std_dev[j];
  }
  return out;
}

}  // namespace interlock::optimizers
