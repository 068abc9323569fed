// Angularity of an outline: the UIAIA angularity of Rao, Tutumluer & Kim (2002).
//
// The procedure (Rao, Tutumluer & Kim 2002, "Quantification of coarse aggregate angularity
// based on image analysis", TRR 1787, pp. 117–124; restated by Peralta 2016 §3.3, "Quantification
// of the AI, FE Ratio, and ST Index by the UIAIA"):
//   1. approximate the outline of each view by an n-sided polygon of equal sides, n = 24;
//   2. compute the angle α at each vertex;
//   3. compute the change of angle β = |α_i − α_{i+1}| between consecutive vertices;
//   4. sort the β into 10° classes, e = 0, 10, 20, ... the lower bound of each class;
//   5. angularity A = Σ_e e · P(e);
//   6. the particle's angularity index AI = Σ_views A·area / Σ_views area (morphology.h).
//
// P(e): a count, not a probability. Peralta (§3.3) calls P(e) "the probability that β has a
// value in the range of e to e+10", but with a normalised distribution A could not exceed the
// largest class, 170°, while the same source quotes Rao et al. (2002) that a projection's
// angularity reaches 720° (Peralta's Table 3.4 discussion; his Appendix A, "Angularity index
// calculation of a triangle", works a pyramid's triangular face by hand, but our copy of the
// thesis text holds only its title), and UIAIA angularity indices of crushed stone are several
// hundred degrees (the Georgia quarries of Peralta's Table 3.2, 443–551° as the issue quotes them).
// With P(e) the number of vertices whose β falls in class e, the 720° follows exactly: a polygon
// whose vertices include the corners of a triangle (8 vertices per side for n = 24) has α = 60° at
// the three corners and 180° elsewhere, so six changes of 120° give A = 6 · 120 = 720°. Any convex
// outline gives at most 2 · 360 = 720° (each corner's exterior angle counted on its way in and
// out), a circle gives 0°, and a triangle whose corners are cut between two vertices gives about
// 360°. So we take P(e) as the count, which is n times the probability: the only reading consistent
// with both numbers the thesis quotes. (Not verified against the text of Rao et al. 2002 itself,
// which we could not read; only against these restatements.)
//
// Classes beyond 170°: Rao et al. sum e up to 170 because β < 180° on a convex outline. A clump's
// outline is concave where pebbles meet (α > 180°), so β can exceed 180°; Peralta reports
// clump angularities above 720° for exactly this reason (§3.3, after Table 3.4). We therefore
// keep classes up to 350° (`max_class_deg`; set it to 170 to drop larger changes).
//
// Equal sides: we place the n vertices at equal arc length along the traced outline (the
// midpoints of its boundary pixel edges, outline.h), which for an outline smooth on the scale of
// a side gives equal chords too. Thesis Appendix B builds equal chords by hand; equal arcs are
// the deterministic equivalent and differ from equal chords only where a side spans a sharp
// corner. Before the walk the outline is smoothed by a moving average over ±0.5% of its points
// (`smoothing`): the pixel staircase otherwise makes arc length depend on the edge's direction
// (up to 8%, outline.h), which drifts the vertices off the corners of a rasterised triangle;
// a window scaled to the perimeter, not to pixels, keeps the result independent of resolution.
//
// Where the polygon starts: the first vertex is the outline point farthest from the outline's
// centroid (a corner of an angular particle; first in walking order on ties), and by default
// the angularity is averaged over `start_phases` = 8 starting offsets spread over one side
// length from there. A triangle shows why: vertices on its corners give 720°, corners cut
// halfway between two vertices 360°. A hand calculation puts vertices on the corners (Peralta's
// Figure 3.10 fits polygons and triangles into the pebbles' outlines); start_phases = 1
// reproduces that, and a rasterised triangle then gives 660–720° (its blunted pixel corners
// move some 120° changes into the 110° class). An analyser that starts its polygon wherever the
// particle happens to lie measures the average over starts, which 8 phases estimate (about 520°
// for the triangle). The average also makes AI stable under resolution: with one start, moving
// a vertex across a pebble's cusp changes A by tens of degrees, and 200 vs 400 pixels differ by
// up to 8%; with eight, by under 2% for the built-ins.
#pragma once

#include <vector>

#include "study/lab/morphology/outline.h"

namespace interlock::morphology {

struct AngularityOptions {
  int sides = 24;                 // n, vertices of the equal-sided polygon (Rao et al.: 24); >= 3
  double class_width_deg = 10.0;  // width of the β classes (Rao et al.: 10°); > 0
  double max_class_deg = 350.0;   // largest class kept (Rao et al.: 170°, see the note above)
  int start_phases = 8;           // starting offsets averaged, k/start_phases of a side; >= 1
  double smoothing = 0.005;       // half-width of the outline's moving average / perimeter; >= 0
  void Validate() const;          // throws InputError naming the field
};

struct PolygonAngularity {
  std::vector<double> vertex_angle_deg;  // α_i, interior angle at vertex i, (0°, 360°)
  std::vector<double> angle_change_deg;  // β_i = |α_i − α_{i+1}|, i = 0..n−1 (cyclic)
  std::vector<int> class_count;          // P(e): vertices per class, e = k · class width
  double angularity_deg = 0.0;           // A = Σ e · P(e)
};

// The angularity of a counter-clockwise polygon taken as it is (its own vertices): steps 2–5.
// Throws InputError for fewer than 3 vertices or options that are invalid.
PolygonAngularity PolygonAngularityOf(const std::vector<Point2>& polygon,
                                      const AngularityOptions& options = {});

// Step 1: `sides` vertices at equal arc length along a closed polygon, the first `offset` (m)
// of arc length past vertex `start` of `polygon`.
std::vector<Point2> EqualArcPolygon(const std::vector<Point2>& polygon, int sides,
                                    std::size_t start = 0, double offset = 0.0);

// Index of the polygon vertex farthest from the polygon's area centroid.
std::size_t FarthestFromCentroid(const std::vector<Point2>& polygon);

// Circular moving average over 2·half_width + 1 consecutive points.
std::vector<Point2> Smoothed(const std::vector<Point2>& polygon, int half_width);

// Steps 1–5 for a traced outline: A of one view, degrees.
double OutlineAngularity(const Outline& outline, const AngularityOptions& options = {});

}  // namespace interlock::morphology
