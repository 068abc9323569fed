// ParseStudy: the study schema and the semantic rules, each rule with a document that breaks
// it and the pointer the issue must carry; valid documents per kind parse into the expected
// spec values.
#include <gtest/gtest.h>

#include "study/config/study_parser.h"

namespace interlock {
namespace {

using nlohmann::json;

json Optimize() {
  return json::parse(R"({
    "name": "tx190l-rib-calibration", "kind": "optimize",
    "test": {"name": "analytic", "parameters": {"function": "rosenbrock", "noise_std": 0.0}},
    "design": {"variables": [
      {"name": "dmax_over_rib", "lower": 0.3, "upper": 1.0, "initial": 0.5},
      {"name": "fines", "kind": "continuous", "lower": 0.0, "upper": 0.2,
       "path": "/test/parameters/gradation/fines"}]},
    "search": {"algorithm": "LN_COBYLA", "maxeval": 50, "maxtime_s": 3600, "xtol_rel": 1e-4,
               "ftol_rel": 1e-6, "initial_step": 0.1, "seed": 7,
               "initial_design": {"method": "latin_hypercube", "points": 8},
               "constraints": [{"metric": "particle_count", "upper": 200000}]},
    "objective": {"metric": "rut_at_n", "sense": "maximize"},
    "replicates": {"count": 3, "base_seed": 11, "common_random_numbers": false},
    "threads": 2
  })");
}

json Sweep() {
  return json::parse(R"({
    "name": "s", "kind": "sweep",
    "test": {"name": "cyclic_plate"},
    "design": {"variables": [
      {"name": "layers", "kind": "integer", "lower": 1, "upper": 4},
      {"name": "grid", "kind": "categorical", "choices": ["TX190L", "none"]}]},
    "sweep": {"method": "latin_hypercube", "points": 12, "seed": 3}
  })");
}

json Calibrate() {
  return json::parse(R"({
    "name": "c", "kind": "calibrate", "test": {"name": "rib_tensile"},
    "design": {"variables": [{"name": "kn", "lower": 1e6, "upper": 1e9}]},
    "search": {"algorithm": "G_MLSL_LDS", "local_algorithm": "LN_BOBYQA", "population": 4},
    "calibrate": {"metric": "stiffness_at_0p5pct", "target": 451000.0}
  })");
}

std::vector<ConfigIssue> IssuesOf(const json& document) {
  std::vector<ConfigIssue> issues;
  ParseStudy(document, issues);
  return issues;
}

std::string List(const std::vector<ConfigIssue>& issues) {
  std::string text;
  for (const ConfigIssue& issue : issues) text += "  " + issue.ToString() + "\n";
  return text;
}

// Exactly one issue, at `pointer`, whose rule contains `words`.
void ExpectOneIssue(const json& document, const std::string& pointer, const std::string& words) {
  const std::vector<ConfigIssue> issues = IssuesOf(document);
  ASSERT_EQ(issues.size(), 1u) << List(issues);
  EXPECT_EQ(issues[0].pointer, pointer) << List(issues);
  EXPECT_NE(issues[0].rule.find(words), std::string::npos) << List(issues);
}

TEST(StudySchema, EmbeddedTextParsesAndBuildsAValidator) {
  EXPECT_EQ(json::parse(StudySchemaText()).at("title"), "Interlock study");
  EXPECT_NO_THROW(StudySchemaValidator());
}

