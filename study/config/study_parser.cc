#include "study/config/study_parser.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "study/text/closest_name.h"
#include "study/config/calibration_targets.h"
#include "study/config/config_file.h"
#include "study/text/json_text.h"
#include "optimizers/nlopt_algorithms.h"
#include "engine/format.h"
#include "study/config/study_schema_text.h"

namespace interlock {
namespace {

using nlohmann::json;

// Shortest round-trip spelling of a number, as in the schema's messages.
std::string Num(double value) { return json(value).dump(); }

bool IsWhole(double value) { return std::isfinite(value) && std::floor(value) == value; }

// Reads the members of one schema-valid object, recording range problems the schema leaves
// open (a count beyond int, a seed beyond 64 bits).
class Reader {
 public:
  Reader(const json& object, std::string pointer, std::vector<ConfigIssue>& issues)
      : object_(object), pointer_(std::move(pointer)), issues_(issues) {}

  bool Has(const char* key) const { return object_.contains(key); }
  std::string At(const char* key) const { return ChildPointer(pointer_, key); }

  std::string String(const char* key, std::string fallback = "") const {
    return Has(key) ? object_.at(key).get<std::string>() : fallback;
  }
  double Double(const char* key, double fallback) const {
    return Has(key) ? object_.at(key).get<double>() : fallback;
  }
  std::optional<double> OptionalDouble(const char* key) const {
    if (!Has(key)) return std::nullopt;
    return object_.at(key).get<double>();
  }
  bool Bool(const char* key, bool fallback) const {
    return Has(key) ? object_.at(key).get<bool>() : fallback;
  }
  int Int(const char* key, int fallback) const {
    if (!Has(key)) return fallback;
    const double value = object_.at(key).get<double>();
    if (value > std::numeric_limits<int>::max() || value < std::numeric_limits<int>::min()) {
      issues_.push_back({At(key), CompactJson(object_.at(key)),
                         "must be <= " + std::to_string(std::numeric_limits<int>::max())});
      return fallback;
    }
    return static_cast<int>(value);
  }
  std::uint64_t Seed(const char* key, std::uint64_t fallback) const {
    if (!Has(key)) return fallback;
    const json& value = object_.at(key);
    if (value.is_number_unsigned()) return value.get<std::uint64_t>();
    if (value.is_number_integer()) return static_cast<std::uint64_t>(value.get<std::int64_t>());
    // 2^64 as a double; integral floats below it convert exactly.
    if (value.get<double>() >= 18446744073709551616.0) {
      issues_.push_back({At(key), CompactJson(value), "must be < 2^64"});
      return fallback;
    }
    return static_cast<std::uint64_t>(value.get<double>());
  }
  const json& Get(const char* key) const { return object_.at(key); }

