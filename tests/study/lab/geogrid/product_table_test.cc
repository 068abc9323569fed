// The built-in geogrid products: they validate, they fill their ribs as the thesis's model does,
// unknown names get a suggestion, and each validation rule names the field and the value.
#include "study/lab/geogrid/product_table.h"

#include <gtest/gtest.h>

#include <string>

#include "engine/error.h"

namespace interlock::geogrid {
namespace {

// The message of the InputError that `f` throws ("" when it throws none).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProductTable, BuiltInProductsValidate) {
  ASSERT_EQ(ProductNames(), (std::vector<std::string>{"TX130S", "TX140", "TX190L"}));
  for (const std::string& name : ProductNames()) {
    const GeogridProduct& p = FindProduct(name);
    EXPECT_EQ(p.name, name);
    EXPECT_NO_THROW(p.Validate("/geogrid"));
  }
}

TEST(ProductTable, SpheresFillEachRib) {
  // The inferred n and junction radii fill the rib exactly: 2·R_j + 2·n·r = L.
  for (const std::string& name : ProductNames()) {
    const GeogridProduct& p = FindProduct(name);
    EXPECT_NEAR(2.0 * p.junction_radius + 2.0 * p.spheres_per_rib * p.sphere_radius, p.rib_length,
                1e-12)
        << name;
  }
}

TEST(ProductTable, Tx190lValues) {
  const GeogridProduct& p = FindProduct("TX190L");
  EXPECT_DOUBLE_EQ(p.rib_length, 0.060);
  EXPECT_DOUBLE_EQ(p.rib_area, 4.06e-6);
  EXPECT_DOUBLE_EQ(p.rib_width * p.rib_thickness, p.rib_area);
  EXPECT_GT(p.rib_thickness, p.rib_width);  // deeper than wide: buckles in plane (§4.4.4)
  EXPECT_EQ(p.spheres_per_rib, 28);
  EXPECT_DOUBLE_EQ(p.rib_tensile_strength, 1230.0);
  // λ·r gives a circle of about the rib area (within 1%).
  const double bond_radius = p.radius_multiplier * p.sphere_radius;
  EXPECT_NEAR(3.141592653589793 * bond_radius * bond_radius / p.rib_area, 1.0, 0.01);
}

TEST(ProductTable, UnknownStrengthsScaleWithArea) {
  const GeogridProduct& tx190l = FindProduct("TX190L");
  for (const char* name : {"TX130S", "TX140"}) {
    const GeogridProduct& p = FindProduct(name);
    EXPECT_NEAR(p.rib_tensile_strength / p.rib_area, tx190l.rib_tensile_strength / tx190l.rib_area,
                1e-3)
        << name;
  }
}

TEST(ProductTable, UnknownNameSuggestsClosest) {
  const std::string message = ErrorOf([] { FindProduct("TX190"); });
  EXPECT_NE(message.find("'TX190'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'TX190L'?"), std::string::npos) << message;
  EXPECT_NE(message.find("TX130S, TX140, TX190L"), std::string::npos) << message;
  EXPECT_NE(ErrorOf([] { FindProduct("tx190"); }).find("did you mean 'TX190L'?"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { FindProduct("TX13OS"); }).find("did you mean 'TX130S'?"),
            std::string::npos);
  // Nothing close: no suggestion, but the list.
  const std::string far = ErrorOf([] { FindProduct("BX1200"); });
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
  EXPECT_NE(far.find("known"), std::string::npos) << far;
}

TEST(ProductValidation, SpheresPerRibBelowTwo) {
  GeogridProduct p = FindProduct("TX190L");
  p.spheres_per_rib = 1;
  const std::string message = ErrorOf([&] { p.Validate("/geogrid"); });
  EXPECT_NE(message.find("/geogrid/spheres_per_rib = 1"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 2"), std::string::npos) << message;
}

TEST(ProductValidation, RadiusMultiplierMustBePositive) {
  for (double lambda : {0.0, -1.14}) {
    GeogridProduct p = FindProduct("TX190L");
    p.radius_multiplier = lambda;
    const std::string message = ErrorOf([&] { p.Validate("/geogrid"); });
    EXPECT_NE(message.find("/geogrid/radius_multiplier"), std::string::npos) << message;
    EXPECT_NE(message.find("positive"), std::string::npos) << message;
  }
}

TEST(ProductValidation, RibTooShortForItsSpheres) {
  GeogridProduct p = FindProduct("TX190L");
  p.spheres_per_rib = 29;  // 4 + 58 = 62 mm > 60 mm
  const std::string message = ErrorOf([&] { p.Validate("/geogrid"); });
  EXPECT_NE(message.find("/geogrid/rib_length = 0.06"), std::string::npos) << message;
  EXPECT_NE(message.find("0.062"), std::string::npos) << message;
  // One sphere fewer leaves a gap, which is allowed.
  p.spheres_per_rib = 27;
  EXPECT_NO_THROW(p.Validate("/geogrid"));
}

TEST(ProductValidation, OtherRules) {
  struct Case {
    const char* field;
    void (*breaks)(GeogridProduct&);
  };
  const Case cases[] = {
      {"/g/rib_tensile_strength", [](GeogridProduct& p) { p.rib_tensile_strength = 0.0; }},
      {"/g/target_stiffness", [](GeogridProduct& p) { p.target_stiffness = -1.0; }},
      {"/g/sphere_radius", [](GeogridProduct& p) { p.sphere_radius = 0.0; }},
      {"/g/junction_radius", [](GeogridProduct& p) { p.junction_radius = 0.5e-3; }},  // < r
      {"/g/poisson_ratio", [](GeogridProduct& p) { p.poisson_ratio = 0.5; }},
      {"/g/rib_width", [](GeogridProduct& p) { p.rib_width = -1e-3; }},
      {"/g/youngs_modulus", [](GeogridProduct& p) { p.youngs_modulus = 0.0; }},
      {"/g/name", [](GeogridProduct& p) { p.name.clear(); }},
  };
  for (const Case& c : cases) {
    GeogridProduct p = FindProduct("TX190L");
    c.breaks(p);
    const std::string message = ErrorOf([&] { p.Validate("/g"); });
    EXPECT_EQ(message.rfind(c.field, 0), 0u) << c.field << ": " << message;
  }
}

}  // namespace
}  // namespace interlock::geogrid
