#include "study/protocols/flexural/flexural.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/world.h"
#include "study/lab/geogrid/tx_patches.h"
#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {

double PeirceBendingLength(double overhang, double tip_angle) {
  // Peirce (1930): c = O·[cos(θ/2) / (8·tan θ)]^(1/3).
  return overhang * std::cbrt(std::cos(0.5 * tip_angle) / (8.0 * std::tan(tip_angle)));
}

double FlexuralRigidity(double mass_per_area, double bending_length, double gravity) {
  return mass_per_area * gravity * bending_length * bending_length * bending_length;
}

double FlexuralRigidityMgCm(double mass_per_area, double bending_length) {
  // 1 kg/m² = 10⁶ mg / 10⁴ cm² = 100 mg/cm²; 1 m = 100 cm (ASTM D1388 / D7748: G = W·c³, mg·cm).
  const double c_cm = 100.0 * bending_length;
  return 100.0 * mass_per_area * c_cm * c_cm * c_cm;
}

double LatticeFlexuralRigidity(double rib_length, double bending_stiffness,
                               double torsional_stiffness) {
  // Rib families at φ = 0, ±60°: Σcos⁴φ = 1 + 2/16 = 9/8, Σsin²φ·cos²φ = 2·3/16 = 3/8.
  return 2.0 / (std::sqrt(3.0) * rib_length) *
         (9.0 / 8.0 * bending_stiffness + 3.0 / 8.0 * torsional_stiffness);
}

double RectangularTorsionConstant(double width, double thickness) {
  const double l = std::max(width, thickness), s = std::min(width, thickness);
  // Roark: K = a·b³·[16/3 − 3.36·(b/a)·(1 − b⁴/(12a⁴))], a = l/2 ≥ b = s/2 (half sides).
  const double q = s / l;
  return l * s * s * s * (1.0 / 3.0 - 0.21 * q * (1.0 - q * q * q * q / 12.0));
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::int64_t kCheckInterval = 20;  // steps between kinetic-energy checks
constexpr double kMinOverhang = 0.1;         // [rib lengths]: shorter stages are skipped

// local_damping's default: none with kinetic damping, PFC's 0.7 with local damping alone.
constexpr double kDefaultKineticDamping = 0.0;
constexpr double kDefaultLocalDamping = 0.7;

// The strip and what every stage measures on it.
struct Strip {
  geogrid::GeogridGeometry geometry;
  std::uint32_t tip = 0;       // the tip junction: the sphere of largest x
  double mass = 0.0;           // [kg]
  double area = 0.0;           // [m²]
  double mass_per_area = 0.0;  // W [kg/m²]
};

Strip MakeStrip(const FlexuralOptions& o) {
  Strip s;
  const geogrid::GeogridProduct& p = o.specimen.product;
  s.geometry = geogrid::GenerateHexagonStrip(p, o.hexagons);
  const geogrid::GeogridGeometry& g = s.geometry;
  for (std::uint32_t i = 0; i < g.size(); ++i) {
    if (g.position[i].x > g.position[s.tip].x) s.tip = i;
    const double r = g.radius[i];
    s.mass += p.density * 4.0 / 3.0 * kPi * r * r * r;  // as World::ResolveMasses
  }
  s.area =
      static_cast<double>(g.aperture_count) * std::sqrt(3.0) / 4.0 * p.rib_length * p.rib_length;
  s.mass_per_area = s.mass / s.area;
  return s;
}

struct EdgeStage {
  double edge_x = 0.0;
  double overhang = 0.0;   // tip junction's initial x − edge_x [m]
  double tip_angle = 0.0;  // [rad], positive below the edge's plane
  std::int64_t steps = 0;
  bool converged = false;
  std::size_t broken_bonds = 0;
  double max_displacement = 0.0;  // largest distance of a sphere from its flat start [m]
  RunStatus status;
};

double KineticEnergy(const Bodies& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] > 0.0) e += 0.5 * SquaredNorm(b.velocity[i]) / b.inv_mass[i];
    if (b.inv_inertia[i] > 0.0) e += 0.5 * SquaredNorm(b.angular_velocity[i]) / b.inv_inertia[i];
  }
  return e;
}

