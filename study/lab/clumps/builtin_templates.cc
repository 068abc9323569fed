#include "study/lab/clumps/builtin_templates.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>

#include "engine/error.h"
#include "study/text/closest_name.h"

namespace interlock::clumps {
namespace {

constexpr int kMaxMidPebbles = 8;
constexpr double kRoundUnitAxialOffsetRatio = 0.6;  // builtin_templates.h, "peralta-round-N"
constexpr double kSphereRadius = 0.01;              // m, the "sphere" built-in and the family's R
constexpr double kLoadingPlateDiameter = 0.3;       // m, thesis §5.3
// Ring spacing of the plates in pebble radii: below 2 so that neighbours overlap, small enough
// that the underside stays flat to 1 - cos(asin(0.75)) = 34% of a radius between pebbles.
constexpr double kPlateSpacingRatio = 1.5;

// Azimuths (degrees) of the mid-section pebbles in the order they are added: opposite pairs
// first, then the diagonals, so that the peaks spread round the equator.
constexpr std::array<double, kMaxMidPebbles> kMidAzimuthDeg = {0, 180, 90, 270, 45, 225, 135, 315};

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError(std::string("clump family ") + field, fmt::format("{}", value),
                     "must be positive and finite");
  }
}

}  // namespace

void PeraltaFamilyOptions::Validate() const {
  if (name_prefix.empty()) {
    throw InputError("clump family name_prefix", "\"\"",
                     "must not be empty (members are named \"<name_prefix>-N\")");
  }
  RequirePositive("middle_radius", middle_radius);
  RequirePositive("axial_radius_ratio", axial_radius_ratio);
  RequirePositive("axial_offset_ratio", axial_offset_ratio);
  RequirePositive("mid_radius_ratio", mid_radius_ratio);
  RequirePositive("mid_offset_ratio", mid_offset_ratio);
  if (axial_offset_ratio >= 1.0 + axial_radius_ratio) {
    throw InputError("clump family axial_offset_ratio", fmt::format("{}", axial_offset_ratio),
                     fmt::format("must be below 1 + axial_radius_ratio ({}) so that the top and "
                                 "bottom pebbles overlap the middle one",
                                 1.0 + axial_radius_ratio));
  }
  if (mid_offset_ratio >= 1.0 + mid_radius_ratio) {
    throw InputError("clump family mid_offset_ratio", fmt::format("{}", mid_offset_ratio),
                     fmt::format("must be below 1 + mid_radius_ratio ({}) so that the "
                                 "mid-section pebbles overlap the middle one",
                                 1.0 + mid_radius_ratio));
  }
}

PeraltaFamilyOptions RoundUnitFamily() {
  PeraltaFamilyOptions options;
  options.name_prefix = "peralta-round";
  options.axial_offset_ratio = kRoundUnitAxialOffsetRatio;
  return options;
}

ClumpTemplate PeraltaClump(int mid_pebbles, const PeraltaFamilyOptions& options) {
  if (mid_pebbles < 0 || mid_pebbles > kMaxMidPebbles) {
    throw InputError("clump family mid-section pebbles", std::to_string(mid_pebbles),
                     "must be 0 to 8 (the thesis's clumps of 3 to 11 pebbles)");
  }
  options.Validate();
  const double r = options.middle_radius;
  ClumpTemplate t;
  t.name = options.name_prefix + "-" + std::to_string(3 + mid_pebbles);
  t.pebbles.push_back({{0.0, 0.0, 0.0}, r});
  const double axial = options.axial_offset_ratio * r;
  t.pebbles.push_back({{0.0, 0.0, axial}, options.axial_radius_ratio * r});
  t.pebbles.push_back({{0.0, 0.0, -axial}, options.axial_radius_ratio * r});
  const double ring = options.mid_offset_ratio * r;
  for (int k = 0; k < mid_pebbles; ++k) {
    const double phi = kMidAzimuthDeg[k] * std::numbers::pi / 180.0;
    t.pebbles.push_back(
        {{ring * std::cos(phi), ring * std::sin(phi), 0.0}, options.mid_radius_ratio * r});
  }
  return t;
}

