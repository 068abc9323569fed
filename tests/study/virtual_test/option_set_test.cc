// The typed-options framework (study/virtual_test/option_set.h, typed_virtual_test.h): one
// declaration reads, validates, documents and records a test's options.
#include "study/virtual_test/option_set.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "study/virtual_test/typed_interface.h"

namespace interlock {
namespace {

struct Grid {
  double radius_multiplier;
  std::string product;
  bool operator==(const Grid&) const = default;
};

struct Options {
  double velocity;
  double damping;
  std::optional<double> gauge;
  int samples;
  bool to_failure;
  std::string function;
  std::string label;
  std::vector<double> x;
  Grid geogrid;
  nlohmann::json table;
  bool operator==(const Options&) const = default;
};

const OptionSet<Grid>& GridSet() {
  static const OptionSet<Grid> set =
      OptionSet<Grid>("a geogrid")
          .Number("radius_multiplier", &Grid::radius_multiplier, "1", 1.14,
                  OptionRange::OpenClosed(0, 1000), "lambda")
          .String("product", &Grid::product, "TX190L", {"TX130S", "TX140", "TX190L"},
                  "built-in product");
  return set;
}

const OptionSet<Options>& Set() {
  static const OptionSet<Options> set =
      OptionSet<Options>("a test")
          .Number("velocity", &Options::velocity, "m/s", 0.05, OptionRange::Positive(),
                  "grip speed")
          .Number("damping", &Options::damping, "1", 0.7, OptionRange::HalfOpen(0, 1),
                  "local damping")
          .OptionalNumber("gauge", &Options::gauge, "m", "the rib length",
                          OptionRange::OpenClosed(0, 10), "gauge length")
          .Integer("samples", &Options::samples, "", 200, 10, 100000, "curve points")
          .Boolean("to_failure", &Options::to_failure, false, "pull until a bond breaks")
          .String("function", &Options::function, "sphere", {"sphere", "rosenbrock"}, "f")
          .String("label", &Options::label, "", {}, "free text")
          .NumberList("x", &Options::x, "m", OptionRange::Closed(-5, 5), "the point")
          .Object("geogrid", &Options::geogrid, GridSet(), "the grid")
          .Json("table", &Options::table, "a raw table",
                [](const nlohmann::json& v, const std::string& pointer,
                   std::vector<ConfigIssue>* issues) {
                  if (!v.is_array()) issues->push_back({pointer, v.dump(), "must be an array"});
                })
          .Rule([](const Options& o, const std::string& pointer, std::vector<ConfigIssue>* i) {
            if (o.to_failure && o.samples < 100) {
              i->push_back({pointer + "/samples", std::to_string(o.samples),
                            "must be at least 100 with to_failure"});
            }
          });
  return set;
}

std::vector<ConfigIssue> Issues(const nlohmann::json& p) {
  std::vector<ConfigIssue> issues;
  Options o;
  const bool ok = Set().Read(p, "/test/parameters", &o, &issues);
  EXPECT_EQ(ok, issues.empty());
  return issues;
}

std::string Dump(const std::vector<ConfigIssue>& issues) {
  std::string s;
  for (const ConfigIssue& i : issues) s += i.ToString() + "\n";
  return s;
}

TEST(OptionSet, DefaultsComeFromTheDeclaration) {
  const Options d = Set().Defaults();
  EXPECT_EQ(d.velocity, 0.05);
  EXPECT_EQ(d.damping, 0.7);
  EXPECT_FALSE(d.gauge.has_value());
  EXPECT_EQ(d.samples, 200);
  EXPECT_FALSE(d.to_failure);
  EXPECT_EQ(d.function, "sphere");
  EXPECT_TRUE(d.x.empty());
  EXPECT_EQ(d.geogrid.radius_multiplier, 1.14);
  EXPECT_EQ(d.geogrid.product, "TX190L");
  EXPECT_TRUE(d.table.is_null());
  Options read;
  EXPECT_TRUE(Set().Read(nlohmann::json::object(), "", &read, nullptr));
  EXPECT_EQ(read, d);
}

TEST(OptionSet, ReadsGivenValues) {
  Options o;
  ASSERT_TRUE(Set().Read({{"velocity", 2.0},
                          {"gauge", 0.1},
                          {"samples", 300},
                          {"to_failure", true},
                          {"function", "rosenbrock"},
                          {"x", {1, -2.5}},
                          {"geogrid", {{"radius_multiplier", 5}}},
                          {"table", {1, 2}}},
                         "", &o, nullptr));
  EXPECT_EQ(o.velocity, 2.0);
  EXPECT_EQ(o.gauge, 0.1);
  EXPECT_EQ(o.samples, 300);
  EXPECT_TRUE(o.to_failure);
  EXPECT_EQ(o.function, "rosenbrock");
  EXPECT_EQ(o.x, (std::vector<double>{1, -2.5}));
  EXPECT_EQ(o.geogrid.radius_multiplier, 5.0);
  EXPECT_EQ(o.geogrid.product, "TX190L");
  EXPECT_EQ(o.table, nlohmann::json({1, 2}));
}

TEST(OptionSet, EveryKindOfIssueIsReportedInOnePass) {
  const auto issues = Issues({{"velocity", "fast"},
                              {"damping", 1.0},
                              {"gauge", 0.0},
                              {"samples", 2.5},
                              {"to_failure", 1},
                              {"function", "spher"},
                              {"label", 3},
                              {"x", {1, "a", 7}},
                              {"geogrid", {{"radius_multiplier", -3}, {"prodct", "TX140"}}},
                              {"table", 3},
                              {"velocty", 1}});
  const std::vector<ConfigIssue> expected = {
      {"/test/parameters/damping", "1.0", "must be in [0, 1)"},
      {"/test/parameters/function", "\"spher\"",
       "must be one of [\"sphere\", \"rosenbrock\"] (did you mean 'sphere'?)"},
      {"/test/parameters/gauge", "0.0", "must be in (0, 10]"},
      {"/test/parameters/geogrid/prodct", "\"TX140\"",
       "unknown key (allowed: product, radius_multiplier)"},
      {"/test/parameters/geogrid/radius_multiplier", "-3", "must be in (0, 1000]"},
      {"/test/parameters/label", "3", "must be a string"},
      {"/test/parameters/samples", "2.5", "must be an integer in [10, 100000]"},
      {"/test/parameters/table", "3", "must be an array"},
      {"/test/parameters/to_failure", "1", "must be true or false"},
      {"/test/parameters/velocity", "\"fast\"", "must be a number"},
      {"/test/parameters/velocty", "1",
       "unknown key (allowed: damping, function, gauge, geogrid, label, samples, table, "
       "to_failure, velocity, x)"},
      {"/test/parameters/x/1", "\"a\"", "must be a number"},
      {"/test/parameters/x/2", "7", "must be in [-5, 5]"},
  };
  ASSERT_EQ(issues.size(), expected.size()) << Dump(issues);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(issues[i].pointer, expected[i].pointer) << i;
    EXPECT_EQ(issues[i].value, expected[i].value) << i;
    EXPECT_EQ(issues[i].rule, expected[i].rule) << i;
  }
}

TEST(OptionSet, BoundsOpenAndClosed) {
  EXPECT_EQ(Issues({{"velocity", 0}}).at(0).rule, "must be > 0");
  EXPECT_TRUE(Issues({{"velocity", 1e-300}}).empty());
  EXPECT_TRUE(Issues({{"damping", 0}}).empty());
  EXPECT_TRUE(Issues({{"gauge", 10}}).empty());
  EXPECT_TRUE(Issues({{"samples", 10}}).empty());
  EXPECT_EQ(Issues({{"samples", 9}}).size(), 1u);
  EXPECT_EQ(Issues({{"samples", 100001}}).size(), 1u);
  EXPECT_EQ(Issues({{"samples", 18446744073709551615ull}}).size(), 1u);
  EXPECT_EQ(Issues({{"samples", -1}}).size(), 1u);
  EXPECT_EQ(OptionRange::NonNegative().Text(), "must be >= 0");
  EXPECT_EQ(OptionRange::Open(0, 1).Text(), "must be in (0, 1)");
  EXPECT_EQ(OptionRange::OpenClosed(0, 1e20).Text(), "must be in (0, 1e+20]");
  EXPECT_FALSE(OptionRange::Any().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(OptionRange::Any().Contains(std::nan("")));
  EXPECT_TRUE(OptionRange::Any().Contains(-1e308));
}

TEST(OptionSet, NotAnObject) {
  const auto issues = Issues(3);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/test/parameters");
  EXPECT_EQ(issues[0].rule, "must be an object");
  const auto nested = Issues({{"geogrid", 2}});
  ASSERT_EQ(nested.size(), 1u);
  EXPECT_EQ(nested[0].pointer, "/test/parameters/geogrid");
}

TEST(OptionSet, RulesRunOnlyWhenEveryFieldIsValid) {
  const auto rule = Issues({{"to_failure", true}, {"samples", 50}});
  ASSERT_EQ(rule.size(), 1u);
  EXPECT_EQ(rule[0].pointer, "/test/parameters/samples");
  EXPECT_EQ(rule[0].rule, "must be at least 100 with to_failure");
  // With another issue, the rule (which would read a default in its place) stays quiet.
  EXPECT_EQ(Issues({{"to_failure", true}, {"samples", 50}, {"velocity", -1}}).size(), 1u);
}

TEST(OptionSet, InvalidFieldsKeepTheirDefaults) {
  Options o;
  EXPECT_FALSE(Set().Read({{"velocity", -1}, {"samples", 300}}, "", &o, nullptr));
  EXPECT_EQ(o.velocity, 0.05);
  EXPECT_EQ(o.samples, 300);
}

TEST(OptionSet, ToJsonRoundTrips) {
  Options o;
  ASSERT_TRUE(Set().Read({{"velocity", 0.1 + 0.2},
                          {"x", {1e-17, 3}},
                          {"geogrid", {{"product", "TX140"}}},
                          {"table", nlohmann::json::array({{{"a", 1}}})}},
                         "", &o, nullptr));
  const nlohmann::json j = Set().ToJson(o);
  // Every field, defaults filled in; a computed default still unset is null.
  EXPECT_EQ(j.size(), Set().infos().size());
  EXPECT_EQ(j.at("damping"), 0.7);
  EXPECT_TRUE(j.at("gauge").is_null());
  EXPECT_EQ(j.at("geogrid").at("radius_multiplier"), 1.14);
  Options back;
  ASSERT_TRUE(Set().Read(j, "", &back, nullptr)) << j.dump();
  EXPECT_EQ(back, o);
  EXPECT_EQ(Set().ToJson(back), j);
  o.gauge = 0.25;
  ASSERT_TRUE(Set().Read(Set().ToJson(o), "", &back, nullptr));
  EXPECT_EQ(back, o);
}

TEST(OptionSet, JsonSchemaShape) {
  const nlohmann::json s = Set().JsonSchema();
  EXPECT_EQ(s.at("type"), "object");
  EXPECT_EQ(s.at("additionalProperties"), false);
  const nlohmann::json& p = s.at("properties");
  EXPECT_EQ(p.at("velocity").at("type"), "number");
  EXPECT_EQ(p.at("velocity").at("exclusiveMinimum"), 0.0);
  EXPECT_FALSE(p.at("velocity").contains("minimum"));
  EXPECT_FALSE(p.at("velocity").contains("maximum"));
  EXPECT_EQ(p.at("velocity").at("default"), 0.05);
  EXPECT_NE(p.at("velocity").at("description").get<std::string>().find("[m/s]"),
            std::string::npos);
  EXPECT_EQ(p.at("damping").at("minimum"), 0.0);
  EXPECT_EQ(p.at("damping").at("exclusiveMaximum"), 1.0);
  EXPECT_FALSE(p.at("gauge").contains("default"));
  EXPECT_NE(p.at("gauge").at("description").get<std::string>().find("the rib length"),
            std::string::npos);
  EXPECT_EQ(p.at("samples").at("type"), "integer");
  EXPECT_EQ(p.at("samples").at("minimum"), 10);
  EXPECT_EQ(p.at("samples").at("maximum"), 100000);
  EXPECT_EQ(p.at("to_failure").at("type"), "boolean");
  EXPECT_EQ(p.at("function").at("enum"), nlohmann::json({"sphere", "rosenbrock"}));
  EXPECT_FALSE(p.at("label").contains("enum"));
  EXPECT_EQ(p.at("x").at("items").at("maximum"), 5.0);
  EXPECT_EQ(p.at("geogrid").at("type"), "object");
  EXPECT_EQ(p.at("geogrid").at("additionalProperties"), false);
  EXPECT_EQ(p.at("geogrid").at("properties").at("radius_multiplier").at("maximum"), 1000.0);
  EXPECT_EQ(p.at("geogrid").at("default").at("product"), "TX190L");
}

TEST(OptionSet, FindByPointer) {
  ASSERT_NE(Set().Find("/velocity"), nullptr);
  EXPECT_EQ(Set().Find("/velocity")->unit, "m/s");
  const OptionInfo* lambda = Set().Find("/geogrid/radius_multiplier");
  ASSERT_NE(lambda, nullptr);
  EXPECT_EQ(lambda->name, "radius_multiplier");
  EXPECT_EQ(lambda->range.upper, 1000.0);
  EXPECT_EQ(Set().Find("/x/1")->name, "x");
  EXPECT_EQ(Set().Find("/geogrid")->type, OptionType::kObject);
  EXPECT_EQ(Set().Find("/nothing"), nullptr);
  EXPECT_EQ(Set().Find("/geogrid/nothing"), nullptr);
  EXPECT_EQ(Set().Find("/velocity/0"), nullptr);
  EXPECT_EQ(Set().Find("velocity"), nullptr);
}

struct Counted {
  std::optional<int> n;
};

TEST(OptionSet, OptionalInteger) {
  static const OptionSet<Counted> set = OptionSet<Counted>("counted").OptionalInteger(
      "n", &Counted::n, "", "the product's", 2, 10, "spheres");
  Counted c;
  ASSERT_TRUE(set.Read(nlohmann::json::object(), "", &c, nullptr));
  EXPECT_FALSE(c.n.has_value());
  EXPECT_TRUE(set.ToJson(c).at("n").is_null());
  ASSERT_TRUE(set.Read({{"n", 4}}, "", &c, nullptr));
  EXPECT_EQ(c.n, 4);
  std::vector<ConfigIssue> issues;
  EXPECT_FALSE(set.Read({{"n", 11}}, "", &c, &issues));
  EXPECT_EQ(issues.at(0).rule, "must be an integer in [2, 10]");
  EXPECT_EQ(set.JsonSchema().at("properties").at("n").at("maximum"), 10);
}

struct Point {
  std::vector<double> x;
};

TEST(OptionSet, IndexedNumbers) {
  static const OptionSet<Point> set = OptionSet<Point>("point").IndexedNumbers(
      "x", &Point::x, "m", OptionRange::Closed(-5, 5), "one coordinate per key");
  Point p;
  ASSERT_TRUE(set.Read({{"x1", 2}, {"x0", 1}, {"x2", 3}}, "", &p, nullptr));
  EXPECT_EQ(p.x, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(set.ToJson(p), nlohmann::json({{"x0", 1.0}, {"x1", 2.0}, {"x2", 3.0}}));
  Point back;
  ASSERT_TRUE(set.Read(set.ToJson(p), "", &back, nullptr));
  EXPECT_EQ(back.x, p.x);
  std::vector<ConfigIssue> issues;
  EXPECT_FALSE(set.Read({{"x0", 1}, {"x2", 3}}, "/p", &p, &issues));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/p/x1");
  issues.clear();
  EXPECT_FALSE(set.Read({{"x0", 9}, {"x01", 1}, {"y", 1}}, "/p", &p, &issues));
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].pointer, "/p/x01");
  EXPECT_EQ(issues[0].rule, "unknown key (allowed: x0, x1, ...)");
  EXPECT_EQ(issues[2].pointer, "/p/x0");
  EXPECT_EQ(issues[2].rule, "must be in [-5, 5]");
  EXPECT_NE(set.Find("/x7"), nullptr);
  EXPECT_EQ(set.Find("/x07"), nullptr);
  EXPECT_TRUE(set.JsonSchema().at("patternProperties").contains("^x(0|[1-9][0-9]*)$"));
}

struct Flat {
  double speed;
  Grid grid;
};

TEST(OptionSet, IncludeReadsANestedSetAtTheSameLevel) {
  static const OptionSet<Flat> set =
      OptionSet<Flat>("flat")
          .Number("speed", &Flat::speed, "m/s", 1.0, OptionRange::Positive(), "speed")
          .Include(&Flat::grid, GridSet());
  Flat f;
  ASSERT_TRUE(set.Read({{"speed", 2}, {"radius_multiplier", 5}}, "", &f, nullptr));
  EXPECT_EQ(f.grid.radius_multiplier, 5.0);
  EXPECT_EQ(f.grid.product, "TX190L");
  std::vector<ConfigIssue> issues;
  EXPECT_FALSE(set.Read({{"radius_multiplier", -3}}, "/p", &f, &issues));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/p/radius_multiplier");
  EXPECT_NE(set.Find("/radius_multiplier"), nullptr);
  EXPECT_EQ(set.ToJson(f).at("product"), "TX190L");
}

TEST(OptionSet, DescribeTextListsEveryOption) {
  const std::string text = Set().DescribeText();
  EXPECT_NE(text.find("a test"), std::string::npos);
  EXPECT_NE(text.find("geogrid.radius_multiplier"), std::string::npos) << text;
  EXPECT_NE(text.find("in (0, 1000]"), std::string::npos) << text;
  EXPECT_NE(text.find("one of sphere, rosenbrock"), std::string::npos) << text;
  EXPECT_NE(text.find("the rib length"), std::string::npos) << text;
}

TEST(OptionSet, ANameDeclaredTwiceIsAProgrammingError) {
  EXPECT_THROW(OptionSet<Grid>("twice")
                   .Number("a", &Grid::radius_multiplier, "", 1, OptionRange::Any(), "")
                   .Number("a", &Grid::radius_multiplier, "", 1, OptionRange::Any(), ""),
               std::logic_error);
}

// A typed test: Run() refuses invalid options, never running the default in their place.
class EchoTest : public TypedVirtualTest<Options> {
 public:
  std::string name() const override { return "echo"; }
  std::vector<std::string> Metrics() const override { return {"velocity"}; }
  const OptionSet<Options>& Declaration() const override { return Set(); }
  void Resolve(Options& o) const override {
    if (!o.gauge) o.gauge = 2.0 * o.velocity;
  }
  std::vector<ConfigIssue> CheckWith(const Options& o, const nlohmann::json&,
                                     const std::string& pointer) const override {
    if (*o.gauge > 1.0) return {{pointer + "/velocity", "", "makes the gauge too long"}};
    return {};
  }
  TestOutcome RunWith(const Options& o, std::uint64_t) const override {
    TestOutcome out;
    out.metrics["velocity"] = o.velocity;
    out.metrics["gauge"] = *o.gauge;
    return out;
  }
  std::map<std::string, double> EstimateWith(const Options& o) const override {
    return {{"estimated_cost", o.velocity}};
  }
};

TEST(TypedVirtualTest, RunRefusesInvalidOptions) {
  const EchoTest test;
  const TestOutcome bad = test.Run({{"velocity", -3}, {"samples", 1}}, 1);
  EXPECT_EQ(bad.status, EvaluationStatus::kFailed);
  EXPECT_EQ(bad.message.rfind(kBadInputPrefix, 0), 0u) << bad.message;
  EXPECT_NE(bad.message.find("/test/parameters/velocity = -3: must be > 0"), std::string::npos)
      << bad.message;
  EXPECT_NE(bad.message.find("/test/parameters/samples = 1"), std::string::npos) << bad.message;
  EXPECT_TRUE(bad.metrics.empty());
  const TestOutcome good = test.Run({{"velocity", 0.25}}, 1);
  EXPECT_EQ(good.status, EvaluationStatus::kOk);
  EXPECT_EQ(good.metrics.at("velocity"), 0.25);
  EXPECT_EQ(good.metrics.at("gauge"), 0.5);  // resolved before the run
  // What CheckWith refuses, the run refuses too.
  const TestOutcome together = test.Run({{"velocity", 1}}, 1);
  EXPECT_EQ(together.status, EvaluationStatus::kFailed);
  EXPECT_NE(together.message.find("makes the gauge too long"), std::string::npos)
      << together.message;
}

TEST(TypedVirtualTest, CheckEstimateAndResolvedParameters) {
  const EchoTest test;
  EXPECT_TRUE(test.Check({{"velocity", 0.25}}, "/p").empty());
  const auto issues = test.Check({{"velocity", -1}, {"function", "abc"}}, "/p");
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].pointer, "/p/function");
  EXPECT_EQ(issues[1].pointer, "/p/velocity");
  const auto together = test.Check({{"velocity", 1}}, "/p");  // gauge 2 > 1
  ASSERT_EQ(together.size(), 1u);
  EXPECT_EQ(together[0].rule, "makes the gauge too long");
  EXPECT_EQ(test.Estimate({{"velocity", 0.5}}).at("estimated_cost"), 0.5);
  EXPECT_TRUE(test.Estimate({{"velocity", -1}}).empty());
  EXPECT_EQ(test.option_set(), &Set());
  const nlohmann::json resolved = test.ResolvedParameters({{"velocity", 0.25}});
  EXPECT_EQ(resolved.at("gauge"), 0.5);
  EXPECT_EQ(resolved.at("samples"), 200);
  EXPECT_EQ(test.MetricInfos().at(0).name, "velocity");
}

}  // namespace
}  // namespace interlock
