// Sphere volumes shared by the gradation, sampling and packing code.
#pragma once

#include <algorithm>
#include <numbers>

namespace interlock::gradation {

// Volume of a sphere of diameter d [m³]: π d³ / 6.
constexpr double SphereVolume(double diameter) {
  return std::numbers::pi / 6.0 * diameter * diameter * diameter;
}

// Volume of the part of a sphere (centre height zc, radius r) between the heights z0 <= z1 [m³]:
// the difference of two spherical caps, V(h) = π h² (3r − h) / 3 for the cap of height h below
// a cut (any geometry handbook; e.g. Weisstein, "Spherical Cap", MathWorld).
constexpr double SphereVolumeBetween(double zc, double r, double z0, double z1) {
  auto below = [&](double z) {  // volume of the sphere below height z
    const double h = std::clamp(z - (zc - r), 0.0, 2.0 * r);
    return std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  };
  return z1 > z0 ? below(z1) - below(z0) : 0.0;
}

}  // namespace interlock::gradation