 private:
  const json& object_;
  std::string pointer_;
  std::vector<ConfigIssue>& issues_;
};

StudyKind KindFrom(const std::string& text) {
  if (text == "sweep") return StudyKind::kSweep;
  if (text == "optimize") return StudyKind::kOptimize;
  if (text == "calibrate") return StudyKind::kCalibrate;
  return StudyKind::kSingle;
}

VariableKind VariableKindFrom(const std::string& text) {
  if (text == "integer") return VariableKind::kInteger;
  if (text == "categorical") return VariableKind::kCategorical;
  return VariableKind::kContinuous;
}

// The most test runs a study may plan (design points x replicates, counting every point a
// search may use): each run's record lives in memory and in the store, so a count typed with
// three zeros too many must be refused before anything is allocated, not end in bad_alloc.
constexpr double kMaxPlannedRuns = 1e6;

// Adds an issue when the study could plan more than kMaxPlannedRuns runs. Counted in doubles:
// a grid's levels^variables overflows any integer.
void CheckPlannedRuns(const StudySpec& spec, std::vector<ConfigIssue>& issues) {
  const double replicates = std::max(1, spec.replicates.count);
  double points = 1.0;
  std::string where = "/replicates/count";
  switch (spec.kind) {
    case StudyKind::kSingle:
      break;
    case StudyKind::kSweep:
      if (spec.sweep.method == SweepMethod::kLatinHypercube) {
        points = spec.sweep.points;
      } else {
        // A grid takes `levels` values of a continuous variable, and every level of an integer
        // or categorical one (optimizers/doe.h FullFactorial).
        for (const VariableSpec& v : spec.design.variables) {
          switch (v.kind) {
            case VariableKind::kContinuous:
              points *= std::max(1, spec.sweep.levels);
              break;
            case VariableKind::kInteger:
              points *= std::max(1.0, std::floor(v.upper) - std::ceil(v.lower) + 1.0);
              break;
            case VariableKind::kCategorical:
              points *= static_cast<double>(std::max<std::size_t>(1, v.choices.size()));
              break;
          }
        }
      }
      where = "/sweep";
      break;
    case StudyKind::kOptimize:
    case StudyKind::kCalibrate:
      points = spec.search.maxeval + spec.search.initial_design.points;
      where = "/search/maxeval";
      break;
  }
  double runs = points * replicates;
  if (spec.kind == StudyKind::kOptimize && spec.confirm.best > 0) {
    const double confirm_replicates =
        spec.confirm.replicates > 0 ? spec.confirm.replicates : replicates;
    runs += (spec.confirm.best + static_cast<double>(spec.confirm.references.size())) *
            confirm_replicates;
  }
  if (runs > kMaxPlannedRuns) {
    issues.push_back({where, "",
                      "the study would plan up to " + FormatNumber(runs) +
                          " test runs (design points x replicates); at most 1e+06 are allowed"});
  }
}

// Which optional sections each kind reads; any other present section is an error.
const std::map<StudyKind, std::set<std::string>> kSectionsUsed = {
    {StudyKind::kSingle, {}},
    {StudyKind::kSweep, {"design", "sweep", "objective"}},
    {StudyKind::kOptimize, {"design", "search", "objective", "confirm"}},
    {StudyKind::kCalibrate, {"design", "search", "calibrate"}},
};

void CheckSections(const json& document, StudyKind kind, std::vector<ConfigIssue>& issues) {
  for (const char* section : {"design", "sweep", "search", "objective", "calibrate", "confirm"}) {
    if (!document.contains(section) || kSectionsUsed.at(kind).count(section) > 0) continue;
    std::vector<std::string> users;
    for (const auto& [other, sections] : kSectionsUsed) {
      if (sections.count(section) > 0) users.push_back(std::string("'") + ToString(other) + "'");
    }
    std::string rule = std::string("not used by a '") + ToString(kind) + "' study";
    if (kind == StudyKind::kCalibrate && std::string(section) == "objective") {
      rule += " (its objective is the misfit to calibrate/target)";
    } else {
      std::string list;
      for (std::size_t i = 0; i < users.size(); ++i) list += (i ? ", " : "") + users[i];
      rule += " (only by " + list + "); remove it or change kind";
    }
    issues.push_back({ChildPointer("", section), CompactJson(document.at(section)), rule});
  }
}

VariableSpec ParseVariable(const json& object, const std::string& pointer,
                           std::vector<ConfigIssue>& issues) {
  Reader r(object, pointer, issues);
  VariableSpec variable;
  variable.name = r.String("name");
  variable.kind = VariableKindFrom(r.String("kind", "continuous"));
  variable.path = r.String("path", "/test/parameters/" + EscapePointerToken(variable.name));
  if (!variable.path.starts_with("/test/parameters/")) {
    issues.push_back({r.At("path"), CompactJson(variable.path),
                      "must lie under /test/parameters/ (design variables set test parameters)"});
  }

  if (variable.kind == VariableKind::kCategorical) {
    for (const char* key : {"lower", "upper", "initial"}) {
      if (r.Has(key)) {
        issues.push_back({r.At(key), CompactJson(r.Get(key)),
                          "not allowed for a categorical variable (its values are the choices)"});
      }
    }
    const json& choices = r.Get("choices");
    for (std::size_t i = 0; i < choices.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (choices[j] == choices[i]) {
          issues.push_back({ChildPointer(r.At("choices"), i), CompactJson(choices[i]),
                            "duplicate choice (same as choices/" + std::to_string(j) + ")"});
          break;
        }
      }
      variable.choices.push_back(choices[i]);
    }
    return variable;
  }

