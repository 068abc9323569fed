// Finite specimens: the single rib, the hexagon strip of the cantilever test and the rectangular
// patch of the compression test — their counts, spacing, clamp sets and connectivity.
#include "study/lab/geogrid/tx_patches.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "engine/error.h"
#include "tests/study/lab/geogrid/geometry_checks.h"

namespace interlock::geogrid {
namespace {

TEST(SingleRib, Geometry) {
  for (const std::string& name : ProductNames()) {
    SCOPED_TRACE(name);
    const GeogridProduct& p = FindProduct(name);
    const GeogridGeometry g = GenerateSingleRib(p);
    const std::size_t n = p.spheres_per_rib;
    ASSERT_EQ(g.size(), n + 2);
    EXPECT_EQ(g.bonds.size(), n + 1);
    EXPECT_EQ(g.junction_count, 2u);
    EXPECT_EQ(g.rib_count, 1u);
    EXPECT_EQ(g.aperture_count, 0u);
    EXPECT_FALSE(g.periodic);
    EXPECT_DOUBLE_EQ(g.position[0].x, -0.5 * p.rib_length);
    EXPECT_DOUBLE_EQ(g.position[1].x, 0.5 * p.rib_length);
    EXPECT_EQ(g.minus_x_edge, std::vector<std::uint32_t>{0});
    EXPECT_EQ(g.plus_x_edge, std::vector<std::uint32_t>{1});
    // Along x, centred, from the −x junction to the +x one, every neighbour touching.
    double sum_x = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g.position[i].y, 0.0);
      EXPECT_EQ(g.position[i].z, 0.0);
      sum_x += g.position[i].x;
    }
    EXPECT_NEAR(sum_x, 0.0, 1e-12);
    for (std::size_t k = 3; k < g.size(); ++k) EXPECT_GT(g.position[k].x, g.position[k - 1].x);
    EXPECT_LE(test::LargestBondGap(g), 1e-9);
    EXPECT_GE(test::MinimumGap(g), -1e-12);
    EXPECT_EQ(test::Components(g), 1u);
    EXPECT_NEAR(g.box_upper.x - g.box_lower.x, p.rib_length + 2.0 * p.junction_radius, 1e-12);
  }
}

TEST(SingleRib, SlackRibHasUniformGaps) {
  GeogridProduct p = FindProduct("TX190L");
  p.spheres_per_rib = 26;  // 4 + 52 = 56 mm in 60 mm: 27 gaps of 4/27 mm
  const GeogridGeometry g = GenerateSingleRib(p);
  for (const auto& [a, b] : g.bonds) {
    EXPECT_NEAR(test::SurfaceGap(g, a, b), 4.0e-3 / 27.0, 1e-12);
  }
}

TEST(HexagonStrip, Counts) {
  const GeogridProduct& p = FindProduct("TX190L");
  const std::size_t n = p.spheres_per_rib;
  for (std::size_t k = 1; k <= 4; ++k) {
    SCOPED_TRACE(k);
    const GeogridGeometry g = GenerateHexagonStrip(p, static_cast<int>(k));
    EXPECT_EQ(g.junction_count, 6 * k + 1);
    EXPECT_EQ(g.rib_count, 14 * k - 2);
    EXPECT_EQ(g.aperture_count, 8 * k - 2);
    EXPECT_EQ(g.size(), 6 * k + 1 + (14 * k - 2) * n);
    EXPECT_EQ(g.bonds.size(), (14 * k - 2) * (n + 1));
    EXPECT_EQ(test::Components(g), 1u);
    // The clamped hexagon: its 7 junctions and 12 ribs, all within one rib of the origin.
    ASSERT_EQ(g.first_hexagon.size(), 7 + 12 * n);
    EXPECT_EQ(std::set<std::uint32_t>(g.first_hexagon.begin(), g.first_hexagon.end()).size(),
              g.first_hexagon.size());
    for (std::uint32_t i : g.first_hexagon) {
      ASSERT_LE(Norm(g.position[i]), p.rib_length * (1.0 + 1e-9));
    }
    // The strip runs along +x: the last hexagon's far junction at (2k − 1)·a.
    EXPECT_NEAR(g.box_upper.x, (2.0 * k - 1.0) * p.rib_length + p.junction_radius, 1e-12);
  }
  const GeogridGeometry four = GenerateHexagonStrip(p, 4);
  EXPECT_GE(test::MinimumGap(four), -1e-12);
  EXPECT_LE(test::LargestBondGap(four), 1e-9);
  EXPECT_THROW(GenerateHexagonStrip(p, 0), InputError);
}

TEST(FinitePatch, CountsAndEdges) {
  const GeogridProduct& p = FindProduct("TX130S");
  const std::size_t n = p.spheres_per_rib;
  for (auto [nx, ny] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{4, 5}}) {
    SCOPED_TRACE(std::to_string(nx) + "x" + std::to_string(ny));
    const GeogridGeometry g = GenerateFinitePatch(p, nx, ny);
    const std::size_t even_rows = ny / 2 + 1, odd_rows = (ny + 1) / 2;
    const std::size_t junctions = even_rows * (nx + 1) + odd_rows * nx;
    const std::size_t ribs = even_rows * nx + odd_rows * (nx - 1) + 2u * nx * ny;
    EXPECT_EQ(g.junction_count, junctions);
    EXPECT_EQ(g.rib_count, ribs);
    EXPECT_EQ(g.aperture_count, static_cast<std::size_t>(ny * (2 * nx - 1)));
    EXPECT_EQ(g.size(), junctions + ribs * n);
    EXPECT_EQ(g.bonds.size(), ribs * (n + 1));
    EXPECT_EQ(test::Components(g), 1u);
    EXPECT_GE(test::MinimumGap(g), -1e-12);
    EXPECT_LE(test::LargestBondGap(g), 1e-9);
    ASSERT_EQ(g.minus_x_edge.size(), even_rows);
    ASSERT_EQ(g.plus_x_edge.size(), even_rows);
    for (std::uint32_t i : g.minus_x_edge) {
      EXPECT_EQ(g.role[i], SphereRole::kJunction);
      EXPECT_NEAR(g.position[i].x, 0.0, 1e-12);
    }
    for (std::uint32_t i : g.plus_x_edge) EXPECT_NEAR(g.position[i].x, nx * p.rib_length, 1e-12);
  }
  EXPECT_THROW(GenerateFinitePatch(p, 0, 2), InputError);
  EXPECT_THROW(GenerateFinitePatch(p, 2, 0), InputError);
}

}  // namespace
}  // namespace interlock::geogrid
