// ContactProperties: the parameters of PFC's linear contact model for one kind of contact.
//
// Itasca PFC 5.0 "Linear Model" (thesis Peralta 2016, §4.2, pp. 73-78): a normal spring that
// carries no tension, an incremental shear spring bounded by Coulomb friction, and normal and
// shear dashpots in parallel. The dashpot coefficients are given either as fractions of critical
// damping (PFC's dp_nratio / dp_sratio: c = 2·beta·sqrt(m*·k), m* the contact's effective mass)
// or as absolute coefficients in N·s/m (LIGGGHTS' absolute_damping), never both.
#pragma once

#include <string>

namespace interlock {

// PFC's dp_mode (Itasca, Linear Model, "Dashpot Force Update"): which dashpot forces are kept.
enum class DashpotMode {
  kFull = 0,              // normal and shear dashpots always active
  kNoTension = 1,         // total normal force (spring + dashpot) clipped at zero: no pull
  kShearOffWhenSliding = 2,  // shear dashpot switched off while the contact slips
  kNoTensionShearOff = 3,    // both 1 and 2
};

enum class DampingInput {
  kCriticalRatio,  // normal_damping / shear_damping are fractions of critical damping [-]
  kAbsolute,       // normal_damping / shear_damping are viscous coefficients [N·s/m]
};

// How the stored shear spring force is carried into the contact plane of the new step, whose
// normal has turned with the bodies (engine/linear_contact.h, ShearIntoNewPlane, has the
// formulas and their sources).
enum class ShearRotation {
  // Remove the normal component only (the engine's original law): |Fs| shrinks at second order
  // in the plane's rotation each step, and the spin of the pair about the normal is ignored.
  kProject = 0,
  // Rotate into the new plane keeping |Fs| (LIGGGHTS' tangential_history rescaling), then turn
  // it about the normal by the pair's mean spin, (ω_i + ω_j)/2·n·dt (PFC's twist; Cundall &
  // Strack 1979). Each step costs a square root and a division more.
  kRotate = 1,
};

struct ContactProperties {
  double normal_stiffness = 1.0e6;  // kn [N/m] of the contact (not of one piece)
  double shear_stiffness = 0.5e6;   // ks [N/m]
  double friction = 0.5;            // Coulomb coefficient mu [-]; slip when |Fs| > mu·Fn
  DampingInput damping_input = DampingInput::kCriticalRatio;
  double normal_damping = 0.0;  // beta_n [-] or c_n [N·s/m], see damping_input
  double shear_damping = 0.0;   // beta_s [-] or c_s [N·s/m]
  DashpotMode dashpot_mode = DashpotMode::kNoTension;
  // Rolling resistance (Itasca PFC 5.0 "Rolling Resistance Linear Model", rrlinear; Ai et al.
  // 2011, "type A" elastic-plastic spring; engine/rolling_resistance.h): a moment against the
  // pieces' relative rolling, incremental with stiffness kr = rolling_stiffness_ratio·ks·R̄²
  // and bounded by rolling_friction·R̄·Fn, R̄ = R1·R2/(R1 + R2) (a wall: R̄ = R). A sphere stands
  // on a slope of angle θ when rolling_friction ≥ tan θ. 0 (default): no rolling resistance,
  // the plain linear model.
  double rolling_friction = 0.0;         // μr [-]
  double rolling_stiffness_ratio = 1.0;  // kr / (ks·R̄²) [-] (PFC: 1)
  ShearRotation shear_rotation = ShearRotation::kProject;  // default: the original projection

  // Throws InputError naming `where` (e.g. "material 'gravel'") if a value is out of range.
  void Validate(const std::string& where) const;
};

// The linear model's coefficients for one pair kind, precomputed once so that the inner loop
// does no table look-ups beyond one index and no divisions.
struct LinearCoefficients {
  double kn = 0.0;             // normal stiffness [N/m]
  double ks = 0.0;             // shear stiffness [N/m]
  double friction = 0.0;       // mu [-]
  double cn_absolute = 0.0;    // normal viscous coefficient [N·s/m] (absolute input)
  double cn_per_sqrt_mass = 0.0;  // 2·beta_n·sqrt(kn): times sqrt(m*) gives c_n (ratio input)
  double cs_absolute = 0.0;
  double cs_per_sqrt_mass = 0.0;
  bool no_tension = true;         // dashpot modes 1 and 3
  bool shear_dashpot_off_when_sliding = false;  // modes 2 and 3
  double rolling_friction = 0.0;       // μr [-]; 0: no rolling resistance
  double rolling_stiffness_per_r2 = 0.0;  // kr / R̄² = ratio·ks [N/m]
  bool rotate_shear = false;  // ShearRotation::kRotate

  static LinearCoefficients From(const ContactProperties& p);
  bool uses_effective_mass() const { return cn_per_sqrt_mass != 0.0 || cs_per_sqrt_mass != 0.0; }
};

// Properties for a contact between two different materials when no pair entry was given:
// stiffnesses combine like two springs in series, scaled so that identical materials give back
// their own value (k = 2·k1·k2/(k1+k2)); friction is the smaller one; damping the mean.
ContactProperties MixContactProperties(const ContactProperties& a, const ContactProperties& b);

}  // namespace interlock
