// NloptSearch against real NLopt runs (no mocks): every accepted algorithm finds the minimum of
// a shifted quadratic, COBYLA stops on an active constraint, exceptions from the objective reach
// the caller, requested stops and roundoff return the best point, and the evaluation budget
// holds for every algorithm.
#include "optimizers/nlopt_search.h"

#include <gtest/gtest.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

using test::Box2d;
using test::ExpectInvalid;

// f(a, b) = (a - 1.3)² + 2 (b + 0.7)², minimum 0 at (1.3, -0.7), inside the box [-5, 5]².
double ShiftedQuadratic(const std::vector<double>& x) {
  return (x[0] - 1.3) * (x[0] - 1.3) + 2.0 * (x[1] + 0.7) * (x[1] + 0.7);
}

// The objective with a record of every point it saw.
struct Recorder {
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  Objective Wrap(Objective f) {
    return [this, f](const std::vector<double>& x) {
      points.push_back(x);
      values.push_back(f(x));
      return values.back();
    };
  }
  bool AllInside(const DesignSpace& space) const {
    return std::all_of(points.begin(), points.end(), [&](const std::vector<double>& p) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!(p[i] >= space.variables[i].lower && p[i] <= space.variables[i].upper)) return false;
      }
      return true;
    });
  }
};

struct AlgorithmCase {
  const char* algorithm;
  const char* local;
  int maxeval;
  double xtol_rel;
  double tolerance;  // on each coordinate of the best point
};

void PrintTo(const AlgorithmCase& c, std::ostream* os) { *os << c.algorithm; }

class EveryAlgorithm : public ::testing::TestWithParam<AlgorithmCase> {};

