// SpecimenSpec's derived sizes and its validation (the spec is declared in layer_specimen.h).
#include "study/protocols/cyclic_plate/layer_specimen.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock::cyclic {

double SpecimenSpec::Dmax() const { return sieve ? sieve->sizes.back() : mixture.CoarseDiameter(); }

double SpecimenSpec::BoxX() const { return periods_x * mixture.rib_length; }
double SpecimenSpec::BoxY() const { return periods_y * mixture.rib_length * std::sqrt(3.0); }

void SpecimenSpec::Validate(const std::string& path) const {
  auto fail = [&](const std::string& field, double value, const std::string& rule) {
    throw InputError(path + "/" + field, FormatNumber(value), rule);
  };
  if (sieve) {
    gradation::Validate(*sieve, path + "/sieve");
  } else {
    gradation::Validate(mixture, path);
  }
  if (!(layer_thickness > 0.0)) fail("layer_thickness", layer_thickness, "must be > 0 [m]");
  if (!(target_porosity > 0.2 && target_porosity < 0.7)) {
    fail("target_porosity", target_porosity, "must be in (0.2, 0.7)");
  }
  if (!(porosity_tolerance >= 0.0 && porosity_tolerance < 0.2)) {
    fail("porosity_tolerance", porosity_tolerance, "must be in [0, 0.2)");
  }
  if (!(compaction_porosity == 0.0 || (compaction_porosity > 0.2 && compaction_porosity < 0.7))) {
    fail("compaction_porosity", compaction_porosity, "must be 0 (none) or in (0.2, 0.7)");
  }
  if (!(compaction_stop_porosity == 0.0 ||
        (compaction_stop_porosity > 0.2 && compaction_stop_porosity < 0.7))) {
    fail("compaction_stop_porosity", compaction_stop_porosity, "must be 0 (none) or in (0.2, 0.7)");
  }
  if (!(settled_porosity_target == 0.0 ||
        (settled_porosity_target > 0.2 && settled_porosity_target < 0.7))) {
    fail("settled_porosity_target", settled_porosity_target, "must be 0 (none) or in (0.2, 0.7)");
  }
  if (settled_porosity_target > 0.0 && (!compact_to_refusal || compaction_porosity > 0.0)) {
    fail("settled_porosity_target", settled_porosity_target,
         "needs compact_to_refusal = true and compaction_porosity = 0");
  }
  if (!(settled_porosity_tolerance > 0.0 && settled_porosity_tolerance < 0.05)) {
    fail("settled_porosity_tolerance", settled_porosity_tolerance, "must be in (0, 0.05)");
  }
  if (settled_porosity_tries < 1 || settled_porosity_tries > 20) {
    fail("settled_porosity_tries", settled_porosity_tries, "must be in [1, 20]");
  }
  if (!(refusal_porosity_change > 0.0 && refusal_porosity_change < 0.1)) {
    fail("refusal_porosity_change", refusal_porosity_change, "must be in (0, 0.1)");
  }
  if (!(refusal_window > 0.0 && refusal_window <= max_compaction_time)) {
    fail("refusal_window", refusal_window,
         fmt::format("must be > 0 and at most max_compaction_time ({:.4g} s) [s]",
                     max_compaction_time));
  }
  if (periods_x < 1) fail("periods_x", periods_x, "must be >= 1");
  if (periods_y < 1) fail("periods_y", periods_y, "must be >= 1");
  if (lifts < 1 || lifts > 20) fail("lifts", lifts, "must be in [1, 20]");
  if (geogrid_lift < 1 || geogrid_lift >= lifts) {
    fail("geogrid_lift", geogrid_lift, fmt::format("must be in [1, lifts - 1 = {}]", lifts - 1));
  }
  const double dmax = Dmax();
  if (dmax > layer_thickness / lifts) {
    fail(sieve ? "sieve/sizes" : "dmax_over_rib", sieve ? dmax : mixture.dmax_over_rib,
         fmt::format("gives Dmax = {:.4g} m, larger than one lift ({:.4g} m = layer_thickness / "
                     "lifts)",
                     dmax, layer_thickness / lifts));
  }
  if (dmax > 0.5 * std::min(BoxX(), BoxY())) {
    fail(sieve ? "sieve/sizes" : "dmax_over_rib", sieve ? dmax : mixture.dmax_over_rib,
         fmt::format("gives Dmax = {:.4g} m, more than half the box's smaller side ({:.4g} m)", dmax,
                     std::min(BoxX(), BoxY())));
  }
  if (!(geogrid_inertia_scale >= 0.0)) {
    fail("geogrid_inertia_scale", geogrid_inertia_scale, "must be >= 0 (0: automatic)");
  }
  if (!(preparation_damping >= 0.0 && preparation_damping < 1.0)) {
    fail("preparation_damping", preparation_damping, "must be in [0, 1)");
  }
  if (!(pour_solid_fraction > 0.01 && pour_solid_fraction <= 0.35)) {
    fail("pour_solid_fraction", pour_solid_fraction, "must be in (0.01, 0.35]");
  }
  if (!(surcharge_pressure >= 0.0)) fail("surcharge_pressure", surcharge_pressure, "must be >= 0 [Pa]");
  if (!(settle_speed > 0.0)) fail("settle_speed", settle_speed, "must be > 0 [m/s]");
  if (!(max_settle_time > 0.0)) fail("max_settle_time", max_settle_time, "must be > 0 [s]");
  if (!(max_compaction_time > 0.0)) fail("max_compaction_time", max_compaction_time, "must be > 0 [s]");
  if (threads < 0) fail("threads", threads, "must be >= 0");
}

}  // namespace interlock::cyclic
