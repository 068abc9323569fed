#include "optimizers/gaussian_process.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

namespace interlock::optimizers {
namespace {

constexpr double kSqrt5 = 2.2360679774997896964;

// Matérn-5/2 correlation at scaled distance r (R&W eq. 4.17 without s_f^2).
double Matern52(double r) {
  const double s = kSqrt5 * r;
  return (1.0 + s + s * s / 3.0) * std::exp(-s);
}

// The factor L of K_y = L L^T, with the jitter that made it succeed.
struct Factor {
  Eigen::LLT<Eigen::MatrixXd> llt;
  bool ok = false;
};

// Cholesky of `k`; when rounding makes it indefinite, retries with jitter of 1e-10 .. 1e-4 of
// the mean diagonal added (the jittered matrix is the one factored and later used).
Factor Factorize(Eigen::MatrixXd k) {
  Factor factor;
  factor.llt.compute(k);
  if (factor.llt.info() == Eigen::Success) {
    factor.ok = true;
    return factor;
  }
  const double mean_diagonal = k.diagonal().mean();
  for (double jitter = 1e-10; jitter <= 1e-4 * 1.0001; jitter *= 10.0) {
    Eigen::MatrixXd jittered = k;
    jittered.diagonal().array() += jitter * mean_diagonal;
    factor.llt.compute(jittered);
    if (factor.llt.info() == Eigen::Success) {
      factor.ok = true;
      return factor;
    }
  }
  return factor;
}

}  // namespace

struct GaussianProcess::State {
  std::vector<std::vector<double>> points;  // unit cube
  std::vector<double> values;               // caller's units
  double y_mean = 0.0;                      // standardization of the outputs
  double y_scale = 1.0;
  GpHyperparameters hp;
  std::vector<double> inverse_squared_lengths;  // 1 / l_j^2
  double signal_variance = 1.0;                 // s_f^2, standardized
  Eigen::MatrixXd x;                            // n x d
  Factor factor;
  Eigen::VectorXd alpha;   // K_y^-1 (y - m 1), standardized
  Eigen::VectorXd k_inv_one;  // K_y^-1 1
  double one_k_inv_one = 1.0;  // 1^T K_y^-1 1
  double mean = 0.0;          // GLS estimate of m, standardized
  double lml = -std::numeric_limits<double>::infinity();
};

GaussianProcess::GaussianProcess() = default;
GaussianProcess::~GaussianProcess() = default;
GaussianProcess::GaussianProcess(const GaussianProcess& other)
    : state_(other.state_ ? std::make_unique<State>(*other.state_) : nullptr) {}
GaussianProcess& GaussianProcess::operator=(const GaussianProcess& other) {
  if (this != &other) state_ = other.state_ ? std::make_unique<State>(*other.state_) : nullptr;
  return *this;
}
GaussianProcess::GaussianProcess(GaussianProcess&&) noexcept = default;
GaussianProcess& GaussianProcess::operator=(GaussianProcess&&) noexcept = default;

namespace {

void CheckData(const std::vector<std::vector<double>>& points, const std::vector<double>& values) {
  if (points.empty()) throw std::invalid_argument("GaussianProcess: no data points");
  if (points.size() != values.size()) {
    throw std::invalid_argument(fmt::format("GaussianProcess: {} points but {} values",
                                            points.size(), values.size()));
  }
  const std::size_t d = points.front().size();
  if (d == 0) throw std::invalid_argument("GaussianProcess: points of dimension 0");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != d) {
      throw std::invalid_argument(fmt::format(
          "GaussianProcess: point {} has dimension {}, point 0 has {}", i, points[i].size(), d));
    }
    for (std::size_t j = 0; j < d; ++j) {
      const double u = points[i][j];
      if (!(u >= 0.0 && u <= 1.0)) {
        throw std::invalid_argument(fmt::format(
            "GaussianProcess: point {} coordinate {} is {}; points must lie in the unit cube", i,
            j, u));
      }
    }
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(
          fmt::format("GaussianProcess: value {} is {}; values must be finite", i, values[i]));
    }
  }
}

