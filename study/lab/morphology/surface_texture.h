// Surface texture (ST) index by erosion and dilation.
//
// Pan & Tutumluer (2007, "Quantification of coarse aggregate surface texture using image
// analysis", J. Testing and Evaluation 35(2); the procedure Peralta 2016 §3.3 cites as Pan and
// Tutumluer 2005): erode the particle's binary image a number of cycles, dilate it the same
// number of cycles, and take the percentage of the particle's area lost,
//     ST = 100 · (A_before − A_after) / A_before,
// per view; the particle's ST index is the area-weighted mean over the three views
// (morphology.h). Fine roughness — asperities narrower than the structuring element — is
// removed by the erosion and not restored by the dilation, so a rougher particle loses more.
//
// Parameters (our choice; the UIAIA's element is a few camera pixels, which ties it to the
// camera rather than to the particle): each cycle uses a disc of radius `disc_radius_fraction`
// of the particle's largest extent, 0.5% by default (one pixel at the default 200-pixel
// resolution), and `cycles` = 2. Since eroding by disc B twice equals eroding once by the disc
// B ⊕ B of twice the radius (and likewise for dilation), the cycles are computed as one
// morphological opening with a disc of radius cycles × disc radius, exactly, through a Euclidean
// distance transform (Felzenszwalb & Huttenlocher 2012, "Distance transforms of sampled
// functions", Theory of Computing 8): a pixel survives erosion when its centre is farther than R
// from every background pixel centre, and dilation restores the pixels within R of a survivor.
//
// What it means for clumps: a union of spheres is smooth on any scale below its smallest
// pebble, so opening with a disc smaller than the smallest projected pebble removes (almost)
// nothing: a clump's ST index is ~0 apart from pixel rounding, whatever its angularity. Peralta
// models texture through the clump's friction coefficient instead (§3.3, "Lastly clumps can mimic
// the ST Index ... by increasing or decreasing the friction coefficient (μ)").
#pragma once

#include "study/lab/morphology/silhouette.h"

namespace interlock::morphology {

struct SurfaceTextureOptions {
  int cycles = 2;                       // erosion cycles, each followed later by a dilation; >= 1
  double disc_radius_fraction = 0.005;  // disc radius per cycle / particle's largest extent; > 0
  void Validate() const;                // throws InputError naming the field
};

// The image opened with a disc of `radius_pixels` (erosion then dilation, Euclidean).
BinaryImage Opening(const BinaryImage& image, double radius_pixels);

// ST of one view, percent of its area; `extent_pixels` is the particle's largest extent in
// pixels (the silhouette resolution). Only the image's largest piece is counted.
double SurfaceTexture(const BinaryImage& image, double extent_pixels,
                      const SurfaceTextureOptions& options = {});

}  // namespace interlock::morphology
