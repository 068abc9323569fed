#include "study/protocols/repose/repose.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "engine/error.h"
#include "engine/world.h"
#include "study/lab/clumps/builtin_templates.h"
#include "study/lab/clumps/template_json.h"
#include "study/text/closest_name.h"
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

struct ReposeOptions {
  clumps::ClumpTemplate shape;  // scaled to particle_size
  double particle_size = 0.04;
  clumps::SizeMeasure size_measure = clumps::SizeMeasure::kLargestDimension;
  ClumpMassRule mass_rule = ClumpMassRule::kUnion;
  int count = 800;
  double density = 2650.0;
  double friction = 0.7;
  double floor_friction = 0.7;
  double wall_friction = 0.3;
  double normal_stiffness = 2.0e5;
  double shear_stiffness = 1.0e5;
  double normal_damping = 0.3;
  double shear_damping = 0.0;
  double rolling_friction = 0.0;  // μr of grain–grain and grain–floor contacts
  double hopper_height = 0.6;
  double outlet_diameter = 0.0;
  double pour_rate = 200.0;
  double floor_sphere_diameter = 0.0;
  double floor_half_width = 0.0;
  double settle_energy = 1e-4;
  double settle_check = 0.02;
  double max_settle_time = 2.0;
  double time_step_safety = 0.3;
  double skin = 0.0;
  HeapFitOptions fit;
  int threads = 1;
  // Derived.
  BoundingSphere bounding;
  double cell = 0.0;  // column lattice cell [m]
};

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

