#include "study/protocols/cyclic_plate/layer_specimen.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/format.h"
#include "study/lab/clumps/clump_template.h"
#include "study/protocols/cyclic_plate/compaction_monitor.h"
#include "study/protocols/cyclic_plate/layer_metrics.h"
#include "study/protocols/cyclic_plate/settled_porosity_match.h"
#include "study/protocols/cyclic_plate/specimen_file.h"
#include "study/protocols/cyclic_plate/specimen_keys.h"
#include "study/lab/geogrid/install_geogrid.h"
#include "study/lab/geogrid/tx_geogrid.h"
#include "study/lab/gradation/packing.h"
#include "study/store/sha256.h"
#include "study/lab/clumps/clump_scene.h"

namespace interlock::cyclic {
namespace {

constexpr double kGravity = 9.81;         // [m/s²]
constexpr double kCheckInterval = 0.01;   // simulated time between "at rest" checks [s]
constexpr double kMinSettleTime = 0.05;   // no stage ends before this [s]
constexpr double kSteelDensity = 7850.0;  // [kg/m³]
constexpr double kPlacementGap = 1e-3;    // clearance of a new lift, sheet or clump [m]

double Elapsed(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ContactProperties AggregateContactProperties(const AggregateContact& a, double friction,
                                             double rolling_friction) {
  ContactProperties c;
  c.rolling_friction = rolling_friction;
  c.normal_stiffness = a.normal_stiffness;
  c.shear_stiffness = a.shear_stiffness;
  c.friction = friction;
  c.normal_damping = a.normal_damping;
  c.shear_rotation = a.shear_rotation;
  return c;
}

// Every contact an aggregate particle makes uses the aggregate's linear model (a geogrid sphere
// or the steel plate is stiffer than the stone, so the stone's springs govern), at `friction`
// and `rolling_friction`.
void SetAggregateFriction(World& world, const SpecimenSpec& spec, double friction,
                          double rolling_friction) {
  const ContactProperties c = AggregateContactProperties(spec.aggregate, friction, rolling_friction);
  world.SetPairProperties(kAggregateMaterial, kAggregateMaterial, c);
  world.SetPairProperties(kAggregateMaterial, kGeogridMaterial, c);
  world.SetPairProperties(kAggregateMaterial, kSteelMaterial, c);
  world.SetPairProperties(kGeogridMaterial, kSteelMaterial, c);
}

double PourHeight(const SpecimenSpec& spec) {
  return spec.layer_thickness / spec.lifts * (1.0 - spec.target_porosity) /
         spec.pour_solid_fraction;
}

double DomainTop(const SpecimenSpec& spec) {
  return spec.layer_thickness + PourHeight(spec) + 4.0 * spec.Dmax() + 0.2;
}

World MakeWorld(const SpecimenSpec& spec) {
  WorldOptions o;
  o.time_step_safety = spec.time_step_safety;
  o.local_damping = spec.preparation_damping;
  o.threads = spec.threads;
  Domain d;
  d.lower = {0.0, 0.0, -0.05};
  d.upper = {spec.BoxX(), spec.BoxY(), DomainTop(spec)};
  d.periodic[0] = d.periodic[1] = true;
  d.periodic[2] = false;
  World world(o, d);
  Material aggregate;
  aggregate.name = "aggregate";
  aggregate.density = spec.aggregate.density;
  aggregate.contact = AggregateContactProperties(spec.aggregate, spec.preparation_friction, 0.0);
  world.AddMaterial(aggregate);
  world.AddMaterial(spec.geogrid.material);
  Material steel;
  steel.name = "steel";
  steel.density = kSteelDensity;
  steel.contact = aggregate.contact;
  world.AddMaterial(steel);
  SetAggregateFriction(world, spec, spec.preparation_friction, 0.0);  // no rolling resistance yet
  WallSpec subgrade;
  subgrade.name = "subgrade";
  subgrade.point = {0.0, 0.0, 0.0};
  subgrade.normal = {0.0, 0.0, 1.0};
  subgrade.contact.normal_stiffness = spec.subgrade_stiffness;
  subgrade.contact.shear_stiffness = spec.subgrade_stiffness;
  subgrade.contact.friction = spec.subgrade_friction;
  subgrade.contact.normal_damping = spec.aggregate.normal_damping;
  subgrade.contact.shear_rotation = spec.aggregate.shear_rotation;
  world.AddWall(subgrade);
  return world;
}

void Check(const RunStatus& status, const std::string& stage) {
  if (!status.ok()) {
    throw std::runtime_error("specimen preparation (" + stage + "): " + status.message);
  }
}

// Runs until every body of `mask` is slower than settle_speed (checked every kCheckInterval
// after kMinSettleTime) or `max_time` has passed. Returns the simulated time used.
// A line per stage for the caller's log (PrepareSpecimen's `log`); empty: silent.
using Log = std::function<void(const std::string&)>;

double Settle(World& world, std::uint32_t mask, double speed, double max_time,
              const std::string& stage, const Log& log) {
  const double start = world.time();
  world.Prepare();
  const auto chunk = std::max<std::int64_t>(1, std::llround(kCheckInterval / world.time_step()));
  double rms = 0.0;
  while (world.time() - start < max_time) {
    Check(world.Run(chunk), stage);
    rms = RmsSpeed(world, mask);
    if (world.time() - start >= kMinSettleTime && rms < speed) break;
  }
  const double fastest = MaxSpeed(world, mask);
  if (log) {
    log(fmt::format("[prepare]   {}: {:.3f} s simulated, rms speed {:.3g} m/s, fastest {:.3g} m/s{}",
                    stage, world.time() - start, rms, fastest,
                    rms < speed ? "" : " (not at rest: max_settle_time reached)"));
  }
  return world.time() - start;
}

// Highest top of any aggregate or geogrid sphere [m] (0 on an empty box: the subgrade).
double HighestTop(const World& world) {
  const Bodies& b = world.bodies();
  double top = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.groups[i] & (kAggregateGroup | kGeogridGroup)) {
      top = std::max(top, b.position[i].z + b.radius[i]);
    }
  }
  return top;
}

// A sieve gradation's particles dealt to the lifts: shuffled (Fisher-Yates on the seeded
// generator, the same on every standard library) and dealt round, so each lift holds the same
// gradation.
std::vector<std::vector<double>> LiftDiameters(std::vector<double> diameters, int lifts,
                                               std::uint64_t seed) {
  SceneRandom random(seed ^ 0x5DEECE66Dull);
  for (std::size_t i = diameters.size(); i > 1; --i) {
    std::swap(diameters[i - 1], diameters[random.Index(i)]);
  }
  std::vector<std::vector<double>> out(static_cast<std::size_t>(lifts));
  for (std::size_t i = 0; i < diameters.size(); ++i) out[i % lifts].push_back(diameters[i]);
  return out;
}

// The diameters of each lift: the coarse and fine counts split as evenly as whole numbers allow.
std::vector<std::vector<double>> LiftDiameters(const gradation::ParticleCounts& counts, int lifts) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(lifts));
  for (int k = 0; k < lifts; ++k) {
    const auto share = [&](std::int64_t n) { return n * (k + 1) / lifts - n * k / lifts; };
    out[k].assign(static_cast<std::size_t>(share(counts.coarse)), counts.coarse_diameter);
    out[k].insert(out[k].end(), static_cast<std::size_t>(share(counts.fine)), counts.fine_diameter);
  }
  return out;
}

