#include "study/protocols/compression/compression.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/error.h"
#include "engine/format.h"
#include "engine/world.h"
#include "study/lab/geogrid/tx_patches.h"
#include "study/protocols/shared/geogrid_specimen.h"
#include "study/virtual_test/run_validity.h"

namespace interlock {
namespace {

// `arched` needs the junctions' deflection this close to the arch mode (cosine similarity).
constexpr double kArchedCoherence = 0.8;

// The imperfection's and the buckling threshold's defaults, in rib-sphere radii.
constexpr double kDefaultPerturbationRadii = 0.01;
constexpr double kDefaultBuckleThresholdRadii = 5.0;

// Uniform in [−1, 1) from the generator's bits alone, the same on every platform (as the
// analytic test draws its noise).
double Symmetric(std::mt19937_64& rng) {
  return 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0;
}

struct OutOfPlane {
  double all = 0.0;        // max |z − z0| over every sphere [m]
  double junction = 0.0;   // over the free junctions [m]
  double coherence = 0.0;  // |cosine| between the free junctions' z − z0 and the arch mode
};

// The first buckling mode of a strip clamped at x = 0 and x = L: (1 − cos(2πx/L))/2 (Timoshenko
// & Gere, Theory of Elastic Stability: the column with both ends built in).
double ArchMode(double x, double length) {
  return 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * x / length));
}

OutOfPlane MeasureOutOfPlane(const Bodies& b, const std::vector<double>& z0_by_id,
                             const std::vector<double>& x0_by_id,
                             const std::vector<bool>& free_junction, double length) {
  OutOfPlane m;
  double dot = 0.0, dz_sq = 0.0, mode_sq = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const BodyId id = b.id[i];
    const double dz = b.position[i].z - z0_by_id[id];
    m.all = std::max(m.all, std::abs(dz));
    if (!free_junction[id]) continue;
    const double mode = ArchMode(x0_by_id[id], length);
    m.junction = std::max(m.junction, std::abs(dz));
    dot += dz * mode;
    dz_sq += dz * dz;
    mode_sq += mode * mode;
  }
  m.coherence = dz_sq > 0.0 && mode_sq > 0.0 ? std::abs(dot) / std::sqrt(dz_sq * mode_sq) : 0.0;
  return m;
}

// Seconds per sphere-step, measured: the default push (50,000 steps of the 1,792-sphere 5 × 4
// TX190L patch) took 15-25 s on one core of the build machine shared with other work.
constexpr double kSecondsPerSphereStep = 2.2e-7;

}  // namespace

