// `interlock bench pour`: the engine benchmark of ../shared/bench/pour-periodic.md.
//
// Times only the stepping loop (not reading the file nor building the first neighbour list)
// and prints particle-steps per second and the final coordination number as its last line, plus
// the time per pipeline stage. With --size-ratio R it also runs the polydisperse variant (90% of
// the spheres R times smaller, same solid volume) after a monodisperse baseline with identical
// settings in the same process, and prints the cost ratio per particle-step.
#include <fmt/format.h>

#include <chrono>
#include <numbers>
#include <random>
#include <cmath>
#include <fstream>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include <unistd.h>

#include <filesystem>

#include "optimizers/benchmark_functions.h"
#include "optimizers/doe.h"
#include "optimizers/nlopt_search.h"
#include "optimizers/surrogate_search.h"
#include "app/study_report.h"  // WriteReportTables of a store
#include "app/commands.h"
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"
#include "engine/scenes/pour_periodic.h"

namespace interlock::cli {
namespace {

struct BenchArgs {
  std::string initial;
  std::int64_t steps = 20000;
  int threads = 1;
  double skin = 0.0;
  double size_ratio = 1.0;
  bool single_grid = false;
  bool no_sort = false;
  std::uint64_t seed = 1;
  int clump_pebbles = 0;
  std::int64_t settle_steps = 0;
  std::string shear_rotation = "project";
};

struct BenchResult {
  double particle_steps_per_second = 0.0;
  double coordination = 0.0;
};

long PeakRssKiB() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      long kib = 0;
      status >> kib;
      return kib;
    }
  }
  return 0;
}

BenchResult RunWorld(const std::string& label, World world, std::int64_t steps,
                     std::int64_t settle_steps = 0) {
  const auto prepare_start = std::chrono::steady_clock::now();
  world.Prepare();  // validation, time step and the first neighbour build: not timed below
  if (settle_steps > 0 && !world.Run(settle_steps).ok()) {
    fmt::print(stderr, "bench: the untimed settling run failed\n");
    throw ExitCode{kExitRunFailed};
  }
  const double prepare_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - prepare_start).count();
  const double first_build_seconds = world.stage_times().seconds[static_cast<int>(Stage::kNeighbor)];
  world.ResetStageTimes();
  const auto start = std::chrono::steady_clock::now();
  const RunStatus status = world.Run(steps);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok()) {
    fmt::print(stderr, "bench: the run failed at step {}: {}\n", status.step, status.message);
    throw ExitCode{kExitRunFailed};
  }
  const std::size_t n = world.bodies().size();
  const StageTimes& t = world.stage_times();
  fmt::print("[{}] {} spheres, {} steps of {:.3g} s, {} thread(s), skin {:.3g} m, {} grid level(s)\n",
             label, n, steps, world.time_step(), world.thread_count(), world.skin(),
             world.neighbor_search().level_count());
  for (int s = 0; s < static_cast<int>(Stage::kCount); ++s) {
    fmt::print("  {:<10} {:8.3f} s  {:5.1f}%\n", kStageNames[s], t.seconds[s],
               100.0 * t.seconds[s] / std::max(t.Total(), 1e-12));
  }
  fmt::print("  neighbour rebuilds {}, pairs in list {}, contacts {}\n", t.neighbor_rebuilds,
             world.state().pairs.size(), world.ContactCount());
  fmt::print("  engine memory {:.0f} bytes/sphere, peak RSS {:.0f} bytes/sphere\n",
             static_cast<double>(world.MemoryBytes()) / n, PeakRssKiB() * 1024.0 / n);
  fmt::print("  first neighbour build {:.3f} s (prepare {:.3f} s), {} grid cells\n",
             first_build_seconds, prepare_seconds, world.neighbor_search().total_cells());
  fmt::print("  loop time {:.3f} s, {:.2f} contacts per sphere\n", seconds,
             static_cast<double>(world.ContactCount()) / static_cast<double>(n));
  fmt::print("  state digest {:016x} (Bodies::Digest)\n", world.bodies().Digest());
  return {static_cast<double>(n) * steps / seconds, world.CoordinationNumber()};
}