double PourLift(World& world, const SpecimenSpec& spec, const std::vector<double>& diameters,
                std::uint64_t seed, int index, const Log& log) {
  const double bottom = HighestTop(world) + kPlacementGap;
  gradation::PackingRegion region;
  region.lower = {0.0, 0.0, bottom};
  region.upper = {spec.BoxX(), spec.BoxY(),
                  bottom + std::max(PourHeight(spec), 1.5 * spec.Dmax())};
  const gradation::PackingResult packing = gradation::PackRandomLoose(
      diameters, region, seed * 1000003ull + static_cast<std::uint64_t>(index));
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    SphereSpec s;
    s.position = packing.centers[i];
    s.radius = 0.5 * diameters[i];
    s.material = kAggregateMaterial;
    s.groups = kAggregateGroup;
    world.AddSphere(s);
  }
  return Settle(world, kAggregateGroup, spec.settle_speed, spec.max_settle_time,
                fmt::format("pouring lift {}", index), log);
}

// The clump's orientation is that of its principal frame (engine/clumps.h), not of the template:
// the one it was created with is kept to put it back flat.
void PlaceSurcharge(World& world, ClumpId surcharge, const Quat& flat, const SpecimenSpec& spec,
                    double pebble) {
  const Vec3 centre{0.5 * spec.BoxX(), 0.5 * spec.BoxY(), HighestTop(world) + pebble + kPlacementGap};
  world.SetClumpPose(surcharge, centre, flat);
  world.SetClumpAppliedForce(surcharge, Vec3{});
}