// Tolerances: local algorithms converge to xtol_rel = 1e-6 well inside 1e-4. The global ones
// run to their budget (xtol_rel = 0: CRS2 with a positive xtol_rel can stop early on one small
// step, 0.15 off for some seeds) and are held to 1e-2, AGS to 3e-2, ESCH (an evolution
// strategy with no local refinement) to 0.15 after 20,000 evaluations; over seeds 1..30 the
// worst errors were DIRECT 4e-10, CRS2 7e-13, ISRES 1.6e-3, AGS 7.9e-3, ESCH 0.088.
TEST_P(EveryAlgorithm, FindsTheShiftedQuadraticMinimum) {
  const AlgorithmCase& c = GetParam();
  SearchOptions options;
  options.algorithm = c.algorithm;
  options.local_algorithm = c.local;
  options.maxeval = c.maxeval;
  options.xtol_rel = c.xtol_rel;
  const DesignSpace space = Box2d();
  Recorder recorder;
  const SearchSummary summary =
      NloptSearch(options).Minimize(recorder.Wrap(ShiftedQuadratic), space, {-3.0, 2.5});
  SCOPED_TRACE(summary.message);
  EXPECT_TRUE(summary.success);
  EXPECT_TRUE(summary.feasible);
  ASSERT_EQ(summary.best_point.size(), 2u);
  EXPECT_NEAR(summary.best_point[0], 1.3, c.tolerance);
  EXPECT_NEAR(summary.best_point[1], -0.7, c.tolerance);
  // The reported value is the objective's at the reported point, the least of all seen.
  EXPECT_EQ(summary.best_value, ShiftedQuadratic(summary.best_point));
  EXPECT_EQ(summary.best_value, *std::min_element(recorder.values.begin(), recorder.values.end()));
  EXPECT_EQ(summary.evaluations, static_cast<int>(recorder.values.size()));
  EXPECT_LE(summary.evaluations, c.maxeval);
  EXPECT_TRUE(recorder.AllInside(space));
  EXPECT_NE(summary.message.find(c.algorithm), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
    Nlopt, EveryAlgorithm,
    ::testing::Values(AlgorithmCase{"LN_COBYLA", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_BOBYQA", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_NELDERMEAD", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_SBPLX", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_PRAXIS", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_NEWUOA_BOUND", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"LN_NEWUOA", "", 500, 1e-6, 1e-4},
                      AlgorithmCase{"GN_DIRECT", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_DIRECT_L", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_DIRECT_L_RAND", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_ORIG_DIRECT", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_ORIG_DIRECT_L", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_AGS", "", 2000, 0.0, 3e-2},
                      AlgorithmCase{"GN_CRS2_LM", "", 2000, 0.0, 1e-2},
                      AlgorithmCase{"GN_ISRES", "", 5000, 0.0, 1e-2},
                      AlgorithmCase{"GN_ESCH", "", 20000, 0.0, 0.15},
                      AlgorithmCase{"G_MLSL_LDS", "LN_BOBYQA", 2000, 1e-6, 1e-2},
                      AlgorithmCase{"G_MLSL", "LN_BOBYQA", 2000, 1e-6, 1e-2},
                      AlgorithmCase{"AUGLAG", "LN_BOBYQA", 500, 1e-6, 1e-4},
                      AlgorithmCase{"AUGLAG_EQ", "LN_COBYLA", 500, 1e-6, 1e-4}),
    [](const ::testing::TestParamInfo<AlgorithmCase>& info) {
      return std::string(info.param.algorithm);
    });

// The budget holds for every algorithm, including the population methods whose first
// population (ISRES: 20·(n+1) = 60 points) is larger than the budget.
TEST(NloptSearch, MaxevalIsHonouredByEveryAlgorithm) {
  for (const AlgorithmInfo& info : SupportedAlgorithms()) {
    SearchOptions options;
    options.algorithm = std::string(info.name);
    if (info.needs_local) options.local_algorithm = "LN_NELDERMEAD";
    options.maxeval = 37;
    options.xtol_rel = 1e-12;
    int calls = 0;
    const SearchSummary summary = NloptSearch(options).Minimize(
        [&calls](const std::vector<double>& x) {
          ++calls;
          return ShiftedQuadratic(x);
        },
        Box2d());
    SCOPED_TRACE(summary.message);
    EXPECT_EQ(summary.evaluations, calls);
    EXPECT_LE(calls, 37);
    EXPECT_GT(calls, 0);
    EXPECT_TRUE(summary.success);
    if (info.global) {
      EXPECT_EQ(summary.termination, Termination::kMaxevalReached);
    }
  }
}

// The summary's line names the best value as the caller describes it; unset, as "value <v>".
TEST(NloptSearch, TheSummaryLineNamesTheBestValueAsTheCallerDescribesIt) {
  SearchOptions options;
  options.maxeval = 20;
  const SearchSummary plain = NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {0.0, 0.0});
  EXPECT_NE(plain.message.find(fmt::format("; best value {} at [", plain.best_value)),
            std::string::npos)
      << plain.message;
  options.describe_value = [](double v) { return fmt::format("height {:.3g} mm", 1e3 * v); };
  const SearchSummary named = NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {0.0, 0.0});
  EXPECT_NE(named.message.find(fmt::format("; best height {:.3g} mm at [", 1e3 * named.best_value)),
            std::string::npos)
      << named.message;
}

TEST(NloptSearch, CobylaStopsOnAnActiveConstraint) {
  // a + b >= 1, i.e. c(x) = 1 - a - b <= 0 cuts off the free minimum (1.3, -0.7). On the line
  // a + b = 1 the minimum of f satisfies a - 1.3 = 2 (b + 0.7): b = -1.7/3, a = 1 + 1.7/3.
  const Constraint half_plane = [](const std::vector<double>& x) { return 1.0 - x[0] - x[1]; };
  for (const char* algorithm : {"LN_COBYLA", "AUGLAG", "AUGLAG_EQ"}) {
    SearchOptions options;
    options.algorithm = algorithm;
    if (options.algorithm == "AUGLAG") options.local_algorithm = "LN_BOBYQA";
    if (options.algorithm == "AUGLAG_EQ") options.local_algorithm = "LN_COBYLA";
    options.maxeval = 2000;
    options.xtol_rel = 1e-8;
    options.constraint_tolerance = 1e-8;
    const SearchSummary summary =
        NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {3.0, 3.0}, {half_plane});
    SCOPED_TRACE(summary.message);
    EXPECT_TRUE(summary.success);
    EXPECT_TRUE(summary.feasible);
    EXPECT_NEAR(summary.best_point[0], 1.0 + 1.7 / 3.0, 1e-3);
    EXPECT_NEAR(summary.best_point[1], -1.7 / 3.0, 1e-3);
    EXPECT_LE(half_plane(summary.best_point), 1e-8);         // feasible
    EXPECT_NEAR(half_plane(summary.best_point), 0.0, 1e-4);  // on the boundary
    EXPECT_EQ(summary.max_constraint, half_plane(summary.best_point));
  }
}

