// Silhouettes: the three orthogonal binary images an aggregate image analyser takes of a
// particle.
//
// The University of Illinois Aggregate Image Analyzer (UIAIA) photographs each particle from
// the top, front and side with three cameras and thresholds the images to black and white
// (Rao, Tutumluer & Kim 2002, TRR 1787; Peralta 2016 §3.2, Figure 3.4). A clump of spheres
// projects orthogonally onto a union of discs (each sphere onto a disc of its own radius round
// its projected centre), so the images are rendered exactly up to the pixel grid: a pixel is
// particle when its centre lies in some disc.
//
// All three views share one pixel size, like calibrated cameras: `resolution` pixels span the
// particle's largest axis-aligned extent. Every image has a background border (`margin`
// pixels) so that outlines never touch its edge.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "study/lab/clumps/clump_template.h"

namespace interlock::morphology {

// The three camera directions. Image axes (u, v) are right-handed in the image plane.
enum class View {
  kFront,  // projection along y onto the xz plane: u = x, v = z
  kTop,    // projection along z onto the xy plane: u = x, v = y
  kSide,   // projection along x onto the yz plane: u = y, v = z
};
constexpr std::array<View, 3> kViews = {View::kFront, View::kTop, View::kSide};
std::string_view ViewName(View view);  // "front", "top", "side"

struct SilhouetteOptions {
  int resolution = 200;   // pixels across the particle's largest extent; >= 16
  int margin = 4;         // background pixels round the particle on every side; >= 1
  void Validate() const;  // throws InputError naming the field
};

// A binary image; pixel (i, j) covers [u0 + i·h, u0 + (i+1)·h] × [v0 + j·h, v0 + (j+1)·h]
// (h = pixel_size, m), row j = 0 at the bottom (smallest v).
struct BinaryImage {
  int width = 0;
  int height = 0;
  double pixel_size = 0.0;  // m
  double u0 = 0.0;          // m, image-plane coordinates of the lower-left corner
  double v0 = 0.0;
  std::vector<std::uint8_t> pixels;  // row-major, 1 = particle

  bool At(int i, int j) const {
    return i >= 0 && j >= 0 && i < width && j < height && pixels[Index(i, j)] != 0;
  }
  std::size_t Index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(i);
  }
  std::size_t Count() const;  // particle pixels
};

// The pixel size (m) RenderSilhouette uses for these pebbles: largest extent / resolution.
double SilhouettePixelSize(const std::vector<clumps::Pebble>& pebbles,
                           const SilhouetteOptions& options);

// Renders one view. Throws InputError when there are no pebbles or the options are invalid.
BinaryImage RenderSilhouette(const std::vector<clumps::Pebble>& pebbles, View view,
                             const SilhouetteOptions& options = {});

}  // namespace interlock::morphology
