#include "study/protocols/repose/repose.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/world.h"
#include "study/lab/clumps/builtin_templates.h"
#include "study/lab/clumps/template_json.h"
#include "study/lab/metrics/heap_surface.h"
#include "study/lab/clumps/clump_scene.h"
#include "study/virtual_test/parameter_reader.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {
namespace {

constexpr double kGravity = 9.81;           // m/s²
constexpr double kCellGap = 1.05;           // column cell = 1.05 × the bounding diameter
constexpr double kFloorGap = 1.02;          // floor spheres 2% apart: fixed spheres never touch
constexpr double kEstimateAngleDeg = 20.0;  // floor sizing: a cone this flat of ...
constexpr double kEstimateSolidFraction = 0.55;  // ... the poured volume at this packing

// The template when none is given.
constexpr const char* kDefaultTemplate = "peralta-5";
// Defaults that follow from other options.
constexpr double kShearOverNormalStiffness = 0.5;
constexpr double kOutletCells = 3.0;           // outlet: 3 cells across, 5 clumps per layer
constexpr double kBinWidthOverSize = 0.25;
constexpr double kFloorHalfWidthOverBase = 1.5;  // floor: 1.5 × the estimated base radius ...
constexpr double kFloorMarginSizes = 2.0;        // ... plus two particle sizes

// "pebbles[3].radius" (template_json.h's locations) → "/pebbles/3/radius".
std::string DottedToPointer(const std::string& where) {
  if (where == "(document)" || where.empty()) return "";
  std::string out = "/";
  for (char ch : where) {
    if (ch == '.' || ch == '[') {
      out += '/';
    } else if (ch != ']') {
      out += ch;
    }
  }
  return out;
}

// A template given as JSON: issues at `where` (below it for an inline object's fields).
void CheckTemplate(const nlohmann::json& t, const std::string& where,
                   std::vector<ConfigIssue>* issues) {
  try {
    if (t.is_string()) {
      (void)clumps::BuiltinTemplate(t.get<std::string>());
    } else if (t.is_object()) {
      (void)clumps::ParseClumpTemplate(t, "");
    } else {
      issues->push_back({where, t.dump(), "must be a built-in template name or a template object"});
    }
  } catch (const InputError& e) {
    if (t.is_string()) {
      issues->push_back({where, e.value(), e.rule()});
    } else {
      issues->push_back({where + DottedToPointer(e.where()), e.value(), e.rule()});
    }
  }
}

// Computed defaults and derived values; throws InputError when the scaled template is not
// valid (the declaration's rule reports it).
void ResolveReposeOptions(ReposeOptions& o) {
  if (o.template_json.is_null()) o.template_json = kDefaultTemplate;
  const nlohmann::json& t = o.template_json;
  const clumps::ClumpTemplate base = t.is_string() ? clumps::BuiltinTemplate(t.get<std::string>())
                                                   : clumps::ParseClumpTemplate(t, "");
  o.size_measure = o.size_measure_name == "volume_equivalent"
                       ? clumps::SizeMeasure::kVolumeEquivalentDiameter
                       : clumps::SizeMeasure::kLargestDimension;
  o.mass_rule = o.mass_rule_name == "sum_of_pebbles" ? ClumpMassRule::kSumOfPebbles
                                                     : ClumpMassRule::kUnion;
  o.shape = base.Scaled(o.particle_size, o.size_measure);
  auto fill = [](std::optional<double>& given, double fallback, double& value) {
    value = given.value_or(fallback);
    given = value;
  };
  fill(o.floor_friction_given, o.friction, o.floor_friction);
  fill(o.shear_stiffness_given, kShearOverNormalStiffness * o.normal_stiffness, o.shear_stiffness);
  fill(o.floor_sphere_diameter_given, o.particle_size, o.floor_sphere_diameter);
  o.fit.sectors = o.sectors;
  fill(o.bin_width_given, kBinWidthOverSize * o.particle_size, o.fit.bin_width);
  o.fit.fit_lower = o.fit_lower;
  o.fit.fit_upper = o.fit_upper;
  fill(o.min_height_given, o.particle_size, o.fit.min_height);
  o.bounding = TemplateBoundingSphere(o.shape);
  o.cell = kCellGap * 2.0 * o.bounding.radius;
  fill(o.outlet_diameter_given, kOutletCells * o.cell, o.outlet_diameter);
  if (!o.floor_half_width_given) {
    const double volume = static_cast<double>(o.count) * o.shape.Volume() / kEstimateSolidFraction;
    const double slope = std::tan(kEstimateAngleDeg * std::numbers::pi / 180.0);
    const double base_radius = std::cbrt(3.0 * volume / (std::numbers::pi * slope));
    o.floor_half_width_given =
        kFloorHalfWidthOverBase * base_radius + kFloorMarginSizes * o.particle_size;
  }
  o.floor_half_width = *o.floor_half_width_given;
}

// Rules over several options (the declaration's): the fit band, the scaled template, the
// outlet and the floor.
void CheckReposeOptions(const ReposeOptions& given, const std::string& pointer,
                        std::vector<ConfigIssue>* issues) {
  if (given.fit_lower >= given.fit_upper) {
    issues->push_back({pointer + "/fit_upper", nlohmann::json(given.fit_upper).dump(),
                       "must exceed fit_lower (" + nlohmann::json(given.fit_lower).dump() + ")"});
  }
  ReposeOptions o = given;
  try {
    ResolveReposeOptions(o);
  } catch (const InputError& e) {
    issues->push_back({pointer + "/template", e.value(), e.rule()});
    return;
  }
  if (o.outlet_diameter < o.cell) {
    issues->push_back({pointer + "/outlet_diameter", nlohmann::json(o.outlet_diameter).dump(),
                       fmt::format("must be at least one column cell ({:.4g} m: 1.05 × the "
                                   "bounding diameter of the scaled clump) for a clump to pass",
                                   o.cell)});
  }
  if (o.floor_half_width < 0.5 * o.outlet_diameter + 2.0 * o.floor_sphere_diameter) {
    issues->push_back(
        {pointer + "/floor_half_width", nlohmann::json(o.floor_half_width).dump(),
         fmt::format("must exceed the outlet radius plus two floor spheres ({:.4g} m)",
                     0.5 * o.outlet_diameter + 2.0 * o.floor_sphere_diameter)});
  }
}

// The time step: time_step_safety × the clump's own critical step, capped below the engine's
// pebble-by-pebble limit (World::ComputeTimeStep, which would refuse anything above it). The
// clump's own step is the smaller of sqrt(m/k) for translation and, for each principal axis a,
// sqrt(I_a/(k·l_a²)) for rotation, l_a the largest distance of a pebble surface from that axis
// (the longest lever a contact force can have about it), k = max(kn, ks).
//
// With rolling resistance (engine/rolling_resistance.h, kr = ks·R̄², the engine's default ratio)
// each rotation also meets the stiffest rolling spring, R̄ = r on the floor plane: kr_max =
// ks·r_max², r_max the largest pebble radius, added to k·l² (and to a pebble's ks·r²).
double TimeStep(const ReposeOptions& o, const ClumpShape& shape) {
  const double k = std::max(o.normal_stiffness, o.shear_stiffness);
  const double mass = o.density * shape.volume;
  double largest_pebble = 0.0;
  for (const Pebble& pebble : shape.pebbles) largest_pebble = std::max(largest_pebble, pebble.radius);
  const double rolling =
      o.rolling_friction > 0.0 ? o.shear_stiffness * largest_pebble * largest_pebble : 0.0;
  double own = std::sqrt(mass / k), engine = HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    double lever = 0.0;
    for (std::size_t p = 0; p < shape.pebbles.size(); ++p) {
      Vec3 off = shape.body_offsets[p];  // principal frame
      off[a] = 0.0;
      lever = std::max(lever, Norm(off) + shape.pebbles[p].radius);
    }
    own = std::min(own, std::sqrt(o.density * shape.principal_inertia[a] /
                                  (k * lever * lever + rolling)));
  }
  for (const Pebble& pebble : shape.pebbles) {
    const double r = pebble.radius;
    const double m = o.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    engine = std::min(engine, std::sqrt(m / k));
    const double rolling_factor = o.rolling_friction > 0.0 ? 2.0 : 1.0;  // ks·r² + kr, R̄ = r
    if (o.shear_stiffness > 0.0) {
      engine = std::min(engine, std::sqrt(0.4 * m / (rolling_factor * o.shear_stiffness)));
    }
  }
  return std::min(o.time_step_safety * own, 0.99 * engine);
}