BenchResult RunOne(const std::string& label, const std::vector<Vec3>& positions,
                   const std::vector<double>& radii, const PourSceneOptions& scene,
                   std::int64_t steps) {
  return RunWorld(label, MakePourScene(positions, radii, scene), steps);
}

// The clump variant: each sphere of the bed becomes a straight clump of k touching pebbles of
// radius r/k inscribed in it, along a direction drawn from the seed; the baseline is the same
// pebbles as free spheres (same geometry, same count, same time step), so the ratio is the
// cost of rigid clumps per pebble-step.
void RunClumpBench(const BenchArgs& a, const std::vector<Vec3>& positions, PourSceneOptions scene) {
  const int k = a.clump_pebbles;
  const double r = scene.radius / k;
  scene.absolute_damping = false;
  scene.time_step = scene.time_step / std::pow(static_cast<double>(k), 1.5);
  std::mt19937_64 rng(a.seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  std::vector<Vec3> axes;
  std::vector<Vec3> pebbles;
  for (const Vec3& centre : positions) {
    const double z = 2.0 * uniform() - 1.0, phi = 2.0 * std::numbers::pi * uniform();
    const double s = std::sqrt(1.0 - z * z);
    const Vec3 axis{s * std::cos(phi), s * std::sin(phi), z};
    axes.push_back(axis);
    for (int p = 0; p < k; ++p) pebbles.push_back(centre + ((2 * p - (k - 1)) * r) * axis);
  }
  const BenchResult free =
      RunWorld(fmt::format("{} free pebbles", pebbles.size()),
               MakePourScene(pebbles, std::vector<double>(pebbles.size(), r), scene), a.steps,
               a.settle_steps);
  World world = MakePourScene({}, {}, scene);
  ClumpShapeSpec shape;
  shape.name = fmt::format("chain-{}", k);
  for (int p = 0; p < k; ++p) shape.pebbles.push_back({{(2 * p - (k - 1)) * r, 0, 0}, r});
  const ClumpShapeId id = world.AddClumpShape(shape);
  for (std::size_t c = 0; c < positions.size(); ++c) {
    ClumpSpec spec;
    spec.shape = id;
    spec.position = positions[c];
    // The rotation taking x onto the clump's axis.
    const Vec3 x{1, 0, 0};
    const Vec3 cross = Cross(x, axes[c]);
    const double sin_angle = Norm(cross), cos_angle = Dot(x, axes[c]);
    spec.orientation = sin_angle > 1e-12
                           ? Quat::FromAxisAngle((1.0 / sin_angle) * cross,
                                                 std::atan2(sin_angle, cos_angle))
                           : Quat{};
    world.AddClump(spec);
  }
  const BenchResult clumps =
      RunWorld(fmt::format("{} clumps of {} pebbles", positions.size(), k), std::move(world),
               a.steps, a.settle_steps);
  fmt::print("cost per pebble-step, clumps / free spheres: {:.2f}\n",
             free.particle_steps_per_second / clumps.particle_steps_per_second);
  fmt::print("{:.4g} particle-steps/s  coordination {:.2f}\n", clumps.particle_steps_per_second,
             clumps.coordination);
}

void RunBench(const BenchArgs& a) {
  const std::vector<Vec3> positions = ReadXyz(a.initial);
  PourSceneOptions scene;
  scene.world.threads = a.threads;
  scene.world.skin = a.skin;
  scene.world.hierarchical_grid = !a.single_grid;
  scene.world.spatial_sort = !a.no_sort;
  scene.shear_rotation =
      a.shear_rotation == "rotate" ? ShearRotation::kRotate : ShearRotation::kProject;
  if (a.clump_pebbles > 0) {
    RunClumpBench(a, positions, scene);
    return;
  }
  if (a.size_ratio == 1.0) {
    const BenchResult r = RunOne("bed", positions, {}, scene, a.steps);
    fmt::print("{:.4g} particle-steps/s  coordination {:.2f}\n", r.particle_steps_per_second,
               r.coordination);
    return;
  }
  // Same settings for both beds: damping as a critical ratio (an absolute coefficient would
  // over-damp the small spheres), and a time step that keeps the same fraction of each bed's
  // critical step (it scales with sqrt(mass), i.e. size_ratio^1.5).
  scene.absolute_damping = false;
  const BenchResult mono = RunOne("monodisperse", positions, {}, scene, a.steps);
  std::vector<Vec3> poly_positions;
  std::vector<double> poly_radii;
  MakePolydisperseBed(positions, scene.radius, a.size_ratio, scene.box_length, a.seed,
                      poly_positions, poly_radii);
  PourSceneOptions poly_scene = scene;
  poly_scene.time_step = scene.time_step / std::pow(a.size_ratio, 1.5);
  const BenchResult poly = RunOne("size ratio " + fmt::format("{:g}", a.size_ratio),
                                  poly_positions, poly_radii, poly_scene, a.steps);
  fmt::print("cost per particle-step, polydisperse / monodisperse: {:.2f}\n",
             mono.particle_steps_per_second / poly.particle_steps_per_second);
  fmt::print("{:.4g} particle-steps/s  coordination {:.2f}\n", poly.particle_steps_per_second,
             poly.coordination);
}

// `interlock bench study`: a whole study of an analytic objective through the pipeline
// (config parsing, NLopt or the design of experiments, the HDF5 store, the report tables), to
// measure the framework's own cost per evaluation.
void RunStudyBench(int evaluations, const std::string& kind) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("interlock-bench-study-{}", ::getpid());
  std::filesystem::remove_all(dir);
  const std::string text =
      kind == "sweep"
          ? fmt::format(R"({{"name": "bench-sweep", "kind": "sweep",
               "test": {{"name": "analytic", "parameters": {{"function": "rosenbrock"}}}},
               "design": {{"variables": [{{"name": "x0", "lower": -2, "upper": 2}},
                                        {{"name": "x1", "lower": -1, "upper": 3}}]}},
               "sweep": {{"method": "latin_hypercube", "points": {}, "seed": 1}}}})",
                        evaluations)
          : fmt::format(R"({{"name": "bench-optimize", "kind": "optimize",
               "test": {{"name": "analytic", "parameters": {{"function": "rosenbrock"}}}},
               "design": {{"variables": [{{"name": "x0", "lower": -2, "upper": 2, "initial": -1.2}},
                                        {{"name": "x1", "lower": -1, "upper": 3, "initial": 1}}]}},
               "search": {{"algorithm": "LN_SBPLX", "maxeval": {}, "xtol_rel": 0, "ftol_rel": 0}},
               "objective": {{"metric": "value"}}}})",
                        evaluations);
  const auto start = std::chrono::steady_clock::now();
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(ParseConfigText(text), issues);
  if (!issues.empty()) throw ConfigError("bench", issues);
  RunnerOptions options;
  options.out_dir = dir.string();
  options.quiet = true;
  const StudyOutcome outcome = RunStudy(spec, text, options);
  const auto store = ResultStore::OpenReadOnly(outcome.store_path);
  WriteReportTables(*store, (dir / "report").string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove_all(dir);
  fmt::print("{} study, {} evaluations: {:.3f} s through configs, search, store and report; "
             "framework {:.1f} us per evaluation\n",
             kind, outcome.evaluations, seconds,
             1e6 * outcome.framework_seconds / std::max<std::int64_t>(1, outcome.evaluations));
}


