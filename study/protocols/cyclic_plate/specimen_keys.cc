#include "study/protocols/cyclic_plate/specimen_keys.h"

#include <fmt/format.h>

#include <omp.h>

#include <cmath>

namespace interlock::cyclic {
namespace {

// Doubles as hexadecimal floats: exact, so that a key changes with the last bit of a parameter.
std::string Hex(double x) { return fmt::format("{:a}", x); }

std::string SieveKey(const SpecimenSpec& s) {
  if (!s.sieve) return "";
  std::string key = fmt::format("|sieve|{}", s.max_particles);
  for (std::size_t i = 0; i < s.sieve->sizes.size(); ++i) {
    key += fmt::format("|{}:{}", Hex(s.sieve->sizes[i]), Hex(s.sieve->percent_passing[i]));
  }
  return key;
}

// The thread count the preparation runs on (0: all of OpenMP's), which sets the order of its
// force sums and so its bits. Appended only when it is not 1, so that the keys of specimens
// prepared on one thread (every study's runs) stay what they were before it was keyed.
std::string ThreadsKey(const SpecimenSpec& s) {
  const int threads = s.threads > 0 ? s.threads : omp_get_max_threads();
  return threads == 1 ? std::string() : fmt::format("|threads {}", threads);
}

// Every lift is poured with the aggregate's shear rotation. Appended only for kRotate, so that
// specimens prepared with the original projection keep their keys.
std::string ShearRotationKey(const SpecimenSpec& s) {
  return s.aggregate.shear_rotation == ShearRotation::kRotate ? "|shear rotate" : "";
}

}  // namespace

std::string SpecimenBaseKey(const SpecimenSpec& s, std::uint64_t seed) {
  const AggregateContact& a = s.aggregate;
  return fmt::format(
      "interlock-specimen-base-v1|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}",
      Hex(s.mixture.dmax_over_rib), Hex(s.mixture.size_ratio), Hex(s.mixture.fines_mass_fraction),
      Hex(s.mixture.rib_length), Hex(s.layer_thickness), Hex(s.target_porosity), s.periods_x,
      s.periods_y, s.lifts, s.geogrid_lift, Hex(a.density), Hex(a.normal_stiffness),
      Hex(a.shear_stiffness), Hex(a.friction), Hex(a.normal_damping), Hex(s.subgrade_stiffness),
      Hex(s.subgrade_friction), Hex(s.preparation_friction), Hex(s.preparation_damping),
      Hex(s.pour_solid_fraction), Hex(s.surcharge_pressure), Hex(s.settle_speed),
      Hex(s.max_settle_time), Hex(s.time_step_safety), seed) + SieveKey(s) + ThreadsKey(s) +
      ShearRotationKey(s);
}

std::string PreparedSpecimenKey(const SpecimenSpec& s, std::uint64_t seed) {
  std::string key = SpecimenBaseKey(s, seed) + fmt::format("|{}|{}|{}", Hex(s.porosity_tolerance),
                                                    Hex(s.max_compaction_time), s.stabilized);
  if (s.compaction_porosity > 0.0) key += fmt::format("|compaction {}", Hex(s.compaction_porosity));
  // Refusal matters only where no compaction_porosity ends the compaction first (reached, the
  // specimen is the same bits with or without refusal watching; refused, there is none).
  if (s.compact_to_refusal && s.compaction_porosity == 0.0) {
    key += fmt::format("|refusal {} {}", Hex(s.refusal_porosity_change), Hex(s.refusal_window));
    if (s.settled_porosity_target > 0.0) {
      key += fmt::format("|settled {} {} {}", Hex(s.settled_porosity_target),
                         Hex(s.settled_porosity_tolerance), s.settled_porosity_tries);
    } else if (s.compaction_stop_porosity > 0.0) {
      key += fmt::format("|stop {}", Hex(s.compaction_stop_porosity));
    }
  }
  if (s.stabilized) {
    const GeogridSpecimen& g = s.geogrid;
    key += fmt::format("|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", g.product.name, Hex(g.product.sphere_radius),
                       g.product.spheres_per_rib, Hex(g.product.radius_multiplier),
                       Hex(g.bond.normal_stiffness), Hex(g.bond.shear_stiffness),
                       Hex(g.bond.tensile_strength), Hex(g.material.contact.normal_stiffness),
                       Hex(g.material.contact.friction), Hex(s.geogrid_inertia_scale));
    // Appended only when not PFC's defaults, so that specimens prepared before these options
    // existed keep their keys.
    if (g.bond.moment_contribution != 1.0 || std::isfinite(g.bond.bending_yield_stress)) {
      key += fmt::format("|{}|{}", Hex(g.bond.moment_contribution),
                         Hex(g.bond.bending_yield_stress));
    }
  }
  // Only the final settling sees it (the lower lifts' BaseKey does not): appended when set, so
  // that specimens without it keep their keys.
  if (s.aggregate.rolling_friction > 0.0) key += fmt::format("|rolling {}", Hex(s.aggregate.rolling_friction));
  return key;
}

nlohmann::json SpecimenRecordJson(const PreparedSpecimen& p) {
  nlohmann::json lifts = nlohmann::json::array();
  for (const LiftRecord& l : p.lifts) {
    lifts.push_back({{"index", l.index}, {"spheres", l.spheres}, {"bottom", l.bottom},
                     {"top", l.top}, {"porosity", l.porosity},
                     {"simulated_time", l.simulated_time}});
  }
  return {{"lifts", lifts},
          {"surface_height", p.surface_height},
          {"layer_porosity", p.layer_porosity},
          {"geogrid_height", p.geogrid_height},
          {"geogrid_spheres", p.geogrid_spheres},
          {"geogrid_bonds", p.geogrid_bonds},
          {"geogrid_inertia_scale", p.geogrid_inertia_scale},
          {"surcharge", p.surcharge},
          {"surcharge_orientation",
           {p.surcharge_orientation.w, p.surcharge_orientation.x, p.surcharge_orientation.y,
            p.surcharge_orientation.z}},
          {"simulated_time", p.simulated_time},
          {"wall_seconds", p.prepared_wall_seconds},
          {"porosity_before_compaction", p.porosity_before_compaction},
          {"porosity_after_compaction", p.porosity_after_compaction},
          {"compaction_time", p.compaction_time},
          {"compaction_end", p.compaction_end},
          {"compaction_tries", p.compaction_tries},
          {"settled_match", p.settled_match}};
}

void ReadSpecimenRecord(const nlohmann::json& j, PreparedSpecimen& p) {
  p.lifts.clear();
  for (const nlohmann::json& l : j.at("lifts")) {
    LiftRecord r;
    r.index = l.at("index");
    r.spheres = l.at("spheres");
    r.bottom = l.at("bottom");
    r.top = l.at("top");
    r.porosity = l.at("porosity");
    r.simulated_time = l.at("simulated_time");
    p.lifts.push_back(r);
  }
  p.surface_height = j.at("surface_height");
  p.layer_porosity = j.at("layer_porosity");
  p.geogrid_height = j.at("geogrid_height");
  p.geogrid_spheres = j.at("geogrid_spheres");
  p.geogrid_bonds = j.at("geogrid_bonds");
  p.geogrid_inertia_scale = j.at("geogrid_inertia_scale");
  p.surcharge = j.at("surcharge");
  const nlohmann::json& q = j.at("surcharge_orientation");
  p.surcharge_orientation = Quat{q.at(0), q.at(1), q.at(2), q.at(3)};
  p.simulated_time = j.at("simulated_time");
  p.prepared_wall_seconds = j.at("wall_seconds");
  // Absent from the records of specimens (and lower lifts) cached before they were kept.
  p.porosity_before_compaction = j.value("porosity_before_compaction", 0.0);
  p.porosity_after_compaction = j.value("porosity_after_compaction", 0.0);
  p.compaction_time = j.value("compaction_time", 0.0);
  p.compaction_end = j.value("compaction_end", std::string());
  p.compaction_tries = j.value("compaction_tries", 1);
  p.settled_match = j.value("settled_match", std::string());
}

}  // namespace interlock::cyclic
