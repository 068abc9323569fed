// The geogrid options every geogrid test shares (study/protocols/shared/geogrid_specimen.h).
#include "study/protocols/shared/geogrid_specimen.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace interlock {
namespace {

std::vector<ConfigIssue> Issues(const nlohmann::json& p, const std::string& at = "/p") {
  std::vector<ConfigIssue> issues;
  GeogridOptions o;
  GeogridOptionSet().Read(p, at, &o, &issues);
  return issues;
}

GeogridSpecimen SpecimenOf(const nlohmann::json& p) {
  GeogridOptions o;
  EXPECT_TRUE(GeogridOptionSet().Read(p, "", &o, nullptr)) << p.dump();
  return MakeGeogridSpecimen(o);
}

TEST(GeogridOptions, DefaultsAreTheProductsOwn) {
  const GeogridSpecimen s = SpecimenOf(nlohmann::json::object());
  const geogrid::GeogridProduct& tx190l = geogrid::FindProduct("TX190L");
  EXPECT_EQ(s.product.name, "TX190L");
  EXPECT_EQ(s.product.radius_multiplier, tx190l.radius_multiplier);
  EXPECT_EQ(s.product.spheres_per_rib, tx190l.spheres_per_rib);
  const BondProperties estimate =
      geogrid::BondPropertiesFor(tx190l, geogrid::DeriveMicromechanics(tx190l));
  EXPECT_EQ(s.bond.normal_stiffness, estimate.normal_stiffness);
  EXPECT_EQ(s.bond.tensile_strength, estimate.tensile_strength);
  EXPECT_EQ(s.bond.bending_yield_stress, estimate.tensile_strength);
  EXPECT_EQ(s.material.contact.friction, 0.5);
}

TEST(GeogridOptions, OverridesAndTheirIssues) {
  const GeogridSpecimen s = SpecimenOf({{"radius_multiplier", 5},
                                        {"bond_normal_stiffness_factor", 2},
                                        {"bond_bending_yield_stress", 0}});
  EXPECT_EQ(s.bond.radius_multiplier, 5.0);
  EXPECT_EQ(s.bond.normal_stiffness,
            2.0 * SpecimenOf({{"radius_multiplier", 5}}).bond.normal_stiffness);
  EXPECT_EQ(s.bond.bending_yield_stress, std::numeric_limits<double>::infinity());
  const auto lambda = Issues({{"radius_multiplier", -3}});
  ASSERT_EQ(lambda.size(), 1u);
  EXPECT_EQ(lambda[0].pointer, "/p/radius_multiplier");
  EXPECT_EQ(lambda[0].rule, "must be in (0, 1000]");
  const auto name = Issues({{"product", "TX190"}});
  ASSERT_EQ(name.size(), 1u);
  EXPECT_NE(name[0].rule.find("did you mean 'TX190L'?"), std::string::npos) << name[0].rule;
  const auto both = Issues({{"bond_normal_stiffness", 1e9}, {"bond_normal_stiffness_factor", 2}});
  ASSERT_EQ(both.size(), 1u);
  EXPECT_EQ(both[0].pointer, "/p/bond_normal_stiffness_factor");
  EXPECT_NE(both[0].rule.find("not both"), std::string::npos);
}

TEST(GeogridOptions, NestedUnderAKeyThePointerNamesIt) {
  struct Outer {
    GeogridOptions geogrid;
  };
  static const OptionSet<Outer> set =
      OptionSet<Outer>("outer").Object("geogrid", &Outer::geogrid, GeogridOptionSet(), "grid");
  std::vector<ConfigIssue> issues;
  Outer o;
  EXPECT_FALSE(set.Read({{"geogrid", {{"radius_multiplier", -3}}}}, "/test/parameters", &o,
                        &issues));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].pointer, "/test/parameters/geogrid/radius_multiplier");
  EXPECT_NE(set.Find("/geogrid/radius_multiplier"), nullptr);
}

TEST(GeogridOptions, ResolvedOptionsReadBackToTheSameSpecimen) {
  for (const nlohmann::json& p :
       {nlohmann::json::object(), nlohmann::json{{"product", "TX140"}, {"spheres_per_rib", 40}},
        nlohmann::json{{"bond_normal_stiffness_factor", 3}, {"bond_tensile_strength", 2e6}}}) {
    GeogridOptions o;
    ASSERT_TRUE(GeogridOptionSet().Read(p, "", &o, nullptr));
    const GeogridSpecimen before = MakeGeogridSpecimen(o);
    ResolveGeogridOptions(o);
    const nlohmann::json resolved = GeogridOptionSet().ToJson(o);
    EXPECT_FALSE(resolved.at("radius_multiplier").is_null());
    const GeogridSpecimen after = SpecimenOf(resolved);
    EXPECT_EQ(after.product.sphere_radius, before.product.sphere_radius) << p.dump();
    EXPECT_EQ(after.bond.normal_stiffness, before.bond.normal_stiffness) << p.dump();
    EXPECT_EQ(after.bond.shear_stiffness, before.bond.shear_stiffness) << p.dump();
    EXPECT_EQ(after.bond.tensile_strength, before.bond.tensile_strength) << p.dump();
    EXPECT_EQ(after.bond.bending_yield_stress, before.bond.bending_yield_stress) << p.dump();
  }
}

}  // namespace
}  // namespace interlock
