// Angularity of polygons and outlines (Rao, Tutumluer & Kim 2002, with P(e) a count).
#include "study/lab/morphology/angularity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/error.h"

namespace interlock::morphology {
namespace {

std::vector<Point2> RegularPolygon(int n, double radius, double phase = 0.0) {
  std::vector<Point2> p;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2 * std::numbers::pi * k / n;
    p.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return p;
}

double SideOf(const std::vector<Point2>& polygon, int sides) {
  return ClosedLength(polygon) / sides;
}

// The 720° of Rao et al. (2002) as Peralta quotes it: a triangle traced by 24 equal sides with
// vertices on its corners has α = 60° at the corners, 180° elsewhere, six changes of 120°.
TEST(Angularity, TriangleWithVerticesOnItsCornersGives720) {
  const std::vector<Point2> triangle = RegularPolygon(3, 1.0, 0.3);
  const std::vector<Point2> polygon = EqualArcPolygon(triangle, 24, 0);
  ASSERT_EQ(polygon.size(), 24u);
  const PolygonAngularity a = PolygonAngularityOf(polygon);
  EXPECT_NEAR(a.vertex_angle_deg[0], 60.0, 1e-9);
  EXPECT_NEAR(a.vertex_angle_deg[1], 180.0, 1e-9);
  EXPECT_EQ(a.class_count[12], 6);  // the 120-130° class
  EXPECT_EQ(a.class_count[0], 18);
  EXPECT_DOUBLE_EQ(a.angularity_deg, 720.0);
  // A probability instead of a count would cap A at 170° and give 30° here.
  EXPECT_DOUBLE_EQ(a.angularity_deg / 24, 30.0);
}

TEST(Angularity, ConvexCornersGiveAtMost720) {
  // Square and hexagon with vertices on the corners: each corner's exterior angle counted twice.
  EXPECT_DOUBLE_EQ(PolygonAngularityOf(EqualArcPolygon(RegularPolygon(4, 1.0), 24)).angularity_deg,
                   720.0);
  EXPECT_DOUBLE_EQ(PolygonAngularityOf(EqualArcPolygon(RegularPolygon(6, 1.0), 24)).angularity_deg,
                   720.0);
  // Corners cut halfway between two vertices: the 120° turn splits into two 60° turns.
  const std::vector<Point2> triangle = RegularPolygon(3, 1.0);
  const std::vector<Point2> cut = EqualArcPolygon(triangle, 24, 0, 0.5 * SideOf(triangle, 24));
  EXPECT_DOUBLE_EQ(PolygonAngularityOf(cut).angularity_deg, 360.0);
}

TEST(Angularity, CircleGivesZero) {
  EXPECT_DOUBLE_EQ(PolygonAngularityOf(RegularPolygon(24, 1.0)).angularity_deg, 0.0);
  EXPECT_DOUBLE_EQ(
      PolygonAngularityOf(EqualArcPolygon(RegularPolygon(360, 1.0), 24, 7)).angularity_deg, 0.0);
}

TEST(Angularity, ConcaveVerticesCanExceed180AndMaxClassDropsThem) {
  // A notched square: the notch vertex is reflex (α > 180°).
  const std::vector<Point2> notched = {{0, 0}, {4, 0}, {4, 4}, {2, 0.5}, {0, 4}};
  AngularityOptions all;
  const PolygonAngularity a = PolygonAngularityOf(notched, all);
  EXPECT_GT(a.vertex_angle_deg[3], 180.0);
  double above = 0.0;
  for (double beta : a.angle_change_deg) {
    if (beta >= 180.0) above += 10.0 * std::floor(beta / 10.0);
  }
  ASSERT_GT(above, 0.0);
  AngularityOptions rao;
  rao.max_class_deg = 170.0;
  EXPECT_DOUBLE_EQ(PolygonAngularityOf(notched, rao).angularity_deg, a.angularity_deg - above);
}

TEST(Angularity, EqualArcPolygonSpacesVerticesEvenly) {
  const std::vector<Point2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Point2> p = EqualArcPolygon(square, 8, 1, 0.25);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_NEAR(p[0].u, 1.0, 1e-12);  // 0.25 past vertex 1 = (1, 0), going up
  EXPECT_NEAR(p[0].v, 0.25, 1e-12);
  EXPECT_NEAR(p[1].v, 0.75, 1e-12);
  EXPECT_NEAR(p[7].u, 0.75, 1e-12);  // the last wraps past the start, on the bottom side
  EXPECT_NEAR(p[7].v, 0.0, 1e-12);
}

// A rasterised equilateral triangle through the whole pipeline.
Outline TriangleOutline(int pixels) {
  BinaryImage image;
  image.width = image.height = pixels + 8;
  image.pixel_size = 1.0;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height, 0);
  const Point2 a{4, 4}, b{4.0 + pixels, 4}, c{4.0 + 0.5 * pixels, 4 + pixels * std::sqrt(0.75)};
  auto left_of = [](const Point2& p, const Point2& q, double u, double v) {
    return (q.u - p.u) * (v - p.v) - (q.v - p.v) * (u - p.u) >= 0.0;
  };
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const double u = i + 0.5;
      const double v = j + 0.5;
      image.pixels[image.Index(i, j)] =
          left_of(a, b, u, v) && left_of(b, c, u, v) && left_of(c, a, u, v);
    }
  }
  return TraceOutline(image);
}

TEST(Angularity, RasterisedTriangleAnchoredAtACornerNears720) {
  AngularityOptions anchored;
  anchored.start_phases = 1;  // the hand calculation's convention: a vertex on a corner
  for (int pixels : {200, 400}) {
    SCOPED_TRACE(pixels);
    const double a = OutlineAngularity(TriangleOutline(pixels), anchored);
    // Pixel rounding at the corners moves a β of 120° into the 110° class now and then.
    EXPECT_GE(a, 650.0);
    EXPECT_LE(a, 730.0);
  }
  // Averaged over where the polygon starts (the default), corners are cut as often as not.
  const double averaged = OutlineAngularity(TriangleOutline(200));
  EXPECT_GT(averaged, 360.0);
  EXPECT_LT(averaged, 720.0);
}

TEST(Angularity, OptionsAreValidated) {
  EXPECT_NO_THROW(AngularityOptions{}.Validate());
  AngularityOptions o;
  o.sides = 2;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.class_width_deg = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.start_phases = 0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(PolygonAngularityOf({{0, 0}, {1, 0}}), InputError);
}

}  // namespace
}  // namespace interlock::morphology