// Kinetic energy of the clumps `ids` (translation with the true mass, rotation ½ ω·L).
double KineticEnergy(const Clumps& c, const std::vector<ClumpId>& ids) {
  double e = 0.0;
  for (const ClumpId id : ids) {
    e += 0.5 * c.mass[id] * SquaredNorm(c.velocity[id]) +
         0.5 * Dot(c.angular_velocity[id], c.angular_momentum[id]);
  }
  return e;
}

// Estimated cost (Estimate): the settling after the last clump landed, typically, and the
// seconds per body-step of a run (pebbles and floor spheres). Measured on the defaults
// (peralta-5, 800 clumps, seed 1): pour 3.98 s, 4.98 s simulated (so 0.78 s of settling after
// the fall), 107,440 steps of 4,822 bodies in 105 s on one core of the build machine shared
// with other work: 2.0e-7 s per body-step.
constexpr double kTypicalSettleTime = 0.75;  // [s]
constexpr double kSecondsPerPebbleStep = 2e-7;
// Validity: the largest energy balance error, relative to the energy dissipated (the
// integrator's error at the impacts; measured 0.046 for the defaults, time_step_safety 0.3).
constexpr double kMaxEnergyError = 0.25;
// A pour of more steps than this is refused at check time (the defaults take 1.1e5).
constexpr double kMaxPourSteps = 1e9;

}  // namespace