  if (r.Has("choices")) {
    issues.push_back({r.At("choices"), CompactJson(r.Get("choices")),
                      "only for categorical variables (this one is " +
                          std::string(ToString(variable.kind)) + ")"});
  }
  variable.lower = r.Double("lower", 0.0);
  variable.upper = r.Double("upper", 0.0);
  variable.initial = r.OptionalDouble("initial");
  if (variable.kind == VariableKind::kInteger) {
    for (const char* key : {"lower", "upper", "initial"}) {
      if (r.Has(key) && !IsWhole(r.Get(key).get<double>())) {
        issues.push_back(
            {r.At(key), CompactJson(r.Get(key)), "must be an integer for an integer variable"});
      }
    }
  }
  if (!(variable.lower < variable.upper)) {
    issues.push_back({r.At("upper"), Num(variable.upper),
                      "must be greater than lower (" + Num(variable.lower) + ")"});
  } else if (variable.initial &&
             (*variable.initial < variable.lower || *variable.initial > variable.upper)) {
    issues.push_back({r.At("initial"), Num(*variable.initial),
                      "must be within [lower, upper] = [" + Num(variable.lower) + ", " +
                          Num(variable.upper) + "]"});
  }
  return variable;
}

DesignSpec ParseDesign(const json& object, std::vector<ConfigIssue>& issues) {
  DesignSpec design;
  const json& variables = object.at("variables");
  std::map<std::string, std::size_t> names;
  std::map<std::string, std::size_t> paths;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const std::string pointer = ChildPointer("/design/variables", i);
    design.variables.push_back(ParseVariable(variables[i], pointer, issues));
    const VariableSpec& variable = design.variables.back();
    if (const auto [it, fresh] = names.emplace(variable.name, i); !fresh) {
      issues.push_back({pointer + "/name", CompactJson(variable.name),
                        "duplicate variable name (also /design/variables/" +
                            std::to_string(it->second) + "/name)"});
    } else if (const auto [other, fresh_path] = paths.emplace(variable.path, i); !fresh_path) {
      issues.push_back(
          {pointer + (variables[i].contains("path") ? "/path" : "/name"),
           CompactJson(variable.path),
           "sets the same parameter as /design/variables/" + std::to_string(other->second)});
    }
  }
  return design;
}

SweepSpec ParseSweep(const json& object, std::vector<ConfigIssue>& issues) {
  Reader r(object, "/sweep", issues);
  SweepSpec sweep;
  sweep.method = r.String("method") == "grid" ? SweepMethod::kGrid : SweepMethod::kLatinHypercube;
  sweep.points = r.Int("points", sweep.points);
  sweep.levels = r.Int("levels", sweep.levels);
  sweep.seed = r.Seed("seed", sweep.seed);
  const bool grid = sweep.method == SweepMethod::kGrid;
  for (const char* key : {"points", "seed"}) {
    if (grid && r.Has(key)) {
      issues.push_back({r.At(key), CompactJson(r.Get(key)),
                        "only used by method \"latin_hypercube\" (a grid takes levels)"});
    }
  }
  if (!grid && r.Has("levels")) {
    issues.push_back({r.At("levels"), CompactJson(r.Get("levels")),
                      "only used by method \"grid\" (a Latin hypercube takes points)"});
  }
  return sweep;
}

std::string AlgorithmRule(const std::string& name) {
  if (optimizers::IsGradientAlgorithm(name)) {
    return "is gradient-based, and a DEM objective has no gradient: use a derivative-free "
           "algorithm (LN_*, GN_*)";
  }
  std::string rule = "unknown NLopt algorithm (known:";
  std::vector<std::string> names;
  for (const optimizers::AlgorithmInfo& info : optimizers::SupportedAlgorithms()) {
    names.emplace_back(info.name);
  }
  for (const std::string& known : names) rule += " " + known;
  rule += "; or gp_ei, Interlock's Gaussian-process search)";
  const std::string closest = ClosestName(name, names);
  if (!closest.empty()) rule += "; did you mean \"" + closest + "\"?";
  return rule;
}