// Work gravity has done on the free bodies since the flat start (every centre began at z = 0).
double GravityWork(const Bodies& b, double gravity) {
  double w = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] > 0.0) w -= b.mass[i] * gravity * b.position[i].z;
  }
  return w;
}

void ZeroVelocities(World& world) {
  const Bodies& b = world.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] == 0.0) continue;
    world.SetBodyVelocity(b.id[i], {});
    world.SetBodyAngularVelocity(b.id[i], {});
  }
}

EdgeStage RunStage(const FlexuralOptions& o, const Strip& strip, double edge_x) {
  const GeogridSpecimen& s = o.specimen;
  const geogrid::GeogridGeometry& g = strip.geometry;
  EdgeStage stage;
  stage.edge_x = edge_x;
  stage.overhang = g.position[strip.tip].x - edge_x;

  WorldOptions wo;
  wo.gravity = {0.0, 0.0, -o.gravity};
  wo.local_damping = *o.local_damping;
  wo.mass_scale = o.mass_scale;
  wo.time_step_safety = o.time_step_safety;
  wo.threads = o.threads;
  // Room for the strip to hang: its overhang below the clamp, plus a margin.
  const double margin = s.product.rib_length;
  const Vec3 lower{g.box_lower.x - margin, g.box_lower.y - margin,
                   -(stage.overhang + 2.0 * margin)};
  const Vec3 upper{g.box_upper.x + margin, g.box_upper.y + margin, g.box_upper.z + margin};
  World world(wo, Domain{lower, upper, {false, false, false}});
  const MaterialId material = world.AddMaterial(s.material);
  const BondTypeId bond_type = world.AddBondType(s.bond);
  std::vector<BodyId> ids;
  ids.reserve(g.size());
  const double clamp_tolerance = 1e-9 * s.product.rib_length;
  for (std::size_t i = 0; i < g.size(); ++i) {
    SphereSpec spec;
    spec.position = g.position[i];
    spec.radius = g.radius[i];
    spec.material = material;
    spec.kinematic = g.position[i].x <= edge_x + clamp_tolerance;  // on the platform
    ids.push_back(world.AddSphere(spec));
  }
  for (const auto& [a, b] : g.bonds) world.AddBond(ids[a], ids[b], bond_type);
  world.Prepare();

  double previous_energy = 0.0;
  int resets = 0;
  while (world.step_count() < o.max_steps_per_stage) {
    stage.status = world.Run(kCheckInterval);
    if (!stage.status.ok()) break;
    const double energy = KineticEnergy(world.bodies());
    const double work = GravityWork(world.bodies(), o.gravity);
    if (o.kinetic) {
      // Kinetic damping: the energy passed a peak in the last interval — stop everything.
      if (energy < previous_energy) {
        const double peak = previous_energy;
        ZeroVelocities(world);
        ++resets;
        previous_energy = 0.0;
        if (resets >= 2 && peak <= o.kinetic_tolerance * work) {
          stage.converged = true;
          break;
        }
      } else {
        previous_energy = energy;
      }
    } else if (work > 0.0 && world.step_count() >= 100 * kCheckInterval &&
               energy <= o.kinetic_tolerance * work) {
      stage.converged = true;
      break;
    }
  }
  stage.steps = world.step_count();
  stage.broken_bonds = world.BrokenBondCount();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec3 x = world.bodies().position[world.IndexOf(ids[i])];
    stage.max_displacement = std::max(stage.max_displacement, Norm(x - g.position[i]));
  }
  const Vec3 tip = world.bodies().position[world.IndexOf(ids[strip.tip])];
  stage.tip_angle = std::atan2(-tip.z, tip.x - edge_x);
  return stage;
}