// Lifts the surcharge above everything and holds it there by a force equal to its weight.
void ParkSurcharge(World& world, ClumpId surcharge, const Quat& flat, const SpecimenSpec& spec,
                   double pebble) {
  const Vec3 centre{0.5 * spec.BoxX(), 0.5 * spec.BoxY(), DomainTop(spec) - 2.0 * pebble};
  world.SetClumpPose(surcharge, centre, flat);
  world.SetClumpAppliedForce(surcharge, Vec3{0.0, 0.0, world.clumps().mass[surcharge] * kGravity});
}

double SurchargePebbleRadius(const SpecimenSpec& spec) { return 0.5 * spec.Dmax(); }

// The surcharge: a flat raft of pebbles on a grid as wide as the periodic box, at most 1.5 radii
// apart (the square holes between four pebbles are then 0.06 radii wide: no particle passes),
// so that it loads the whole cross-section evenly. The thesis's "surcharge clump consisting of
// sixty-six pebbles" (§5.3.2) has no stated shape; a disc narrower than the periodic box lets a
// low-friction layer flow out from under it and never comes to rest.
clumps::ClumpTemplate SurchargeRaft(double length_x, double length_y, double pebble) {
  clumps::ClumpTemplate t;
  t.name = "surcharge-raft";
  const int nx = static_cast<int>(std::ceil(length_x / (1.5 * pebble)));
  const int ny = static_cast<int>(std::ceil(length_y / (1.5 * pebble)));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      t.pebbles.push_back({{(i + 0.5) * length_x / nx - 0.5 * length_x,
                            (j + 0.5) * length_y / ny - 0.5 * length_y, 0.0},
                           pebble});
    }
  }
  return t;
}

double LayerPorosity(const World& world, double surface) {
  const Domain& d = world.domain();
  const double area = (d.upper.x - d.lower.x) * (d.upper.y - d.lower.y);
  return 1.0 - SolidVolumeInSlab(world, kAggregateGroup, 0.0, surface) / (area * surface);
}

// The geogrid's own critical time step: the sheet alone in a world with the same properties.
double GeogridCriticalStep(const SpecimenSpec& spec, const geogrid::GeogridGeometry& sheet) {
  World probe = MakeWorld(spec);
  const BondTypeId bond = probe.AddBondType(spec.geogrid.bond);
  geogrid::InstallGeogrid(probe, sheet, kGeogridMaterial, bond, kGeogridGroup);
  probe.Prepare();
  return probe.critical_time_step();
}

void SaveCached(const World& world, const nlohmann::json& record, const std::string& stem) {
  SaveSpecimenFile(stem + ".h5", world, record);
}

bool LoadCached(const std::string& stem, World* world, nlohmann::json* record) {
  return LoadSpecimenFile(stem + ".h5", world, record);
}

// The preparation's progress log: a line per stage with the simulated and wall time.
struct Progress {
  const Log& log;
  std::chrono::steady_clock::time_point start;
  void operator()(const std::string& what, const World& w) const {
    if (log) {
      log(fmt::format("[prepare] {}: t = {:.3f} s simulated, {:.1f} s wall, {} bodies, dt {:.3g} s",
                      what, w.time(), Elapsed(start), w.bodies().size(), w.time_step()));
    }
  }
};