SearchSpec ParseSearch(const json& object, const DesignSpec& design,
                       std::vector<ConfigIssue>& issues) {
  Reader r(object, "/search", issues);
  SearchSpec search;
  search.algorithm = r.String("algorithm");
  search.local_algorithm = r.String("local_algorithm");
  search.maxeval = r.Int("maxeval", search.maxeval);
  search.maxtime_s = r.Double("maxtime_s", search.maxtime_s);
  search.xtol_rel = r.Double("xtol_rel", search.xtol_rel);
  search.ftol_rel = r.Double("ftol_rel", search.ftol_rel);
  search.initial_step = r.OptionalDouble("initial_step");
  search.population = r.Int("population", search.population);
  search.seed = r.Seed("seed", search.seed);
  search.batch = r.Int("batch", search.batch);
  search.acquisition = r.String("acquisition", search.acquisition);
  if (r.Has("initial_design")) {
    Reader d(r.Get("initial_design"), r.At("initial_design"), issues);
    search.initial_design.points = d.Int("points", 0);
    search.initial_design.feasible_only = d.Bool("feasible_only", false);
  }

  const bool surrogate = UsesSurrogateSearch(search);
  if (surrogate) {
    // NLopt's stopping rules and step sizes mean nothing to it: refused, not silently ignored.
    for (const char* key :
         {"local_algorithm", "maxtime_s", "xtol_rel", "ftol_rel", "initial_step", "population"}) {
      if (r.Has(key)) {
        issues.push_back({r.At(key), CompactJson(r.Get(key)),
                          std::string("not used by gp_ei (it reads maxeval, seed, batch, "
                                      "acquisition, initial_design and constraints)")});
      }
    }
  } else {
    for (const char* key : {"batch", "acquisition"}) {
      if (r.Has(key)) {
        issues.push_back({r.At(key), CompactJson(r.Get(key)),
                          "only used by algorithm \"gp_ei\" (an NLopt search proposes one "
                          "point at a time)"});
      }
    }
  }
  const optimizers::AlgorithmInfo* info =
      surrogate ? nullptr : optimizers::FindAlgorithm(search.algorithm);
  if (surrogate) {
    // Checked above; the NLopt rules below do not apply.
  } else if (info == nullptr) {
    issues.push_back(
        {r.At("algorithm"), CompactJson(search.algorithm), AlgorithmRule(search.algorithm)});
  } else if (info->needs_local && search.local_algorithm.empty()) {
    issues.push_back(
        {r.At("local_algorithm"), "", "required by " + search.algorithm + " (e.g. \"LN_BOBYQA\")"});
  } else if (!info->needs_local && r.Has("local_algorithm")) {
    issues.push_back({r.At("local_algorithm"), CompactJson(search.local_algorithm),
                      "not used by " + search.algorithm +
                          " (only G_MLSL, G_MLSL_LDS, AUGLAG and AUGLAG_EQ take one)"});
  }
  if (info != nullptr && info->needs_local && !search.local_algorithm.empty()) {
    const optimizers::AlgorithmInfo* local = optimizers::FindAlgorithm(search.local_algorithm);
    if (local == nullptr) {
      issues.push_back({r.At("local_algorithm"), CompactJson(search.local_algorithm),
                        AlgorithmRule(search.local_algorithm)});
    } else if (!local->usable_as_local) {
      issues.push_back({r.At("local_algorithm"), CompactJson(search.local_algorithm),
                        "must be a local algorithm (LN_*), e.g. \"LN_BOBYQA\""});
    }
  }

  if (r.Has("constraints")) {
    const json& constraints = r.Get("constraints");
    if (info != nullptr && !info->inequality_constraints && !constraints.empty()) {
      issues.push_back({r.At("constraints"), CompactJson(constraints),
                        search.algorithm + " does not support inequality constraints; use "
                                           "LN_COBYLA, GN_ISRES, GN_AGS or AUGLAG"});
    }
    for (std::size_t i = 0; i < constraints.size(); ++i) {
      Reader c(constraints[i], ChildPointer(r.At("constraints"), i), issues);
      ConstraintSpec constraint{c.String("metric"), c.OptionalDouble("lower"),
                                c.OptionalDouble("upper")};
      if (constraint.lower && constraint.upper && !(*constraint.lower < *constraint.upper)) {
        issues.push_back({c.At("upper"), Num(*constraint.upper),
                          "must be greater than lower (" + Num(*constraint.lower) + ")"});
      }
      search.constraints.push_back(std::move(constraint));
    }
  }
  if (search.population > 0 && info != nullptr && !info->uses_population) {
    issues.push_back({r.At("population"), std::to_string(search.population),
                      "not used by " + search.algorithm +
                          " (only GN_CRS2_LM, GN_ISRES, GN_ESCH, G_MLSL and G_MLSL_LDS)"});
  }
  if (search.initial_step && *search.initial_step > 1.0) {
    issues.push_back({r.At("initial_step"), Num(*search.initial_step),
                      "must be <= 1 (a fraction of each variable's range)"});
  }
  for (std::size_t i = 0; i < design.variables.size(); ++i) {
    if (design.variables[i].kind != VariableKind::kContinuous) {
      issues.push_back({ChildPointer("/design/variables", i) + "/kind",
                        CompactJson(ToString(design.variables[i].kind)),
                        std::string("only continuous variables can be searched with ") +
                            (surrogate ? "gp_ei" : "NLopt") + "; integer and "
                        "categorical variables are for sweeps"});
    }
  }
  return search;
}