constexpr double Degrees(double radians) { return radians * 180.0 / kPi; }

// The stages the run takes: one per edge position that leaves the tip overhanging.
int StageCount(const FlexuralOptions& o, const Strip& strip) {
  const double a = o.specimen.product.rib_length;
  int stages = 0;
  for (int i = 0; i <= o.edge_steps; ++i) {
    const double edge_x = a * (1.0 - i * o.edge_step);
    if (strip.geometry.position[strip.tip].x - edge_x >= kMinOverhang * a) ++stages;
  }
  return stages;
}

// Estimated cost. A stage settles in a number of steps set by the strip's modes, not by the
// bond stiffness (flexural.h): measured 8.2e5 steps for the 3 default stages (λ = 1.14)
// and 4.8e5 at λ = 5, so 2.7e5 per stage, capped by max_steps_per_stage. Seconds per
// sphere-step: the λ = 1.14 default run, 8.2e5 steps of 1,537 spheres in 200 s on one shared
// core of the build machine, 1.6e-7 s.
constexpr double kTypicalStepsPerStage = 2.7e5;
constexpr double kSecondsPerSphereStep = 1.6e-7;

// The overhang where the tip angle crosses `line` (ASTM D1388's reading), interpolated between
// the stages around the crossing; the first or last stage's when the line is not crossed.
double OverhangAtLine(const std::vector<EdgeStage>& stages, double line) {
  if (stages.front().tip_angle >= line) return stages.front().overhang;
  if (stages.back().tip_angle < line) return stages.back().overhang;
  for (std::size_t i = 0; i + 1 < stages.size(); ++i) {
    const EdgeStage &u = stages[i], &v = stages[i + 1];
    if (u.tip_angle < line && v.tip_angle >= line) {
      return u.overhang +
             (line - u.tip_angle) / (v.tip_angle - u.tip_angle) * (v.overhang - u.overhang);
    }
  }
  return stages.back().overhang;
}

void AddBeamTheoryReferences(const GeogridSpecimen& s, std::map<std::string, double>& m) {
  const double a = s.product.rib_length;
  // Beam theory for the model: a rib's n + 1 bonds in series over one rib length bend like a
  // beam of EI = k̄n·Ī·a/(n+1) and twist like GJ = k̄s·J̄·a/(n+1) (P&C 2004 eqs. 6-9).
  const BondSection bond =
      BondSection::OfRadius(s.bond.radius_multiplier * s.product.sphere_radius);
  const double per_bond = a / (s.product.spheres_per_rib + 1.0);
  m["model_lattice_flexural_rigidity"] =
      LatticeFlexuralRigidity(a, s.bond.normal_stiffness * bond.inertia * per_bond,
                              s.bond.shear_stiffness * bond.polar * per_bond);
  if (s.product.rib_width > 0.0 && s.product.rib_thickness > 0.0) {
    // The physical rib (thesis Table 4.5, Figure 4.18a): E·I_x out of plane, G·J in torsion.
    const auto moments =
        geogrid::RectangularRibSecondMoments(s.product.rib_width, s.product.rib_thickness);
    const double ei = s.product.youngs_modulus * moments.out_of_plane;
    const double gj = s.micro.shear_modulus *
                      RectangularTorsionConstant(s.product.rib_width, s.product.rib_thickness);
    m["reference_rib_bending_stiffness"] = ei;
    m["reference_flexural_rigidity"] = LatticeFlexuralRigidity(a, ei, gj);
  }
}

