// Outline of a silhouette: the ordered, closed boundary polygon the shape indices walk along.
//
// The outer boundary of the particle is traced along pixel edges ("crack following", the
// edge-based form of Moore neighbour tracing): start on the bottom edge of the lowest,
// leftmost particle pixel and walk with the particle on the left, at each corner turning right
// when the pixel ahead-right is particle (so diagonal neighbours join: 8-connectivity), going
// straight when only the pixel ahead-left is, and turning left otherwise. The walk closes on
// its start and yields the corner polygon, counter-clockwise, which encloses exactly the
// particle's pixels with any holes filled.
//
// Two polygons come out of the walk:
//   - `corners`, the pixel corners: exact pixel area (shoelace);
//   - `boundary`, the midpoints of the boundary pixel edges. Its length is closer to the true
//     perimeter than the corner staircase's (which overstates a 45° edge by √2): a digital circle
//     comes out about 5.5% long, the worst direction (slope 1/2) about 8%. It is the curve the
//     angularity's equal-sided polygon walks along (angularity.h) and the one the dimensions
//     are measured on (flat_elongated.h: a disc of D pixels measures D + ~1 pixel).
// Only the largest 8-connected piece of the image is traced: a projected clump is connected,
// and pixels split off where two pebbles barely touch are a rendering artefact.
#pragma once

#include <cstddef>
#include <vector>

#include "study/lab/morphology/silhouette.h"

namespace interlock::morphology {

struct Point2 {
  double u = 0.0;  // m, image-plane coordinates
  double v = 0.0;
};

struct Outline {
  std::vector<Point2> corners;   // pixel-corner polygon, counter-clockwise, not repeated at the end
  std::vector<Point2> boundary;  // midpoints of the boundary pixel edges, same order
  double area = 0.0;             // m², enclosed by `corners` (particle pixels, holes filled)
  double perimeter = 0.0;        // m, length of `boundary`
};

// The image reduced to its largest 8-connected piece of particle pixels (ties: the piece
// found first scanning rows from the bottom); an empty image stays empty.
BinaryImage LargestPiece(const BinaryImage& image);

// Traces the outline of the image's largest 8-connected piece. Throws InputError when the image
// holds no particle pixel.
Outline TraceOutline(const BinaryImage& image);

// Shoelace area (positive for counter-clockwise) and closed length of a polygon.
double SignedArea(const std::vector<Point2>& polygon);
double ClosedLength(const std::vector<Point2>& polygon);

}  // namespace interlock::morphology
