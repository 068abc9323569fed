#include "study/lab/gradation/binary_mixture.h"

#include <algorithm>
#include <cmath>

#include "study/lab/gradation/input_check.h"
#include "study/lab/gradation/sphere_volume.h"

namespace interlock::gradation {

BinaryMixtureSpec ThesisBm50() {
  BinaryMixtureSpec s;
  s.dmax_over_rib = kThesisBm50DmaxOverRib;
  s.size_ratio = kThesisSizeRatio;
  s.fines_mass_fraction = kThesisFinesMassFraction;
  s.rib_length = 0.060;
  return s;
}

BinaryMixtureSpec ThesisBm70() {
  BinaryMixtureSpec s = ThesisBm50();
  s.dmax_over_rib = 0.7;
  return s;
}

double ParticleCounts::CountedSolidVolume() const {
  return static_cast<double>(coarse) * SphereVolume(coarse_diameter) +
         static_cast<double>(fine) * SphereVolume(fine_diameter);
}

double ParticleCounts::CountedFinesMassFraction() const {
  const double total = CountedSolidVolume();
  return total > 0.0 ? static_cast<double>(fine) * SphereVolume(fine_diameter) / total : 0.0;
}

void Validate(const BinaryMixtureSpec& spec, std::string_view path) {
  RequirePositive(Path(path, "rib_length"), spec.rib_length);
  RequirePositive(Path(path, "dmax_over_rib"), spec.dmax_over_rib);
  Require(std::isfinite(spec.size_ratio) && spec.size_ratio >= 1.0, Path(path, "size_ratio"),
          spec.size_ratio, "Dmax/Dmin must be a finite number >= 1");
  Require(std::isfinite(spec.fines_mass_fraction) && spec.fines_mass_fraction >= 0.0 &&
              spec.fines_mass_fraction <= 1.0,
          Path(path, "fines_mass_fraction"), spec.fines_mass_fraction,
          "a mass fraction must be within 0 .. 1");
}

void Validate(const LayerBox& layer, std::string_view path) {
  RequirePositive(Path(path, "length_x"), layer.length_x);
  RequirePositive(Path(path, "length_y"), layer.length_y);
  RequirePositive(Path(path, "thickness"), layer.thickness);
}

ParticleCounts BinaryMixtureCounts(const BinaryMixtureSpec& spec, const LayerBox& layer,
                                   double target_porosity) {
  Validate(spec);
  Validate(layer);
  Require(std::isfinite(target_porosity) && target_porosity >= 0.0 && target_porosity < 1.0,
          "gradation/target_porosity", target_porosity, "a porosity must be within [0, 1)");
  const double dmax = spec.CoarseDiameter();
  Require(dmax <= layer.thickness, "gradation/dmax_over_rib", spec.dmax_over_rib,
          "Dmax = " + Number(dmax) + " m is larger than the layer thickness " +
              Number(layer.thickness) + " m");
  const double side = std::min(layer.length_x, layer.length_y);
  Require(dmax <= side, "gradation/dmax_over_rib", spec.dmax_over_rib,
          "Dmax = " + Number(dmax) + " m cannot fit the periodic box (smallest side " +
              Number(side) + " m): a sphere would touch its own image");

  ParticleCounts out;
  out.coarse_diameter = dmax;
  out.fine_diameter = spec.FineDiameter();
  out.porosity_used = target_porosity;
  out.solid_volume = layer.Volume() * (1.0 - target_porosity);
  // One density: mass fractions are volume fractions.
  const double fine_volume = spec.fines_mass_fraction * out.solid_volume;
  const double coarse_volume = out.solid_volume - fine_volume;
  out.coarse = std::llround(coarse_volume / SphereVolume(out.coarse_diameter));
  out.fine = std::llround(fine_volume / SphereVolume(out.fine_diameter));
  if (out.coarse + out.fine == 0) {
    throw InputError("layer", Number(layer.Volume()) + " m³",
                     "holds no whole sphere of the mixture at porosity " + Number(target_porosity) +
                         " (a larger layer or smaller spheres)");
  }
  return out;
}

SieveTable BinaryMixtureTable(const BinaryMixtureSpec& spec) {
  Validate(spec);
  const double dmax = spec.CoarseDiameter(), dmin = spec.FineDiameter();
  if (!(dmin < dmax)) return {{dmax, dmax}, {0.0, 100.0}};
  const double f = 100.0 * spec.fines_mass_fraction;
  return {{dmin, dmin, dmax, dmax}, {0.0, f, f, 100.0}};
}

}  // namespace interlock::gradation