// The binary mixture's counts for the layer (a sieve gradation: its extreme sizes and volume).
gradation::ParticleCounts LayerCounts(const SpecimenSpec& spec, const gradation::LayerBox& box) {
  gradation::ParticleCounts counts;
  if (!spec.sieve) {
    counts = gradation::BinaryMixtureCounts(spec.mixture, box, spec.target_porosity);
  } else {
    counts.coarse_diameter = spec.Dmax();
    counts.fine_diameter = spec.sieve->sizes.front();
    counts.solid_volume = box.Volume() * (1.0 - spec.target_porosity);
    counts.porosity_used = spec.target_porosity;
  }
  return counts;
}

// The diameters of each lift, from the counts or a sample of the sieve gradation.
std::vector<std::vector<double>> AllLiftDiameters(const SpecimenSpec& spec,
                                                  const gradation::LayerBox& box,
                                                  const gradation::ParticleCounts& counts,
                                                  std::uint64_t seed) {
  if (!spec.sieve) return LiftDiameters(counts, spec.lifts);
  gradation::SampleOptions sample;
  sample.max_particles = spec.max_particles;
  return LiftDiameters(
      gradation::SampleParticles(*spec.sieve, box.Volume() * (1.0 - spec.target_porosity), seed,
                                 sample),
      spec.lifts, seed);
}

// Lifts k_begin .. k_end - 1 poured one after the other (the surcharge on the lower lifts after
// lift geogrid_lift when `lower`), each recorded in out.lifts.
void PourLifts(PreparedSpecimen& out, const SpecimenSpec& spec,
               const std::vector<std::vector<double>>& lift_diameters, int k_begin, int k_end,
               bool lower, std::uint64_t seed, double pebble, const Log& log,
               const Progress& say) {
  World& world = out.world;
  for (int k = k_begin; k < k_end; ++k) {
    LiftRecord lift;
    lift.index = k + 1;
    lift.spheres = static_cast<int>(lift_diameters[k].size());
    lift.bottom = k == 0 ? 0.0 : out.lifts.back().top;
    lift.simulated_time = PourLift(world, spec, lift_diameters[k], seed, k + 1, log);
    if (lower && k + 1 == spec.geogrid_lift && spec.surcharge_pressure > 0.0) {
      PlaceSurcharge(world, out.surcharge, out.surcharge_orientation, spec, pebble);
      lift.simulated_time += Settle(world, kAggregateGroup | kSurchargeGroup, spec.settle_speed,
                                    spec.max_settle_time, "surcharge on the lower lifts", log);
      ParkSurcharge(world, out.surcharge, out.surcharge_orientation, spec, pebble);
      lift.simulated_time += Settle(world, kAggregateGroup, spec.settle_speed,
                                    spec.max_settle_time, "lower lifts after the surcharge", log);
    }
    lift.top = SurfaceHeight(world, kAggregateGroup, spec.Dmax());
    out.lifts.push_back(lift);
    say(fmt::format("lift {} ({} spheres, surface {:.4f} m)", lift.index, lift.spheres, lift.top),
        world);
  }
}

// A new world with the parked surcharge and the lifts below the geogrid.
void PrepareLowerLifts(PreparedSpecimen& out, const SpecimenSpec& spec,
                       const std::vector<std::vector<double>>& lift_diameters, std::uint64_t seed,
                       double pebble, const Log& log, const Progress& say) {
  World& world = out.world;
  world = MakeWorld(spec);
  // The surcharge exists from the start, parked: adding it later would be as good (history is
  // kept), but this way its id is fixed.
  const clumps::ClumpTemplate surcharge_shape = SurchargeRaft(spec.BoxX(), spec.BoxY(), pebble);
  ClumpSpec cs;
  cs.shape = AddClumpTemplate(world, surcharge_shape);
  cs.material = kSteelMaterial;
  cs.groups = kSurchargeGroup;
  cs.mass = std::max(spec.surcharge_pressure * spec.BoxX() * spec.BoxY() / kGravity, 1e-3);
  cs.position = {0.5 * spec.BoxX(), 0.5 * spec.BoxY(), DomainTop(spec) - 2.0 * pebble};
  out.surcharge = world.AddClump(cs);
  out.surcharge_orientation = world.clumps().orientation[out.surcharge];
  ParkSurcharge(world, out.surcharge, out.surcharge_orientation, spec, pebble);
  PourLifts(out, spec, lift_diameters, 0, spec.geogrid_lift, true, seed, pebble, log, say);
}