// Validity (flexural.h): no bond broke, and no sphere moved more than twice its overhang.
void CheckStripValidity(const std::vector<EdgeStage>& stages, std::size_t broken,
                        TestOutcome& out) {
  RunValidity validity;
  validity.Require(broken == 0, fmt::format("{} bonds broke under the strip's weight: the "
                                            "reading is not a bending one (raise "
                                            "bond_tensile_strength to keep them)",
                                            broken));
  for (const EdgeStage& st : stages) {
    validity.Require(st.max_displacement <= 2.0 * st.overhang,
                     fmt::format("a sphere moved {:.3g} m in the stage with the edge at x = "
                                 "{:.3g} m, more than twice its overhang {:.3g} m: the strip "
                                 "blew up",
                                 st.max_displacement, st.edge_x, st.overhang));
  }
  validity.ApplyTo(out);
}

}  // namespace

const OptionSet<FlexuralOptions>& FlexuralOptionSet() {
  using O = FlexuralOptions;
  static const OptionSet<O> set =
      OptionSet<O>("cantilever flexural rigidity of a geogrid strip (ASTM D1388 / D7748, thesis "
                   "§4.4.4)")
          .Include(&O::geogrid, GeogridOptionSet())
          .Integer("hexagons", &O::hexagons, "", 4, 1, 50,
                   "strip length in hexagons (4, the thesis's)")
          .Integer("edge_steps", &O::edge_steps, "", 2, 0, 100,
                   "further stages after the first, the edge receding each time")
          .Number("edge_step", &O::edge_step, "rib lengths", 0.5, OptionRange::OpenClosed(0, 2),
                  "how far the edge recedes per stage (edge_steps × edge_step < 2)")
          .String("settling", &O::settling, "kinetic", {"kinetic", "local"},
                  "how each stage settles: kinetic damping or local damping alone")
          .OptionalNumber("local_damping", &O::local_damping, "1",
                          FormatNumber(kDefaultKineticDamping) + " with kinetic settling, " +
                              FormatNumber(kDefaultLocalDamping) + " with local",
                          OptionRange::Closed(0, 0.99), "PFC local damping α while settling")
          .Number("kinetic_tolerance", &O::kinetic_tolerance, "1", 1e-5,
                  OptionRange::OpenClosed(0, 1), "settled when KE ≤ this × gravity work")
          .Integer("max_steps_per_stage", &O::max_steps_per_stage, "", 3'000'000, 100,
                   2'000'000'000, "step limit of one stage (then converged = 0)")
          .Number("mass_scale", &O::mass_scale, "1", 1.0, OptionRange::OpenClosed(0, 1e12),
                  "inertia multiplier, weight unchanged")
          .Number("time_step_safety", &O::time_step_safety, "1", 0.8,
                  OptionRange::OpenClosed(0, 1), "fraction of the critical time step")
          .Number("gravity", &O::gravity, "m/s^2", 9.81, OptionRange::OpenClosed(0, 1e6),
                  "magnitude of gravity")
          .Integer("threads", &O::threads, "", 1, 0, 1024,
                   "OpenMP threads of the run (1: ~1,500 spheres)")
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            CheckTimeStepFraction(o.time_step_safety, pointer + "/time_step_safety", issues);
            if (o.edge_steps * o.edge_step >= 2.0) {
              issues->push_back(
                  {pointer + "/edge_steps", std::to_string(o.edge_steps),
                   fmt::format("edge_steps × edge_step = {} must be below 2 rib lengths: the "
                               "edge would leave the first hexagon and free the whole strip",
                               o.edge_steps * o.edge_step)});
            }
            // The tip junction is at x = (2k − 1)·a, the last edge at a·(1 − edge_steps·edge_step).
            if (2.0 * o.hexagons - 2.0 + o.edge_steps * o.edge_step < kMinOverhang) {
              issues->push_back(
                  {pointer + "/edge_steps", std::to_string(o.edge_steps),
                   fmt::format("with hexagons = 1 the first stage has no overhang: edge_steps × "
                               "edge_step must be at least {} so that a stage overhangs",
                               kMinOverhang)});
            }
          });
  return set;
}

void FlexuralTest::Resolve(FlexuralOptions& o) const {
  o.specimen = MakeGeogridSpecimen(o.geogrid);
  ResolveGeogridOptions(o.geogrid);
  o.kinetic = o.settling != "local";
  if (!o.local_damping) o.local_damping = o.kinetic ? kDefaultKineticDamping : kDefaultLocalDamping;
}

