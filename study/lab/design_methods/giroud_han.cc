#include "study/lab/design_methods/giroud_han.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace interlock::design_methods {
namespace {

constexpr double kRutReference = 0.075;     // f_s = 75 mm [m]
constexpr double kCbrToShearStrength = 30e3;  // f_c = 30 kPa per CBR point [Pa]
constexpr double kModulusRatioCap = 5.0;    // R_E <= 5 (G&H 2004 part I)

void CheckInput(const GiroudHanInput& in, double thickness) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("Giroud-Han: " + what); };
  if (!(in.load > 0.0)) bad("load must be > 0 N");
  if (!(in.contact_radius > 0.0)) bad("contact_radius must be > 0 m");
  if (!(in.subgrade_cbr > 0.0)) bad("subgrade_cbr must be > 0");
  if (!(in.base_cbr > 0.0)) bad("base_cbr must be > 0");
  if (!(in.aperture_stability_modulus >= 0.0)) bad("aperture_stability_modulus must be >= 0");
  if (!(in.bearing_capacity_factor > 0.0)) bad("bearing_capacity_factor must be > 0");
  if (!(in.passes >= 1.0)) bad("passes must be >= 1");
  if (!(thickness > 0.0)) bad("thickness must be > 0 m");
}

// f_E = 1 + 0.204 (R_E - 1), with R_E = min(3.48 CBR_bc^0.3 / CBR_sg, 5).
double ModulusFactor(const GiroudHanInput& in) {
  const double ratio = std::min(3.48 * std::pow(in.base_cbr, 0.3) / in.subgrade_cbr,
                                kModulusRatioCap);
  return 1.0 + 0.204 * (ratio - 1.0);
}

// The first factor of the thickness equation: [0.868 + (0.661 - 1.006 J²)(r/h)^1.5 log N] / f_E.
double DistributionFactor(const GiroudHanInput& in, double h) {
  const double J = in.aperture_stability_modulus;
  const double rh = in.contact_radius / h;
  return (0.868 + (0.661 - 1.006 * J * J) * std::pow(rh, 1.5) * std::log10(in.passes)) /
         ModulusFactor(in);
}

// 1 - 0.9 exp(-(r/h)²): the part of m that does not depend on s.
double MobilizationShape(const GiroudHanInput& in, double h) {
  const double rh = in.contact_radius / h;
  return 1.0 - 0.9 * std::exp(-rh * rh);
}

double Pressure(const GiroudHanInput& in) {
  return in.load / (std::numbers::pi * in.contact_radius * in.contact_radius);
}

// The right-hand side of the thickness equation at thickness h for rut s.
double ThicknessEquation(const GiroudHanInput& in, double h, double s) {
  const double m = s / kRutReference * MobilizationShape(in, h);
  const double cu = kCbrToShearStrength * in.subgrade_cbr;
  const double ratio = Pressure(in) / (m * in.bearing_capacity_factor * cu);
  return DistributionFactor(in, h) * (std::sqrt(ratio) - 1.0) * in.contact_radius;
}

}  // namespace

GiroudHanInput Unreinforced(GiroudHanInput input) {
  input.aperture_stability_modulus = 0.0;
  input.bearing_capacity_factor = 3.14;
  return input;
}

GiroudHanInput WithGeogrid(GiroudHanInput input, double aperture_stability_modulus) {
  input.aperture_stability_modulus = aperture_stability_modulus;
  input.bearing_capacity_factor = 5.71;
  return input;
}

double PredictedRut(const GiroudHanInput& in, double thickness) {
  CheckInput(in, thickness);
  // h = A (sqrt(p / (m N_c c_u)) - 1) r  =>  m = p / (N_c c_u (h / (A r) + 1)²), and
  // s = f_s m / (1 - 0.9 exp(-(r/h)²)).
  const double A = DistributionFactor(in, thickness);
  if (!(A > 0.0)) {
    // (0.661 - 1.006 J²) log N can outweigh 0.868 for a very stiff grid after many passes:
    // outside the calibrated range, where the equation stops meaning anything.
    throw std::domain_error("Giroud-Han: the stress-distribution factor is not positive (J too "
                            "large for this N)");
  }
  const double cu = kCbrToShearStrength * in.subgrade_cbr;
  const double root = thickness / (A * in.contact_radius) + 1.0;
  const double m = Pressure(in) / (in.bearing_capacity_factor * cu * root * root);
  return kRutReference * m / MobilizationShape(in, thickness);
}

double RequiredThickness(const GiroudHanInput& in, double allowable_rut) {
  CheckInput(in, 1.0);
  if (!(allowable_rut > 0.0)) throw std::invalid_argument("Giroud-Han: allowable rut must be > 0 m");
  // g(h) = h - RHS(h): negative for thin bases (they need more), positive for thick ones.
  auto g = [&](double h) { return h - ThicknessEquation(in, h, allowable_rut); };
  double lo = 1e-3, hi = 20.0;
  if (g(lo) >= 0.0) {
    throw std::domain_error("Giroud-Han: the subgrade carries the load with no base at this rut");
  }
  if (g(hi) <= 0.0) throw std::domain_error("Giroud-Han: no base under 20 m keeps this rut");
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string Validity(const GiroudHanInput& in, double thickness) {
  std::string notes;
  auto add = [&](const std::string& n) { notes += (notes.empty() ? "" : "; ") + n; };
  if (in.subgrade_cbr > 5.0) add("subgrade CBR above 5 (the method targets soft subgrades)");
  if (thickness < 0.1) add("base thinner than 0.1 m");
  if (in.aperture_stability_modulus > 0.65) add("J above the calibrated 0.65 m·N/°");
  return notes;
}

}  // namespace interlock::design_methods