const OptionSet<ReposeOptions>& ReposeOptionSet() {
  using O = ReposeOptions;
  const HeapFitOptions fit{};  // the surface fit's own defaults (heap_surface.h)
  static const OptionSet<O> set =
      OptionSet<O>("angle of repose of a heap poured from a hopper")
          .Json("template", &O::template_json,
                std::string("clump template: a built-in name (default \"") + kDefaultTemplate +
                    "\"; sphere, peralta-3 … peralta-11, peralta-round-3 … -11, …) or an "
                    "inline object {name, pebbles: [{position, radius}]}",
                CheckTemplate)
          .Number("particle_size", &O::particle_size, "m", 0.04, OptionRange::OpenClosed(0, 10),
                  "size the template is scaled to (the thesis's coarse aggregate is 30–42 mm)")
          .String("size_measure", &O::size_measure_name, "largest_dimension",
                  {"largest_dimension", "volume_equivalent"},
                  "what particle_size measures: the longest caliper diameter or the "
                  "volume-equivalent diameter")
          .String("mass_rule", &O::mass_rule_name, "union", {"union", "sum_of_pebbles"},
                  "clump mass: the union of the pebbles (overlaps once) or their sum (PFC)")
          .Integer("count", &O::count, "", 800, 1, 1'000'000, "clumps poured")
          .Number("density", &O::density, "kg/m^3", 2650.0, OptionRange::OpenClosed(0, 1e6),
                  "grain density")
          .Number("friction", &O::friction, "1", 0.7, OptionRange::Closed(0, 100),
                  "clump–clump friction coefficient (the thesis's)")
          .OptionalNumber("floor_friction", &O::floor_friction_given, "1", "friction",
                          OptionRange::Closed(0, 100),
                          "clump–floor friction (fixed spheres and the plane beneath)")
          .Number("wall_friction", &O::wall_friction, "1", 0.3, OptionRange::Closed(0, 100),
                  "friction of the four side walls")
          .Number("normal_stiffness", &O::normal_stiffness, "N/m", 2.0e5,
                  OptionRange::OpenClosed(0, 1e15),
                  "kn of every contact (a 40 mm clump landing at 3.4 m/s overlaps about a "
                  "quarter of its smallest pebble's radius)")
          .OptionalNumber("shear_stiffness", &O::shear_stiffness_given, "N/m",
                          FormatNumber(kShearOverNormalStiffness) + " × normal_stiffness",
                          OptionRange::OpenClosed(0, 1e15), "ks of every contact")
          .Number("normal_damping", &O::normal_damping, "1", 0.3, OptionRange::HalfOpen(0, 1),
                  "fraction of critical damping, normal")
          .Number("shear_damping", &O::shear_damping, "1", 0.0, OptionRange::HalfOpen(0, 1),
                  "fraction of critical damping, shear")
          .Number("rolling_friction", &O::rolling_friction, "1", 0.0, OptionRange::Closed(0, 10),
                  "μr of grain–grain and grain–floor contacts (engine rolling_resistance.h)")
          .Number("hopper_height", &O::hopper_height, "m", 0.6, OptionRange::OpenClosed(0, 100),
                  "outlet height above the floor spheres' tops (the thesis's)")
          .OptionalNumber("outlet_diameter", &O::outlet_diameter_given, "m",
                          FormatNumber(kOutletCells) + " column cells (5 clumps per layer)",
                          OptionRange::OpenClosed(0, 100), "hopper outlet diameter")
          .Number("pour_rate", &O::pour_rate, "1/s", 200.0, OptionRange::OpenClosed(0, 1e7),
                  "clumps per second leaving the outlet")
          .OptionalNumber("floor_sphere_diameter", &O::floor_sphere_diameter_given, "m",
                          "particle_size", OptionRange::OpenClosed(0, 10),
                          "diameter of the rough floor's fixed spheres")
          .OptionalNumber("floor_half_width", &O::floor_half_width_given, "m",
                          FormatNumber(kFloorHalfWidthOverBase) +
                              " × the base radius of a 20° cone of the poured volume at solid "
                              "fraction 0.55, plus " +
                              FormatNumber(kFloorMarginSizes) + " particle sizes",
                          OptionRange::OpenClosed(0, 1000),
                          "half side of the square floor and its walls")
          .Number("settle_energy", &O::settle_energy, "1", 1e-4, OptionRange::OpenClosed(0, 1),
                  "settled when kinetic energy ≤ this × total weight × particle size")
          .Number("settle_check", &O::settle_check, "s", 0.02, OptionRange::OpenClosed(0, 100),
                  "interval of the settling and blow-up checks")
          .Number("max_settle_time", &O::max_settle_time, "s", 2.0,
                  OptionRange::OpenClosed(0, 1000), "settling time allowed after the last clump "
                                                    "landed")
          .Number("time_step_safety", &O::time_step_safety, "1", 0.3,
                  OptionRange::OpenClosed(0, 1), "fraction of the clump's own critical step")
          .Number("skin", &O::skin, "m", 0.0, OptionRange::Closed(0, 10),
                  "Verlet skin (0: the engine's 0.2 × mean pebble radius)")
          .Integer("sectors", &O::sectors, "", fit.sectors, 1, 360,
                   "angular sectors of the surface fit")
          .OptionalNumber("bin_width", &O::bin_width_given, "m",
                          FormatNumber(kBinWidthOverSize) + " × particle_size",
                          OptionRange::OpenClosed(0, 10), "radial bin of the surface fit")
          .Number("fit_lower", &O::fit_lower, "1", fit.fit_lower, OptionRange::Closed(0, 1),
                  "flank: from this fraction of the heap height ...")
          .Number("fit_upper", &O::fit_upper, "1", fit.fit_upper, OptionRange::Closed(0, 1),
                  "... to this one")
          .OptionalNumber("min_height", &O::min_height_given, "m", "particle_size",
                          OptionRange::Closed(0, 100), "flank points at least this high")
          .Integer("threads", &O::threads, "", 1, 0, 1024, "OpenMP threads")
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            CheckTimeStepFraction(o.time_step_safety, pointer + "/time_step_safety", issues);
            CheckReposeOptions(o, pointer, issues);
          });
  return set;
}

