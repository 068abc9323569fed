// The periodic triaxial sheet: counts per cell, no overlaps and touching bonds by minimum image,
// ribs that close across the periodic faces, one connected body, and boxes that are not a whole
// number of cells refused with the cell length and the nearest valid lengths.
#include "study/lab/geogrid/tx_geogrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/error.h"
#include "tests/study/lab/geogrid/geometry_checks.h"

namespace interlock::geogrid {
namespace {

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

SheetOptions Periods(int px, int py) {
  SheetOptions o;
  o.periods_x = px;
  o.periods_y = py;
  return o;
}

TEST(TriaxialSheet, CountsPerCell) {
  for (const std::string& name : ProductNames()) {
    const GeogridProduct& p = FindProduct(name);
    for (auto [px, py] : {std::pair{2, 1}, std::pair{3, 2}, std::pair{4, 3}}) {
      SCOPED_TRACE(name + " " + std::to_string(px) + "x" + std::to_string(py));
      const GeogridGeometry g = GenerateTriaxialSheet(p, Periods(px, py));
      const std::size_t junctions = 2u * px * py;
      const std::size_t n = p.spheres_per_rib;
      EXPECT_EQ(g.junction_count, junctions);
      EXPECT_EQ(g.rib_count, 3 * junctions);
      EXPECT_EQ(g.size(), junctions + 3 * junctions * n);
      EXPECT_EQ(g.bonds.size(), 3 * junctions * (n + 1));
      EXPECT_EQ(g.aperture_count, 4u * px * py);
      EXPECT_TRUE(g.periodic);
      EXPECT_NEAR(g.box_upper.x - g.box_lower.x, px * p.rib_length, 1e-15);
      EXPECT_NEAR(g.box_upper.y - g.box_lower.y, py * std::sqrt(3.0) * p.rib_length, 1e-15);
      // Every junction holds six ribs, every rib sphere two bonds.
      const std::vector<int> degree = test::Degrees(g);
      for (std::size_t i = 0; i < g.size(); ++i) {
        ASSERT_EQ(degree[i], g.role[i] == SphereRole::kJunction ? 6 : 2) << "sphere " << i;
        ASSERT_EQ(g.rib[i] < 0, g.role[i] == SphereRole::kJunction);
      }
    }
  }
}

TEST(TriaxialSheet, Tx190lSphereCount) {
  // The thesis's sheet: 42 apertures, 2,222 spheres (finite). Periodic boxes give 4 apertures
  // and 2 + 6n = 170 spheres per cell; print the candidates near it for the record.
  const GeogridProduct& p = FindProduct("TX190L");
  for (auto [px, py] : {std::pair{5, 2}, std::pair{4, 3}, std::pair{3, 4}, std::pair{5, 3}}) {
    const GeogridGeometry g = GenerateTriaxialSheet(p, Periods(px, py));
    std::printf("TX190L %d x %d periods (%.4g m x %.4g m): %zu spheres, %zu apertures, %zu bonds\n",
                px, py, g.box_upper.x - g.box_lower.x, g.box_upper.y - g.box_lower.y, g.size(),
                g.aperture_count, g.bonds.size());
  }
  const GeogridGeometry g = GenerateTriaxialSheet(p, SheetOptions{});  // default 4 x 3
  EXPECT_EQ(g.size(), 2040u);
  EXPECT_EQ(g.aperture_count, 48u);
}

TEST(TriaxialSheet, NoOverlapsAndTouchingBonds) {
  for (const std::string& name : ProductNames()) {
    SCOPED_TRACE(name);
    SheetOptions o = Periods(3, 2);
    o.origin_x = -0.05;
    o.origin_y = 0.02;
    o.height = 0.1;
    const GeogridGeometry g = GenerateTriaxialSheet(FindProduct(name), o);
    EXPECT_GE(test::MinimumGap(g), -1e-12);
    EXPECT_LE(test::LargestBondGap(g), 1e-9);
    for (std::size_t i = 0; i < g.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        ASSERT_GE(g.position[i][a], g.box_lower[a]) << "sphere " << i;
        ASSERT_LT(g.position[i][a], g.box_upper[a]) << "sphere " << i;
      }
      ASSERT_DOUBLE_EQ(g.position[i].z, 0.1);
    }
  }
}

TEST(TriaxialSheet, BondsCrossThePeriodicFaces) {
  const GeogridGeometry g = GenerateTriaxialSheet(FindProduct("TX190L"), Periods(2, 1));
  const Vec3 length = g.box_upper - g.box_lower;
  int cross_x = 0, cross_y = 0;
  for (const auto& [a, b] : g.bonds) {
    const Vec3 d = g.position[b] - g.position[a];
    cross_x += std::abs(d.x) > 0.5 * length.x;
    cross_y += std::abs(d.y) > 0.5 * length.y;
  }
  EXPECT_GT(cross_x, 0);
  EXPECT_GT(cross_y, 0);
}

TEST(TriaxialSheet, OneConnectedBody) {
  for (auto [px, py] : {std::pair{1, 1}, std::pair{2, 1}, std::pair{4, 3}}) {
    const GeogridGeometry g = GenerateTriaxialSheet(FindProduct("TX140"), Periods(px, py));
    EXPECT_EQ(test::Components(g), 1u) << px << "x" << py;
  }
}

TEST(TriaxialSheet, BoxGivenAsLengths) {
  const GeogridProduct& p = FindProduct("TX190L");
  SheetOptions o;
  o.periods_x = 0;
  o.periods_y = 0;
  o.box_x = 0.30;
  o.box_y = 3.0 * std::sqrt(3.0) * 0.060;
  const GeogridGeometry g = GenerateTriaxialSheet(p, o);
  EXPECT_EQ(g.periods_x, 5);
  EXPECT_EQ(g.periods_y, 3);
  // A count that agrees with the length is accepted too.
  o.periods_x = 5;
  EXPECT_NO_THROW(GenerateTriaxialSheet(p, o));
}

TEST(TriaxialSheet, BoxNotWholePeriodsIsRefused) {
  const GeogridProduct& p = FindProduct("TX190L");
  SheetOptions o;
  o.periods_x = 0;
  o.box_x = 0.25;
  const std::string message = ErrorOf([&] { GenerateTriaxialSheet(p, o); });
  EXPECT_NE(message.find("sheet/box_x = 0.25 m"), std::string::npos) << message;
  EXPECT_NE(message.find("periods of 0.06 m"), std::string::npos) << message;
  EXPECT_NE(message.find("0.24 m (4 periods)"), std::string::npos) << message;
  EXPECT_NE(message.find("0.3 m (5 periods)"), std::string::npos) << message;

  SheetOptions y;
  y.periods_y = 0;
  y.box_y = 0.3;  // the y period is a√3 = 0.1039 m
  const std::string message_y = ErrorOf([&] { GenerateTriaxialSheet(p, y); });
  EXPECT_NE(message_y.find("sheet/box_y = 0.3 m"), std::string::npos) << message_y;
  EXPECT_NE(message_y.find("0.1039"), std::string::npos) << message_y;

  SheetOptions tiny;
  tiny.periods_x = 0;
  tiny.box_x = 0.05;
  EXPECT_NE(ErrorOf([&] { GenerateTriaxialSheet(p, tiny); }).find("shorter than one period"),
            std::string::npos);
}

TEST(TriaxialSheet, ConflictingOrMissingCountsAreRefused) {
  const GeogridProduct& p = FindProduct("TX190L");
  SheetOptions o;  // periods_x = 4 by default
  o.box_x = 0.30;  // 5 periods
  const std::string message = ErrorOf([&] { GenerateTriaxialSheet(p, o); });
  EXPECT_NE(message.find("sheet/periods_x = 4"), std::string::npos) << message;
  EXPECT_NE(message.find("5 periods"), std::string::npos) << message;

  SheetOptions none;
  none.periods_y = 0;
  EXPECT_NE(ErrorOf([&] { GenerateTriaxialSheet(p, none); }).find("sheet/periods_y"),
            std::string::npos);
  SheetOptions negative;
  negative.periods_x = -2;
  EXPECT_THROW(GenerateTriaxialSheet(p, negative), InputError);
}

TEST(TriaxialSheet, InvalidProductIsRefused) {
  GeogridProduct p = FindProduct("TX190L");
  p.spheres_per_rib = 1;
  EXPECT_THROW(GenerateTriaxialSheet(p, SheetOptions{}), InputError);
}

}  // namespace
}  // namespace interlock::geogrid
