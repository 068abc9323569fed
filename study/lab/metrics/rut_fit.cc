#include "study/lab/metrics/rut_fit.h"

#include <cmath>
#include <vector>

namespace interlock::cyclic {
namespace {

// Least squares y = c0 + c1·x. Returns false when x has no spread.
bool LineFit(const std::vector<double>& x, const std::vector<double>& y, double& c0, double& c1) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) return false;
  c1 = sxy / sxx;
  c0 = my - c1 * mx;
  return true;
}

void Quality(RutFit& fit, const std::vector<double>& cycles, const std::vector<double>& rut) {
  double mean = 0.0;
  for (double r : rut) mean += r;
  mean /= static_cast<double>(rut.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < rut.size(); ++i) {
    const double e = rut[i] - fit.Predict(cycles[i]);
    ss_res += e * e;
    ss_tot += (rut[i] - mean) * (rut[i] - mean);
  }
  fit.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : (ss_res == 0.0 ? 1.0 : 0.0);
  fit.rms_residual = std::sqrt(ss_res / static_cast<double>(rut.size()));
  fit.points = static_cast<int>(rut.size());
}

RutFit Fit(std::span<const double> cycles, std::span<const double> rut, double first_cycle,
           bool power) {
  RutFit fit;
  fit.model = power ? "power_law" : "logarithmic";
  std::vector<double> n_used, r_used, x, y;
  const std::size_t count = std::min(cycles.size(), rut.size());
  for (std::size_t i = 0; i < count; ++i) {
    const double n = cycles[i], r = rut[i];
    if (!(n >= std::max(1.0, first_cycle)) || !std::isfinite(r)) continue;
    if (power && !(r > 0.0)) continue;
    n_used.push_back(n);
    r_used.push_back(r);
    x.push_back(std::log(n));
    y.push_back(power ? std::log(r) : r);
  }
  if (x.size() < 3) {
    fit.message = "needs at least 3 points with cycle >= " + std::to_string(first_cycle) +
                  (power ? " and rut > 0" : "") + " (has " + std::to_string(x.size()) + ")";
    return fit;
  }
  double c0 = 0.0, c1 = 0.0;
  if (!LineFit(x, y, c0, c1)) {
    fit.message = "all points at one cycle";
    return fit;
  }
  fit.a = power ? std::exp(c0) : c0;
  fit.b = c1;
  fit.ok = true;
  Quality(fit, n_used, r_used);
  return fit;
}

}  // namespace

double RutFit::Predict(double cycle) const {
  if (model == "power_law") return a * std::pow(cycle, b);
  return a + b * std::log(cycle);
}

RutFit FitPowerLaw(std::span<const double> cycles, std::span<const double> rut,
                   double first_cycle) {
  return Fit(cycles, rut, first_cycle, true);
}

RutFit FitLogarithmic(std::span<const double> cycles, std::span<const double> rut,
                      double first_cycle) {
  return Fit(cycles, rut, first_cycle, false);
}

}  // namespace interlock::cyclic
