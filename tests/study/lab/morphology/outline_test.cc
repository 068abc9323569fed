// Silhouettes and their traced outlines.
#include "study/lab/morphology/outline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/error.h"
#include "study/lab/morphology/silhouette.h"

namespace interlock::morphology {
namespace {

BinaryImage Blank(int w, int h) {
  BinaryImage image;
  image.width = w;
  image.height = h;
  image.pixel_size = 1.0;
  image.pixels.assign(static_cast<std::size_t>(w) * h, 0);
  return image;
}

void Fill(BinaryImage& image, int i0, int j0, int i1, int j1) {
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) image.pixels[image.Index(i, j)] = 1;
  }
}

TEST(Silhouette, SphereDiscHasItsArea) {
  const std::vector<clumps::Pebble> sphere = {{{0.1, -0.2, 0.3}, 0.01}};
  for (View view : kViews) {
    SCOPED_TRACE(std::string(ViewName(view)));
    const BinaryImage image = RenderSilhouette(sphere, view);
    EXPECT_EQ(image.width, 200 + 2 * 4);
    EXPECT_EQ(image.height, 200 + 2 * 4);
    EXPECT_NEAR(image.pixel_size, 0.02 / 200, 1e-18);
    const double area = image.Count() * image.pixel_size * image.pixel_size;
    EXPECT_NEAR(area, std::numbers::pi * 1e-4, std::numbers::pi * 1e-4 * 0.005);
  }
}

TEST(Silhouette, ViewsProjectAlongTheirAxes) {
  // A rod along x: long in front (xz) and top (xy), round from the side (yz).
  const std::vector<clumps::Pebble> rod = {{{-1, 0, 0}, 1.0}, {{0, 0, 0}, 1.0}, {{1, 0, 0}, 1.0}};
  const BinaryImage front = RenderSilhouette(rod, View::kFront);
  const BinaryImage top = RenderSilhouette(rod, View::kTop);
  const BinaryImage side = RenderSilhouette(rod, View::kSide);
  EXPECT_EQ(front.width, 208);
  EXPECT_NEAR(front.height, 8 + 200 / 2, 1);
  EXPECT_EQ(top.width, front.width);
  EXPECT_NEAR(side.width, 8 + 100, 1);
  EXPECT_NEAR(side.height, side.width, 1);
}

TEST(Silhouette, OptionsAreValidated) {
  const std::vector<clumps::Pebble> sphere = {{{0, 0, 0}, 1.0}};
  SilhouetteOptions o;
  o.resolution = 4;
  EXPECT_THROW(RenderSilhouette(sphere, View::kTop, o), InputError);
  EXPECT_THROW(RenderSilhouette({}, View::kTop), InputError);
  EXPECT_NO_THROW(SilhouetteOptions{}.Validate());
}

TEST(Outline, BlockIsTracedCounterClockwiseAlongPixelEdges) {
  BinaryImage image = Blank(6, 6);
  Fill(image, 1, 2, 3, 4);  // 3 × 3 block
  const Outline outline = TraceOutline(image);
  EXPECT_EQ(outline.corners.size(), 12u);  // one corner per boundary pixel edge
  EXPECT_DOUBLE_EQ(outline.area, 9.0);
  EXPECT_DOUBLE_EQ(outline.corners[0].u, 1.0);  // lower-left corner of the lowest pixel
  EXPECT_DOUBLE_EQ(outline.corners[0].v, 2.0);
  EXPECT_DOUBLE_EQ(outline.corners[1].u, 2.0);  // then eastwards
  EXPECT_GT(SignedArea(outline.boundary), 0.0);
  // Edge midpoints of a square cut its four corners: 8 straight steps and 4 diagonal halves.
  EXPECT_NEAR(outline.perimeter, 8.0 + 4.0 * std::sqrt(0.5), 1e-12);
}

TEST(Outline, DiagonalNeighboursJoinAndHolesAreFilled) {
  BinaryImage image = Blank(8, 8);
  Fill(image, 1, 1, 2, 2);
  Fill(image, 3, 3, 5, 5);              // touches the first block at one corner only
  image.pixels[image.Index(4, 4)] = 0;  // a hole
  const Outline outline = TraceOutline(image);
  EXPECT_DOUBLE_EQ(outline.area, 4.0 + 9.0);
}

TEST(Outline, OnlyTheLargestPieceIsTraced) {
  BinaryImage image = Blank(12, 6);
  Fill(image, 1, 1, 2, 2);
  Fill(image, 5, 1, 9, 4);
  EXPECT_DOUBLE_EQ(TraceOutline(image).area, 20.0);
  EXPECT_EQ(LargestPiece(image).Count(), 20u);
}

TEST(Outline, CirclePerimeterFollowsTheTrueLength) {
  const std::vector<clumps::Pebble> sphere = {{{0, 0, 0}, 1.0}};
  const Outline outline = TraceOutline(RenderSilhouette(sphere, View::kFront));
  EXPECT_NEAR(outline.area, std::numbers::pi, std::numbers::pi * 0.005);
  // The corner staircase would overstate it by 4/π (27%); edge midpoints by about 5.5%.
  EXPECT_GT(outline.perimeter, 2 * std::numbers::pi);
  EXPECT_LT(outline.perimeter, 2 * std::numbers::pi * 1.07);
}

TEST(Outline, EmptyImageIsAnError) { EXPECT_THROW(TraceOutline(Blank(4, 4)), InputError); }

}  // namespace
}  // namespace interlock::morphology