const OptionSet<CompressionOptions>& CompressionOptionSet() {
  using O = CompressionOptions;
  static const OptionSet<O> set =
      OptionSet<O>("in-plane compression of a finite geogrid patch (thesis §4.4.4)")
          .Include(&O::geogrid, GeogridOptionSet())
          .Integer("nx", &O::nx, "", 5, 1, 200, "patch size along the push, in junctions")
          .Integer("ny", &O::ny, "", 4, 1, 200, "patch size across the push")
          .Number("strain", &O::strain, "1", 0.05, OptionRange::OpenClosed(0, 0.5),
                  "compressive strain of the push")
          .Integer("push_steps", &O::push_steps, "", 50'000, 1, 2'000'000'000,
                   "steps of the push (50,000, the thesis's)")
          .Integer("hold_steps", &O::hold_steps, "", 0, 0, 2'000'000'000,
                   "steps held at the final shortening")
          .OptionalNumber("perturbation", &O::perturbation, "m",
                          FormatNumber(kDefaultPerturbationRadii) + " × sphere radius",
                          OptionRange::Closed(0, 1), "out-of-plane imperfection amplitude")
          .OptionalNumber("buckle_threshold", &O::buckle_threshold, "m",
                          FormatNumber(kDefaultBuckleThresholdRadii) + " × sphere radius",
                          OptionRange::OpenClosed(0, 10), "out-of-plane deflection that counts "
                                                          "as buckled")
          .Boolean("gravity", &O::gravity, false, "g = 9.81 m/s² along −z")
          .Number("local_damping", &O::local_damping, "1", 0.7, OptionRange::Closed(0, 0.99),
                  "PFC local damping")
          .Number("mass_scale", &O::mass_scale, "1", 1.0, OptionRange::OpenClosed(0, 1e12),
                  "inertia multiplier, weight unchanged")
          .Number("time_step_safety", &O::time_step_safety, "1", 0.8,
                  OptionRange::OpenClosed(0, 1), "fraction of the critical time step")
          .Integer("samples", &O::samples, "", 50, 1, 100'000, "points of the series")
          .Integer("threads", &O::threads, "", 1, 0, 1024, "OpenMP threads")
          .Rule([](const O& o, const std::string& pointer, std::vector<ConfigIssue>* issues) {
            CheckTimeStepFraction(o.time_step_safety, pointer + "/time_step_safety", issues);
          });
  return set;
}

void CompressionTest::Resolve(CompressionOptions& o) const {
  o.specimen = MakeGeogridSpecimen(o.geogrid);
  ResolveGeogridOptions(o.geogrid);
  const double radius = o.specimen.product.sphere_radius;
  if (!o.perturbation) o.perturbation = kDefaultPerturbationRadii * radius;
  if (!o.buckle_threshold) o.buckle_threshold = kDefaultBuckleThresholdRadii * radius;
}

std::vector<MetricInfo> CompressionTest::MetricInfos() const {
  return {{"max_out_of_plane", "m", "max |z − z0| over all spheres"},
          {"junction_out_of_plane", "m", "max |z − z0| over the free junctions"},
          {"arch_coherence", "1", "|cosine| of the junctions' deflection with the arch mode"},
          {"arch_ratio", "1", "max_out_of_plane / L"},
          {"buckled", "", "1 when max_out_of_plane > buckle_threshold"},
          {"arched", "", "1 when the junctions arched beyond buckle_threshold"},
          {"in_plane_shortening", "m", "imposed displacement of the +x edge"},
          {"strain", "1", "in_plane_shortening / L"},
          {"peak_force", "N", "largest compressive reaction on the clamped edge"},
          {"final_force", "N", "compressive reaction at the end"},
          {"broken_bonds", "", "bonds broken at the end"},
          {"sphere_count", "", "spheres of the patch"},
          {"steps", "", "steps run"},
          {"radius_multiplier", "1", "λ used"},
          {"time_step", "s", "time step"}};
}

std::vector<std::string> CompressionTest::Estimates() const {
  return {"estimated_steps", "estimated_cost"};
}

std::map<std::string, double> CompressionTest::EstimateWith(const CompressionOptions& o) const {
  try {
    const geogrid::GeogridGeometry g = geogrid::GenerateFinitePatch(o.specimen.product, o.nx, o.ny);
    // The push and the hold are counted in steps, whatever the time step.
    const double steps = static_cast<double>(o.push_steps) + o.hold_steps;
    return {{"estimated_steps", steps},
            {"estimated_cost", steps * static_cast<double>(g.size()) * kSecondsPerSphereStep}};
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<std::string> CompressionTest::Metrics() const {
  std::vector<std::string> names;
  for (const MetricInfo& m : MetricInfos()) names.push_back(m.name);
  return names;
}

namespace {

WorldOptions PatchWorldOptions(const CompressionOptions& o) {
  WorldOptions wo;
  wo.gravity = o.gravity ? Vec3{0.0, 0.0, -9.81} : Vec3{0.0, 0.0, 0.0};
  wo.local_damping = o.local_damping;
  wo.mass_scale = o.mass_scale;
  wo.time_step_safety = o.time_step_safety;
  wo.threads = o.threads;
  return wo;
}

// The patch's spheres and bonds in a fresh world, both x edges clamped (kinematic), and each
// body's start position and whether it is a free junction, indexed by body id.
struct PatchBodies {
  std::vector<BodyId> ids;
  std::vector<double> z0_by_id, x0_by_id;
  std::vector<bool> free_junction;
};

PatchBodies AddPatch(World& world, const geogrid::GeogridGeometry& g, const GeogridSpecimen& s) {
  const MaterialId material = world.AddMaterial(s.material);
  const BondTypeId bond_type = world.AddBondType(s.bond);
  std::vector<bool> clamped(g.size(), false);
  for (std::uint32_t j : g.minus_x_edge) clamped[j] = true;
  for (std::uint32_t j : g.plus_x_edge) clamped[j] = true;
  PatchBodies p;
  p.z0_by_id.resize(g.size());
  p.x0_by_id.resize(g.size());
  p.free_junction.assign(g.size(), false);
  for (std::size_t i = 0; i < g.size(); ++i) {
    SphereSpec spec;
    spec.position = g.position[i];
    spec.radius = g.radius[i];
    spec.material = material;
    spec.kinematic = clamped[i];
    p.ids.push_back(world.AddSphere(spec));
    // A fresh world numbers its bodies 0, 1, ...; junctions come first (geogrid_geometry.h).
    p.z0_by_id.at(p.ids.back()) = g.position[i].z;
    p.x0_by_id.at(p.ids.back()) = g.position[i].x;
    p.free_junction.at(p.ids.back()) = i < g.junction_count && !clamped[i];
  }
  for (const auto& [a, b] : g.bonds) world.AddBond(p.ids[a], p.ids[b], bond_type);
  return p;
}

void ReportPatch(const CompressionOptions& o, const OutOfPlane& m, double length,
                 double shortening, double peak_force, double final_force, const World& world,
                 std::map<std::string, double>& r) {
  const double coherence = m.coherence;
  r["max_out_of_plane"] = m.all;
  r["junction_out_of_plane"] = m.junction;
  r["arch_coherence"] = coherence;
  r["arch_ratio"] = m.all / length;
  r["buckled"] = m.all > *o.buckle_threshold ? 1.0 : 0.0;
  r["arched"] = m.junction > *o.buckle_threshold && coherence > kArchedCoherence ? 1.0 : 0.0;
  r["in_plane_shortening"] = shortening;
  r["strain"] = o.strain;
  r["peak_force"] = peak_force;
  r["final_force"] = final_force;
  r["broken_bonds"] = static_cast<double>(world.BrokenBondCount());
  r["sphere_count"] = static_cast<double>(world.bodies().size());
  r["steps"] = static_cast<double>(world.step_count());
  r["radius_multiplier"] = o.specimen.bond.radius_multiplier;
  r["time_step"] = world.time_step();
}

}  // namespace

TestOutcome CompressionTest::RunWith(const CompressionOptions& o, std::uint64_t seed) const {
  TestOutcome out;
  const GeogridSpecimen& s = o.specimen;
  geogrid::GeogridGeometry g;
  try {
    g = geogrid::GenerateFinitePatch(s.product, o.nx, o.ny);
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = kBadInputPrefix + std::string(e.what());
    return out;
  }
  const double length = o.nx * s.product.rib_length;  // junction centre to junction centre
  // The imperfection, from the seed alone (common random numbers across design points).
  std::mt19937_64 rng(seed);
  for (Vec3& x : g.position) x.z += *o.perturbation * Symmetric(rng);

  const Vec3 margin{s.product.rib_length, s.product.rib_length, length};
  World world(PatchWorldOptions(o),
              Domain{g.box_lower - margin, g.box_upper + margin, {false, false, false}});
  const PatchBodies patch = AddPatch(world, g, s);
  const std::vector<BodyId>& ids = patch.ids;
  const std::vector<double>& z0_by_id = patch.z0_by_id;
  const std::vector<double>& x0_by_id = patch.x0_by_id;
  const std::vector<bool>& free_junction = patch.free_junction;
  try {
    world.Prepare();
  } catch (const InputError& e) {
    out.status = EvaluationStatus::kFailed;
    out.message = kBadInputPrefix + std::string(e.what());
    return out;
  }
  const double dt = world.time_step();
  const double shortening = o.strain * length;
  const double speed = shortening / (o.push_steps * dt);
  for (std::uint32_t j : g.plus_x_edge) world.SetBodyVelocity(ids[j], {-speed, 0.0, 0.0});

  TimeSeries bulge{
      "out_of_plane_vs_shortening", "shortening [m]", "max out of plane [m]", {0.0}, {0.0}};
  TimeSeries force{"force_vs_shortening", "shortening [m]", "force [N]", {0.0}, {0.0}};
  double peak_force = 0.0, final_force = 0.0;
  // Compressive reaction on the clamped −x junctions: at rest, local damping leaves their force
  // untouched (it acts against the velocity's sign).
  auto reaction = [&] {
    double fx = 0.0;
    for (std::uint32_t j : g.minus_x_edge) fx += world.bodies().force[world.IndexOf(ids[j])].x;
    return -fx;
  };
  const std::int64_t total = static_cast<std::int64_t>(o.push_steps) + o.hold_steps;
  const std::int64_t stride = std::max<std::int64_t>(1, total / o.samples);
  while (world.step_count() < total) {
    const std::int64_t step = world.step_count();
    // Chunks end exactly at the end of the push, where the +x edge stops.
    const std::int64_t end = step < o.push_steps
                                 ? std::min<std::int64_t>(o.push_steps, step + stride)
                                 : std::min<std::int64_t>(total, step + stride);
    const RunStatus status = world.Run(end - step);
    if (!status.ok()) {
      out.status = EvaluationStatus::kFailed;
      out.message = "the compression run failed: " + status.message;
      return out;
    }
    if (world.step_count() == o.push_steps) {
      for (std::uint32_t j : g.plus_x_edge) world.SetBodyVelocity(ids[j], {});
    }
    const double moved =
        speed * dt * static_cast<double>(std::min<std::int64_t>(world.step_count(), o.push_steps));
    final_force = reaction();
    peak_force = std::max(peak_force, final_force);
    const double out_of_plane =
        MeasureOutOfPlane(world.bodies(), z0_by_id, x0_by_id, free_junction, length).all;
    bulge.x.push_back(moved);
    bulge.y.push_back(out_of_plane);
    if (out_of_plane > length) {
      // Validity (compression.h): an inextensible arch of the whole shortening rises
      // √(4·L·ΔL)/π, 0.14 L at 5% strain; a sphere a patch length out of plane blew up.
      RunValidity validity;
      validity.Require(false, fmt::format("a sphere is {:.3g} m out of plane after a shortening "
                                          "of {:.3g} m, more than the patch length {:.3g} m: the "
                                          "patch blew up",
                                          out_of_plane, moved, length));
      validity.ApplyTo(out);
      return out;
    }
    force.x.push_back(moved);
    force.y.push_back(final_force);
  }

  const OutOfPlane m = MeasureOutOfPlane(world.bodies(), z0_by_id, x0_by_id, free_junction, length);
  ReportPatch(o, m, length, shortening, peak_force, final_force, world, out.metrics);
  out.series.push_back(std::move(bulge));
  out.series.push_back(std::move(force));
  return out;
}

}  // namespace interlock
