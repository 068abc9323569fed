#include "reports/extrapolation.h"

#include <cmath>

namespace interlock {

bool ExtrapolationShown(double rut, double r_squared, double layer_thickness) {
  if (!std::isfinite(rut)) return false;
  if (std::isfinite(layer_thickness) && rut > layer_thickness) return false;
  if (std::isfinite(r_squared) && r_squared < kMinExtrapolationR2) return false;
  return true;
}

}  // namespace interlock