// The geogrid, just above the highest particle, dropped by gravity.
void DropGeogrid(PreparedSpecimen& out, const SpecimenSpec& spec, const Log& log,
                 const Progress& say) {
  World& world = out.world;
  const geogrid::GeogridProduct& product = spec.geogrid.product;
  geogrid::SheetOptions sheet_options;
  sheet_options.periods_x = spec.periods_x;
  sheet_options.periods_y = spec.periods_y;
  sheet_options.height = HighestTop(world) + product.junction_radius + kPlacementGap;
  const geogrid::GeogridGeometry sheet = geogrid::GenerateTriaxialSheet(product, sheet_options);
  world.Prepare();
  double scale = spec.geogrid_inertia_scale;
  if (scale == 0.0) {
    const double ratio = world.critical_time_step() / GeogridCriticalStep(spec, sheet);
    scale = std::max(1.0, ratio * ratio);
  }
  out.geogrid_inertia_scale = scale;
  const BondTypeId bond = world.AddBondType(spec.geogrid.bond);
  geogrid::InstallGeogrid(world, sheet, kGeogridMaterial, bond, kGeogridGroup, scale);
  out.geogrid_spheres = static_cast<int>(sheet.size());
  out.geogrid_bonds = static_cast<int>(sheet.bonds.size());
  Settle(world, kGeogridGroup | kAggregateGroup, spec.settle_speed, spec.max_settle_time,
         "dropping the geogrid", log);
  say(fmt::format("geogrid ({} spheres, inertia scale {:.4g})", sheet.size(), scale), world);
}

// The compaction under the surcharge (compaction_monitor.h) and the final settling, on the
// poured layer.
class Compaction {
 public:
  Compaction(PreparedSpecimen& out, const SpecimenSpec& spec, double pebble, const Log& log,
             const Progress& say)
      : out_(out), spec_(spec), pebble_(pebble), log_(log), say_(say),
        own_(spec.compaction_porosity > 0.0),
        limit_(own_ ? spec.compaction_porosity : spec.target_porosity + spec.porosity_tolerance),
        // To refusal the surcharge always goes on (unless the layer is already at its stop
        // porosity); to a porosity only while the layer is above it.
        to_refusal_(spec.compact_to_refusal && !own_) {
    out_.porosity_before_compaction = Porosity();
  }

  // The whole compaction: once, or to a settled porosity target.
  void Run() {
    if (to_refusal_ && spec_.settled_porosity_target > 0.0) {
      ToSettledPorosity();
    } else {
      CompactAndSettle(to_refusal_ ? spec_.compaction_stop_porosity : 0.0);
    }
  }

 private:
  double Porosity() const {
    return LayerPorosity(out_.world, SurfaceHeight(out_.world, kAggregateGroup, spec_.Dmax()));
  }

  // Under the surcharge until `rule` ends it or max_compaction_time; returns the porosity.
  double UnderSurcharge(const CompactionRule& rule, SettledTry& attempt) {
    World& world = out_.world;
    CompactionMonitor monitor(rule);
    PlaceSurcharge(world, out_.surcharge, out_.surcharge_orientation, spec_, pebble_);
    world.Prepare();
    const double weight = spec_.surcharge_pressure * spec_.BoxX() * spec_.BoxY();
    const auto chunk = std::max<std::int64_t>(1, std::llround(kCheckInterval / world.time_step()));
    const double t0 = world.time();
    double porosity = out_.porosity_before_compaction;
    CompactionState state = CompactionState::kCompacting;
    while (state == CompactionState::kCompacting &&
           world.time() - t0 < spec_.max_compaction_time) {
      Check(world.Run(chunk), "compaction under the surcharge");
      porosity = Porosity();
      const bool resting = world.clumps().contact_force[out_.surcharge].z >= 0.5 * weight;
      state = monitor.Add(world.time(), porosity, resting);
      say_(fmt::format("compacting, porosity {:.4f}{}", porosity,
                       resting ? "" : " (surcharge landing)"),
           world);
    }
    attempt.refused = state != CompactionState::kReached;
    out_.compaction_time = world.time() - t0;
    out_.compaction_end = state == CompactionState::kCompacting ? "time limit" : ToString(state);
    say_(fmt::format("compaction ended ({}), porosity {:.4f} from {:.4f}", out_.compaction_end,
                     porosity, out_.porosity_before_compaction),
         world);
    ParkSurcharge(world, out_.surcharge, out_.surcharge_orientation, spec_, pebble_);
    return porosity;
  }

