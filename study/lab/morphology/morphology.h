// Morphology of a clump: the three UIAIA shape indices of a set of pebbles.
//
// What for: Peralta (2016, chapter III) measured Georgia aggregates with the University of
// Illinois Aggregate Image Analyzer — angularity index AI, flat and elongated ratio FE, surface
// texture index ST — and built clumps whose AI he computed by hand and checked on 3D prints
// (Tables 3.4, 3.5). This module renders a clump's three orthogonal silhouettes and computes the
// same indices from them, so that clump templates can be compared with, and chosen for, measured
// aggregates (template_match.h).
//
// Pipeline per view (front, top, side; silhouette.h): render → trace the outline of the largest
// piece (outline.h) → angularity A (angularity.h), dimensions L and W (flat_elongated.h),
// texture ST (surface_texture.h). Then
//   AI = Σ A_view·area_view / Σ area_view           (Rao, Tutumluer & Kim 2002)
//   FE = max / min of the six dimensions            (Rao et al. 2001)
//   ST = Σ ST_view·area_view / Σ area_view          (Pan & Tutumluer 2007)
// The indices do not depend on the clump's size, only on its shape and on how it lies relative
// to the cameras: the template's own axes are the cameras' axes (a built-in thesis clump stands
// on its axis, z).
//
// Resolution: AI is a sum of 10° classes over 24 vertices, so one vertex moving across a class
// boundary moves it by 10°; averaged over 8 starting points (angularity.h) the built-in clumps'
// AI agrees within 2% between 200 and 400 pixels (tested at 3%) and within about 3% anywhere
// from 100 to 800 pixels; FE within 1%. The cost is about 10 ms per clump at 200 pixels and
// 50 ms at 400 (one core).
#pragma once

#include <array>
#include <vector>

#include "study/lab/clumps/clump_template.h"
#include "study/lab/morphology/angularity.h"
#include "study/lab/morphology/flat_elongated.h"
#include "study/lab/morphology/silhouette.h"
#include "study/lab/morphology/surface_texture.h"

namespace interlock::morphology {

struct MorphologyOptions {
  SilhouetteOptions silhouette;                  // resolution 200 pixels, margin 4
  AngularityOptions angularity;                  // 24 sides, 10° classes up to 350°
  SurfaceTextureOptions texture;                 // 2 cycles of a 0.5% disc
  FeWidth fe_width = FeWidth::kSmallestCaliper;  // flat_elongated.h
  void Validate() const;                         // throws InputError naming the field
};

struct ViewReport {
  View view = View::kFront;
  double area = 0.0;             // m², silhouette area (holes filled)
  double perimeter = 0.0;        // m
  double angularity_deg = 0.0;   // A of this view
  ViewDimensions dimensions;     // L and W, m
  double surface_texture = 0.0;  // % area lost by the opening
};

struct MorphologyReport {
  double angularity_index_deg = 0.0;    // AI, degrees
  double flat_elongated_ratio = 0.0;    // FE, ≥ 1, with options.fe_width
  double flat_elongated_literal = 0.0;  // FE with FeWidth::kPerpendicularToLongest
  double surface_texture_index = 0.0;   // ST, percent
  std::array<ViewReport, 3> views;      // front, top, side
};

// Throws InputError for no pebbles, invalid pebbles (non-finite, radius <= 0) or invalid
// options. The pebbles need not form a connected template.
MorphologyReport Analyze(const std::vector<clumps::Pebble>& pebbles,
                         const MorphologyOptions& options = {});

}  // namespace interlock::morphology