// Fills everything in `s` that follows from its data and hyperparameters. Returns false when
// K_y could not be factored even with jitter.
bool Update(GaussianProcess::State& s) {
  const std::size_t n = s.points.size();
  const std::size_t d = s.points.front().size();
  s.inverse_squared_lengths.resize(d);
  for (std::size_t j = 0; j < d; ++j) {
    s.inverse_squared_lengths[j] = std::exp(-2.0 * s.hp.log_length_scales[j]);
  }
  s.signal_variance = std::exp(s.hp.log_signal_variance);
  const double noise = std::exp(s.hp.log_noise_variance);
  Eigen::MatrixXd k(n, n);
  for (std::size_t a = 0; a < n; ++a) {
    k(a, a) = s.signal_variance + noise;
    for (std::size_t b = 0; b < a; ++b) {
      double r2 = 0.0;
      for (std::size_t j = 0; j < d; ++j) {
        const double diff = s.x(a, j) - s.x(b, j);
        r2 += diff * diff * s.inverse_squared_lengths[j];
      }
      const double c = s.signal_variance * Matern52(std::sqrt(r2));
      k(a, b) = c;
      k(b, a) = c;
    }
  }
  s.factor = Factorize(std::move(k));
  if (!s.factor.ok) return false;
  Eigen::VectorXd y(n);
  for (std::size_t i = 0; i < n; ++i) y(i) = (s.values[i] - s.y_mean) / s.y_scale;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n));
  s.k_inv_one = s.factor.llt.solve(one);
  const Eigen::VectorXd k_inv_y = s.factor.llt.solve(y);
  s.one_k_inv_one = one.dot(s.k_inv_one);
  // GLS estimate of the constant mean (R&W §2.7 with a vague prior).
  s.mean = one.dot(k_inv_y) / s.one_k_inv_one;
  s.alpha = k_inv_y - s.mean * s.k_inv_one;
  const Eigen::VectorXd residual = y - s.mean * one;
  const auto& l = s.factor.llt.matrixLLT();
  double half_log_det = 0.0;
  for (std::size_t i = 0; i < n; ++i) half_log_det += std::log(l(i, i));
  // R&W eq. 2.30.
  s.lml = -0.5 * residual.dot(s.alpha) - half_log_det -
          0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
  return std::isfinite(s.lml);
}

// Sets the data of `s` (points, values, standardization, the matrix of points).
void SetData(GaussianProcess::State& s, const std::vector<std::vector<double>>& points,
             const std::vector<double>& values) {
  s.points = points;
  s.values = values;
  const std::size_t n = values.size();
  const std::size_t d = points.front().size();
  double sum = 0.0;
  for (double v : values) sum += v;
  s.y_mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (double v : values) ss += (v - s.y_mean) * (v - s.y_mean);
  // One point, or all values equal: no spread to standardize by; unit scale keeps the units.
  const double sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  s.y_scale = sd > 0.0 && std::isfinite(sd) ? sd : 1.0;
  s.x.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j) s.x(i, j) = points[i][j];
  }
}

struct LikelihoodContext {
  GaussianProcess::State* state = nullptr;
  std::vector<double> best_theta;
  double best_lml = -std::numeric_limits<double>::infinity();
};

void SetTheta(GaussianProcess::State& s, const double* theta, std::size_t d) {
  s.hp.log_length_scales.assign(theta, theta + d);
  s.hp.log_signal_variance = theta[d];
  s.hp.log_noise_variance = theta[d + 1];
}

double NegativeLml(unsigned n, const double* theta, double* /*grad*/, void* data) {
  auto* ctx = static_cast<LikelihoodContext*>(data);
  const std::size_t d = n - 2;
  SetTheta(*ctx->state, theta, d);
  if (!Update(*ctx->state)) return 1e300;
  const double lml = ctx->state->lml;
  // Strictly greater: the first start that reaches a value keeps it, so ties resolve the same
  // way every time.
  if (lml > ctx->best_lml) {
    ctx->best_lml = lml;
    ctx->best_theta.assign(theta, theta + n);
  }
  return -lml;
}

}  // namespace

void GaussianProcess::Fit(const std::vector<std::vector<double>>& points,
                          const std::vector<double>& values, const GpFitOptions& options) {
  CheckData(points, values);
  if (options.max_evaluations_per_start <= 0) {
    throw std::invalid_argument(fmt::format(
        "GpFitOptions.max_evaluations_per_start is {}; it must be positive",
        options.max_evaluations_per_start));
  }
  if (options.starts.empty()) throw std::invalid_argument("GpFitOptions.starts is empty");
  auto s = std::make_unique<State>();
  SetData(*s, points, values);
  const std::size_t d = points.front().size();
  const std::size_t dim = d + 2;
  std::vector<double> lower(dim), upper(dim);
  for (std::size_t j = 0; j < d; ++j) {
    lower[j] = std::log(kGpMinLengthScale);
    upper[j] = std::log(kGpMaxLengthScale);
  }
  lower[d] = std::log(kGpMinSignalVariance);
  upper[d] = std::log(kGpMaxSignalVariance);
  lower[d + 1] = std::log(kGpMinNoiseVariance);
  upper[d + 1] = std::log(kGpMaxNoiseVariance);

  LikelihoodContext ctx;
  ctx.state = s.get();
  for (const GpFitOptions::Start& start : options.starts) {
    std::vector<double> theta(dim);
    for (std::size_t j = 0; j < d; ++j) theta[j] = std::log(start.length_scale);
    theta[d] = std::log(start.signal_variance);
    theta[d + 1] = std::log(start.noise_variance);
    for (std::size_t j = 0; j < dim; ++j) theta[j] = std::clamp(theta[j], lower[j], upper[j]);
    if (points.size() < 2) {
      // One point says nothing about the hyperparameters: keep the first start.
      NegativeLml(static_cast<unsigned>(dim), theta.data(), nullptr, &ctx);
      break;
    }
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(dim));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(NegativeLml, &ctx);
    opt.set_maxeval(options.max_evaluations_per_start);
    // Log-hyperparameters to 1e-3: a 0.1 % change in a length scale does not move a
    // prediction.
    opt.set_xtol_abs(1e-3);
    opt.set_initial_step(0.5);
    double value = 0.0;
    try {
      opt.optimize(theta, value);
    } catch (const nlopt::roundoff_limited&) {
      // The best point seen is tracked in ctx; roundoff only ends the local search.
    } catch (const std::runtime_error&) {
      // NLopt's generic failure (e.g. a start on a flat region): the other starts still count.
    }
  }
  if (ctx.best_theta.empty()) {
    throw std::runtime_error(
        "GaussianProcess: the covariance matrix could not be factored for any hyperparameters "
        "(are the values finite and the points distinct enough?)");
  }
  SetTheta(*s, ctx.best_theta.data(), d);
  Update(*s);
  state_ = std::move(s);
}