void ReposeTest::Resolve(ReposeOptions& o) const { ResolveReposeOptions(o); }

std::vector<ConfigIssue> ReposeTest::CheckWith(const ReposeOptions& o,
                                               const nlohmann::json& parameters,
                                               const std::string& pointer) const {
  std::vector<ConfigIssue> issues;
  // A pour of more steps than kMaxPourSteps is refused: the step is set by the contact
  // stiffness (time_step_safety × sqrt(m/k) of the clump), the pour's length by count and
  // pour_rate.
  const std::map<std::string, double> estimate = EstimateWith(o);
  const auto steps = estimate.find("estimated_steps");
  if (steps != estimate.end() && steps->second > kMaxPourSteps) {
    const std::string key = parameters.contains("normal_stiffness") ? "normal_stiffness"
                            : parameters.contains("count")          ? "count"
                                                                    : "particle_size";
    issues.push_back(
        {pointer + "/" + key, parameters.contains(key) ? parameters.at(key).dump() : "default",
         fmt::format("makes the pour {:.3g} steps of {:.3g} s (more than {:.0e}, about {:.0f} "
                     "hours): use softer contacts (normal_stiffness), fewer clumps or larger "
                     "ones",
                     steps->second, estimate.at("estimated_time_step"), kMaxPourSteps,
                     estimate.at("estimated_cost") / 3600.0)});
  }
  return issues;
}

std::vector<std::string> ReposeTest::Estimates() const {
  return {"estimated_time_step", "estimated_steps", "estimated_cost"};
}