TEST(ParseStudy, OptimizeDocumentGivesTheExpectedSpec) {
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(Optimize(), issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_EQ(spec.name, "tx190l-rib-calibration");
  EXPECT_EQ(spec.kind, StudyKind::kOptimize);
  EXPECT_EQ(spec.test.name, "analytic");
  EXPECT_EQ(spec.test.parameters.at("function"), "rosenbrock");
  ASSERT_EQ(spec.design.variables.size(), 2u);
  const VariableSpec& v = spec.design.variables[0];
  EXPECT_EQ(v.name, "dmax_over_rib");
  EXPECT_EQ(v.kind, VariableKind::kContinuous);
  EXPECT_EQ(v.lower, 0.3);
  EXPECT_EQ(v.upper, 1.0);
  ASSERT_TRUE(v.initial.has_value());
  EXPECT_EQ(*v.initial, 0.5);
  EXPECT_EQ(v.path, "/test/parameters/dmax_over_rib");
  EXPECT_EQ(spec.design.variables[1].path, "/test/parameters/gradation/fines");
  EXPECT_FALSE(spec.design.variables[1].initial.has_value());
  EXPECT_EQ(spec.search.algorithm, "LN_COBYLA");
  EXPECT_EQ(spec.search.local_algorithm, "");
  EXPECT_EQ(spec.search.maxeval, 50);
  EXPECT_EQ(spec.search.maxtime_s, 3600.0);
  EXPECT_EQ(spec.search.xtol_rel, 1e-4);
  EXPECT_EQ(spec.search.ftol_rel, 1e-6);
  EXPECT_EQ(spec.search.initial_step, 0.1);
  EXPECT_EQ(spec.search.seed, 7u);
  EXPECT_EQ(spec.search.initial_design.points, 8);
  ASSERT_EQ(spec.search.constraints.size(), 1u);
  EXPECT_EQ(spec.search.constraints[0].metric, "particle_count");
  EXPECT_EQ(spec.search.constraints[0].upper, 200000.0);
  EXPECT_FALSE(spec.search.constraints[0].lower.has_value());
  ASSERT_TRUE(spec.objective.has_value());
  EXPECT_EQ(spec.objective->metric, "rut_at_n");
  EXPECT_EQ(spec.objective->sense, ObjectiveSense::kMaximize);
  EXPECT_EQ(spec.replicates.count, 3);
  EXPECT_EQ(spec.replicates.base_seed, 11u);
  EXPECT_FALSE(spec.replicates.common_random_numbers);
  EXPECT_EQ(spec.threads, 2);
  EXPECT_EQ(spec.document, Optimize());
}

TEST(ParseStudy, SweepDocumentGivesTheExpectedSpec) {
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(Sweep(), issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_EQ(spec.kind, StudyKind::kSweep);
  EXPECT_TRUE(spec.test.parameters.is_object());
  EXPECT_TRUE(spec.test.parameters.empty());
  EXPECT_EQ(spec.sweep.method, SweepMethod::kLatinHypercube);
  EXPECT_EQ(spec.sweep.points, 12);
  EXPECT_EQ(spec.sweep.seed, 3u);
  EXPECT_EQ(spec.design.variables[0].kind, VariableKind::kInteger);
  EXPECT_EQ(spec.design.variables[1].kind, VariableKind::kCategorical);
  EXPECT_EQ(spec.design.variables[1].choices, (std::vector<json>{"TX190L", "none"}));
  EXPECT_FALSE(spec.objective.has_value());
  // Defaults where the document says nothing.
  EXPECT_EQ(spec.replicates.count, 1);
  EXPECT_EQ(spec.replicates.base_seed, 1u);
  EXPECT_TRUE(spec.replicates.common_random_numbers);
  EXPECT_EQ(spec.threads, 0);
}

TEST(ParseStudy, CalibrateAndSingleDocuments) {
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(Calibrate(), issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_EQ(spec.kind, StudyKind::kCalibrate);
  EXPECT_EQ(spec.calibrate.metric, "stiffness_at_0p5pct");
  EXPECT_EQ(spec.calibrate.target, 451000.0);
  EXPECT_EQ(spec.calibrate.tolerance_rel, 0.01);
  EXPECT_EQ(spec.search.local_algorithm, "LN_BOBYQA");
  EXPECT_EQ(spec.search.population, 4);
  EXPECT_EQ(spec.search.maxeval, 100);

  const StudySpec single = ParseStudy(
      json::parse(R"({"name": "one", "kind": "single", "test": {"name": "analytic"}})"), issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_EQ(single.kind, StudyKind::kSingle);
  EXPECT_TRUE(single.design.variables.empty());
}

// --- schema-level rules -------------------------------------------------------------------

TEST(ParseStudy, RequiredTopLevelKeys) {
  const std::vector<ConfigIssue> issues = IssuesOf(json::object());
  ASSERT_EQ(issues.size(), 3u) << List(issues);
  EXPECT_EQ(issues[0].pointer, "/name");
  EXPECT_EQ(issues[1].pointer, "/kind");
  EXPECT_EQ(issues[2].pointer, "/test");
}

TEST(ParseStudy, EmptyNameAndUnknownKind) {
  json d = Optimize();
  d["name"] = "";
  ExpectOneIssue(d, "/name", "must not be empty");
  d = Optimize();
  d["kind"] = "optimise";
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_EQ(issues.size(), 1u) << List(issues);
  EXPECT_EQ(issues[0].rule,
            "must be one of [\"single\", \"sweep\", \"optimize\", \"calibrate\"]; did you mean "
            "\"optimize\"?");
}

TEST(ParseStudy, UnknownKeysAreNeverIgnored) {
  json d = Optimize();
  d["search"]["max_eval"] = 10;
  ExpectOneIssue(d, "/search/max_eval", "did you mean 'maxeval'?");
  d = Optimize();
  d["design"]["variables"][0]["uper"] = 2;
  ExpectOneIssue(d, "/design/variables/0/uper", "unknown key");
  d = Optimize();
  d["thread"] = 1;
  ExpectOneIssue(d, "/thread", "did you mean 'threads'?");
}

TEST(ParseStudy, UnknownTestName) {
  json d = Optimize();
  d["test"]["name"] = "rib_tensil";
  ExpectOneIssue(d, "/test/name", "did you mean \"rib_tensile\"?");
}

TEST(ParseStudy, KindRequiresItsSections) {
  json d = Optimize();
  d.erase("search");
  d.erase("objective");
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_EQ(issues.size(), 2u) << List(issues);
  EXPECT_EQ(issues[0].pointer, "/search");
  EXPECT_EQ(issues[1].pointer, "/objective");
  d = Sweep();
  d.erase("sweep");
  ExpectOneIssue(d, "/sweep", "required key 'sweep' is missing");
  d = Calibrate();
  d.erase("calibrate");
  ExpectOneIssue(d, "/calibrate", "required key 'calibrate' is missing");
}

TEST(ParseStudy, MissingBoundsAndChoices) {
  json d = Optimize();
  d["design"]["variables"][0].erase("upper");
  ExpectOneIssue(d, "/design/variables/0/upper", "required key 'upper' is missing");
  d = Sweep();
  d["design"]["variables"][1].erase("choices");
  ExpectOneIssue(d, "/design/variables/1/choices", "required key 'choices' is missing");
  d = Sweep();
  d["design"]["variables"][1]["choices"] = json::array();
  ExpectOneIssue(d, "/design/variables/1/choices", "must have at least 1 item");
}

TEST(ParseStudy, NumericRangesFromTheSchema) {
  json d = Optimize();
  d["search"]["maxeval"] = 0;
  ExpectOneIssue(d, "/search/maxeval", "must be >= 1");
  d = Optimize();
  d["replicates"]["count"] = 0;
  ExpectOneIssue(d, "/replicates/count", "must be >= 1");
  d = Optimize();
  d["threads"] = -1;
  ExpectOneIssue(d, "/threads", "must be >= 0");
  d = Optimize();
  d["search"]["maxeval"] = 2.5;
  ExpectOneIssue(d, "/search/maxeval", "must be an integer");
}

TEST(ParseStudy, AllSchemaIssuesAtOnce) {
  json d = Optimize();
  d["name"] = "";
  d["threads"] = "all";
  d["search"]["maxeval"] = 0;
  d["objective"]["sense"] = "min";
  d["design"]["variables"][1]["name"] = "2fines";
  EXPECT_EQ(IssuesOf(d).size(), 5u) << List(IssuesOf(d));
}

// --- semantic rules -----------------------------------------------------------------------

TEST(ParseStudy, LowerMustBeBelowUpper) {
  json d = Optimize();
  d["design"]["variables"][0]["upper"] = 0.2;
  d["design"]["variables"][0].erase("initial");
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_EQ(issues.size(), 1u) << List(issues);
  EXPECT_EQ(issues[0].ToString(),
            "/design/variables/0/upper = 0.2: must be greater than lower (0.3)");
  d["design"]["variables"][0]["upper"] = 0.3;
  ExpectOneIssue(d, "/design/variables/0/upper", "must be greater than lower");
}

TEST(ParseStudy, InitialWithinBounds) {
  json d = Optimize();
  d["design"]["variables"][0]["initial"] = 1.5;
  ExpectOneIssue(d, "/design/variables/0/initial", "must be within [lower, upper] = [0.3, 1.0]");
  d["design"]["variables"][0]["initial"] = 0.3;  // bounds are inclusive
  EXPECT_TRUE(IssuesOf(d).empty()) << List(IssuesOf(d));
}

TEST(ParseStudy, CategoricalHasNoBounds) {
  json d = Sweep();
  d["design"]["variables"][1]["lower"] = 0;
  d["design"]["variables"][1]["upper"] = 1;
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_EQ(issues.size(), 2u) << List(issues);
  EXPECT_EQ(issues[0].pointer, "/design/variables/1/lower");
  EXPECT_EQ(issues[1].pointer, "/design/variables/1/upper");
  EXPECT_NE(issues[0].rule.find("categorical"), std::string::npos);
}

TEST(ParseStudy, ChoicesOnlyForCategoricalAndUnique) {
  json d = Sweep();
  d["design"]["variables"][0]["choices"] = {1, 2};
  ExpectOneIssue(d, "/design/variables/0/choices", "only for categorical variables");
  d = Sweep();
  d["design"]["variables"][1]["choices"] = {"TX190L", "none", "TX190L"};
  ExpectOneIssue(d, "/design/variables/1/choices/2", "duplicate choice");
}

TEST(ParseStudy, IntegerBoundsAreIntegers) {
  json d = Sweep();
  d["design"]["variables"][0]["lower"] = 0.5;
  ExpectOneIssue(d, "/design/variables/0/lower", "must be an integer");
  d = Sweep();
  d["design"]["variables"][0]["upper"] = 4.0;  // integral float is fine
  EXPECT_TRUE(IssuesOf(d).empty()) << List(IssuesOf(d));
}

TEST(ParseStudy, DuplicateVariableNamesAndPaths) {
  json d = Optimize();
  d["design"]["variables"][1]["name"] = "dmax_over_rib";
  ExpectOneIssue(d, "/design/variables/1/name",
                 "duplicate variable name (also /design/variables/0/name)");
  d = Optimize();
  d["design"]["variables"][1]["path"] = "/test/parameters/dmax_over_rib";
  ExpectOneIssue(d, "/design/variables/1/path", "same parameter as /design/variables/0");
  d = Optimize();
  d["design"]["variables"][1]["path"] = "/threads";
  ExpectOneIssue(d, "/design/variables/1/path", "/test/parameters/");
}

TEST(ParseStudy, UnknownAndGradientAlgorithms) {
  json d = Optimize();
  d["search"]["algorithm"] = "LN_COBILA";
  ExpectOneIssue(d, "/search/algorithm", "did you mean \"LN_COBYLA\"?");
  d["search"]["algorithm"] = "LD_MMA";
  ExpectOneIssue(d, "/search/algorithm", "gradient-based");
}

TEST(ParseStudy, KnownDerivativeFreeAlgorithmsAreAccepted) {
  for (const char* algorithm :
       {"LN_COBYLA", "LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_PRAXIS", "LN_NEWUOA_BOUND",
        "GN_DIRECT", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_AGS"}) {
    json d = Optimize();
    d["search"]["algorithm"] = algorithm;
    d["search"].erase("constraints");
    EXPECT_TRUE(IssuesOf(d).empty()) << algorithm << "\n" << List(IssuesOf(d));
  }
  for (const char* algorithm : {"G_MLSL_LDS", "G_MLSL", "AUGLAG"}) {
    json d = Optimize();
    d["search"]["algorithm"] = algorithm;
    d["search"]["local_algorithm"] = "LN_BOBYQA";
    d["search"].erase("constraints");
    EXPECT_TRUE(IssuesOf(d).empty()) << algorithm << "\n" << List(IssuesOf(d));
  }
}

TEST(ParseStudy, LocalAlgorithmExactlyWhereTaken) {
  json d = Calibrate();
  d["search"].erase("local_algorithm");
  ExpectOneIssue(d, "/search/local_algorithm", "required by G_MLSL_LDS");
  d = Optimize();
  d["search"]["local_algorithm"] = "LN_BOBYQA";
  ExpectOneIssue(d, "/search/local_algorithm", "not used by LN_COBYLA");
  d = Calibrate();
  d["search"]["local_algorithm"] = "GN_DIRECT";
  ExpectOneIssue(d, "/search/local_algorithm", "must be a local algorithm");
  d = Calibrate();
  d["search"]["local_algorithm"] = "LN_BOBYQ";
  ExpectOneIssue(d, "/search/local_algorithm", "did you mean \"LN_BOBYQA\"?");
}

TEST(ParseStudy, ConstraintsNeedAnAlgorithmThatSupportsThem) {
  for (const char* algorithm : {"LN_COBYLA", "GN_ISRES", "GN_AGS"}) {
    json d = Optimize();
    d["search"]["algorithm"] = algorithm;
    EXPECT_TRUE(IssuesOf(d).empty()) << algorithm << "\n" << List(IssuesOf(d));
  }
  json d = Optimize();
  d["search"]["algorithm"] = "AUGLAG";
  d["search"]["local_algorithm"] = "LN_BOBYQA";
  EXPECT_TRUE(IssuesOf(d).empty()) << List(IssuesOf(d));
  d = Optimize();
  d["search"]["algorithm"] = "LN_BOBYQA";
  ExpectOneIssue(d, "/search/constraints", "does not support inequality constraints");
}

TEST(ParseStudy, ConstraintShape) {
  json d = Optimize();
  d["search"]["constraints"][0].erase("upper");
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].pointer.rfind("/search/constraints/0", 0), 0u) << List(issues);
  d = Optimize();
  d["search"]["constraints"][0]["lower"] = 300000;
  ExpectOneIssue(d, "/search/constraints/0/upper", "must be greater than lower");
}

TEST(ParseStudy, OnlyContinuousVariablesInASearch) {
  json d = Optimize();
  d["design"]["variables"][1] =
      json::parse(R"({"name": "grid", "kind": "categorical", "choices": ["a"]})");
  ExpectOneIssue(d, "/design/variables/1/kind", "only continuous variables");
  d = Optimize();
  d["design"]["variables"][1] =
      json::parse(R"({"name": "n", "kind": "integer", "lower": 1, "upper": 3})");
  ExpectOneIssue(d, "/design/variables/1/kind", "only continuous variables");
}

TEST(ParseStudy, PopulationOnlyWhereUsed) {
  json d = Optimize();
  d["search"]["population"] = 20;
  ExpectOneIssue(d, "/search/population", "not used by LN_COBYLA");
  d["search"]["algorithm"] = "GN_ISRES";
  EXPECT_TRUE(IssuesOf(d).empty()) << List(IssuesOf(d));
}

// gp_ei (Interlock's Gaussian-process search) with only the options it reads.
json GpEi() {
  json d = Optimize();
  d["search"] = json::parse(R"({"algorithm": "gp_ei", "maxeval": 20, "seed": 3, "batch": 4,
                                "acquisition": "ei",
                                "initial_design": {"method": "latin_hypercube", "points": 6},
                                "constraints": [{"metric": "x_norm_estimate", "upper": 1.5}]})");
  return d;
}

TEST(ParseStudy, GpEiIsAcceptedWithItsOptions) {
  std::vector<ConfigIssue> issues;
  const StudySpec spec = ParseStudy(GpEi(), issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_TRUE(UsesSurrogateSearch(spec.search));
  EXPECT_EQ(spec.search.maxeval, 20);
  EXPECT_EQ(spec.search.batch, 4);
  EXPECT_EQ(spec.search.acquisition, "ei");
  EXPECT_EQ(spec.search.seed, 3u);
  EXPECT_EQ(spec.search.initial_design.points, 6);
  ASSERT_EQ(spec.search.constraints.size(), 1u);
  // Defaults: one point at a time (the same on every machine) and the noise-aware criterion.
  json d = GpEi();
  d["search"].erase("batch");
  d["search"].erase("acquisition");
  const StudySpec defaults = ParseStudy(d, issues);
  ASSERT_TRUE(issues.empty()) << List(issues);
  EXPECT_EQ(defaults.search.batch, 1);
  EXPECT_EQ(defaults.search.acquisition, "augmented_ei");
}

TEST(ParseStudy, GpEiRefusesNloptOptions) {
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, json>>{{"local_algorithm", "LN_BOBYQA"},
                                                 {"maxtime_s", 60},
                                                 {"xtol_rel", 1e-3},
                                                 {"ftol_rel", 1e-3},
                                                 {"initial_step", 0.1},
                                                 {"population", 8}}) {
    json d = GpEi();
    d["search"][key] = value;
    ExpectOneIssue(d, "/search/" + key, "not used by gp_ei");
  }
}

TEST(ParseStudy, GpEiOptionsAreRefusedForNlopt) {
  json d = Optimize();
  d["search"]["batch"] = 2;
  ExpectOneIssue(d, "/search/batch", "only used by algorithm \"gp_ei\"");
  d = Optimize();
  d["search"]["acquisition"] = "ei";
  ExpectOneIssue(d, "/search/acquisition", "only used by algorithm \"gp_ei\"");
}

TEST(ParseStudy, GpEiBadValuesAndKinds) {
  json d = GpEi();
  d["search"]["acquisition"] = "ucb";
  EXPECT_FALSE(IssuesOf(d).empty());
  EXPECT_EQ(IssuesOf(d).front().pointer, "/search/acquisition") << List(IssuesOf(d));
  d = GpEi();
  d["search"]["batch"] = 0;
  EXPECT_EQ(IssuesOf(d).front().pointer, "/search/batch") << List(IssuesOf(d));
  d = GpEi();
  d["design"]["variables"][1] =
      json::parse(R"({"name": "n", "kind": "integer", "lower": 1, "upper": 3})");
  ExpectOneIssue(d, "/design/variables/1/kind", "only continuous variables can be searched with gp_ei");
  d = Calibrate();
  d["search"] = json::parse(R"({"algorithm": "gp_ei", "maxeval": 10})");
  ExpectOneIssue(d, "/search/algorithm", "is for kind \"optimize\"");
  // An unknown name still lists gp_ei among the choices.
  d = Optimize();
  d["search"]["algorithm"] = "gp_eii";
  ExpectOneIssue(d, "/search/algorithm", "gp_ei");
}

TEST(ParseStudy, InitialStepIsAFractionOfTheRange) {
  json d = Optimize();
  d["search"]["initial_step"] = 2.0;
  ExpectOneIssue(d, "/search/initial_step", "must be <= 1");
  d["search"]["initial_step"] = 0;
  ExpectOneIssue(d, "/search/initial_step", "must be > 0");
}

TEST(ParseStudy, SweepOptionsMatchTheMethod) {
  json d = Sweep();
  d["sweep"]["method"] = "grid";
  const std::vector<ConfigIssue> issues = IssuesOf(d);
  ASSERT_EQ(issues.size(), 2u) << List(issues);
  EXPECT_EQ(issues[0].pointer, "/sweep/points");
  EXPECT_EQ(issues[1].pointer, "/sweep/seed");
  d = Sweep();
  d["sweep"]["levels"] = 3;
  ExpectOneIssue(d, "/sweep/levels", "only used by method \"grid\"");
}

TEST(ParseStudy, SectionsAKindDoesNotUseAreErrors) {
  json d = Sweep();
  d["search"] = {{"algorithm", "LN_COBYLA"}};
  ExpectOneIssue(d, "/search", "not used by a 'sweep' study");
  d = Calibrate();
  d["objective"] = {{"metric", "x"}};
  ExpectOneIssue(d, "/objective", "misfit");
  d = json::parse(R"({"name": "one", "kind": "single", "test": {"name": "analytic"},
                      "design": {"variables": [{"name": "x", "lower": 0, "upper": 1}]}})");
  ExpectOneIssue(d, "/design", "not used by a 'single' study");
}

TEST(ParseStudy, CalibrationTargetMustNotBeZero) {
  json d = Calibrate();
  d["calibrate"]["target"] = 0.0;
  ExpectOneIssue(d, "/calibrate/target", "relative to the target");
}

TEST(ParseStudy, OutOfRangeIntegersAreIssuesNotOverflow) {
  json d = Optimize();
  d["search"]["maxeval"] = 1e12;
  ExpectOneIssue(d, "/search/maxeval", "must be <= 1000000");
}

TEST(ParseStudy, AllSemanticIssuesAtOnce) {
  json d = Optimize();
  d["design"]["variables"][0]["upper"] = 0.1;             // lower >= upper
  d["design"]["variables"][1]["name"] = "dmax_over_rib";  // duplicate name
  d["search"]["algorithm"] = "LN_BOBYQA";                 // constraints unsupported
  d["search"]["population"] = 3;                          // not used
  EXPECT_EQ(IssuesOf(d).size(), 4u) << List(IssuesOf(d));
}

TEST(LoadStudyFile, ThrowsConfigErrorWithAllIssues) {
  EXPECT_THROW(LoadStudyFile("/nonexistent.json"), ConfigError);
}

}  // namespace
}  // namespace interlock