// The global algorithms that take constraints, held to 5e-2 (worst over seeds 1..30: ISRES
// below 1e-2, ORIG_DIRECT_L 1.7e-2, AGS 4.4e-3).
TEST(NloptSearch, GlobalAlgorithmsRespectAConstraint) {
  for (const char* algorithm : {"GN_ISRES", "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L", "GN_AGS"}) {
    SearchOptions options;
    options.algorithm = algorithm;
    options.maxeval = options.algorithm == "GN_ISRES" ? 8000 : 2000;
    options.xtol_rel = 0.0;
    const Constraint half_plane = [](const std::vector<double>& x) { return 1.0 - x[0] - x[1]; };
    const SearchSummary summary =
        NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {}, {half_plane});
    SCOPED_TRACE(summary.message);
    EXPECT_TRUE(summary.success);
    EXPECT_TRUE(summary.feasible);
    EXPECT_LE(half_plane(summary.best_point), 1e-8);
    EXPECT_NEAR(summary.best_point[0], 1.0 + 1.7 / 3.0, 5e-2);
    EXPECT_NEAR(summary.best_point[1], -1.7 / 3.0, 5e-2);
  }
}

TEST(NloptSearch, InfeasibleProblemReportsLeastViolation) {
  SearchOptions options;
  options.maxeval = 300;
  // a >= 10 cannot hold in [-5, 5]: the best is the least violation, at a = 5.
  const Constraint impossible = [](const std::vector<double>& x) { return 10.0 - x[0]; };
  const SearchSummary summary =
      NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {}, {impossible});
  SCOPED_TRACE(summary.message);
  EXPECT_FALSE(summary.feasible);
  EXPECT_FALSE(summary.success);
  EXPECT_NEAR(summary.best_point[0], 5.0, 1e-6);
  EXPECT_NEAR(summary.max_constraint, 5.0, 1e-6);
  EXPECT_NE(summary.message.find("no feasible point"), std::string::npos);
}

TEST(NloptSearch, PointsAreClippedToTheBounds) {
  // Minimum at a = 7, outside [-5, 5]: the search must end on the bound, never evaluating past.
  const DesignSpace space = Box2d();
  for (const char* algorithm : {"LN_COBYLA", "LN_PRAXIS", "LN_NELDERMEAD"}) {
    SearchOptions options;
    options.algorithm = algorithm;
    options.maxeval = 500;
    Recorder recorder;
    const SearchSummary summary =
        NloptSearch(options).Minimize(recorder.Wrap([](const std::vector<double>& x) {
          return (x[0] - 7.0) * (x[0] - 7.0) + x[1] * x[1];
        }),
                                      space);
    SCOPED_TRACE(summary.message);
    EXPECT_TRUE(recorder.AllInside(space));
    EXPECT_NEAR(summary.best_point[0], 5.0, 1e-3);
  }
}

TEST(NloptSearch, MaximizeReportsTheFunctionsOwnValue) {
  SearchOptions options;
  options.algorithm = "LN_BOBYQA";
  const SearchSummary summary = NloptSearch(options).Maximize(
      [](const std::vector<double>& x) { return 3.0 - ShiftedQuadratic(x); }, Box2d());
  SCOPED_TRACE(summary.message);
  EXPECT_TRUE(summary.success);
  EXPECT_NEAR(summary.best_value, 3.0, 1e-8);
  EXPECT_NEAR(summary.best_point[0], 1.3, 1e-4);
}

struct DemRunFailed : std::exception {
  const char* what() const noexcept override { return "DEM run 5 exploded: overlap 0.8"; }
};

