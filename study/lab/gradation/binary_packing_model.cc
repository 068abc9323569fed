#include "study/lab/gradation/binary_packing_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "study/lab/gradation/input_check.h"

namespace interlock::gradation {
namespace {

void RequireFraction(double fines_fraction) {
  Require(std::isfinite(fines_fraction) && fines_fraction >= 0.0 && fines_fraction <= 1.0,
          "packing_model/fines_fraction", fines_fraction, "a fraction must be within 0 .. 1");
}

void RequireSizeRatio(double size_ratio) {
  Require(std::isfinite(size_ratio) && size_ratio >= 1.0, "packing_model/size_ratio", size_ratio,
          "Dmax/Dmin must be a finite number >= 1");
}

// de Larrard (1999) §1.2: loosening effect of fines on the coarse skeleton and wall effect of
// the coarse grains on the fines, for r = Dmin/Dmax in (0, 1].
double Loosening(double r) { return std::sqrt(1.0 - std::pow(1.0 - r, 1.02)); }
double Wall(double r) { return 1.0 - std::pow(1.0 - r, 1.50); }

// The two branches of the linear packing model (Stovall et al. 1986): γ1 coarse-dominant,
// γ2 fine-dominant, with y the fines volume fraction.
struct Branches {
  double pc, pf;  // single-size packing fractions
  double a, b;    // interaction coefficients
  double CoarseDominant(double y) const { return pc / (1.0 - (1.0 - a * pc / pf) * y); }
  double FineDominantCoefficient() const { return 1.0 - pf + b * pf * (1.0 - 1.0 / pc); }
  double FineDominant(double y) const { return pf / (1.0 - FineDominantCoefficient() * (1.0 - y)); }
};

Branches MakeBranches(double size_ratio, const BinaryPackingOptions& o) {
  const double r = 1.0 / size_ratio;
  return {o.coarse_packing, o.fine_packing, Loosening(r), Wall(r)};
}

}  // namespace

void Validate(const BinaryPackingOptions& options, std::string_view path) {
  for (auto [name, value] : {std::pair{"coarse_packing", options.coarse_packing},
                             std::pair{"fine_packing", options.fine_packing}}) {
    Require(std::isfinite(value) && value > 0.0 && value < 1.0, Path(path, name), value,
            "a packing fraction must be within (0, 1)");
  }
}

double IdealBinaryPackingFraction(double fines_fraction, const BinaryPackingOptions& options) {
  RequireFraction(fines_fraction);
  Validate(options);
  const double y = fines_fraction;
  // Westman & Hugill (1930): apparent volume per unit solid volume, the larger of the two
  // ways of mixing.
  const double coarse_dominant = (1.0 - y) / options.coarse_packing;
  const double fine_dominant = (1.0 - y) + y / options.fine_packing;
  return 1.0 / std::max(coarse_dominant, fine_dominant);
}

double BinaryPackingFraction(double fines_fraction, double size_ratio,
                             const BinaryPackingOptions& options) {
  RequireFraction(fines_fraction);
  RequireSizeRatio(size_ratio);
  Validate(options);
  const Branches m = MakeBranches(size_ratio, options);
  return std::min(m.CoarseDominant(fines_fraction), m.FineDominant(fines_fraction));
}

DensestBinaryMixture DensestBinaryPacking(double size_ratio, const BinaryPackingOptions& options) {
  RequireSizeRatio(size_ratio);
  Validate(options);
  const Branches m = MakeBranches(size_ratio, options);
  // γ1(y) = γ2(y): pc (1 − c (1 − y)) = pf (1 − (1 − a pc/pf) y), with c the fine-dominant
  // coefficient, is linear in y.
  const double c = m.FineDominantCoefficient();
  const double numerator = m.pf - m.pc + m.pc * c;
  const double denominator = m.pc * c + m.pf - m.a * m.pc;
  double y = std::abs(denominator) > 1e-12 ? numerator / denominator : 0.0;
  y = std::clamp(y, 0.0, 1.0);
  // Where the branches do not cross inside [0, 1] (unequal single-size packings) the minimum is
  // monotone and the densest mixture is an end: take the best of the three.
  DensestBinaryMixture best{y, std::min(m.CoarseDominant(y), m.FineDominant(y))};
  for (double end : {0.0, 1.0}) {
    const double phi = std::min(m.CoarseDominant(end), m.FineDominant(end));
    if (phi > best.packing_fraction) best = {end, phi};
  }
  return best;
}

}  // namespace interlock::gradation
