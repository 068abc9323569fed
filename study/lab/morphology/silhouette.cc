#include "study/lab/morphology/silhouette.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/error.h"

namespace interlock::morphology {
namespace {

// Image-plane axes (indices into Vec3) of each view.
struct Axes {
  int u;
  int v;
};
Axes AxesOf(View view) {
  switch (view) {
    case View::kFront:
      return {0, 2};
    case View::kTop:
      return {0, 1};
    case View::kSide:
      return {1, 2};
  }
  return {0, 1};
}

}  // namespace

std::string_view ViewName(View view) {
  switch (view) {
    case View::kFront:
      return "front";
    case View::kTop:
      return "top";
    case View::kSide:
      return "side";
  }
  return "?";
}

void SilhouetteOptions::Validate() const {
  if (resolution < 16 || resolution > 20000) {
    throw InputError("resolution", std::to_string(resolution),
                     "must be 16 to 20000 pixels across the particle");
  }
  if (margin < 1 || margin > 1000) {
    throw InputError("margin", std::to_string(margin), "must be 1 to 1000 pixels");
  }
}

std::size_t BinaryImage::Count() const {
  return static_cast<std::size_t>(std::count(pixels.begin(), pixels.end(), std::uint8_t{1}));
}

double SilhouettePixelSize(const std::vector<clumps::Pebble>& pebbles,
                           const SilhouetteOptions& options) {
  return clumps::PebbleBounds(pebbles).LargestSide() / options.resolution;
}

BinaryImage RenderSilhouette(const std::vector<clumps::Pebble>& pebbles, View view,
                             const SilhouetteOptions& options) {
  options.Validate();
  if (pebbles.empty()) throw InputError("pebbles", "0 pebbles", "a silhouette needs a pebble");
  const clumps::Extent extent = clumps::PebbleBounds(pebbles);
  const double h = SilhouettePixelSize(pebbles, options);
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw InputError("pebbles", "extent " + std::to_string(extent.LargestSide()),
                     "must have a positive, finite size");
  }
  const Axes axes = AxesOf(view);
  BinaryImage image;
  image.pixel_size = h;
  image.u0 = extent.lower[axes.u] - options.margin * h;
  image.v0 = extent.lower[axes.v] - options.margin * h;
  image.width = static_cast<int>(std::ceil((extent.upper[axes.u] - extent.lower[axes.u]) / h)) +
                2 * options.margin;
  image.height = static_cast<int>(std::ceil((extent.upper[axes.v] - extent.lower[axes.v]) / h)) +
                 2 * options.margin;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height, 0);
  // Each disc sets the pixels whose centres it covers; only its bounding box is visited.
  for (const clumps::Pebble& p : pebbles) {
    const double cu = p.position[axes.u];
    const double cv = p.position[axes.v];
    const double r2 = p.radius * p.radius;
    const int i_lo = std::max(0, static_cast<int>(std::floor((cu - p.radius - image.u0) / h)));
    const int i_hi =
        std::min(image.width - 1, static_cast<int>(std::ceil((cu + p.radius - image.u0) / h)));
    const int j_lo = std::max(0, static_cast<int>(std::floor((cv - p.radius - image.v0) / h)));
    const int j_hi =
        std::min(image.height - 1, static_cast<int>(std::ceil((cv + p.radius - image.v0) / h)));
    for (int j = j_lo; j <= j_hi; ++j) {
      const double dv = image.v0 + (j + 0.5) * h - cv;
      for (int i = i_lo; i <= i_hi; ++i) {
        const double du = image.u0 + (i + 0.5) * h - cu;
        if (du * du + dv * dv <= r2) image.pixels[image.Index(i, j)] = 1;
      }
    }
  }
  return image;
}

}  // namespace interlock::morphology
