#include "study/lab/metrics/shakedown.h"

#include <cmath>
#include <cstddef>

namespace interlock::cyclic {
namespace {

// The rut after cycle c (c = 0: before the first, where the rut is zero by definition).
double RutAt(std::span<const double> rut, std::size_t c) { return c == 0 ? 0.0 : rut[c - 1]; }

// The mean rate [m/cycle] from the end of cycle `from` to the end of cycle `to` (> from).
double Rate(std::span<const double> rut, std::size_t from, std::size_t to) {
  return (RutAt(rut, to) - RutAt(rut, from)) / static_cast<double>(to - from);
}

}  // namespace

ShakedownClassification ClassifyShakedown(std::span<const double> rut, double layer_thickness,
                                          const ShakedownOptions& options) {
  ShakedownClassification out;
  const std::size_t n = rut.size();
  if (n < 5) {
    out.message = "the shakedown range needs at least 5 cycles (its fifths must be distinct)";
    return out;
  }
  if (!(layer_thickness > 0.0)) {
    out.message = "the shakedown range needs a layer thickness > 0";
    return out;
  }
  const std::size_t window_start = n - (2 * n) / 5;
  const double window_rate = Rate(rut, window_start, n);
  out.window_strain = window_rate * options.window_cycles / layer_thickness;
  out.rate_second_fifth = Rate(rut, n / 5, (2 * n) / 5);
  out.rate_last_fifth = Rate(rut, (4 * n) / 5, n);
  out.decaying = out.rate_last_fifth <= 0.0 || out.rate_last_fifth < 0.5 * out.rate_second_fifth;
  if (out.window_strain > options.limit_b) {
    out.range = 3;
  } else if (out.window_strain < options.limit_a && out.decaying) {
    out.range = 1;
  } else {
    out.range = 2;
  }
  out.ok = true;
  return out;
}

const char* ShakedownRangeLetter(int range) {
  switch (range) {
    case 1: return "A";
    case 2: return "B";
    case 3: return "C";
    default: return "-";
  }
}

double LateRutSlope(std::span<const double> rut) {
  const std::size_t n = rut.size();
  if (n < 2) return std::nan("");
  const std::size_t first = n >= 200 ? 100 : n - n / 2;  // first cycle of the fit: ⌈N/2⌉
  double sx = 0.0, sy = 0.0;
  const double m = static_cast<double>(n - first + 1);
  for (std::size_t c = first; c <= n; ++c) {
    sx += static_cast<double>(c);
    sy += rut[c - 1];
  }
  const double mx = sx / m, my = sy / m;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t c = first; c <= n; ++c) {
    const double dx = static_cast<double>(c) - mx;
    sxy += dx * (rut[c - 1] - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

}  // namespace interlock::cyclic
