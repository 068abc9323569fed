#include "study/lab/gradation/sieve_gradation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "engine/error.h"
#include "study/lab/gradation/input_check.h"
#include "study/lab/gradation/sphere_volume.h"
#include "study/lab/gradation/uniform.h"

namespace interlock::gradation {
namespace {

std::string Indexed(std::string_view path, std::string_view field, std::size_t i) {
  return Path(path, field) + "/" + std::to_string(i);
}

// Mean of d³ for the number density of `law` on [a, b], a < b: with n(d) ∝ d⁻⁴ (log-uniform
// mass) E[d³] = 3 ln(b/a) / (a⁻³ − b⁻³); with n(d) ∝ d⁻³ (uniform mass) E[d³] = 2 (b − a) /
// (a⁻² − b⁻²). Both follow from integrating d³ n(d) over [a, b].
double MeanCube(IntervalLaw law, double a, double b) {
  if (law == IntervalLaw::kLogUniform) {
    return 3.0 * std::log(b / a) / (1.0 / (a * a * a) - 1.0 / (b * b * b));
  }
  return 2.0 * (b - a) / (1.0 / (a * a) - 1.0 / (b * b));
}

// One diameter from the number density of `law` on [a, b] by inverting its cumulative
// distribution at u in [0, 1): F(d) = (a⁻ᵏ − d⁻ᵏ) / (a⁻ᵏ − b⁻ᵏ) with k = 3 (n ∝ d⁻⁴) or k = 2
// (n ∝ d⁻³). Returns a when a == b (a single-size fraction).
double DrawDiameter(IntervalLaw law, double a, double b, double u) {
  if (!(b > a)) return a;
  const double k = law == IntervalLaw::kLogUniform ? 3.0 : 2.0;
  const double ak = std::pow(a, -k), bk = std::pow(b, -k);
  const double d = std::pow(ak - u * (ak - bk), -1.0 / k);
  return std::clamp(d, a, b);  // guard the ends against rounding
}

}  // namespace

void Validate(const SieveTable& table, std::string_view path) {
  const auto& s = table.sizes;
  const auto& p = table.percent_passing;
  if (s.size() < 2) {
    throw InputError(Path(path, "sizes"), std::to_string(s.size()) + " sieves",
                     "needs at least two sizes: the smallest particle (0 % passing) and the "
                     "largest (100 % passing)");
  }
  if (p.size() != s.size()) {
    throw InputError(Path(path, "percent_passing"), std::to_string(p.size()) + " entries",
                     "needs one entry per sieve size (" + std::to_string(s.size()) + ")");
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string where = Indexed(path, "sizes", i);
    Require(std::isfinite(s[i]) && s[i] > 0.0, where, s[i],
            "sieve sizes must be finite and > 0 [m]");
    if (i == 0) continue;
    Require(s[i] >= s[i - 1], where, s[i],
            "sieve sizes must ascend (the previous size is " + Number(s[i - 1]) + " m)");
    Require(!(i >= 2 && s[i] == s[i - 1] && s[i] == s[i - 2]), where, s[i],
            "a size may appear at most twice (twice marks a single-size fraction)");
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string where = Indexed(path, "percent_passing", i);
    Require(std::isfinite(p[i]) && p[i] >= 0.0 && p[i] <= 100.0, where, p[i],
            "percent passing must be within 0 .. 100");
    if (i > 0) {
      Require(p[i] >= p[i - 1], where, p[i],
              "percent passing must not decrease with size (the previous sieve passes " +
                  Number(p[i - 1]) + " %)");
    }
  }
  Require(p.front() == 0.0, Indexed(path, "percent_passing", 0), p.front(),
          "the smallest size is the smallest particle and must pass 0 % (add a smaller sieve "
          "for the fines)");
  Require(p.back() == 100.0, Indexed(path, "percent_passing", p.size() - 1), p.back(),
          "the largest size is the largest particle and must pass 100 %");
}

void Validate(const SampleOptions& options, std::string_view path) {
  if (options.interval_law != IntervalLaw::kLogUniform &&
      options.interval_law != IntervalLaw::kLinear) {
    throw InputError(Path(path, "interval_law"),
                     std::to_string(static_cast<int>(options.interval_law)),
                     "must be log_uniform or linear");
  }
  Require(options.max_particles >= 1, Path(path, "max_particles"),
          static_cast<double>(options.max_particles), "must be >= 1");
}

double PercentPassingAt(const SieveTable& table, double size, IntervalLaw law) {
  const auto& s = table.sizes;
  const auto& p = table.percent_passing;
  if (size < s.front()) return 0.0;
  if (size >= s.back()) return 100.0;
  // The last sieve not larger than `size` (the upper entry of a repeated size).
  const auto k =
      static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), size) - s.begin()) - 1;
  const double a = s[k], b = s[k + 1];
  const double t =
      law == IntervalLaw::kLogUniform ? std::log(size / a) / std::log(b / a) : (size - a) / (b - a);
  return p[k] + t * (p[k + 1] - p[k]);
}

