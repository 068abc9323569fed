// SearchOptions::Validate: defaults are valid, every listed algorithm is accepted with what it
// needs, and each bad combination is refused with a message naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "optimizers/nlopt_search.h"
#include "tests/optimizers/test_support.h"

namespace interlock::optimizers {
namespace {

using test::ExpectInvalid;

SearchOptions With(const std::string& algorithm, const std::string& local = "") {
  SearchOptions options;
  options.algorithm = algorithm;
  options.local_algorithm = local;
  return options;
}

TEST(SearchOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(SearchOptions{}.Validate());
  EXPECT_NO_THROW(NloptSearch(SearchOptions{}));
}

TEST(SearchOptions, EveryListedAlgorithmIsAccepted) {
  for (const char* name :
       {"LN_COBYLA", "LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_PRAXIS", "LN_NEWUOA",
        "LN_NEWUOA_BOUND", "GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND", "GN_ORIG_DIRECT",
        "GN_ORIG_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_AGS"}) {
    EXPECT_NO_THROW(With(name).Validate()) << name;
  }
  for (const char* name : {"G_MLSL_LDS", "G_MLSL", "AUGLAG", "AUGLAG_EQ"}) {
    EXPECT_NO_THROW(With(name, "LN_BOBYQA").Validate()) << name;
    EXPECT_NO_THROW(With(name, "LN_COBYLA").Validate()) << name;
  }
  EXPECT_EQ(SupportedAlgorithms().size(), 20u);
  ASSERT_NE(FindAlgorithm("GN_ISRES"), nullptr);
  EXPECT_TRUE(FindAlgorithm("GN_ISRES")->inequality_constraints);
  EXPECT_EQ(FindAlgorithm("LD_MMA"), nullptr);
}

TEST(SearchOptions, RefusesUnknownAndGradientAlgorithms) {
  ExpectInvalid([] { With("LN_COBYLAA").Validate(); }, {"algorithm", "unknown", "LN_COBYLAA"});
  ExpectInvalid([] { With("").Validate(); }, {"algorithm", "unknown"});
  ExpectInvalid([] { With("LD_MMA").Validate(); }, {"algorithm", "LD_MMA", "gradients"});
  ExpectInvalid([] { NloptSearch(With("GD_STOGO")); }, {"algorithm", "GD_STOGO"});
}

TEST(SearchOptions, LocalAlgorithmMissingUnneededOrNotLocal) {
  ExpectInvalid([] { With("G_MLSL_LDS").Validate(); }, {"local_algorithm", "G_MLSL_LDS"});
  ExpectInvalid([] { With("AUGLAG").Validate(); }, {"local_algorithm", "AUGLAG"});
  ExpectInvalid([] { With("LN_COBYLA", "LN_BOBYQA").Validate(); },
                {"local_algorithm", "LN_BOBYQA", "LN_COBYLA"});
  ExpectInvalid([] { With("G_MLSL", "GN_DIRECT").Validate(); }, {"local_algorithm", "GN_DIRECT"});
  ExpectInvalid([] { With("G_MLSL", "LD_LBFGS").Validate(); }, {"local_algorithm", "LD_LBFGS"});
  ExpectInvalid([] { With("AUGLAG", "AUGLAG").Validate(); }, {"local_algorithm"});
  SearchOptions no_local_stop = With("G_MLSL", "LN_BOBYQA");
  no_local_stop.xtol_rel = 0.0;
  no_local_stop.ftol_rel = 0.0;
  ExpectInvalid([&] { no_local_stop.Validate(); }, {"xtol_rel", "ftol_rel", "local search"});
  no_local_stop.ftol_rel = 1e-6;
  EXPECT_NO_THROW(no_local_stop.Validate());
}

TEST(SearchOptions, ConstraintsNeedAnAlgorithmThatTakesThem) {
  for (const char* name :
       {"LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_PRAXIS", "LN_NEWUOA", "LN_NEWUOA_BOUND",
        "GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND", "GN_CRS2_LM", "GN_ESCH"}) {
    ExpectInvalid([&] { With(name).Validate(2); }, {"algorithm", name, "constraints", "LN_COBYLA"});
  }
  ExpectInvalid([] { With("G_MLSL", "LN_COBYLA").Validate(1); }, {"algorithm", "G_MLSL"});
  EXPECT_NO_THROW(With("LN_COBYLA").Validate(3));
  EXPECT_NO_THROW(With("GN_ISRES").Validate(1));
  EXPECT_NO_THROW(With("AUGLAG", "LN_BOBYQA").Validate(1));
  EXPECT_NO_THROW(With("GN_ORIG_DIRECT").Validate(1));
  EXPECT_NO_THROW(With("GN_AGS").Validate(1));
  // AUGLAG_EQ hands inequality constraints to its local algorithm.
  EXPECT_NO_THROW(With("AUGLAG_EQ", "LN_COBYLA").Validate(1));
  ExpectInvalid([] { With("AUGLAG_EQ", "LN_BOBYQA").Validate(1); },
                {"local_algorithm", "AUGLAG_EQ", "LN_BOBYQA", "LN_COBYLA"});
}

TEST(SearchOptions, NumbersOutOfRangeNameTheirField) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const auto bad = [](auto change, std::vector<std::string> fragments) {
    SearchOptions options;
    change(options);
    ExpectInvalid([&] { options.Validate(); }, fragments);
  };
  bad([](SearchOptions& o) { o.maxeval = 0; }, {"maxeval", "0", "positive"});
  bad([](SearchOptions& o) { o.maxeval = -5; }, {"maxeval", "-5"});
  bad([](SearchOptions& o) { o.maxtime_s = -1; }, {"maxtime_s", "-1"});
  bad([nan](SearchOptions& o) { o.maxtime_s = nan; }, {"maxtime_s"});
  bad([](SearchOptions& o) { o.xtol_rel = -1e-3; }, {"xtol_rel", "-0.001"});
  bad([inf](SearchOptions& o) { o.xtol_rel = inf; }, {"xtol_rel"});
  bad([](SearchOptions& o) { o.ftol_rel = -1; }, {"ftol_rel"});
  bad([nan](SearchOptions& o) { o.ftol_rel = nan; }, {"ftol_rel"});
  bad([](SearchOptions& o) { o.initial_step = 0; }, {"initial_step", "(0, 1]"});
  bad([](SearchOptions& o) { o.initial_step = 1.5; }, {"initial_step", "1.5"});
  bad([nan](SearchOptions& o) { o.initial_step = nan; }, {"initial_step"});
  bad([](SearchOptions& o) { o.population = -1; }, {"population", "-1"});
  bad([](SearchOptions& o) { o.population = 20; }, {"population", "LN_COBYLA", "GN_CRS2_LM"});
  bad([](SearchOptions& o) { o.constraint_tolerance = -1e-9; }, {"constraint_tolerance"});
  bad([inf](SearchOptions& o) { o.constraint_tolerance = inf; }, {"constraint_tolerance"});
  SearchOptions population = With("GN_CRS2_LM");
  population.population = 40;
  EXPECT_NO_THROW(population.Validate());
}

}  // namespace
}  // namespace interlock::optimizers
