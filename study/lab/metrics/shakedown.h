// What a rut-against-cycles curve says about the layer's long-term behaviour: the late slope of
// the curve, and the shakedown range it falls in. Plain numerics, no engine state.
//
// Shakedown ranges (Werkmeister, Dawson & Wellner 2001, "Permanent deformation behaviour of
// granular materials and the shakedown concept", Transportation Research Record 1757, 75-81;
// Werkmeister, Dawson & Wellner 2004, "Pavement design model for unbound granular materials",
// J. Transp. Eng. 130(5)) for unbound granular material under repeated load:
//   A  plastic shakedown: the permanent strain rate decays to about zero; the response becomes
//      purely resilient after a finite number of cycles.
//   B  plastic creep: the permanent strain keeps growing at a roughly constant, small rate.
//   C  incremental collapse: the permanent strain rate does not decay; failure follows.
// Werkmeister's criterion is on the permanent strain accumulated between cycles 3000 and 5000 of
// a repeated-load triaxial test: A below 4.5e-5, B from 4.5e-5 to 4e-4, C above 4e-4.
//
// The adaptation to a plate test of a few hundred cycles (ours; not in the source):
//   - permanent strain = rut / layer_thickness (the layer's mean vertical strain);
//   - the window: the last 40 % of the cycles run, cycles c0..N with c0 = N − ⌊0.4·N⌋; the rate
//     in it is (rut(N) − rut(c0)) / (N − c0), and the strain a 2000-cycle window accumulates at
//     that rate, rate · 2000 / layer_thickness, is compared with Werkmeister's two limits;
//   - range A also needs the rate to be decaying: the rate in the last fifth of the cycles
//     (cycles ⌊4N/5⌋..N) below half the rate in the second fifth (⌊N/5⌋..⌊2N/5⌋), or not
//     positive at all (a curve that has stopped). A small but steady rate is range B.
// Rates are end-point differences (rut(0) = 0: the rut is measured from first contact); the
// test's curve is one reading per cycle. At least 5 cycles are needed, so that the fifths are
// distinct.
#pragma once

#include <span>
#include <string>

namespace interlock::cyclic {

// Werkmeister et al.'s limits and the window they are stated over.
struct ShakedownOptions {
  double limit_a = 4.5e-5;  // permanent strain per window below which range A is possible [-]
  double limit_b = 4.0e-4;  // ... above which the range is C [-]
  double window_cycles = 2000.0;  // cycles 3000..5000 of the repeated-load triaxial test
};

struct ShakedownClassification {
  bool ok = false;       // false: too few cycles (message says why)
  std::string message;
  int range = 0;         // 1, 2, 3 for A, B, C
  double window_strain = 0.0;     // rate over the last 40 % × window_cycles / thickness [-]
  double rate_second_fifth = 0.0;  // [m/cycle]
  double rate_last_fifth = 0.0;    // [m/cycle]
  bool decaying = false;
};

// `rut[k]` is the rut after cycle k + 1 [m] (consecutive cycles from 1); `layer_thickness` [m].
ShakedownClassification ClassifyShakedown(std::span<const double> rut, double layer_thickness,
                                          const ShakedownOptions& options = {});

// "A", "B", "C" for ranges 1, 2, 3; "-" otherwise.
const char* ShakedownRangeLetter(int range);

// The least-squares slope of rut against cycle [m/cycle] over cycles 100..N when N >= 200 ran,
// else over the last half (cycles ⌈N/2⌉..N); `rut[k]` as above. NaN with fewer than 2 cycles.
double LateRutSlope(std::span<const double> rut);

}  // namespace interlock::cyclic
