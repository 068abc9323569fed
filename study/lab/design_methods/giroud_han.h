// The Giroud & Han (2004) design method for unpaved roads over soft subgrade, as a continuum
// baseline beside the DEM cyclic plate test: the base thickness a layer needs for an allowable
// rut, and, inverted, the rut a given layer is predicted to reach after N load passes.
//
// Giroud, J.P., Han, J. (2004). Design method for geogrid-reinforced unpaved roads. I.
// Development of design method; II. Calibration and applications. J. Geotech. Geoenviron. Eng.
// 130(8), 775-786 and 787-797. The calibrated thickness equation (part II, Eq. 6 in the
// summary of Giroud & Han, Geosynthetics 30(1), 2012):
//
//   h = [0.868 + (0.661 - 1.006 J²) (r/h)^1.5 log10 N] / f_E
//       × [ sqrt( (P / (π r²)) / (m N_c c_u) ) - 1 ] r
//
//   f_E = 1 + 0.204 (R_E - 1),  R_E = min(E_bc / E_sg, 5),  E_bc / E_sg = 3.48 CBR_bc^0.3 / CBR_sg
//   m   = (s / f_s) [1 - 0.9 exp(-(r/h)²)]      (bearing capacity mobilization, f_s = 75 mm)
//   c_u = f_c CBR_sg                             (f_c = 30 kPa)
//   N_c = 3.14 unreinforced, 5.14 geotextile, 5.71 geogrid
//
// J is the geogrid's aperture stability modulus [m·N/°] (0 without a geogrid; G&H calibrated
// BX1100 at 0.32 and BX1200 at 0.65). P the wheel (plate) load, r the radius of its contact
// area, s the rut, N the number of passes (cycles). The method is stated for CBR_sg up to about
// 5 and base thicknesses of at least 0.1 m; Validity() says when an input lies outside.
//
// Units: SI at the interface (N, m, Pa); the equation's constants are converted here.
#pragma once

#include <string>

namespace interlock::design_methods {

struct GiroudHanInput {
  double load = 40.0e3;                      // P: wheel or plate load [N]
  double contact_radius = 0.15;              // r: radius of the loaded area [m]
  double subgrade_cbr = 1.7;                 // CBR_sg [%] (thesis §5.3.1: E = 25 MPa, CBR 1.7)
  double base_cbr = 20.0;                    // CBR_bc [%] of the aggregate layer
  double aperture_stability_modulus = 0.0;   // J [m·N/°]; 0: no geogrid
  double bearing_capacity_factor = 3.14;     // N_c: 3.14 none, 5.14 geotextile, 5.71 geogrid
  double passes = 1.0;                       // N >= 1
};

// The unreinforced input (J = 0, N_c = 3.14) and the geogrid one (N_c = 5.71, J given).
GiroudHanInput Unreinforced(GiroudHanInput input);
GiroudHanInput WithGeogrid(GiroudHanInput input, double aperture_stability_modulus);

// The rut [m] a base of `thickness` [m] is predicted to reach after input.passes: the thickness
// equation solved for s (closed form: s appears only in m). Throws std::invalid_argument for
// inputs outside their domain (non-positive load, radius, CBRs or thickness; passes < 1).
double PredictedRut(const GiroudHanInput& input, double thickness);

// The base thickness [m] that keeps the rut at `allowable_rut` [m] after input.passes: the
// implicit equation solved by bisection on [1e-3 m, 20 m] (it is monotone in h there).
// Throws std::invalid_argument for bad inputs, std::domain_error when no thickness in that range
// gives the rut (the subgrade alone carries the load: P/(πr²) <= m N_c c_u at every h).
double RequiredThickness(const GiroudHanInput& input, double allowable_rut);

// "" when the input lies within what the method was calibrated for, else why not (a note for
// reports, not an error).
std::string Validity(const GiroudHanInput& input, double thickness);

}  // namespace interlock::design_methods