std::vector<std::string> FlexuralTest::Estimates() const {
  return {"estimated_steps", "estimated_cost"};
}

std::map<std::string, double> FlexuralTest::EstimateWith(const FlexuralOptions& o) const {
  try {
    const Strip strip = MakeStrip(o);
    const double steps =
        StageCount(o, strip) *
        std::min(kTypicalStepsPerStage, static_cast<double>(o.max_steps_per_stage));
    return {{"estimated_steps", steps},
            {"estimated_cost",
             steps * static_cast<double>(strip.geometry.size()) * kSecondsPerSphereStep}};
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<MetricInfo> FlexuralTest::MetricInfos() const {
  return {{"overhang_length", "m", "overhang of the reading (41.5° line or the last stage)"},
          {"bending_length", "m", "c = overhang / 2 at the line (ASTM D1388)"},
          {"flexural_rigidity", "N·m", "G = W·g·c³"},
          {"flexural_rigidity_mgcm", "mg·cm", "G in the standards' unit"},
          {"bending_length_peirce", "m", "Peirce's c from the tip angle"},
          {"flexural_rigidity_peirce", "N·m", "G from Peirce's c"},
          {"flexural_rigidity_peirce_mgcm", "mg·cm", "G from Peirce's c, standards' unit"},
          {"bending_length_spread", "1", "spread of Peirce's c over the stages"},
          {"mass_per_area", "kg/m^2", "W of the strip"},
          {"tip_angle_deg", "deg", "tip angle of the last stage"},
          {"exceeds_at_min_overhang", "", "1 when the shortest overhang is beyond the line"},
          {"short_at_max_overhang", "", "1 when the longest overhang is short of the line"},
          {"converged", "", "1 when every stage settled"},
          {"min_overhang", "m", "shortest stage overhang"},
          {"max_overhang", "m", "longest stage overhang"},
          {"model_lattice_flexural_rigidity", "N·m", "beam-theory prediction for the bonds"},
          {"reference_rib_bending_stiffness", "N·m^2", "E·I_x of the physical rib"},
          {"reference_flexural_rigidity", "N·m", "lattice rigidity of the physical rib"},
          {"radius_multiplier", "1", "λ used"},
          {"bond_normal_stiffness", "Pa/m", "k̄n used"},
          {"broken_bonds", "", "most bonds broken in any stage"},
          {"sphere_count", "", "spheres of the strip"},
          {"steps", "", "steps of all stages"}};
}

std::vector<std::string> FlexuralTest::Metrics() const {
  std::vector<std::string> names;
  for (const MetricInfo& m : MetricInfos()) names.push_back(m.name);
  return names;
}

TestOutcome FlexuralTest::RunWith(const FlexuralOptions& o, std::uint64_t) const {
  TestOutcome out;
  const GeogridSpecimen& s = o.specimen;
  const double a = s.product.rib_length;
  Strip strip;
  std::vector<EdgeStage> stages;
  try {
    strip = MakeStrip(o);
    for (int i = 0; i <= o.edge_steps; ++i) {
      const double edge_x = a * (1.0 - i * o.edge_step);
      if (strip.geometry.position[strip.tip].x - edge_x < kMinOverhang * a) continue;
      stages.push_back(RunStage(o, strip, edge_x));
      if (!stages.back().status.ok()) {
        out.status = EvaluationStatus::kFailed;
        out.message = fmt::format("stage {} (edge at x = {} m) failed: {}", i, edge_x,
                                  stages.back().status.message);
        return out;
      }
    }
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = kBadInputPrefix + std::string(e.what());
    return out;
  }
  if (stages.empty()) {  // Check() rules this out
    out.status = EvaluationStatus::kFailed;
    out.message = "no stage overhangs the edge";
    return out;
  }
  const double line = kCantileverLineAngleDeg * kPi / 180.0;
  const double w = strip.mass_per_area;

  // The standard's reading: the overhang where the tip angle crosses 41.5°.
  const bool exceeds = stages.front().tip_angle >= line;
  const bool short_of_line = stages.back().tip_angle < line;
  const double overhang = OverhangAtLine(stages, line);
  const double c = 0.5 * overhang;

  // Peirce's formula at the stage nearest the line (among those where it applies, 0 < θ < 80°).
  const EdgeStage* nearest = nullptr;
  double c_min = HUGE_VAL, c_max = 0.0, c_sum = 0.0;
  int c_count = 0;
  TimeSeries angles{"tip_angle_vs_overhang", "overhang [m]", "tip angle [deg]", {}, {}};
  TimeSeries lengths{
      "peirce_bending_length_vs_overhang", "overhang [m]", "Peirce bending length [m]", {}, {}};
  bool converged = true;
  std::int64_t steps = 0;
  std::size_t broken = 0;
  for (const EdgeStage& st : stages) {
    broken = std::max(broken, st.broken_bonds);
    angles.x.push_back(st.overhang);
    angles.y.push_back(Degrees(st.tip_angle));
    converged = converged && st.converged;
    steps += st.steps;
    if (!(st.tip_angle > 0.0 && st.tip_angle < 80.0 * kPi / 180.0)) continue;
    const double cp = PeirceBendingLength(st.overhang, st.tip_angle);
    lengths.x.push_back(st.overhang);
    lengths.y.push_back(cp);
    c_min = std::min(c_min, cp);
    c_max = std::max(c_max, cp);
    c_sum += cp;
    ++c_count;
    if (!nearest || std::abs(st.tip_angle - line) < std::abs(nearest->tip_angle - line)) {
      nearest = &st;
    }
  }

  auto& m = out.metrics;
  m["overhang_length"] = overhang;
  m["bending_length"] = c;
  m["flexural_rigidity"] = FlexuralRigidity(w, c, o.gravity);
  m["flexural_rigidity_mgcm"] = FlexuralRigidityMgCm(w, c);
  if (nearest) {
    const double cp = PeirceBendingLength(nearest->overhang, nearest->tip_angle);
    m["bending_length_peirce"] = cp;
    m["flexural_rigidity_peirce"] = FlexuralRigidity(w, cp, o.gravity);
    m["flexural_rigidity_peirce_mgcm"] = FlexuralRigidityMgCm(w, cp);
    m["bending_length_spread"] = (c_max - c_min) / (c_sum / c_count);
  } else {
    out.message = "no stage had a tip angle in (0°, 80°): Peirce's estimate is not reported";
  }
  m["mass_per_area"] = w;
  m["tip_angle_deg"] = Degrees(stages.back().tip_angle);
  m["exceeds_at_min_overhang"] = exceeds ? 1.0 : 0.0;
  m["short_at_max_overhang"] = short_of_line ? 1.0 : 0.0;
  m["converged"] = converged ? 1.0 : 0.0;
  m["min_overhang"] = stages.front().overhang;
  m["max_overhang"] = stages.back().overhang;

  AddBeamTheoryReferences(s, m);
  m["radius_multiplier"] = s.bond.radius_multiplier;
  m["bond_normal_stiffness"] = s.bond.normal_stiffness;
  m["broken_bonds"] = static_cast<double>(broken);
  m["sphere_count"] = static_cast<double>(strip.geometry.size());
  m["steps"] = static_cast<double>(steps);
  if (!converged) {
    out.message += (out.message.empty() ? "" : "; ") +
                   fmt::format("a stage reached max_steps_per_stage ({}) before settling",
                               o.max_steps_per_stage);
  }
  CheckStripValidity(stages, broken, out);
  out.series.push_back(std::move(angles));
  out.series.push_back(std::move(lengths));
  return out;
}

}  // namespace interlock