void GaussianProcess::Condition(const std::vector<std::vector<double>>& points,
                                const std::vector<double>& values,
                                const GpHyperparameters& hyperparameters) {
  CheckData(points, values);
  if (hyperparameters.log_length_scales.size() != points.front().size()) {
    throw std::invalid_argument(fmt::format(
        "GaussianProcess: {} length scales for points of dimension {}",
        hyperparameters.log_length_scales.size(), points.front().size()));
  }
  auto s = std::make_unique<State>();
  SetData(*s, points, values);
  s->hp = hyperparameters;
  if (!Update(*s)) {
    throw std::runtime_error(
        "GaussianProcess: the covariance matrix could not be factored even with jitter");
  }
  state_ = std::move(s);
}

void GaussianProcess::AddObservation(const std::vector<double>& point, double value) {
  if (!state_) throw std::logic_error("GaussianProcess: AddObservation before Fit");
  std::vector<std::vector<double>> one_point{point};
  CheckData(one_point, {value});
  if (point.size() != dimension()) {
    throw std::invalid_argument(fmt::format(
        "GaussianProcess: adding a point of dimension {} to a model of dimension {}",
        point.size(), dimension()));
  }
  auto s = std::make_unique<State>(*state_);
  s->points.push_back(point);
  s->values.push_back(value);
  const auto n = static_cast<Eigen::Index>(s->points.size());
  s->x.conservativeResize(n, Eigen::NoChange);
  for (std::size_t j = 0; j < point.size(); ++j) {
    s->x(n - 1, static_cast<Eigen::Index>(j)) = point[j];
  }
  if (!Update(*s)) {
    throw std::runtime_error(
        "GaussianProcess: the covariance matrix could not be factored even with jitter");
  }
  state_ = std::move(s);
}

bool GaussianProcess::fitted() const { return state_ != nullptr; }
std::size_t GaussianProcess::size() const { return state_ ? state_->points.size() : 0; }
std::size_t GaussianProcess::dimension() const {
  return state_ ? state_->points.front().size() : 0;
}

const GpHyperparameters& GaussianProcess::hyperparameters() const {
  if (!state_) throw std::logic_error("GaussianProcess: not fitted");
  return state_->hp;
}

double GaussianProcess::log_marginal_likelihood() const {
  if (!state_) throw std::logic_error("GaussianProcess: not fitted");
  return state_->lml;
}

double GaussianProcess::noise_variance() const {
  if (!state_) throw std::logic_error("GaussianProcess: not fitted");
  return std::exp(state_->hp.log_noise_variance) * state_->y_scale * state_->y_scale;
}

const std::vector<std::vector<double>>& GaussianProcess::points() const {
  if (!state_) throw std::logic_error("GaussianProcess: not fitted");
  return state_->points;
}

const std::vector<double>& GaussianProcess::values() const {
  if (!state_) throw std::logic_error("GaussianProcess: not fitted");
  return state_->values;
}

GpPrediction GaussianProcess::Predict(const std::vector<double>& x) const {
  if (!state_) throw std::logic_error("GaussianProcess: Predict before Fit");
  const State& s = *state_;
  const std::size_t n = s.points.size();
  const std::size_t d = s.points.front().size();
  if (x.size() != d) {
    throw std::invalid_argument(
        fmt::format("GaussianProcess: predicting at dimension {}, fitted at {}", x.size(), d));
  }
  Eigen::VectorXd k_star(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    double r2 = 0.0;
    for (std::size_t j = 0; j < d; ++j) {
      const double diff = x[j] - s.x(i, j);
      r2 += diff * diff * s.inverse_squared_lengths[j];
    }
    k_star(i) = s.signal_variance * Matern52(std::sqrt(r2));
  }
  // R&W eq. 2.25 plus the mean; eq. 2.26 plus the mean's uncertainty (eq. 2.42).
  const double mean = s.mean + k_star.dot(s.alpha);
  const Eigen::VectorXd v = s.factor.llt.matrixL().solve(k_star);
  const double r = 1.0 - s.k_inv_one.dot(k_star);
  const double variance = std::max(0.0, s.signal_variance - v.squaredNorm() +
                                            r * r / s.one_k_inv_one);
  GpPrediction p;
  p.mean = s.y_mean + s.y_scale * mean;
  p.variance = variance * s.y_scale * s.y_scale;
  return p;
}

}  // namespace interlock::optimizers