  // One compaction, ending at or below `stop` (0: none) or by refusal, then the final settling.
  SettledTry CompactAndSettle(double stop) {
    SettledTry attempt;
    attempt.stop_porosity = stop;
    double porosity = out_.porosity_before_compaction;
    out_.compaction_time = 0.0;
    out_.compaction_end = "not needed";
    const bool at_stop = stop > 0.0 && porosity <= stop;
    if (((to_refusal_ && !at_stop) || porosity > limit_) && spec_.surcharge_pressure > 0.0) {
      attempt.compacted = true;
      CompactionRule rule;
      // Without refusal the compaction stops at target + tolerance, as it always did.
      rule.stop_porosity = to_refusal_ ? stop : limit_;
      // Refusal also ends a compaction to a porosity it cannot reach (the error below says so).
      rule.refusal_change = spec_.compact_to_refusal ? spec_.refusal_porosity_change : 0.0;
      rule.refusal_window = spec_.refusal_window;
      porosity = UnderSurcharge(rule, attempt);
    }
    out_.porosity_after_compaction = porosity;
    if (porosity > limit_) {
      throw PreparationError(
          own_ ? "/test/parameters/compaction_porosity" : "/test/parameters/target_porosity",
          FormatNumber(own_ ? spec_.compaction_porosity : spec_.target_porosity),
          fmt::format("not reached: the layer's porosity is {:.4f} after {:.3g} s under the "
                      "surcharge ({:.4g} Pa; compaction ended: {}; limit {:.4f}: "
                      "compaction_porosity, or target + porosity_tolerance); raise "
                      "target_porosity or compaction_porosity, surcharge_pressure or "
                      "max_compaction_time, or lower preparation_friction",
                      porosity, out_.compaction_time, spec_.surcharge_pressure,
                      out_.compaction_end, limit_));
    }
    SetAggregateFriction(out_.world, spec_, spec_.aggregate.friction,
                         spec_.aggregate.rolling_friction);
    Settle(out_.world, kAggregateGroup | kGeogridGroup, spec_.settle_speed, spec_.max_settle_time,
           "final settling", log_);
    attempt.settled_porosity = Porosity();
    return attempt;
  }

  // A porosity at rest to match (settled_porosity_match.h): each try starts from the state
  // before compaction, and the one closest to the target is kept.
  void ToSettledPorosity() {
    World& world = out_.world;
    const World before = world;
    SettledPorosityMatch match(spec_.settled_porosity_target, spec_.settled_porosity_tolerance,
                               spec_.settled_porosity_tries, out_.porosity_before_compaction);
    double stop = match.FirstStop();
    std::optional<World> best_world;
    struct {
      double time = 0.0, porosity_after = 0.0;
      std::string end;
    } best;  // the kept try's compaction record
    for (;;) {
      const SettledTry attempt = CompactAndSettle(stop);
      say_(fmt::format("try {}: stop {:.4f}, settled {:.4f} (target {:.4f})",
                       match.tries().size() + 1, stop, attempt.settled_porosity,
                       spec_.settled_porosity_target),
           world);
      const bool again = match.Add(attempt);
      if (match.BestTry() + 1 == match.tries().size()) {
        best_world = world;
        best = {out_.compaction_time, out_.porosity_after_compaction, out_.compaction_end};
      }
      if (!again) break;
      stop = match.NextStop();
      world = before;
    }
    world = std::move(*best_world);
    out_.compaction_time = best.time;
    out_.compaction_end = best.end;
    out_.porosity_after_compaction = best.porosity_after;
    out_.compaction_tries = static_cast<int>(match.tries().size());
    out_.settled_match = match.outcome();
  }