// The confirmation stage (schema-checked already): reference values name every design variable
// and lie within its bounds.
ConfirmSpec ParseConfirm(const json& object, const DesignSpec& design, std::vector<ConfigIssue>& issues) {
  Reader r(object, "/confirm", issues);
  ConfirmSpec confirm;
  confirm.best = r.Int("best", 1);
  confirm.replicates = r.Int("replicates", 0);
  confirm.metric = r.String("metric", "");
  if (r.Has("parameters")) confirm.parameters = object.at("parameters");
  if (!r.Has("references")) return confirm;
  const json& list = object.at("references");
  std::set<std::string> names;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = ChildPointer("/confirm/references", k);
    ReferenceDesignSpec ref;
    ref.name = list[k].at("name").get<std::string>();
    if (!names.insert(ref.name).second) {
      issues.push_back({at + "/name", CompactJson(ref.name), "two references share this name"});
    }
    const json& values = list[k].at("values");
    for (const auto& [key, value] : values.items()) {
      bool known = false;
      for (const VariableSpec& v : design.variables) known = known || v.name == key;
      if (!known) {
        issues.push_back({at + "/values/" + EscapePointerToken(key), CompactJson(value),
                          "no design variable of this name"});
      }
    }
    for (std::size_t i = 0; i < design.variables.size(); ++i) {
      const VariableSpec& v = design.variables[i];
      if (!values.contains(v.name)) {
        issues.push_back({at + "/values", CompactJson(values),
                          "gives no value for the design variable '" + v.name + "'"});
        continue;
      }
      const double x = values.at(v.name).get<double>();
      if (v.kind != VariableKind::kContinuous) {
        issues.push_back({at + "/values/" + EscapePointerToken(v.name), Num(x),
                          "references are for continuous design variables (optimize studies)"});
      } else if (x < v.lower || x > v.upper) {
        issues.push_back({at + "/values/" + EscapePointerToken(v.name), Num(x),
                          "must lie within the variable's bounds [" + Num(v.lower) + ", " +
                              Num(v.upper) + "]"});
      }
      ref.point.push_back(x);
    }
    confirm.references.push_back(std::move(ref));
  }
  return confirm;
}

// Schema issues that leave the document's structure sound: unknown keys only, which the
// rest of the checks can read past as if they were absent.
bool OnlyUnknownKeys(const std::vector<ConfigIssue>& schema_issues) {
  for (const ConfigIssue& i : schema_issues) {
    if (i.pointer.empty() || i.rule.rfind("unknown key", 0) != 0) return false;
  }
  return true;
}

// The document without the members at `issues`' pointers.
json WithoutMembers(json document, const std::vector<ConfigIssue>& issues) {
  for (const ConfigIssue& i : issues) {
    try {
      const json::json_pointer member(i.pointer);
      json& parent = document.at(member.parent_pointer());
      if (parent.is_object()) parent.erase(member.back());
    } catch (const json::exception&) {
      // Already gone with its parent.
    }
  }
  return document;
}

}  // namespace

std::string_view StudySchemaText() { return generated::kStudySchemaJson; }

const SchemaValidator& StudySchemaValidator() {
  // Built on first use and never changed: the schema is part of the program.
  static const SchemaValidator validator(json::parse(StudySchemaText()));
  return validator;
}

StudySpec ParseStudy(const json& document, std::vector<ConfigIssue>& issues) {
  return ParseStudy(document, issues, nullptr);
}