std::map<std::string, double> ReposeTest::EstimateWith(const ReposeOptions& o) const {
  try {
    const ClumpShape shape = ComputeClumpShape(ToClumpShapeSpec(o.shape, o.mass_rule));
    const double dt = TimeStep(o, shape);
    // As Run(): the column's layers leave the outlet at pour_rate, the last clump falls the
    // hopper height, the heap settles (typically; at most max_settle_time).
    const double outlet_r = 0.5 * o.outlet_diameter;
    const PlacementRegion column{{-outlet_r, -outlet_r, 0.0}, {outlet_r, outlet_r, HUGE_VAL},
                                 outlet_r};
    const std::size_t per_layer = CellsPerLayer(column, o.cell);
    const std::size_t layers = (static_cast<std::size_t>(o.count) + per_layer - 1) / per_layer;
    const double column_speed = o.pour_rate * o.cell / static_cast<double>(per_layer);
    const double pour_time = static_cast<double>(layers) * o.cell / column_speed;
    const double fall = (std::sqrt(column_speed * column_speed +
                                   2.0 * kGravity * (o.hopper_height + o.cell)) -
                         column_speed) /
                        kGravity;
    const double steps =
        std::ceil((pour_time + fall + std::min(kTypicalSettleTime, o.max_settle_time)) / dt);
    // The floor: a hexagonal layer over the square of floor_half_width (as Run() lays it).
    const double spacing = kFloorGap * o.floor_sphere_diameter;
    const double floor_spheres = 4.0 * o.floor_half_width * o.floor_half_width /
                                 (spacing * spacing * std::sqrt(3.0) / 2.0);
    const double bodies = static_cast<double>(o.count) * o.shape.pebbles.size() + floor_spheres;
    return {{"estimated_time_step", dt},
            {"estimated_steps", steps},
            {"estimated_cost", steps * bodies * kSecondsPerPebbleStep}};
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<MetricInfo> ReposeTest::MetricInfos() const {
  return {{"angle_of_repose_deg", "deg", "angle of repose, mean over the sectors"},
          {"angle_std_deg", "deg", "spread of the angle across the sectors"},
          {"angle_pooled_deg", "deg", "angle of the pooled flank fit"},
          {"heap_height", "m", "above the floor spheres' tops"},
          {"base_radius", "m", "radius of the heap's base (pooled fit)"},
          {"sectors_fitted", "", "sectors with an angle"},
          {"flank_points", "", "surface points on the flank"},
          {"clump_count", "", "clumps poured"},
          {"pebbles_per_clump", "", "pebbles of the template"},
          {"heap_clumps", "", "clumps within 1.2 base radii of the axis"},
          {"particle_size", "m", "size the template was scaled to"},
          {"clump_mass", "kg", "mass of one clump"},
          {"settled", "", "1 when the heap came to rest"},
          {"settled_kinetic_energy", "J", "kinetic energy at the end"},
          {"kinetic_energy_ratio", "1", "its ratio to total weight × particle size"},
          {"pour_time", "s", "time of the pour"},
          {"simulated_time", "s", "time simulated"},
          {"steps", "", "steps run"},
          {"time_step", "s", "time step"},
          {"energy_balance_error", "1", "energy balance error over the energy dissipated"}};
}

std::vector<std::string> ReposeTest::Metrics() const {
  std::vector<std::string> names;
  for (const MetricInfo& m : MetricInfos()) names.push_back(m.name);
  return names;
}

namespace {

// The heap's world before the pour: floor, walls and the clumps waiting in the column (stage 1
// of a run).
struct ReposeScene {
  World world;
  ClumpShapeId shape_id = 0;
  std::vector<ClumpId> ids;
  std::vector<double> release_time;  // when its bounding sphere's bottom reaches the outlet
  std::vector<std::size_t> order;    // release order: by release time (ties by placement)
  std::size_t floor_spheres = 0;
  std::size_t per_layer = 0;
  double floor_top = 0.0;
  double column_top = 0.0;
  double margin = 0.0;
  double column_speed = 0.0;  // the column descends at the speed that lets pour_rate through
};

ReposeScene BuildReposeScene(const ReposeOptions& o, const ClumpShapeSpec& shape_spec,
                             double dt, std::uint64_t seed) {
  // Geometry: floor spheres' centres at z = r_f on the plane z = 0, their tops at 2 r_f; the
  // outlet hopper_height above the tops; the column above the outlet.
  const double rf = 0.5 * o.floor_sphere_diameter;
  const double floor_top = 2.0 * rf;
  const double outlet_z = floor_top + o.hopper_height;
  const double a = o.floor_half_width;
  const double outlet_r = 0.5 * o.outlet_diameter;
  const PlacementRegion column{
      {-outlet_r, -outlet_r, outlet_z}, {outlet_r, outlet_r, HUGE_VAL}, outlet_r};
  const std::size_t per_layer = CellsPerLayer(column, o.cell);
  const std::size_t layers = (static_cast<std::size_t>(o.count) + per_layer - 1) / per_layer;
  const double column_top = outlet_z + static_cast<double>(layers) * o.cell;
  const double margin = 2.0 * o.particle_size;
  const double column_speed = o.pour_rate * o.cell / static_cast<double>(per_layer);

  WorldOptions wo;
  wo.gravity = {0.0, 0.0, -kGravity};
  wo.local_damping = 0.0;
  wo.time_step = dt;
  wo.skin = o.skin;
  wo.threads = o.threads;
  wo.track_energy = true;  // for the energy balance (validity); it changes no force
  ReposeScene scene{World(wo, Domain{{-a - margin, -a - margin, -rf - margin},
                                     {a + margin, a + margin, column_top + margin},
                                     {false, false, false}}),
                    0, {}, {}, {}, 0, 0, 0.0, 0.0, 0.0, 0.0};
  scene.per_layer = per_layer;
  scene.floor_top = floor_top;
  scene.column_top = column_top;
  scene.margin = margin;
  scene.column_speed = column_speed;
  World& world = scene.world;
  ContactProperties contact;
  contact.normal_stiffness = o.normal_stiffness;
  contact.shear_stiffness = o.shear_stiffness;
  contact.friction = o.friction;
  contact.damping_input = DampingInput::kCriticalRatio;
  contact.normal_damping = o.normal_damping;
  contact.shear_damping = o.shear_damping;
  contact.dashpot_mode = DashpotMode::kNoTension;
  contact.rolling_friction = o.rolling_friction;
  ContactProperties floor_contact = contact;
  floor_contact.friction = o.floor_friction;
  ContactProperties wall_contact = contact;
  wall_contact.friction = o.wall_friction;
  wall_contact.rolling_friction = 0.0;  // the side walls only catch strays
  const MaterialId grain = world.AddMaterial({"clump", o.density, contact});
  const MaterialId floor = world.AddMaterial({"floor", o.density, floor_contact});
  world.SetPairProperties(grain, floor, floor_contact);

  // Walls: the plane beneath the floor spheres and four side walls.
  {
    WallSpec w;
    w.name = "floor";
    w.point = {0.0, 0.0, 0.0};
    w.normal = {0.0, 0.0, 1.0};
    w.contact = floor_contact;
    world.AddWall(w);
    const Vec3 normals[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    const char* names[4] = {"side -x", "side +x", "side -y", "side +y"};
    for (int k = 0; k < 4; ++k) {
      WallSpec s;
      s.name = names[k];
      s.normal = normals[k];
      s.point = -a * normals[k];
      s.contact = wall_contact;
      world.AddWall(s);
    }
  }
  // The rough floor: a hexagonal layer of fixed spheres, clear of the side walls.
  {
    const double spacing = kFloorGap * o.floor_sphere_diameter;
    const double edge = a - 1.5 * rf;
    const double row = spacing * std::sqrt(3.0) / 2.0;
    int j = 0;
    for (double y = -edge; y <= edge; y += row, ++j) {
      for (double x = -edge + (j % 2 ? 0.5 * spacing : 0.0); x <= edge; x += spacing) {
        SphereSpec s;
        s.position = {x, y, rf};
        s.radius = rf;
        s.material = floor;
        s.kinematic = true;
        world.AddSphere(s);
        ++scene.floor_spheres;
      }
    }
  }

  // The clumps, in the column, weightless until released.
  scene.shape_id = world.AddClumpShape(shape_spec);
  SceneRandom random(seed);
  const std::vector<ClumpPlacement> places =
      PlaceClumps(o.shape, static_cast<std::size_t>(o.count), column, o.cell, random);
  for (const ClumpPlacement& place : places) {
    ClumpSpec spec;
    spec.shape = scene.shape_id;
    spec.position = place.position;
    spec.orientation = place.orientation;
    spec.velocity = {0.0, 0.0, -column_speed};
    spec.material = grain;
    const ClumpId id = world.AddClump(spec);
    world.SetClumpAppliedForce(id, -(world.clumps().mass[id] * wo.gravity));
    scene.ids.push_back(id);
    scene.release_time.push_back((place.centre.z - o.bounding.radius - outlet_z) / column_speed);
  }
  scene.order.resize(scene.ids.size());
  std::iota(scene.order.begin(), scene.order.end(), std::size_t{0});
  std::stable_sort(scene.order.begin(), scene.order.end(), [&](std::size_t x, std::size_t y) {
    return scene.release_time[x] < scene.release_time[y];
  });
  world.Prepare();
  return scene;
}

// What the pour, the fall and the settling left (stage 2 of a run).
struct PourResult {
  bool ok = false;  // false: `out` holds the failure
  bool settled = false;
  double kinetic = 0.0;
  double pour_time = 0.0;
  double energy_error = 0.0;
  double total_mass = 0.0;
  double energy_scale = 0.0;
  TimeSeries energy_series{"kinetic_energy", "time [s]", "kinetic energy [J]", {}, {}};
};

PourResult PourAndSettle(const ReposeOptions& o, double dt, ReposeScene& scene,
                         TestOutcome& out) {
  World& world = scene.world;
  PourResult r;
  std::vector<ClumpId> released;  // in release order
  released.reserve(scene.ids.size());
  const EnergyReport energy_start = world.Energy();
  for (ClumpId id : scene.ids) r.total_mass += world.clumps().mass[id];
  r.energy_scale = r.total_mass * kGravity * o.particle_size;
  double next_sample = 0.0;
  // Validity (repose.h): no clump faster than twice what a fall from the column's top gives it,
  // checked at every sample.
  const double speed_limit =
      2.0 * (scene.column_speed + std::sqrt(2.0 * kGravity * (scene.column_top + scene.margin)));
  double fastest = 0.0;
  auto sample = [&](bool force) {
    if (!force && world.time() + 0.5 * dt < next_sample) return;
    r.energy_series.x.push_back(world.time());
    r.energy_series.y.push_back(KineticEnergy(world.clumps(), released));
    next_sample = world.time() + o.settle_check;
    for (const ClumpId id : released) {
      fastest = std::max(fastest, Norm(world.clumps().velocity[id]));
    }
  };
  auto blown_up = [&] {
    if (fastest <= speed_limit) return false;
    RunValidity validity;
    validity.Require(false, fmt::format("a clump moved at {:.3g} m/s at t = {:.4g} s, more than "
                                        "twice a fall from the column's top ({:.3g} m/s): the "
                                        "pour blew up",
                                        fastest, world.time(), 0.5 * speed_limit));
    validity.ApplyTo(out);
    return true;
  };
  // One stretch of steps, then a sample and the blow-up check; false when the run must stop.
  auto advance = [&](std::int64_t steps) -> bool {
    const RunStatus status = world.Run(steps);
    if (!status.ok()) {
      out.status = EvaluationStatus::kFailed;
      out.message = fmt::format("the pour failed at t = {:.4g} s: {}", world.time(),
                                status.message);
      return false;
    }
    sample(false);
    return !blown_up();
  };

  // Pour: chunks short enough that the column moves under 2% of a cell between releases.
  const auto chunk = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::floor(0.02 * o.cell / (scene.column_speed * dt))));
  std::size_t next = 0;
  while (next < scene.order.size()) {
    while (next < scene.order.size() &&
           scene.release_time[scene.order[next]] <= world.time() + 0.5 * dt) {
      const ClumpId id = scene.ids[scene.order[next]];
      world.SetClumpAppliedForce(id, Vec3{});
      released.push_back(id);
      ++next;
    }
    if (next == scene.order.size()) break;
    if (!advance(chunk)) return r;
  }
  r.pour_time = world.time();
  // Fall: the last clump leaves the outlet at column_speed and falls hopper_height.
  const double v0 = scene.column_speed;
  const double fall =
      (std::sqrt(v0 * v0 + 2.0 * kGravity * (o.hopper_height + o.cell)) - v0) / kGravity;
  const auto check_steps =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(o.settle_check / dt)));
  const double landed = r.pour_time + fall;
  while (world.time() < landed) {
    if (!advance(check_steps)) return r;
  }
  // Settle.
  while (true) {
    r.kinetic = KineticEnergy(world.clumps(), released);
    if (r.kinetic <= o.settle_energy * r.energy_scale) {
      r.settled = true;
      break;
    }
    if (world.time() >= landed + o.max_settle_time) break;
    if (!advance(check_steps)) return r;
  }
  sample(true);
  if (blown_up()) return r;
  // The energy balance over the run, relative to the energy the dashpots and friction took
  // (the clumps' fall, nearly all of it once the heap is at rest).
  const EnergyReport energy_end = world.Energy();
  r.energy_error = (energy_end.Total() - energy_start.Total()) /
                   std::max(energy_end.Dissipated() + energy_end.Kinetic(), 1e-300);
  if (!(std::abs(r.energy_error) <= kMaxEnergyError)) {
    RunValidity validity;
    validity.Require(false, fmt::format("the energy balance error is {:.3g} of the energy "
                                        "dissipated (at most {}): the time step is too large "
                                        "for the contacts (lower time_step_safety)",
                                        r.energy_error, kMaxEnergyError));
    validity.ApplyTo(out);
    return r;
  }
  r.ok = true;
  return r;
}

