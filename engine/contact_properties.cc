#include "engine/contact_properties.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock {

void ContactProperties::Validate(const std::string& where) const {
  auto positive = [&](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError(where + " " + name, FormatNumber(v), "must be a positive finite number");
    }
  };
  auto non_negative = [&](const char* name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      throw InputError(where + " " + name, FormatNumber(v), "must be zero or positive");
    }
  };
  positive("normal_stiffness", normal_stiffness);
  positive("shear_stiffness", shear_stiffness);
  non_negative("friction", friction);
  non_negative("normal_damping", normal_damping);
  non_negative("shear_damping", shear_damping);
  non_negative("rolling_friction", rolling_friction);
  positive("rolling_stiffness_ratio", rolling_stiffness_ratio);
  if (shear_rotation != ShearRotation::kProject && shear_rotation != ShearRotation::kRotate) {
    throw InputError(where + " shear_rotation",
                     std::to_string(static_cast<int>(shear_rotation)),
                     "must be kProject (0) or kRotate (1)");
  }
  if (damping_input == DampingInput::kCriticalRatio) {
    // beta >= 1 is overdamped; PFC accepts it but a contact then never rebounds. Beyond 1 the
    // restitution formula has no meaning, so refuse it rather than silently misbehave.
    if (normal_damping >= 1.0) {
      throw InputError(where + " normal_damping", FormatNumber(normal_damping),
                       "a critical-damping ratio must be below 1");
    }
    if (shear_damping >= 1.0) {
      throw InputError(where + " shear_damping", FormatNumber(shear_damping),
                       "a critical-damping ratio must be below 1");
    }
  }
}

LinearCoefficients LinearCoefficients::From(const ContactProperties& p) {
  LinearCoefficients c;
  c.kn = p.normal_stiffness;
  c.ks = p.shear_stiffness;
  c.friction = p.friction;
  if (p.damping_input == DampingInput::kAbsolute) {
    c.cn_absolute = p.normal_damping;
    c.cs_absolute = p.shear_damping;
  } else {
    // Critical damping of a spring k and mass m*: c_crit = 2·sqrt(m*·k) (PFC Linear Model).
    c.cn_per_sqrt_mass = 2.0 * p.normal_damping * std::sqrt(p.normal_stiffness);
    c.cs_per_sqrt_mass = 2.0 * p.shear_damping * std::sqrt(p.shear_stiffness);
  }
  c.no_tension = p.dashpot_mode == DashpotMode::kNoTension ||
                 p.dashpot_mode == DashpotMode::kNoTensionShearOff;
  c.shear_dashpot_off_when_sliding = p.dashpot_mode == DashpotMode::kShearOffWhenSliding ||
                                     p.dashpot_mode == DashpotMode::kNoTensionShearOff;
  c.rolling_friction = p.rolling_friction;
  c.rolling_stiffness_per_r2 =
      p.rolling_friction > 0.0 ? p.rolling_stiffness_ratio * p.shear_stiffness : 0.0;
  c.rotate_shear = p.shear_rotation == ShearRotation::kRotate;
  return c;
}

ContactProperties MixContactProperties(const ContactProperties& a, const ContactProperties& b) {
  auto series = [](double x, double y) { return 2.0 * x * y / (x + y); };
  ContactProperties m;
  m.normal_stiffness = series(a.normal_stiffness, b.normal_stiffness);
  m.shear_stiffness = series(a.shear_stiffness, b.shear_stiffness);
  m.friction = std::min(a.friction, b.friction);
  // Mixed damping is only defined when both materials give it the same way; the caller names
  // the pair when it is not (World resolves pairs and reports it as an InputError).
  m.damping_input = a.damping_input;
  m.normal_damping = 0.5 * (a.normal_damping + b.normal_damping);
  m.shear_damping = 0.5 * (a.shear_damping + b.shear_damping);
  m.dashpot_mode = a.dashpot_mode;
  // Rolling resistance as friction: the smaller coefficient (a smooth piece rolls on a rough one).
  m.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
  m.rolling_stiffness_ratio = 0.5 * (a.rolling_stiffness_ratio + b.rolling_stiffness_ratio);
  // The rotation is a correction of the law, not a material property: asked for by either
  // material, the pair gets it.
  m.shear_rotation = a.shear_rotation == ShearRotation::kRotate ? a.shear_rotation
                                                                 : b.shear_rotation;
  return m;
}

}  // namespace interlock