StudySpec ParseStudy(const json& document, std::vector<ConfigIssue>& issues, bool* whole) {
  StudySpec spec;
  if (whole) *whole = true;
  std::vector<ConfigIssue> schema_issues = StudySchemaValidator().Validate(document);
  if (!schema_issues.empty()) {
    issues.insert(issues.end(), schema_issues.begin(), schema_issues.end());
    // A misspelt key breaks no structure: the rest is parsed without it, and every semantic
    // issue comes with it (and, through `whole`, the test's own checks).
    if (OnlyUnknownKeys(schema_issues)) {
      const json pruned = WithoutMembers(document, schema_issues);
      if (StudySchemaValidator().Validate(pruned).empty()) return ParseStudy(pruned, issues, whole);
    }
    if (whole) *whole = false;
    // Still run the semantic checks of the sections in which the schema found nothing, so
    // that every error is reported in one run, not one kind of error per run.
    auto clean = [&](const std::string& key) {
      if (!document.is_object() || !document.contains(key)) return false;
      const std::string pointer = "/" + key;
      for (const ConfigIssue& i : schema_issues) {
        if (i.pointer == pointer || i.pointer.rfind(pointer + "/", 0) == 0) return false;
      }
      return true;
    };
    try {
      DesignSpec design;
      const bool design_ok = clean("design");
      if (design_ok) design = ParseDesign(document.at("design"), issues);
      if (clean("sweep")) ParseSweep(document.at("sweep"), issues);
      // With a design the schema rejected, the search is checked against no variables (the
      // checks that need them wait for the next run).
      if (clean("search")) ParseSearch(document.at("search"), design, issues);
    } catch (const json::exception&) {
      // A section the schema passed but a sibling's error made unreadable: already reported.
    }
    return spec;
  }

  Reader r(document, "", issues);
  spec.name = r.String("name");
  spec.description = r.String("description");
  spec.kind = KindFrom(r.String("kind"));
  spec.test.name = document.at("test").at("name").get<std::string>();
  if (document.at("test").contains("parameters")) {
    spec.test.parameters = document.at("test").at("parameters");
  }
  spec.threads = r.Int("threads", 0);
  CheckSections(document, spec.kind, issues);

  if (document.contains("design")) spec.design = ParseDesign(document.at("design"), issues);
  if (spec.kind == StudyKind::kSweep) spec.sweep = ParseSweep(document.at("sweep"), issues);
  if (spec.kind == StudyKind::kOptimize || spec.kind == StudyKind::kCalibrate) {
    spec.search = ParseSearch(document.at("search"), spec.design, issues);
    if (spec.kind == StudyKind::kCalibrate && UsesSurrogateSearch(spec.search)) {
      issues.push_back({"/search/algorithm", CompactJson(spec.search.algorithm),
                        "is for kind \"optimize\"; a calibration stops at its target, which "
                        "an NLopt algorithm does (e.g. \"LN_BOBYQA\")"});
    }
  }
  if (document.contains("objective") && spec.kind != StudyKind::kCalibrate) {
    Reader o(document.at("objective"), "/objective", issues);
    spec.objective = ObjectiveSpec{o.String("metric"), o.String("sense", "minimize") == "maximize"
                                                           ? ObjectiveSense::kMaximize
                                                           : ObjectiveSense::kMinimize};
  }
  if (spec.kind == StudyKind::kCalibrate) {
    Reader c(document.at("calibrate"), "/calibrate", issues);
    spec.calibrate.metric = c.String("metric");
    spec.calibrate.target = c.Double("target", 0.0);
    spec.calibrate.tolerance_rel = c.Double("tolerance_rel", spec.calibrate.tolerance_rel);
    spec.calibrate.jacobian_step = c.Double("jacobian_step", spec.calibrate.jacobian_step);
    if (c.Has("targets")) {
      spec.calibrate.targets = ParseCalibrationTargets(c.Get("targets"), spec.test, issues);
    } else if (spec.calibrate.target == 0.0) {
      issues.push_back(
          {"/calibrate/target", "0", "must not be 0: tolerance_rel is relative to the target"});
    }
  }
  if (document.contains("confirm") && spec.kind == StudyKind::kOptimize) {
    spec.confirm = ParseConfirm(document.at("confirm"), spec.design, issues);
  }
  if (document.contains("replicates")) {
    Reader rep(document.at("replicates"), "/replicates", issues);
    spec.replicates.count = rep.Int("count", spec.replicates.count);
    spec.replicates.base_seed = rep.Seed("base_seed", spec.replicates.base_seed);
    spec.replicates.common_random_numbers =
        rep.Bool("common_random_numbers", spec.replicates.common_random_numbers);
  }
  CheckPlannedRuns(spec, issues);
  spec.document = document;
  return spec;
}

StudySpec LoadStudyFile(const std::string& path) {
  const LoadedConfig loaded = LoadConfigFile(path);
  std::vector<ConfigIssue> issues;
  StudySpec spec = ParseStudy(loaded.document, issues);
  if (!issues.empty()) throw ConfigError(path, std::move(issues));
  return spec;
}

}  // namespace interlock