  PreparedSpecimen& out_;
  const SpecimenSpec& spec_;
  const double pebble_;
  const Log& log_;
  const Progress& say_;
  const bool own_;       // compaction_porosity set: the compaction ends there
  const double limit_;   // the most the layer may be after compaction
  const bool to_refusal_;
};

// The prepared layer's figures, from its final state.
void RecordPreparedLayer(PreparedSpecimen& out, const SpecimenSpec& spec) {
  const World& world = out.world;
  out.surface_height = SurfaceHeight(world, kAggregateGroup, spec.Dmax());
  out.layer_porosity = LayerPorosity(world, out.surface_height);
  // Lift porosities from the final state, each lift between the surface heights measured when
  // it was poured (the top one up to the final surface).
  for (std::size_t k = 0; k < out.lifts.size(); ++k) {
    LiftRecord& l = out.lifts[k];
    if (k + 1 == out.lifts.size()) l.top = out.surface_height;
    l.porosity = SlabPorosity(world, kAggregateGroup, l.bottom, std::min(l.top, out.surface_height));
  }
  if (spec.stabilized) out.geogrid_height = MeanHeight(world, kGeogridGroup);
  out.time_step = world.time_step();
  out.simulated_time = world.time();
}

}  // namespace

PreparedSpecimen PrepareSpecimen(const SpecimenSpec& spec, std::uint64_t seed,
                                 const std::string& cache_dir,
                                 const std::function<void(const std::string&)>& log) {
  spec.Validate("/test/parameters");
  const Progress say{log, std::chrono::steady_clock::now()};
  const gradation::LayerBox box{spec.BoxX(), spec.BoxY(), spec.layer_thickness};
  const gradation::ParticleCounts counts = LayerCounts(spec, box);

  std::string base_stem, prepared_stem;
  if (!cache_dir.empty()) {
    std::filesystem::create_directories(cache_dir);
    base_stem = cache_dir + "/" + Sha256Hex(SpecimenBaseKey(spec, seed)).substr(0, 24) + "-base";
    prepared_stem = cache_dir + "/" + Sha256Hex(PreparedSpecimenKey(spec, seed)).substr(0, 24) +
                    (spec.stabilized ? "-stabilized" : "-unstabilized");
  }
  PreparedSpecimen out(World(WorldOptions{}, Domain{}));
  out.counts = counts;
  nlohmann::json record;
  if (!prepared_stem.empty() && LoadCached(prepared_stem, &out.world, &record)) {
    ReadSpecimenRecord(record, out);
    out.counts = counts;
    out.from_cache = true;
    out.snapshot_path = prepared_stem + ".h5";
    out.time_step = out.world.time_step();
    out.world.SetThreads(spec.threads);
    return out;
  }

  const double pebble = SurchargePebbleRadius(spec);
  const std::vector<std::vector<double>> lift_diameters =
      AllLiftDiameters(spec, box, counts, seed);
  double base_wall_from_cache = 0.0;  // preparation time of lifts loaded from the cache
  if (!base_stem.empty() && LoadCached(base_stem, &out.world, &record)) {
    ReadSpecimenRecord(record, out);
    base_wall_from_cache = out.prepared_wall_seconds;
    out.world.SetThreads(spec.threads);
  } else {
    PrepareLowerLifts(out, spec, lift_diameters, seed, pebble, log, say);
    out.simulated_time = out.world.time();
    out.prepared_wall_seconds = Elapsed(say.start);
    if (!base_stem.empty()) SaveCached(out.world, SpecimenRecordJson(out), base_stem);
  }
  if (spec.stabilized) DropGeogrid(out, spec, log, say);
  // The upper lifts, on the geogrid.
  PourLifts(out, spec, lift_diameters, spec.geogrid_lift, spec.lifts, false, seed, pebble, log,
            say);
  Compaction(out, spec, pebble, log, say).Run();
  say("settled", out.world);
  RecordPreparedLayer(out, spec);
  out.wall_seconds = Elapsed(say.start);
  out.prepared_wall_seconds = base_wall_from_cache + out.wall_seconds;
  if (!prepared_stem.empty()) {
    SaveCached(out.world, SpecimenRecordJson(out), prepared_stem);
    out.snapshot_path = prepared_stem + ".h5";
  }
  return out;
}

}  // namespace interlock::cyclic
