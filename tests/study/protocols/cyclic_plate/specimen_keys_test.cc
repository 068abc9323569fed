// The specimen cache's keys (study/protocols/cyclic_plate/specimen_keys.h) and the record saved with a snapshot.
// A key that changes by accident makes every cached specimen of every study stale (each is
// prepared again, minutes to an hour); one that fails to change with a parameter would load a
// specimen prepared with another value. Both are pinned here.
#include "study/protocols/cyclic_plate/specimen_keys.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "study/config/study_parser.h"
#include "study/protocols/registry.h"
#include "study/runner/prerun_constraints.h"
#include "study/runner/study_design.h"
#include "study/store/sha256.h"
#include "study/protocols/cyclic_plate/cyclic_plate_options.h"
#include "study/virtual_test/interface.h"

namespace interlock::cyclic {
namespace {

using interlock::ConfigIssue;

// A world the record does not look at.
World EmptyWorld() {
  Domain d;
  d.lower = {0.0, 0.0, 0.0};
  d.upper = {1.0, 1.0, 1.0};
  return World(WorldOptions{}, d);
}

// The file stem the cache gives a key (layer_specimen.cc): its SHA-256's first 24 hex digits.
std::string Stem(const std::string& key) { return Sha256Hex(key).substr(0, 24); }

// The specimen of the declaration's defaults (SpecimenSpec itself holds none).
SpecimenSpec DefaultSpec() {
  CyclicPlateOptions o = CyclicPlateOptionSet().Defaults();
  ResolveCyclicPlateOptions(o);
  return SpecimenSpecOf(o);
}

TEST(SpecimenKeys, TheTx190lStudysFirstDesignKeepsTheStemsItsCacheHolds) {
  // configs/optimize-tx190l.json's first initial design point, read as its runs read it. The
  // build before the keys left layer_specimen.cc (6b3bd06) wrote these two lower-lift stems for
  // its seeds 1 and 2 into the study's DIR/specimens; a change here would prepare every cached
  // specimen of every study again.
  const StudySpec study =
      LoadStudyFile(std::string(INTERLOCK_SOURCE_DIR) + "/configs/optimize-tx190l.json");
  const std::unique_ptr<VirtualTest> test = MakeVirtualTest(study.test.name);
  const PrerunConstraints prerun(study, *test);
  const std::vector<double> first = InitialDesign(study, prerun).front();
  std::vector<ConfigIssue> issues;
  CyclicPlateOptions o;
  ASSERT_TRUE(CyclicPlateOptionSet().Read(ParametersAt(study, first), "/test/parameters", &o,
                                          &issues));
  ResolveCyclicPlateOptions(o);
  const SpecimenSpec spec = SpecimenSpecOf(o);
  EXPECT_EQ(Stem(SpecimenBaseKey(spec, 1)), "695bb55d78b9e8efe68c8632");
  EXPECT_EQ(Stem(SpecimenBaseKey(spec, 2)), "a7be79ba70f035699b814f42");
}

TEST(SpecimenKeys, ATwinSharesTheLowerLiftsButNotTheSpecimen) {
  SpecimenSpec grid = DefaultSpec();
  grid.geogrid.bond.normal_stiffness = 1e6;
  SpecimenSpec twin = grid;
  twin.stabilized = false;
  EXPECT_EQ(SpecimenBaseKey(grid, 3), SpecimenBaseKey(twin, 3));
  EXPECT_NE(PreparedSpecimenKey(grid, 3), PreparedSpecimenKey(twin, 3));
  // The geogrid's parameters key the stabilized specimen only.
  SpecimenSpec stiffer = grid;
  stiffer.geogrid.bond.normal_stiffness = 2e6;
  EXPECT_NE(PreparedSpecimenKey(grid, 3), PreparedSpecimenKey(stiffer, 3));
  SpecimenSpec stiffer_twin = stiffer;
  stiffer_twin.stabilized = false;
  EXPECT_EQ(PreparedSpecimenKey(twin, 3), PreparedSpecimenKey(stiffer_twin, 3));
}

TEST(SpecimenKeys, EveryParameterAndTheSeedChangeTheKey) {
  const SpecimenSpec base = DefaultSpec();
  const std::string key = PreparedSpecimenKey(base, 1);
  EXPECT_NE(PreparedSpecimenKey(base, 2), key);
  auto changed = [&](auto&& edit) {
    SpecimenSpec s = base;
    edit(s);
    return PreparedSpecimenKey(s, 1) != key;
  };
  // The last bit of a double counts (keys write doubles as hexadecimal floats).
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.mixture.size_ratio = std::nextafter(2.1, 3.0); }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.mixture.dmax_over_rib = 0.7; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.mixture.fines_mass_fraction = 0.3; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.lifts = 5; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.aggregate.friction = 0.5; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.time_step_safety = 0.45; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.porosity_tolerance = 0.02; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.compaction_porosity = 0.36; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.aggregate.rolling_friction = 0.2; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.aggregate.shear_rotation = ShearRotation::kRotate; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.geogrid.bond.moment_contribution = 0.5; }));
  EXPECT_TRUE(changed([](SpecimenSpec& s) {
    gradation::SieveTable t;
    t.sizes = {0.01, 0.02};
    t.percent_passing = {0.0, 100.0};
    s.sieve = t;
  }));
  // The thread count sets the order of the force sums, so a specimen prepared on two threads is
  // not the one-thread specimen's bits; one thread keeps the key it had before threads were keyed.
  EXPECT_TRUE(changed([](SpecimenSpec& s) { s.threads = 2; }));
}