TEST(NloptSearch, ObjectiveExceptionPropagatesWithTypeAndMessage) {
  for (const AlgorithmInfo& info : SupportedAlgorithms()) {
    SearchOptions options;
    options.algorithm = std::string(info.name);
    if (info.needs_local) options.local_algorithm = "LN_COBYLA";
    int calls = 0;
    const Objective failing = [&calls](const std::vector<double>& x) {
      if (++calls == 5) throw DemRunFailed();
      return ShiftedQuadratic(x);
    };
    try {
      NloptSearch(options).Minimize(failing, Box2d());
      ADD_FAILURE() << info.name << ": no exception";
    } catch (const DemRunFailed& e) {
      EXPECT_STREQ(e.what(), "DEM run 5 exploded: overlap 0.8");
    }
    // The search ended at the throw: the objective was not called again.
    EXPECT_EQ(calls, 5) << info.name;
  }
  // A standard exception keeps its type and message too, also from a constraint.
  SearchOptions options;
  int calls = 0;
  const Constraint failing = [&calls](const std::vector<double>&) -> double {
    if (++calls == 3) throw std::out_of_range("gradation sieve 19 mm missing");
    return -1.0;
  };
  try {
    NloptSearch(options).Minimize(ShiftedQuadratic, Box2d(), {}, {failing});
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "gradation sieve 19 mm missing");
  }
}

TEST(NloptSearch, NanObjectiveIsADomainError) {
  const Objective nan_at_third = [calls = 0](const std::vector<double>& x) mutable {
    return ++calls == 3 ? std::nan("") : ShiftedQuadratic(x);
  };
  try {
    NloptSearch(SearchOptions{}).Minimize(nan_at_third, Box2d());
    ADD_FAILURE() << "no exception";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
}

TEST(NloptSearch, StopSearchReturnsTheBestPointSeen) {
  for (const char* algorithm : {"LN_COBYLA", "GN_CRS2_LM"}) {
    SearchOptions options;
    options.algorithm = algorithm;
    Recorder recorder;
    const Objective inner = recorder.Wrap(ShiftedQuadratic);
    const SearchSummary summary = NloptSearch(options).Minimize(
        [&](const std::vector<double>& x) {
          if (recorder.values.size() == 10) throw StopSearch("wall-clock budget of the study");
          return inner(x);
        },
        Box2d());
    SCOPED_TRACE(summary.message);
    EXPECT_EQ(summary.termination, Termination::kForcedStop);
    EXPECT_STREQ(TerminationName(summary.termination), "forced stop");
    EXPECT_TRUE(summary.success);
    EXPECT_EQ(summary.evaluations, 10);
    ASSERT_EQ(recorder.values.size(), 10u);
    const auto best = std::min_element(recorder.values.begin(), recorder.values.end());
    EXPECT_EQ(summary.best_value, *best);
    EXPECT_EQ(summary.best_point, recorder.points[best - recorder.values.begin()]);
    EXPECT_NE(summary.message.find("wall-clock budget"), std::string::npos);
  }
}

TEST(NloptSearch, RoundoffLimitedIsAResultWithTheBestPoint) {
  // With no tolerance at all, BOBYQA shrinks its trust region until NLopt reports
  // NLOPT_ROUNDOFF_LIMITED (nlopt::roundoff_limited in the C++ API); COBYLA on f + 1 goes on
  // until it proposes a NaN point (NLopt 2.7.1), which the adapter also reports as roundoff.
  struct Case {
    const char* algorithm;
    double offset;
  };
  for (const Case c : {Case{"LN_BOBYQA", 0.0}, Case{"LN_COBYLA", 1.0}}) {
    SearchOptions options;
    options.algorithm = c.algorithm;
    options.xtol_rel = 0.0;
    options.ftol_rel = 0.0;
    options.maxeval = 5000;
    Recorder recorder;
    const SearchSummary summary =
        NloptSearch(options).Minimize(recorder.Wrap([&c](const std::vector<double>& x) {
          return c.offset + ShiftedQuadratic(x);
        }),
                                      Box2d());
    SCOPED_TRACE(summary.message);
    EXPECT_EQ(summary.termination, Termination::kRoundoffLimited);
    EXPECT_STREQ(TerminationName(summary.termination), "roundoff limited");
    EXPECT_TRUE(summary.success);
    EXPECT_LT(summary.evaluations, 5000);
    EXPECT_NEAR(summary.best_point[0], 1.3, 1e-6);
    EXPECT_NEAR(summary.best_point[1], -0.7, 1e-6);
    EXPECT_EQ(summary.best_value,
              *std::min_element(recorder.values.begin(), recorder.values.end()));
  }
}

TEST(NloptSearch, MaxtimeEndsTheSearch) {
  SearchOptions options;
  options.algorithm = "GN_CRS2_LM";
  options.maxeval = 1'000'000;
  options.xtol_rel = 0.0;
  options.maxtime_s = 0.05;
  const auto start = std::chrono::steady_clock::now();
  const SearchSummary summary = NloptSearch(options).Minimize(
      [](const std::vector<double>& x) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return ShiftedQuadratic(x);
      },
      Box2d());
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SCOPED_TRACE(summary.message);
  EXPECT_EQ(summary.termination, Termination::kMaxtimeReached);
  EXPECT_TRUE(summary.success);
  EXPECT_LT(elapsed, 2.0);
  EXPECT_GE(summary.elapsed_s, 0.05);
}

