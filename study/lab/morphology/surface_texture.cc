#include "study/lab/morphology/surface_texture.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/error.h"
#include "study/lab/morphology/outline.h"

namespace interlock::morphology {
namespace {

constexpr double kFar = 1e20;  // "no site" in the distance transform, larger than any d²

// One-dimensional squared distance transform of Felzenszwalb & Huttenlocher (2012, §2.1):
// d[q] = min_p (q − p)² + f[p], by the lower envelope of parabolas. `f` and `d` have n entries.
void Transform1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                 std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  // z[0] = −∞ stops the backtracking at the first parabola.
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + q * static_cast<double>(q)) - (f[p] + p * static_cast<double>(p))) /
          (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

// Squared Euclidean distance (in pixels) from each pixel centre to the nearest pixel whose
// value equals `site`.
std::vector<double> SquaredDistanceTo(const BinaryImage& image, std::uint8_t site) {
  const int w = image.width;
  const int h = image.height;
  std::vector<double> dist(image.pixels.size());
  for (std::size_t k = 0; k < dist.size(); ++k) dist[k] = image.pixels[k] == site ? 0.0 : kFar;
  const int n = std::max(w, h);
  std::vector<double> f(n);
  std::vector<double> d(n);
  std::vector<int> v(n);
  std::vector<double> z(n + 1);
  // Columns, then rows (the transform is separable).
  f.resize(h);
  d.resize(h);
  for (int i = 0; i < w; ++i) {
    for (int j = 0; j < h; ++j) f[j] = dist[image.Index(i, j)];
    Transform1d(f, d, v, z);
    for (int j = 0; j < h; ++j) dist[image.Index(i, j)] = d[j];
  }
  f.resize(w);
  d.resize(w);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) f[i] = dist[image.Index(i, j)];
    Transform1d(f, d, v, z);
    for (int i = 0; i < w; ++i) dist[image.Index(i, j)] = d[i];
  }
  return dist;
}

}  // namespace

void SurfaceTextureOptions::Validate() const {
  if (cycles < 1 || cycles > 1000) {
    throw InputError("surface texture cycles", std::to_string(cycles), "must be 1 to 1000");
  }
  if (!std::isfinite(disc_radius_fraction) || disc_radius_fraction <= 0.0 ||
      disc_radius_fraction > 0.5) {
    throw InputError("surface texture disc_radius_fraction",
                     fmt::format("{}", disc_radius_fraction),
                     "must be in (0, 0.5] of the particle's largest extent");
  }
}

BinaryImage Opening(const BinaryImage& image, double radius_pixels) {
  const double r2 = radius_pixels * radius_pixels;
  // Erosion: keep the pixels farther than R from every background pixel. The image border
  // counts as background too: the silhouette's margin guarantees a background pixel there.
  const std::vector<double> to_background = SquaredDistanceTo(image, 0);
  BinaryImage eroded = image;
  for (std::size_t k = 0; k < eroded.pixels.size(); ++k) {
    eroded.pixels[k] = image.pixels[k] && to_background[k] > r2;
  }
  // Dilation: every pixel within R of a survivor.
  const std::vector<double> to_survivor = SquaredDistanceTo(eroded, 1);
  BinaryImage opened = image;
  for (std::size_t k = 0; k < opened.pixels.size(); ++k) opened.pixels[k] = to_survivor[k] <= r2;
  return opened;
}

double SurfaceTexture(const BinaryImage& image, double extent_pixels,
                      const SurfaceTextureOptions& options) {
  options.Validate();
  const BinaryImage piece = LargestPiece(image);
  const double before = static_cast<double>(piece.Count());
  if (before == 0.0) return 0.0;
  const double radius = options.cycles * options.disc_radius_fraction * extent_pixels;
  const double after = static_cast<double>(Opening(piece, radius).Count());
  return 100.0 * (before - after) / before;
}

}  // namespace interlock::morphology