ClumpTemplate PebbleDisc(std::string name, int rings, double ring_spacing, double pebble_radius) {
  ClumpTemplate t;
  t.name = std::move(name);
  t.pebbles.push_back({{0.0, 0.0, 0.0}, pebble_radius});
  for (int k = 1; k <= rings; ++k) {
    const int count = static_cast<int>(std::ceil(2.0 * std::numbers::pi * k));
    const double rho = k * ring_spacing;
    // Alternate rings start half a step round so that pebbles of neighbouring rings nest.
    const double phase = (k % 2 == 0) ? std::numbers::pi / count : 0.0;
    for (int i = 0; i < count; ++i) {
      const double phi = phase + 2.0 * std::numbers::pi * i / count;
      t.pebbles.push_back({{rho * std::cos(phi), rho * std::sin(phi), 0.0}, pebble_radius});
    }
  }
  return t;
}

ClumpTemplate LoadingPlate(double diameter, double pebble_radius) {
  if (!std::isfinite(pebble_radius) || pebble_radius <= 0.0) {
    throw InputError("loading plate pebble radius", fmt::format("{}", pebble_radius),
                     "must be positive and finite (m)");
  }
  if (!std::isfinite(diameter) || diameter < 2.0 * pebble_radius) {
    throw InputError("loading plate diameter", fmt::format("{}", diameter),
                     fmt::format("must be finite and at least twice the pebble radius ({} m)",
                                 2.0 * pebble_radius));
  }
  // Rings at most kPlateSpacingRatio radii apart, as many as it takes for the outermost
  // pebbles to touch the rim from inside: rings * spacing + pebble_radius = diameter / 2.
  const double reach = 0.5 * diameter - pebble_radius;
  const int rings =
      static_cast<int>(std::ceil(reach / (kPlateSpacingRatio * pebble_radius) - 1e-9));
  const double spacing = rings > 0 ? reach / rings : 0.0;
  return PebbleDisc("loading-plate", rings, spacing, pebble_radius);
}

ClumpTemplate SurchargeClump(double diameter) {
  if (!std::isfinite(diameter) || diameter <= 0.0) {
    throw InputError("surcharge clump diameter", fmt::format("{}", diameter),
                     "must be positive and finite (m)");
  }
  // Four rings: 0.5 D = 4 · 1.5 r + r = 7 r.
  const double r = diameter / 14.0;
  return PebbleDisc("surcharge-66", 4, kPlateSpacingRatio * r, r);
}

// The built-in clump families, in the order BuiltinTemplateNames() lists them; each member's
// name comes from its options' name_prefix, so a family is named in one place.
namespace {
std::array<PeraltaFamilyOptions, 2> BuiltinFamilies() {
  return {PeraltaFamilyOptions{}, RoundUnitFamily()};
}
}  // namespace

std::vector<std::string> BuiltinTemplateNames() {
  std::vector<std::string> names = {"sphere"};
  for (const PeraltaFamilyOptions& family : BuiltinFamilies()) {
    for (int k = 0; k <= kMaxMidPebbles; ++k) {
      names.push_back(family.name_prefix + "-" + std::to_string(3 + k));
    }
  }
  names.push_back("surcharge-66");
  names.push_back("loading-plate");
  return names;
}

ClumpTemplate BuiltinTemplate(const std::string& name) {
  if (name == "sphere") return ClumpTemplate{"sphere", {{{0.0, 0.0, 0.0}, kSphereRadius}}};
  for (const PeraltaFamilyOptions& family : BuiltinFamilies()) {
    for (int k = 0; k <= kMaxMidPebbles; ++k) {
      if (name == family.name_prefix + "-" + std::to_string(3 + k)) return PeraltaClump(k, family);
    }
  }
  if (name == "surcharge-66") return SurchargeClump();
  if (name == "loading-plate") return LoadingPlate(kLoadingPlateDiameter);
  const std::vector<std::string> names = BuiltinTemplateNames();
  const std::string closest = ClosestName(name, names);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("clump template", "\"" + name + "\"",
                   "is not a built-in template" +
                       (closest.empty() ? std::string() : " (did you mean '" + closest + "'?)") +
                       "; built-ins: " + list);
}

}  // namespace interlock::clumps