TEST(NloptSearch, StochasticAlgorithmsAreDeterministicPerSeed) {
  for (const AlgorithmInfo& info : SupportedAlgorithms()) {
    if (!info.stochastic) continue;
    SearchOptions options;
    options.algorithm = std::string(info.name);
    if (info.needs_local) options.local_algorithm = "LN_NELDERMEAD";
    options.maxeval = 300;
    options.seed = 11;
    const SearchSummary first = NloptSearch(options).Minimize(ShiftedQuadratic, Box2d());
    const SearchSummary again = NloptSearch(options).Minimize(ShiftedQuadratic, Box2d());
    EXPECT_EQ(first.best_point, again.best_point) << info.name;
    EXPECT_EQ(first.evaluations, again.evaluations) << info.name;
    // PRAXIS and DIRECT_L_RAND draw little (directions, ties) and may end on the same point.
    if (info.name == "LN_PRAXIS" || info.name == "GN_DIRECT_L_RAND") continue;
    options.seed = 12;
    const SearchSummary other = NloptSearch(options).Minimize(ShiftedQuadratic, Box2d());
    EXPECT_NE(first.best_point, other.best_point) << info.name;
  }
}

TEST(NloptSearch, RefusesBadProblems) {
  const NloptSearch search{SearchOptions{}};
  ExpectInvalid([&] { search.Minimize(ShiftedQuadratic, DesignSpace{}); }, {"no variables"});
  ExpectInvalid(
      [&] {
        search.Minimize(ShiftedQuadratic, Box2d(), {6.0, 0.0});
      },
      {"initial point", "'a'", "6"});
  ExpectInvalid([&] { search.Minimize(ShiftedQuadratic, Box2d(), {0.0}); }, {"1 coordinates"});
  ExpectInvalid([&] { search.Minimize(Objective{}, Box2d()); }, {"objective"});
  ExpectInvalid([&] { search.Minimize(ShiftedQuadratic, Box2d(), {}, {Constraint{}}); },
                {"constraints[0]"});
  DesignSpace discrete = Box2d();
  discrete.variables.push_back(test::Integer("layers", 1, 4));
  ExpectInvalid([&] { search.Minimize(ShiftedQuadratic, discrete); }, {"'layers'", "integer"});
  SearchOptions bobyqa;
  bobyqa.algorithm = "LN_BOBYQA";
  const Constraint c = [](const std::vector<double>& x) { return x[0]; };
  ExpectInvalid([&] { NloptSearch(bobyqa).Minimize(ShiftedQuadratic, Box2d(), {}, {c}); },
                {"algorithm", "LN_BOBYQA", "constraints"});
  // What only NLopt can check (it depends on the dimension) still arrives as invalid_argument.
  SearchOptions small_population;
  small_population.algorithm = "GN_CRS2_LM";
  small_population.population = 2;
  ExpectInvalid([&] { NloptSearch(small_population).Minimize(ShiftedQuadratic, Box2d()); },
                {"GN_CRS2_LM", "population 2"});
}

TEST(NloptSearch, TerminationNames) {
  EXPECT_STREQ(TerminationName(Termination::kXtolReached), "xtol_rel reached");
  EXPECT_STREQ(TerminationName(Termination::kFtolReached), "ftol_rel reached");
  EXPECT_STREQ(TerminationName(Termination::kMaxevalReached), "maxeval reached");
  EXPECT_STREQ(TerminationName(Termination::kMaxtimeReached), "maxtime reached");
  EXPECT_STREQ(TerminationName(Termination::kSuccess), "success");
  EXPECT_STREQ(TerminationName(Termination::kFailure), "failure");
}

}  // namespace
}  // namespace interlock::optimizers
