// gradation_curves.svg: percent passing (linear, 0-100 %) against sieve size (log axis, mm) of
// the best design and of each reference design, on one plot, with the geogrid's aperture and
// rib length as vertical lines — where the gradation sits against the grid is the question the
// optimization of a stabilized layer asks (Peralta 2016 §5.3: Dmax/rib).
//
// A binary mixture of Dmax and Dmin with fines mass fraction f passes 0 % below Dmin, 100·f %
// from Dmin to below Dmax and 100 % from Dmax on: drawn as steps. A design given by a sieve
// table ({"sizes", "percent_passing"}) plots its points, joined.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

struct DesignGradation {
  bool sieve = false;                  // a sieve table rather than a binary mixture
  double dmax = 0.0, dmin = 0.0;       // binary mixture [m]
  double fines = 0.0;                  // fines mass fraction [-]
  std::vector<double> sizes, passing;  // sieve table [m], [%]
};

// The gradation evaluation `e` ran with, from its options: Dmax = dmax_over_rib × the geogrid
// product's rib length, Dmin = Dmax / size_ratio; or its sieve table. None when the options do
// not say (not a cyclic plate study, an unknown product).
std::optional<DesignGradation> GradationOf(const StudySpec& spec, const EvaluationRecord& e);

// The curve to draw: sizes [mm] and percent passing, steps for a binary mixture (from 0.5·Dmin
// to 2·Dmax, so that the 0 % and 100 % plateaus show).
void GradationCurve(const DesignGradation& g, std::vector<double>& size_mm,
                    std::vector<double>& passing);

// The geogrid's rib length and its aperture (the diameter of the circle inscribed in a
// triangular aperture, rib_length / √3 less the rib width) [m]; NaN when the product is unknown.
struct GridOpening {
  std::string product;
  double rib_length = std::nan("");
  double aperture = std::nan("");
};
GridOpening GridOpeningOf(const StudySpec& spec, const EvaluationRecord& e);

// Writes gradation_curves.svg for a cyclic plate study with a best design; lists it in `files`.
void WriteGradationCurves(const ResultStore& store, const StudySpec& spec,
                          const std::string& directory, ReportFiles& files);

}  // namespace interlock