TEST(SpecimenKeys, TheRecordReadsBackWhatWasSaved) {
  PreparedSpecimen p(EmptyWorld());
  p.lifts = {{1, 120, 0.0, 0.06, 0.38, 0.9}, {2, 121, 0.06, 0.125, 0.39, 1.1}};
  p.surface_height = 0.125;
  p.layer_porosity = 0.372;
  p.geogrid_height = 0.061;
  p.geogrid_spheres = 3060;
  p.geogrid_bonds = 3132;
  p.geogrid_inertia_scale = 7483.0;
  p.surcharge = 5;
  p.surcharge_orientation = Quat{0.5, 0.5, 0.5, 0.5};
  p.simulated_time = 4.2;
  p.prepared_wall_seconds = 612.0;
  p.porosity_before_compaction = 0.39;
  p.porosity_after_compaction = 0.37;
  p.compaction_time = 0.4;
  p.compaction_end = "refusal";
  p.compaction_tries = 2;
  p.settled_match = "matched";
  PreparedSpecimen q(EmptyWorld());
  ReadSpecimenRecord(SpecimenRecordJson(p), q);
  ASSERT_EQ(q.lifts.size(), 2u);
  EXPECT_EQ(q.lifts[1].spheres, 121);
  EXPECT_EQ(q.lifts[1].top, 0.125);
  EXPECT_EQ(q.lifts[0].simulated_time, 0.9);
  EXPECT_EQ(q.layer_porosity, 0.372);
  EXPECT_EQ(q.geogrid_bonds, 3132);
  EXPECT_EQ(q.geogrid_inertia_scale, 7483.0);
  EXPECT_EQ(q.surcharge, 5u);
  EXPECT_EQ(q.surcharge_orientation.y, 0.5);
  EXPECT_EQ(q.prepared_wall_seconds, 612.0);
  EXPECT_EQ(q.compaction_end, "refusal");
  EXPECT_EQ(q.compaction_tries, 2);
  EXPECT_EQ(q.settled_match, "matched");
  // A record cached before the compaction was recorded reads with the defaults.
  nlohmann::json old = SpecimenRecordJson(p);
  old.erase("compaction_end");
  old.erase("compaction_tries");
  ReadSpecimenRecord(old, q);
  EXPECT_EQ(q.compaction_end, "");
  EXPECT_EQ(q.compaction_tries, 1);
}

}  // namespace
}  // namespace interlock::cyclic