// `interlock bench search`: today's search protocol against the surrogate search on noisy
// analytic problems with known minima (docs/benchmarks-search.md). Each (problem, noise,
// budget, seed) draws its noise from its own generator, shared by both methods' runs.
namespace search_bench {

using optimizers::BenchmarkFunction;

// Standard normal draws from mt19937_64 by Box–Muller: the same on every standard library.
class NoisyProblem {
 public:
  NoisyProblem(const BenchmarkFunction& f, double noise_sd, std::uint64_t seed)
      : f_(&f), noise_sd_(noise_sd), rng_(seed) {}
  double operator()(const std::vector<double>& x) {
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    return f_->value(x) +
           noise_sd_ * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  const BenchmarkFunction* f_;
  double noise_sd_;
  std::mt19937_64 rng_;
};

// Today's protocol (configs/optimize-tx190l.json): a Latin hypercube, then LN_COBYLA from its
// best point with initial_step 0.2 and xtol_rel 0.01, every point the mean of 2 replicates,
// each replicate one evaluation of the budget; the design with the lowest observed mean is the
// result. The hypercube takes ~40 % of the budget (TX190L: 8 of 16 points).
std::vector<double> TodaysProtocol(const BenchmarkFunction& f, NoisyProblem& noisy, int budget,
                                   std::uint64_t seed) {
  constexpr int kReplicates = 2;
  const int lhs_points = std::max(2, static_cast<int>(std::lround(0.4 * budget / kReplicates)));
  const int cobyla_points = (budget - kReplicates * lhs_points) / kReplicates;
  std::vector<double> best_point;
  double best_mean = std::numeric_limits<double>::infinity();
  const auto mean_of_replicates = [&](const std::vector<double>& x) {
    double sum = 0.0;
    for (int r = 0; r < kReplicates; ++r) sum += noisy(x);
    const double mean = sum / kReplicates;
    if (mean < best_mean) {
      best_mean = mean;
      best_point = x;
    }
    return mean;
  };
  optimizers::LatinHypercubeOptions lhs;
  lhs.points = lhs_points;
  lhs.seed = seed;
  for (const std::vector<double>& x : optimizers::LatinHypercube(f.space, lhs)) {
    mean_of_replicates(x);
  }
  if (cobyla_points > 0) {
    optimizers::SearchOptions options;
    options.algorithm = "LN_COBYLA";
    options.maxeval = cobyla_points;
    options.initial_step = 0.2;
    options.xtol_rel = 0.01;
    const optimizers::NloptSearch search(options);
    search.Minimize(mean_of_replicates, f.space, best_point);
  }
  return best_point;
}

std::vector<double> Surrogate(const BenchmarkFunction& f, NoisyProblem& noisy, int budget,
                              std::uint64_t seed) {
  optimizers::SurrogateSearchOptions options;
  options.budget = budget;
  options.seed = seed;
  optimizers::SurrogateSearch search(f.space, options);
  return search.Minimize([&noisy](const std::vector<double>& x) { return noisy(x); })
      .recommendation.point;
}

// Quantile of sorted values, linear between order statistics (Hyndman & Fan's type 7).
double Quantile(const std::vector<double>& sorted, double p) {
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

void Run(int seeds, const std::vector<int>& budgets) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<BenchmarkFunction> problems = {optimizers::Branin(), optimizers::Hartmann3()};
  const std::vector<double> noise_levels = {0.02, 0.10};
  fmt::print("Simple regret f(recommended) - f*, noise-free f, over {} seeds (median [q1, q3])\n\n",
             seeds);
  fmt::print("| problem | noise sd / range | budget | today: LHS + COBYLA, 2 replicates | "
             "surrogate: GP + augmented EI | median ratio |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  for (std::size_t p = 0; p < problems.size(); ++p) {
    const BenchmarkFunction& f = problems[p];
    for (std::size_t n = 0; n < noise_levels.size(); ++n) {
      const double noise_sd = noise_levels[n] * f.range;
      for (int budget : budgets) {
        std::vector<double> today, surrogate;
        for (int s = 1; s <= seeds; ++s) {
          const std::uint64_t noise_seed = (static_cast<std::uint64_t>(p) << 48) ^
                                           (static_cast<std::uint64_t>(n) << 40) ^
                                           (static_cast<std::uint64_t>(budget) << 20) ^
                                           static_cast<std::uint64_t>(s);
          NoisyProblem noisy_today(f, noise_sd, noise_seed);
          today.push_back(f.value(TodaysProtocol(f, noisy_today, budget, s)) - f.minimum);
          NoisyProblem noisy_surrogate(f, noise_sd, noise_seed);
          surrogate.push_back(f.value(Surrogate(f, noisy_surrogate, budget, s)) - f.minimum);
        }
        std::sort(today.begin(), today.end());
        std::sort(surrogate.begin(), surrogate.end());
        const double today_median = Quantile(today, 0.5);
        const double surrogate_median = Quantile(surrogate, 0.5);
        fmt::print("| {} | {:.0f} % | {} | {:.3g} [{:.3g}, {:.3g}] | {:.3g} [{:.3g}, {:.3g}] | "
                   "{:.2f} |\n",
                   f.name, 100.0 * noise_levels[n], budget, today_median, Quantile(today, 0.25),
                   Quantile(today, 0.75), surrogate_median, Quantile(surrogate, 0.25),
                   Quantile(surrogate, 0.75),
                   today_median > 0.0 ? surrogate_median / today_median : 0.0);
        std::fflush(stdout);
      }
    }
  }
  fmt::print("\n{:.1f} s\n",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace search_bench
}  // namespace

void AddBenchCommand(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Engine benchmarks (speed is measured here, never in tests)");
  bench->require_subcommand(1);
  CLI::App* pour = bench->add_subcommand(
      "pour", "The pour-periodic protocol (../shared/bench/pour-periodic.md): prints "
              "particle-steps/s and the final coordination number as its last line");
  auto args = std::make_shared<BenchArgs>();
  pour->add_option("--initial", args->initial, "Initial positions, one \"x y z\" line per sphere (m)")
      ->required()
      ->check(CLI::ExistingFile);
  pour->add_option("--steps", args->steps, "Timed steps")->check(CLI::PositiveNumber)->capture_default_str();
  pour->add_option("--threads", args->threads, "OpenMP threads")->check(CLI::PositiveNumber)->capture_default_str();
  pour->add_option("--skin", args->skin, "Verlet skin in m (0: 0.2 x mean radius)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  pour->add_option("--size-ratio", args->size_ratio,
                   "Polydisperse variant: 90% of the spheres this many times smaller (runs a "
                   "monodisperse baseline first)")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  pour->add_option("--clumps", args->clump_pebbles,
                   "Clump variant: each sphere becomes a clump of this many pebbles (runs the "
                   "same pebbles as free spheres first and prints the cost ratio)")
      ->check(CLI::Range(2, 20));
  pour->add_option("--settle-steps", args->settle_steps,
                   "Untimed steps before the timed ones (lets a clump bed come into contact)")
      ->check(CLI::NonNegativeNumber);
  pour->add_flag("--single-grid", args->single_grid,
                 "One cell grid sized by the largest sphere instead of the hierarchy");
  pour->add_flag("--no-sort", args->no_sort, "Do not reorder spheres spatially");
  pour->add_option("--seed", args->seed, "Seed of the polydisperse bed's small spheres")->capture_default_str();
  pour->add_option("--shear-rotation", args->shear_rotation,
                   "How contacts carry the shear spring into the turned contact plane: project "
                   "(the protocol's) or rotate (keep |Fs|, plus the twist; docs/shear-rotation.md)")
      ->check(CLI::IsMember({"project", "rotate"}))
      ->capture_default_str();
  pour->callback([args] { RunBench(*args); });

  auto study_evaluations = std::make_shared<int>(1000);
  auto study_kind = std::make_shared<std::string>("optimize");
  CLI::App* study = bench->add_subcommand(
      "study", "A study of an analytic objective through the whole pipeline: framework cost");
  study->add_option("--evaluations", *study_evaluations, "Evaluations")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  study->add_option("--kind", *study_kind, "optimize (NLopt SBPLX) or sweep (Latin hypercube)")
      ->check(CLI::IsMember({"optimize", "sweep"}))
      ->capture_default_str();
  study->callback([study_evaluations, study_kind] { RunStudyBench(*study_evaluations, *study_kind); });

  auto search_seeds = std::make_shared<int>(20);
  auto search_budgets = std::make_shared<std::vector<int>>(std::vector<int>{20, 30, 50});
  CLI::App* search = bench->add_subcommand(
      "search", "Today's LHS + COBYLA protocol against the surrogate search on noisy Branin and "
                "Hartmann-3: simple regret per problem, noise, budget and method");
  search->add_option("--seeds", *search_seeds, "Seeds per case")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  search->add_option("--budgets", *search_budgets, "Budgets of evaluations")
      ->check(CLI::Range(4, 1000))
      ->capture_default_str();
  search->callback(
      [search_seeds, search_budgets] { search_bench::Run(*search_seeds, *search_budgets); });
}

}  // namespace interlock::cli