double ExpectedParticleCount(const SieveTable& table, double solid_volume, IntervalLaw law) {
  double count = 0.0;
  for (std::size_t k = 0; k + 1 < table.sizes.size(); ++k) {
    const double fraction = (table.percent_passing[k + 1] - table.percent_passing[k]) / 100.0;
    if (fraction <= 0.0) continue;
    const double a = table.sizes[k], b = table.sizes[k + 1];
    const double mean_cube = b > a ? MeanCube(law, a, b) : a * a * a;
    count += fraction * solid_volume / SphereVolume(std::cbrt(mean_cube));
  }
  return count;
}

std::vector<double> SampleParticles(const SieveTable& table, double solid_volume,
                                    std::uint64_t seed, const SampleOptions& options) {
  Validate(table);
  Validate(options);
  Require(std::isfinite(solid_volume) && solid_volume > 0.0, "gradation/solid_volume", solid_volume,
          "must be a finite volume > 0 [m³]");
  const double expected = ExpectedParticleCount(table, solid_volume, options.interval_law);
  Require(expected <= static_cast<double>(options.max_particles), "gradation/solid_volume",
          solid_volume,
          "needs about " + Number(expected) + " particles with this gradation, more than " +
              "max_particles = " + std::to_string(options.max_particles) +
              " (a smaller volume, a coarser smallest size or a larger max_particles)");

  std::vector<double> diameters;
  diameters.reserve(static_cast<std::size_t>(expected * 1.05) + 16);
  std::mt19937_64 rng(seed);
  for (std::size_t k = 0; k + 1 < table.sizes.size(); ++k) {
    const double fraction = (table.percent_passing[k + 1] - table.percent_passing[k]) / 100.0;
    if (fraction <= 0.0) continue;
    const double a = table.sizes[k], b = table.sizes[k + 1];
    const double target = fraction * solid_volume;
    // Draw until the next particle would overshoot the interval's volume by more than half of
    // itself: a single-size fraction then gets round(target / particle volume) particles, as
    // Peralta's counts do (binary_mixture.h).
    double accrued = 0.0;
    while (true) {
      const double d = DrawDiameter(options.interval_law, a, b, Uniform01(rng));
      const double v = SphereVolume(d);
      if (accrued + 0.5 * v > target) break;
      diameters.push_back(d);
      accrued += v;
      Require(diameters.size() <= static_cast<std::size_t>(options.max_particles),
              "gradation/solid_volume", solid_volume,
              "drew more than max_particles = " + std::to_string(options.max_particles) +
                  " particles (raise max_particles)");
    }
  }
  return diameters;
}

std::vector<double> PercentPassing(std::span<const double> diameters,
                                   std::span<const double> sizes) {
  if (diameters.empty()) {
    throw InputError("diameters", "0 particles", "needs at least one particle");
  }
  std::vector<double> sorted(diameters.begin(), diameters.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    Require(std::isfinite(sorted[i]) && sorted[i] > 0.0, "diameters/" + std::to_string(i),
            sorted[i], "diameters must be finite and > 0 [m]");
  }
  std::sort(sorted.begin(), sorted.end());
  // Prefix sums of d³ (the π/6 cancels in the ratio).
  std::vector<double> cumulative(sorted.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    sum += sorted[i] * sorted[i] * sorted[i];
    cumulative[i] = sum;
  }
  std::vector<double> out;
  out.reserve(sizes.size());
  for (double size : sizes) {
    const auto n = static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), size) -
                                            sorted.begin());
    out.push_back(n == 0 ? 0.0 : 100.0 * cumulative[n - 1] / sum);
  }
  return out;
}

}  // namespace interlock::gradation
