// `interlock demo`: the built-in default job — a small but real gradation optimization for the
// TX190L geogrid (configs/optimize-demo.json, compiled in): cyclic plate tests on reduced
// specimens, a Latin hypercube and COBYLA under a particle budget, the best design confirmed at
// a higher fidelity beside the thesis's BM70, about ten minutes on two cores. It ends by printing
// the best gradation and where the report is. With --engine it instead pours a lattice of
// spheres into the periodic pour box, lets it settle and prints the bed's figures (the engine
// demonstration).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <thread>

#include "app/default_study_text.h"
#include "reports/optimization_report.h"
#include "app/study_report.h"  // WriteReportTables of a store
#include "app/commands.h"
#include "app/stop_signals.h"
#include "app/store_errors.h"
#include "app/suite.h"
#include "study/config/config_file.h"
#include "study/config/study_parser.h"
#include "study/runner/study_runner.h"
#include "study/store/config_identity.h"
#include "study/store/evaluation_cache.h"
#include "study/lab/metrics/solid_fraction.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"

namespace interlock::cli {
namespace {

struct DemoArgs {
  bool engine = false;
  std::string out;
  bool resume = false;  // continue the demo study stored in --out
  bool force = false;   // replace whatever --out holds
  bool quiet = false;
  CacheArgs cache;  // --cache, --no-cache
  int layers = 6;
  double seconds = 0.3;
  double time_step = 2.5e-6;  // a quarter of the benchmark's, so the energy balance closes
  int threads = 0;
  int jobs = 0;  // 0: one per core
};

// The open mode of the demo's store, by `run`'s rules plus one: without --resume or --force, a
// directory holding the demo's own earlier store (the same study, by content) is replaced (a
// demonstration starts afresh), and one holding any other study's store is refused, never
// replaced. Exits 2 when refused.
OpenMode DemoOpenMode(const DemoArgs& a, const std::string& out_dir, const std::string& text) {
  if (a.resume && a.force) {
    fmt::print(stderr, "error: --resume and --force exclude each other\n");
    throw ExitCode{kExitBadInput};
  }
  if (a.resume) return OpenMode::kResume;
  if (a.force || !ResultStore::Exists(out_dir)) return OpenMode::kForce;
  std::string stored;
  try {
    stored = ResultStore::OpenReadOnly(out_dir)->config_text();
  } catch (const StoreError& e) {
    fmt::print(stderr, "error: {} holds a result store that cannot be read ({}); interlock "
               "demo replaces only its own earlier demo store: use --force to replace it, or "
               "choose another --out\n", out_dir, e.what());
    throw ExitCode{kExitBadInput};
  }
  if (!SameStudyConfig(stored, text)) {
    fmt::print(stderr, "error: {} holds another study's results; interlock demo replaces only "
               "its own earlier demo store: use --force to replace them, or choose another "
               "--out\n", out_dir);
    throw ExitCode{kExitBadInput};
  }
  return OpenMode::kForce;
}

void RunDefaultStudy(const DemoArgs& a) {
  const std::string text = generated::kDefaultStudyJson;
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(ParseConfigText(text, generated::kDefaultStudyFile), issues);
  if (!issues.empty()) {  // the shipped config is tested; this would be a build problem
    fmt::print(stderr, "{}\n", ConfigError(generated::kDefaultStudyFile, issues).what());
    throw ExitCode{kExitBadInput};
  }
  RunnerOptions options;
  options.out_dir = a.out.empty() ? "results/" + spec.name : a.out;
  options.mode = DemoOpenMode(a, options.out_dir, text);
  options.quiet = a.quiet;
  options.jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  options.cache_dir = CacheDirectory(a.cache);
  if (!a.quiet) {
    fmt::print("Default study '{}' ({}):\n{}\n\n", spec.name, generated::kDefaultStudyFile,
               spec.description);
  }
  SetResumeHint("interlock demo --resume --out " + options.out_dir);
  StudyRow row{spec, {}};
  try {
    row.outcome = RunStudy(spec, text, options);
  } catch (const StoreError& e) {
    throw ExitCode{ReportStoreError(e, "interlock demo --resume --out " + options.out_dir)};
  } catch (const EvaluationCacheError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    throw ExitCode{kExitRunFailed};
  }
  const std::unique_ptr<ResultStore> store = ResultStore::OpenReadOnly(row.outcome.store_path);
  const ReportFiles report = WriteReportTables(*store, options.out_dir + "/report");
  if (spec.kind == StudyKind::kOptimize) {
    // The suite table is shaped for calibrations (target, relative error); an optimization's
    // figures are its evaluations, its time and its best design.
    fmt::print("{}: {} evaluations ({} run, {} from the store) in {:.0f} s\nsearch: {}\n",
               spec.name, row.outcome.evaluations, row.outcome.computed, row.outcome.reused,
               row.outcome.wall_seconds, row.outcome.termination);
  } else {
    SuiteSpec suite;
    suite.name = spec.name;
    fmt::print("{}\nsearch: {}\n", SuiteTable(suite, {row}), row.outcome.termination);
  }
  if (const std::string best = BestDesignLine(*store, spec); !best.empty()) {
    fmt::print("best gradation: {}\n", best);
  }
  fmt::print("results: {}\nreport: {}/{}\n", row.outcome.store_path, report.directory,
             spec.kind == StudyKind::kOptimize ? "optimization.md" : "summary.md");
}

// The demonstration's own validity checks. The balance error is the integrator's, and it grows
// with the square of the time step: measured on one 256-sphere layer poured for 0.1 s, 1.1% of
// the energy released at 2.5e-6 s (0.075 of the critical step), 4.6% at 1e-5 s (0.30), 14% at
// 2.5e-5 s (0.75) and 18% at 3e-5 s (0.90); the default demo (6 layers, 0.3 s), 3.7%. Beyond
// kMaxBalanceError the ledger's figures are not the run's: exit 1. Beyond kMaxTimeStepFraction
// of the critical step a warning says so before the run starts.
constexpr double kMaxBalanceError = 0.05;     // of the energy released
constexpr double kMaxTimeStepFraction = 0.5;  // of the engine's critical time step

void RunEngineDemo(const DemoArgs& a) {
  PourSceneOptions scene;
  scene.world.threads = a.threads;
  scene.world.track_energy = true;
  scene.time_step = a.time_step;
  World world = MakePourScene(JitteredLattice(a.layers, 12345), {}, scene);
  world.Prepare();
  const auto steps = static_cast<std::int64_t>(a.seconds / world.time_step());
  fmt::print("Pouring {} spheres (r = 5 mm) into a 0.2 m periodic box: {} steps of {:.3g} s "
             "on {} thread(s)\n",
             world.bodies().size(), steps, world.time_step(), world.thread_count());
  const double fraction = world.time_step() / world.critical_time_step();
  const double suggested = 0.075 * world.critical_time_step();  // the default's fraction
  if (fraction > kMaxTimeStepFraction) {
    std::fflush(stdout);
    fmt::print(stderr,
               "demo: warning: the time step {:.3g} s is {:.2f} of the critical time step {:.3g} "
               "s (more than {}): the energy balance will not close; use a smaller --time-step "
               "(e.g. {:.2g})\n",
               world.time_step(), fraction, world.critical_time_step(), kMaxTimeStepFraction,
               suggested);
  }
  const EnergyReport e0_report = world.Energy();
  const double e0 = e0_report.Total();
  const auto start = std::chrono::steady_clock::now();
  constexpr int kReports = 6;
  for (int report = 1; report <= kReports; ++report) {
    const std::int64_t target = steps * report / kReports;
    const RunStatus status = world.Run(target - world.step_count());
    if (!status.ok()) {
      fmt::print(stderr, "demo: the run failed at step {}: {}\n", status.step, status.message);
      throw ExitCode{kExitRunFailed};
    }
    const EnergyReport e = world.Energy();
    fmt::print("  t = {:5.3f} s  kinetic {:9.3e} J  coordination {:4.2f}\n", world.time(),
               e.Kinetic(), world.CoordinationNumber());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EnergyReport e = world.Energy();
  const double top = BedTop(world);
  const double r = scene.radius;
  fmt::print("Settled bed: top {:.4f} m, solid fraction {:.3f} (slab {:.3f}-{:.3f} m), "
             "coordination {:.2f}\n",
             top, SolidFractionInSlab(world, 2 * r, top - 2 * r), 2 * r, top - 2 * r,
             world.CoordinationNumber());
  // The balance error is the integrator's: it shrinks with the square of the time step. The
  // energy released is what the dashpots and friction took, or, while the spheres still fall,
  // the potential energy they lost (so that a short run is not judged against nothing).
  const double released = std::max({e.Dissipated(), e0_report.potential - e.potential, 1e-300});
  const double balance_error = e.Total() - e0;
  fmt::print("Energy: dissipated {:.4f} J (dashpots {:.4f}, friction {:.4f}); balance error "
             "{:.2e} J ({:.2f}% of the energy released)\n",
             e.Dissipated(), e.flows.dashpot_dissipated, e.flows.friction_dissipated,
             balance_error, 100.0 * balance_error / released);
  fmt::print("Wall time {:.2f} s ({:.3g} particle-steps/s)\n", wall,
             static_cast<double>(world.bodies().size()) * steps / wall);
  if (!(std::abs(balance_error) <= kMaxBalanceError * released)) {
    std::fflush(stdout);
    fmt::print(stderr,
               "demo: the energy balance error is {:.1f}% of the energy released (at most {:.0f}% "
               "allowed): the time step {:.3g} s ({:.2f} of the critical step) is too large for "
               "this bed; rerun with a smaller --time-step (e.g. {:.2g})\n",
               100.0 * std::abs(balance_error) / released, 100.0 * kMaxBalanceError,
               world.time_step(), fraction, suggested);
    throw ExitCode{kExitRunFailed};
  }
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  CLI::App* demo = app.add_subcommand(
      "demo", "Run the built-in default job: a small gradation optimization for the TX190L "
              "geogrid over DEM cyclic plate tests, about 10 minutes on 2 cores (--engine: an "
              "engine demonstration instead)");
  auto args = std::make_shared<DemoArgs>();
  demo->add_option("--out", args->out, "Output directory (default: results/optimize-demo)");
  demo->add_flag("--resume", args->resume,
                 "Continue the demo study stored in the output directory");
  demo->add_flag("--force", args->force,
                 "Replace whatever the output directory holds (without --resume or --force, "
                 "only an earlier store of the demo itself is replaced; another study's store "
                 "is refused)");
  demo->add_flag("--quiet", args->quiet, "No progress line");
  AddCacheFlags(demo, args->cache);
  demo->add_option("--jobs", args->jobs, "Test runs at a time (0: one per core)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  demo->add_flag("--engine", args->engine,
                 "Pour and settle a bed of spheres instead (engine demonstration; the options "
                 "below apply to it)");
  demo->add_option("--layers", args->layers, "Lattice layers of 256 spheres")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  demo->add_option("--seconds", args->seconds, "Simulated time (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  demo->add_option("--time-step", args->time_step,
                   "Time step (s); above 0.5 of the critical step a warning, and an energy "
                   "balance error above 5% of the energy released exits 1")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  demo->add_option("--threads", args->threads, "OpenMP threads (0: all)")->capture_default_str();
  demo->callback([args] {
    if (args->engine) {
      RunEngineDemo(*args);
    } else {
      RunDefaultStudy(*args);
    }
  });
}

}  // namespace interlock::cli