std::string Choices(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

// A string that must be one of `names`; the issue has a did-you-mean hint.
std::string Choice(ParameterReader& r, const std::string& key, const std::string& fallback,
                   const std::vector<std::string>& names) {
  const std::string value = r.String(key, fallback);
  if (std::find(names.begin(), names.end(), value) != names.end()) return value;
  const std::string closest = ClosestName(value, names);
  r.Issue(key, nlohmann::json(value).dump(),
          "must be one of " + Choices(names) +
              (closest.empty() ? "" : " (did you mean '" + closest + "'?)"));
  return fallback;
}

ReposeOptions Read(const nlohmann::json& p, const std::string& pointer,
                   std::vector<ConfigIssue>* issues) {
  ReposeOptions o;
  auto issue = [&](const std::string& where, const std::string& value, const std::string& rule) {
    if (issues) issues->push_back({where, value, rule});
  };
  // The template: a built-in name or an inline object, checked here; the reader below sees a
  // placeholder so that it knows the key.
  clumps::ClumpTemplate base;
  bool have_template = false;
  nlohmann::json rest = p;
  if (p.is_object() && p.contains("template")) {
    const nlohmann::json& t = p.at("template");
    const std::string where = pointer + "/template";
    try {
      if (t.is_string()) {
        base = clumps::BuiltinTemplate(t.get<std::string>());
        have_template = true;
      } else if (t.is_object()) {
        base = clumps::ParseClumpTemplate(t, "");
        have_template = true;
      } else {
        issue(where, t.dump(), "must be a built-in template name or a template object");
      }
    } catch (const InputError& e) {
      if (t.is_string()) {
        issue(where, e.value(), e.rule());
      } else {
        issue(where + DottedToPointer(e.where()), e.value(), e.rule());
      }
    }
    rest["template"] = "";
  }
  if (!have_template) base = clumps::BuiltinTemplate("peralta-5");

  ParameterReader r(rest, pointer, issues);
  r.String("template", "");
  o.particle_size = r.Positive("particle_size", o.particle_size, 10.0);
  o.size_measure = Choice(r, "size_measure", "largest_dimension",
                          {"largest_dimension", "volume_equivalent"}) == "volume_equivalent"
                       ? clumps::SizeMeasure::kVolumeEquivalentDiameter
                       : clumps::SizeMeasure::kLargestDimension;
  o.mass_rule = Choice(r, "mass_rule", "union", {"union", "sum_of_pebbles"}) == "sum_of_pebbles"
                    ? ClumpMassRule::kSumOfPebbles
                    : ClumpMassRule::kUnion;
  o.count = r.Integer("count", o.count, 1, 1'000'000);
  o.density = r.Positive("density", o.density, 1e6);
  o.friction = r.Number("friction", o.friction, 0.0, 100.0);
  o.floor_friction = r.Number("floor_friction", o.friction, 0.0, 100.0);
  o.wall_friction = r.Number("wall_friction", o.wall_friction, 0.0, 100.0);
  o.normal_stiffness = r.Positive("normal_stiffness", o.normal_stiffness, 1e15);
  o.shear_stiffness = r.Positive("shear_stiffness", 0.5 * o.normal_stiffness, 1e15);
  o.normal_damping = r.DampingRatio("normal_damping", o.normal_damping);
  o.shear_damping = r.DampingRatio("shear_damping", o.shear_damping);
  o.rolling_friction = r.Number("rolling_friction", o.rolling_friction, 0.0, 10.0);
  o.hopper_height = r.Positive("hopper_height", o.hopper_height, 100.0);
  const double outlet = r.Positive("outlet_diameter", HUGE_VAL, 100.0);
  o.pour_rate = r.Positive("pour_rate", o.pour_rate, 1e7);
  o.floor_sphere_diameter = r.Positive("floor_sphere_diameter", o.particle_size, 10.0);
  const double half_width = r.Positive("floor_half_width", HUGE_VAL, 1000.0);
  o.settle_energy = r.Positive("settle_energy", o.settle_energy, 1.0);
  o.settle_check = r.Positive("settle_check", o.settle_check, 100.0);
  o.max_settle_time = r.Positive("max_settle_time", o.max_settle_time, 1000.0);
  o.time_step_safety = ReadTimeStepFraction(r, "time_step_safety", o.time_step_safety);
  o.skin = r.Number("skin", o.skin, 0.0, 10.0);
  o.fit.sectors = r.Integer("sectors", o.fit.sectors, 1, 360);
  o.fit.bin_width = r.Positive("bin_width", 0.25 * o.particle_size, 10.0);
  o.fit.fit_lower = r.Number("fit_lower", o.fit.fit_lower, 0.0, 1.0);
  o.fit.fit_upper = r.Number("fit_upper", o.fit.fit_upper, 0.0, 1.0);
  o.fit.min_height = r.Number("min_height", o.particle_size, 0.0, 100.0);
  o.threads = r.Integer("threads", o.threads, 0, 1024);
  if (o.fit.fit_lower >= o.fit.fit_upper) {
    r.Issue("fit_upper", nlohmann::json(o.fit.fit_upper).dump(),
            "must exceed fit_lower (" + nlohmann::json(o.fit.fit_lower).dump() + ")");
  }
  r.RejectUnknownKeys();

  // The scaled template and what follows from it.
  try {
    o.shape = base.Scaled(o.particle_size, o.size_measure);
  } catch (const InputError& e) {
    issue(pointer + "/template", e.value(), e.rule());
    o.shape = clumps::BuiltinTemplate("sphere").Scaled(o.particle_size);
  }
  o.bounding = TemplateBoundingSphere(o.shape);
  o.cell = kCellGap * 2.0 * o.bounding.radius;
  // Default outlet: 3 cells across, i.e. 5 clumps per column layer.
  o.outlet_diameter = std::isinf(outlet) ? 3.0 * o.cell : outlet;
  if (o.outlet_diameter < o.cell) {
    r.Issue("outlet_diameter", nlohmann::json(o.outlet_diameter).dump(),
            fmt::format("must be at least one column cell ({:.4g} m: 1.05 × the bounding "
                        "diameter of the scaled clump) for a clump to pass",
                        o.cell));
  }
  if (std::isinf(half_width)) {
    const double volume = static_cast<double>(o.count) * o.shape.Volume() / kEstimateSolidFraction;
    const double slope = std::tan(kEstimateAngleDeg * std::numbers::pi / 180.0);
    const double base_radius = std::cbrt(3.0 * volume / (std::numbers::pi * slope));
    o.floor_half_width = 1.5 * base_radius + 2.0 * o.particle_size;
  } else {
    o.floor_half_width = half_width;
  }
  if (o.floor_half_width < 0.5 * o.outlet_diameter + 2.0 * o.floor_sphere_diameter) {
    r.Issue("floor_half_width", nlohmann::json(o.floor_half_width).dump(),
            fmt::format("must exceed the outlet radius plus two floor spheres ({:.4g} m)",
                        0.5 * o.outlet_diameter + 2.0 * o.floor_sphere_diameter));
  }
  return o;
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

std::vector<ConfigIssue> ReposeTest::Check(const nlohmann::json& parameters,
                                           const std::string& pointer) const {
  std::vector<ConfigIssue> issues;
  Read(parameters, pointer, &issues);
  if (!issues.empty()) return issues;
  // A pour of more steps than kMaxPourSteps is refused: the step is set by the contact
  // stiffness (time_step_safety × sqrt(m/k) of the clump), the pour's length by count and
  // pour_rate.
  const std::map<std::string, double> estimate = Estimate(parameters);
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

std::map<std::string, double> ReposeTest::Estimate(const nlohmann::json& parameters) const {
  std::vector<ConfigIssue> issues;
  const ReposeOptions o = Read(parameters, "", &issues);
  if (!issues.empty()) return {};  // an invalid point has no estimate (Check() says why)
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

std::vector<std::string> ReposeTest::Metrics() const {
  return {"angle_of_repose_deg",
          "angle_std_deg",
          "angle_pooled_deg",
          "heap_height",
          "base_radius",
          "sectors_fitted",
          "flank_points",
          "clump_count",
          "pebbles_per_clump",
          "heap_clumps",
          "particle_size",
          "clump_mass",
          "settled",
          "settled_kinetic_energy",
          "kinetic_energy_ratio",
          "pour_time",
          "simulated_time",
          "steps",
          "time_step",
          "energy_balance_error"};
}

TestOutcome ReposeTest::Run(const nlohmann::json& parameters, std::uint64_t seed) const {
  TestOutcome out;
  auto fail = [&](const std::string& message) {
    out.status = EvaluationStatus::kFailed;
    out.message = message;
    return out;
  };
  try {
    const ReposeOptions o = Read(parameters, "", nullptr);
    const ClumpShapeSpec shape_spec = ToClumpShapeSpec(o.shape, o.mass_rule);
    const ClumpShape shape = ComputeClumpShape(shape_spec);
    const double dt = TimeStep(o, shape);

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
    // The column descends at the speed that lets pour_rate clumps through the outlet.
    const double column_speed = o.pour_rate * o.cell / static_cast<double>(per_layer);

    WorldOptions wo;
    wo.gravity = {0.0, 0.0, -kGravity};
    wo.local_damping = 0.0;
    wo.time_step = dt;
    wo.skin = o.skin;
    wo.threads = o.threads;
    wo.track_energy = true;  // for the energy balance (validity); it changes no force
    World world(wo, Domain{{-a - margin, -a - margin, -rf - margin},
                           {a + margin, a + margin, column_top + margin},
                           {false, false, false}});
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
    std::size_t floor_spheres = 0;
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
          ++floor_spheres;
        }
      }
    }

    // The clumps, in the column, weightless until released.
    const ClumpShapeId shape_id = world.AddClumpShape(shape_spec);
    SceneRandom random(seed);
    const std::vector<ClumpPlacement> places =
        PlaceClumps(o.shape, static_cast<std::size_t>(o.count), column, o.cell, random);
    std::vector<ClumpId> ids;
    std::vector<double> release_time;  // when its bounding sphere's bottom reaches the outlet
    for (const ClumpPlacement& place : places) {
      ClumpSpec spec;
      spec.shape = shape_id;
      spec.position = place.position;
      spec.orientation = place.orientation;
      spec.velocity = {0.0, 0.0, -column_speed};
      spec.material = grain;
      const ClumpId id = world.AddClump(spec);
      world.SetClumpAppliedForce(id, -(world.clumps().mass[id] * wo.gravity));
      ids.push_back(id);
      release_time.push_back((place.centre.z - o.bounding.radius - outlet_z) / column_speed);
    }
    // Release order: by release time (ties by placement order).
    std::vector<std::size_t> order(ids.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return release_time[x] < release_time[y];
    });
    std::vector<ClumpId> released;  // in release order
    released.reserve(ids.size());
    world.Prepare();
    const EnergyReport energy_start = world.Energy();

    double total_mass = 0.0;
    for (ClumpId id : ids) total_mass += world.clumps().mass[id];
    const double energy_scale = total_mass * kGravity * o.particle_size;
    TimeSeries energy_series{"kinetic_energy", "time [s]", "kinetic energy [J]", {}, {}};
    double next_sample = 0.0;
    // Validity (repose_test.h): no clump faster than twice what a fall from the column's top
    // gives it, checked at every sample.
    const double speed_limit =
        2.0 * (column_speed + std::sqrt(2.0 * kGravity * (column_top + margin)));
    double fastest = 0.0;
    auto sample = [&](bool force) {
      if (!force && world.time() + 0.5 * dt < next_sample) return;
      energy_series.x.push_back(world.time());
      energy_series.y.push_back(KineticEnergy(world.clumps(), released));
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
    auto run = [&](std::int64_t steps) -> bool {
      const RunStatus status = world.Run(steps);
      if (!status.ok()) {
        fail(fmt::format("the pour failed at t = {:.4g} s: {}", world.time(), status.message));
        return false;
      }
      return true;
    };

    // Pour: chunks short enough that the column moves under 2% of a cell between releases.
    const auto chunk = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::floor(0.02 * o.cell / (column_speed * dt))));
    std::size_t next = 0;
    while (next < order.size()) {
      while (next < order.size() && release_time[order[next]] <= world.time() + 0.5 * dt) {
        const ClumpId id = ids[order[next]];
        world.SetClumpAppliedForce(id, Vec3{});
        released.push_back(id);
        ++next;
      }
      if (next == order.size()) break;
      if (!run(chunk)) return out;
      sample(false);
      if (blown_up()) return out;
    }
    const double pour_time = world.time();
    // Fall: the last clump leaves the outlet at column_speed and falls hopper_height.
    const double v0 = column_speed;
    const double fall =
        (std::sqrt(v0 * v0 + 2.0 * kGravity * (o.hopper_height + o.cell)) - v0) / kGravity;
    const auto check_steps =
        std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(o.settle_check / dt)));
    const double landed = pour_time + fall;
    while (world.time() < landed) {
      if (!run(check_steps)) return out;
      sample(false);
      if (blown_up()) return out;
    }
    // Settle.
    bool settled = false;
    double kinetic = 0.0;
    while (true) {
      kinetic = KineticEnergy(world.clumps(), released);
      if (kinetic <= o.settle_energy * energy_scale) {
        settled = true;
        break;
      }
      if (world.time() >= landed + o.max_settle_time) break;
      if (!run(check_steps)) return out;
      sample(false);
      if (blown_up()) return out;
    }
    sample(true);
    if (blown_up()) return out;
    // The energy balance over the run, relative to the energy the dashpots and friction took
    // (the clumps' fall, nearly all of it once the heap is at rest).
    const EnergyReport energy_end = world.Energy();
    const double energy_error = (energy_end.Total() - energy_start.Total()) /
                                std::max(energy_end.Dissipated() + energy_end.Kinetic(), 1e-300);
    if (!(std::abs(energy_error) <= kMaxEnergyError)) {
      RunValidity validity;
      validity.Require(false, fmt::format("the energy balance error is {:.3g} of the energy "
                                          "dissipated (at most {}): the time step is too large "
                                          "for the contacts (lower time_step_safety)",
                                          energy_error, kMaxEnergyError));
      validity.ApplyTo(out);
      return out;
    }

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
    {
      double lowest = HUGE_VAL;
      for (ClumpId id : ids) lowest = std::min(lowest, c.position[id].z);
      if (lowest < 0.0) {
        RunValidity validity;
        validity.Require(false, fmt::format("a clump's centre is {:.3g} m below the floor plane: "
                                            "it fell through the floor",
                                            -lowest));
        validity.ApplyTo(out);
        return out;
      }
    }
    HeapFitOptions fit_options = o.fit;
    fit_options.floor_height = floor_top;
    const HeapFit fit = FitHeapSurface(pebbles, fit_options);
    if (fit.sectors_fitted == 0) {
      return fail(fmt::format(
          "the heap's flank could not be fitted ({} surface points between {} and {} of the "
          "heap height {:.4g} m): pour more clumps or use a smaller bin_width",
          fit.flank_points, o.fit.fit_lower, o.fit.fit_upper, fit.height));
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
    out.metrics["clump_mass"] = total_mass / static_cast<double>(ids.size());
    out.metrics["settled"] = settled ? 1.0 : 0.0;
    out.metrics["settled_kinetic_energy"] = kinetic;
    out.metrics["kinetic_energy_ratio"] = kinetic / energy_scale;
    out.metrics["pour_time"] = pour_time;
    out.metrics["simulated_time"] = world.time();
    out.metrics["steps"] = static_cast<double>(world.step_count());
    out.metrics["time_step"] = world.time_step();
    out.metrics["energy_balance_error"] = energy_error;
    out.series.push_back(
        {"surface_profile", "radius [m]", "height [m]", fit.profile_radius, fit.profile_height});
    out.series.push_back(std::move(energy_series));
    if (!settled) {
      out.message = fmt::format("not settled after {} s: kinetic energy {:.3g} of weight × size",
                                o.max_settle_time, kinetic / energy_scale);
    }
    if (!fit_note.empty()) out.message += (out.message.empty() ? "" : "; ") + fit_note;
    out.message += (out.message.empty() ? "" : "; ") +
                   fmt::format(
                       "{} floor spheres, {} clumps per column layer, column speed "
                       "{:.3g} m/s",
                       floor_spheres, per_layer, column_speed);
    return out;
  } catch (const InputError& e) {
    return fail(kBadInputPrefix + std::string(e.what()));
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

}  // namespace interlock