// The heap's surface fit and the metrics (stage 3 of a run).
void MeasureHeap(const ReposeOptions& o, const ReposeScene& scene, PourResult& pour,
                 TestOutcome& out) {
  const World& world = scene.world;
  const std::vector<ClumpId>& ids = scene.ids;
  // The heap's surface from the pebbles (exact positions from each clump's pose).
  const Clumps& c = world.clumps();
  std::vector<SurfaceSphere> pebbles;
  for (ClumpId id : ids) {
    const ClumpShape& s = world.clump_shape(c.shape[id]);
    for (std::uint32_t p = c.first_pebble[id]; p < c.first_pebble[id + 1]; ++p) {
      const std::size_t k = p - c.first_pebble[id];
      pebbles.push_back({c.position[id] + Rotate(c.orientation[id], c.pebble_offset[p]),
                         s.pebbles[k].radius * c.scale[id]});
    }
  }
  // Validity: every clump above the floor plane (one beneath it fell through the floor).
  double lowest = HUGE_VAL;
  for (ClumpId id : ids) lowest = std::min(lowest, c.position[id].z);
  if (lowest < 0.0) {
    RunValidity validity;
    validity.Require(false, fmt::format("a clump's centre is {:.3g} m below the floor plane: "
                                        "it fell through the floor",
                                        -lowest));
    validity.ApplyTo(out);
    return;
  }
  HeapFitOptions fit_options = o.fit;
  fit_options.floor_height = scene.floor_top;
  const HeapFit fit = FitHeapSurface(pebbles, fit_options);
  if (fit.sectors_fitted == 0) {
    out.status = EvaluationStatus::kFailed;
    out.message = fmt::format(
        "the heap's flank could not be fitted ({} surface points between {} and {} of the "
        "heap height {:.4g} m): pour more clumps or use a smaller bin_width",
        fit.flank_points, o.fit.fit_lower, o.fit.fit_upper, fit.height);
    return;
  }
  std::size_t in_heap = 0;
  for (ClumpId id : ids) {
    const double r = std::hypot(c.position[id].x - fit.centre_x, c.position[id].y - fit.centre_y);
    if (std::isfinite(fit.base_radius) && r <= 1.2 * fit.base_radius) ++in_heap;
  }

  out.metrics["angle_of_repose_deg"] = fit.angle_deg;
  out.metrics["angle_std_deg"] = fit.angle_std_deg;
  // The pooled fit can fail where the sectors' fits did not: its figures are then left out
  // (a metric that is not a number would fail the run, task_runner.cc), with a note.
  std::string fit_note;
  if (std::isfinite(fit.pooled_angle_deg)) {
    out.metrics["angle_pooled_deg"] = fit.pooled_angle_deg;
  } else {
    fit_note = "the pooled flank fit failed: angle_pooled_deg not reported";
  }
  out.metrics["heap_height"] = fit.height;
  if (std::isfinite(fit.base_radius)) {
    out.metrics["base_radius"] = fit.base_radius;
  } else {
    fit_note += std::string(fit_note.empty() ? "" : "; ") +
                "the pooled flank does not fall outwards: base_radius not reported";
  }
  out.metrics["sectors_fitted"] = fit.sectors_fitted;
  out.metrics["flank_points"] = fit.flank_points;
  out.metrics["clump_count"] = static_cast<double>(ids.size());
  out.metrics["pebbles_per_clump"] = static_cast<double>(o.shape.pebbles.size());
  out.metrics["heap_clumps"] = static_cast<double>(in_heap);
  out.metrics["particle_size"] = o.particle_size;
  out.metrics["clump_mass"] = pour.total_mass / static_cast<double>(ids.size());
  out.metrics["settled"] = pour.settled ? 1.0 : 0.0;
  out.metrics["settled_kinetic_energy"] = pour.kinetic;
  out.metrics["kinetic_energy_ratio"] = pour.kinetic / pour.energy_scale;
  out.metrics["pour_time"] = pour.pour_time;
  out.metrics["simulated_time"] = world.time();
  out.metrics["steps"] = static_cast<double>(world.step_count());
  out.metrics["time_step"] = world.time_step();
  out.metrics["energy_balance_error"] = pour.energy_error;
  out.series.push_back(
      {"surface_profile", "radius [m]", "height [m]", fit.profile_radius, fit.profile_height});
  out.series.push_back(std::move(pour.energy_series));
  if (!pour.settled) {
    out.message = fmt::format("not settled after {} s: kinetic energy {:.3g} of weight × size",
                              o.max_settle_time, pour.kinetic / pour.energy_scale);
  }
  if (!fit_note.empty()) out.message += (out.message.empty() ? "" : "; ") + fit_note;
  out.message += (out.message.empty() ? "" : "; ") +
                 fmt::format("{} floor spheres, {} clumps per column layer, column speed "
                             "{:.3g} m/s",
                             scene.floor_spheres, scene.per_layer, scene.column_speed);
}

}  // namespace

TestOutcome ReposeTest::RunWith(const ReposeOptions& o, std::uint64_t seed) const {
  TestOutcome out;
  try {
    const ClumpShapeSpec shape_spec = ToClumpShapeSpec(o.shape, o.mass_rule);
    const ClumpShape shape = ComputeClumpShape(shape_spec);
    const double dt = TimeStep(o, shape);
    ReposeScene scene = BuildReposeScene(o, shape_spec, dt, seed);
    PourResult pour = PourAndSettle(o, dt, scene, out);
    if (pour.ok) MeasureHeap(o, scene, pour, out);
    return out;
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = kBadInputPrefix + std::string(e.what());
    return out;
  } catch (const std::exception& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = e.what();
    return out;
  }
}

}  // namespace interlock
