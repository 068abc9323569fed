// Flat and elongated (FE) ratio of a particle from its three silhouettes.
//
// The UIAIA recipe (Rao et al. 2001, "Development of a computer vision based aggregate image
// analyzer"; restated by Peralta 2016 §3.3): in each of the three images find the longest
// dimension of the particle, then the dimension perpendicular to it; "the six dimensions
// recorded (two from each side) are sorted, and the maximum and minimum dimensions are
// determined"; FE = maximum / minimum.
//
// Our reading, per view:
//   - longest dimension L: the largest Feret (caliper) diameter, the greatest distance between
//     two outline points, found on the convex hull of the outline's boundary polygon (the
//     midpoints of its boundary pixel edges, outline.h);
//   - the dimension perpendicular to it, in one of two readings (FeWidth):
//       kPerpendicularToLongest, the literal one: the extent across the direction of L;
//       kSmallestCaliper (default): the view's smallest caliper (Feret) width.
// FE = max(L_front, W_front, L_top, W_top, L_side, W_side) / min(the same six).
//
// Why the default departs from the literal reading: for an elongated particle the two are the
// same (the narrowest width is across the long axis), but for a symmetric outline several
// chords tie for the longest, and the width across each can differ a lot. The top view of a
// thesis clump with mid-section pebbles at 0°, 180°, 90°, 270°, 45° and 225° has longest chords
// of equal length along 0°, 90° and 45°; the width across the first two is 2.5 R and across the
// third 2.0 R, so which one the pixels favour flips FE between 1.44 and 1.79 from one resolution
// to the next. The smallest caliper width is continuous in the shape, equals the literal width
// for elongated particles, and is the "thickness" of the classical flat-and-elongated ratio
// (length over thickness, ASTM D4791). Both are computed; the CLI prints the default.
//
// Checks: a sphere gives 1 and a straight chain of k equal touching pebbles gives k (length 2kr
// in two views over the 2r width every view shows). The boundary polygon measures a disc of D
// pixels as about D + 1 (the pixels whose centres it covers reach half a pixel beyond it in
// places), so the ratio is good to about one pixel of the smallest dimension: 1% for an equant
// clump at 200 pixels, 2.5% for a 5:1 chain.
#pragma once

#include <vector>

#include "study/lab/morphology/outline.h"

namespace interlock::morphology {

enum class FeWidth { kSmallestCaliper, kPerpendicularToLongest };

struct ViewDimensions {
  double longest = 0.0;        // m, largest Feret diameter L
  double perpendicular = 0.0;  // m, extent across the direction of L
  double smallest = 0.0;       // m, smallest caliper width
  double Width(FeWidth reading) const {
    return reading == FeWidth::kSmallestCaliper ? smallest : perpendicular;
  }
};

// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
std::vector<Point2> ConvexHull(std::vector<Point2> points);

ViewDimensions MeasureDimensions(const Outline& outline);

// max / min over the six dimensions (L and the chosen width) of three views.
double FlatElongatedRatio(const std::vector<ViewDimensions>& views,
                          FeWidth reading = FeWidth::kSmallestCaliper);

}  // namespace interlock::morphology
