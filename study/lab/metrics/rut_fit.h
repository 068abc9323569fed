// Permanent-deformation models fitted to a rut-against-cycles curve, for the short fidelity of a
// search: run a few tens of cycles, fit, and extrapolate to the 500 cycles of the full test.
//
// Two standard models of accumulated permanent deformation under repeated load:
//   power law    rut = a·N^b          (Monismith et al. 1975; Sweere 1990 for unbound granular
//                                     layers — the most used model for unbound bases)
//   logarithmic  rut = a + b·ln N     (Barksdale 1972, "Laboratory evaluation of rutting in base
//                                     course materials": permanent strain linear in log N)
// The power law is fitted by linear least squares on (ln N, ln rut), which needs rut > 0; the
// logarithmic model by linear least squares on (ln N, rut). Fit quality is reported for both in
// the rut's own space (R² = 1 − SS_res/SS_tot of rut, and the RMS residual), so that the two
// models compare on the same footing.
#pragma once

#include <span>
#include <string>

namespace interlock::cyclic {

struct RutFit {
  std::string model;          // "power_law" or "logarithmic"
  bool ok = false;            // false: too few usable points (message says why)
  std::string message;
  double a = 0.0;             // power law: rut at N = 1 [m]; logarithmic: intercept [m]
  double b = 0.0;             // power law: exponent [-]; logarithmic: slope per ln N [m]
  double r_squared = 0.0;     // in rut space [-]
  double rms_residual = 0.0;  // [m]
  int points = 0;             // points used
  double Predict(double cycle) const;  // model value at N = cycle [m]
};

// Fits over the points with cycle >= first_cycle (cycles >= 1); the power law also skips points
// with rut <= 0. Needs at least 3 usable points with two distinct cycles.
RutFit FitPowerLaw(std::span<const double> cycles, std::span<const double> rut,
                   double first_cycle = 1.0);
RutFit FitLogarithmic(std::span<const double> cycles, std::span<const double> rut,
                      double first_cycle = 1.0);

}  // namespace interlock::cyclic
