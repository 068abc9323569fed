// Typed study specs: what a study document says, as plain structs (SI units, defaults as
// documented beside each field). ParseStudy (study_parser.h) fills them from a validated
// document; nothing downstream sees JSON strings except the test's own parameters, which the
// virtual test validates itself.
//
// Field names match the JSON keys one to one (configs/schema/study.schema.json).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "optimizers/variable_kind.h"

namespace interlock {

enum class StudyKind { kSingle, kSweep, kOptimize, kCalibrate };
// One definition with the optimizers' design variables (optimizers/variable_kind.h).
using optimizers::VariableKind;
enum class SweepMethod { kGrid, kLatinHypercube };
enum class ObjectiveSense { kMinimize, kMaximize };

// The virtual test a study runs.
struct TestSpec {
  std::string name;                                      // "analytic", "rib_tensile", ...
  nlohmann::json parameters = nlohmann::json::object();  // test-specific, checked by the test
};

// One design variable. Continuous and integer variables have bounds; categorical ones choices.
struct VariableSpec {
  std::string name;
  VariableKind kind = VariableKind::kContinuous;
  double lower = 0.0;                   // inclusive, in the unit of the parameter it sets
  double upper = 0.0;                   // inclusive, > lower
  std::optional<double> initial;        // search start; absent: the middle of the range
  std::vector<nlohmann::json> choices;  // categorical: the values (strings, numbers, booleans)
  std::string path;                     // JSON pointer set in the document; default
                                        // "/test/parameters/<name>"
};

struct DesignSpec {
  std::vector<VariableSpec> variables;
};

struct SweepSpec {
  SweepMethod method = SweepMethod::kGrid;
  int points = 20;         // latin_hypercube: number of points
  int levels = 5;          // grid: levels per continuous/integer variable (categorical: all)
  std::uint64_t seed = 1;  // latin_hypercube sampling seed
};

// An inequality on a metric: lower <= metric <= upper (either side optional).
struct ConstraintSpec {
  std::string metric;
  std::optional<double> lower;
  std::optional<double> upper;
};

// A Latin hypercube evaluated before the search, whose best point starts it.
struct InitialDesignSpec {
  int points = 0;  // 0: none
  // true: the points are spread over the designs that meet the pre-run constraints (a Latin
  // hypercube drawn 4, 8, ... up to 64 times larger, its feasible points thinned by the maximin
  // rule, optimizers::MaximinSubset) instead of over the whole box, where a tight particle
  // budget would skip most of them.
  bool feasible_only = false;
};

// The algorithm name of Interlock's own noise-aware search (optimizers/surrogate_search.h:
// a Gaussian process and expected improvement) rather than an NLopt one.
inline constexpr const char* kSurrogateAlgorithm = "gp_ei";

// Search options. NLopt's: zeros mean "not set" exactly as NLopt treats them. The gp_ei search
// reads only maxeval, seed, initial_design, constraints (pre-run ones only), batch and
// acquisition; the parser refuses the others for it.
struct SearchSpec {
  std::string algorithm;               // NLopt name, e.g. "LN_COBYLA", or "gp_ei"
  std::string local_algorithm;         // for G_MLSL, G_MLSL_LDS, AUGLAG(_EQ); else ""
  int maxeval = 100;                   // >= 1 evaluations (each one a full set of replicates)
  double maxtime_s = 0.0;              // wall-clock limit [s]; 0: none
  double xtol_rel = 1e-4;              // relative tolerance on the design point; 0: off
  double ftol_rel = 0.0;               // relative tolerance on the objective; 0: off
  std::optional<double> initial_step;  // fraction of each variable's range; absent: NLopt's
  int population = 0;                  // stochastic global algorithms; 0: NLopt's default
  std::uint64_t seed = 1;              // nlopt_srand; gp_ei: its designs and acquisitions
  // gp_ei: points proposed per round and evaluated as one batch (>= 1). A fixed number, not
  // the number of workers, so that a study proposes the same points on every machine; set it
  // to the --jobs or MPI workers available to keep them busy.
  int batch = 1;
  std::string acquisition = "augmented_ei";  // gp_ei: "augmented_ei" (noise-aware) or "ei"
  InitialDesignSpec initial_design;
  std::vector<ConstraintSpec> constraints;
};

inline bool UsesSurrogateSearch(const SearchSpec& s) { return s.algorithm == kSurrogateAlgorithm; }

// A named design point the confirmation stage also runs (the thesis's BM50 and BM70), so that
// the report sets the best design beside known gradations at the same fidelity.
struct ReferenceDesignSpec {
  std::string name;
  std::vector<double> point;  // in the design's variable order (categorical: choice index)
};

// Multi-fidelity: after an optimize study's search (the screening fidelity), its best designs
// run again at a higher fidelity — the test parameters overridden (say 500 cycles instead of
// 30) and more replicates. Their records carry phase "confirm" ("reference:NAME" for the
// references) and the study's best is the best confirmed design.
struct ConfirmSpec {
  int best = 0;                  // how many of the best distinct screened designs; 0: no stage
  int replicates = 0;            // replicates per confirmed design; 0: the study's count
  nlohmann::json parameters = nlohmann::json::object();  // merged into /test/parameters
  std::string metric;            // the objective at this fidelity; "": the study's objective
  std::vector<ReferenceDesignSpec> references;
};

struct ObjectiveSpec {
  std::string metric;
  ObjectiveSense sense = ObjectiveSense::kMinimize;
};

// One measured laboratory target of a multi-target calibration (calibration_targets.h).
struct CalibrationTargetSpec {
  std::string name;         // unique; default TEST/METRIC
  std::string test;         // virtual test; default the study's test
  nlohmann::json parameters = nlohmann::json::object();  // the test's, before the variables
  std::string metric;
  double value = 0.0;        // measured, in the metric's unit
  double uncertainty = 0.0;  // standard deviation, > 0 (uncertainty_rel x |value| when given so)
};

// Calibration: find the design whose metric matches target within tolerance_rel; or, with
// `targets`, the design that fits several targets by weighted least squares.
struct CalibrateSpec {
  std::string metric;
  double target = 0.0;          // in the metric's unit
  double tolerance_rel = 0.01;  // |metric - target| <= tolerance_rel * |target| counts as met
  std::vector<CalibrationTargetSpec> targets;  // empty: the single-target form above
  double jacobian_step = 0.01;  // targets: finite-difference step, fraction of each variable
};

// Replicates of each evaluation with different seeds (noise of the packing).
struct ReplicateSpec {
  int count = 1;                      // >= 1
  std::uint64_t base_seed = 1;        // replicate r uses base_seed + r
  bool common_random_numbers = true;  // the same seeds at every design point
};

struct StudySpec {
  std::string name;
  std::string description;
  StudyKind kind = StudyKind::kSingle;
  TestSpec test;
  DesignSpec design;                       // empty for "single"
  SweepSpec sweep;                         // used by "sweep"
  SearchSpec search;                       // used by "optimize" and "calibrate"
  std::optional<ObjectiveSpec> objective;  // required by "optimize"; optional for "sweep"
  CalibrateSpec calibrate;                 // used by "calibrate"
  ConfirmSpec confirm;                     // used by "optimize" (optional)
  ReplicateSpec replicates;
  int threads = 0;          // 0: all cores
  nlohmann::json document;  // the validated document, where design values are set by path
};

// JSON spellings of the enums ("single", "latin_hypercube", ...).
const char* ToString(StudyKind kind);
const char* ToString(VariableKind kind);
const char* ToString(SweepMethod method);
const char* ToString(ObjectiveSense sense);

}  // namespace interlock
