#include "study/lab/morphology/outline.h"

#include <cmath>
#include <cstdint>

#include "engine/error.h"

namespace interlock::morphology {
namespace {

struct Step {
  int du;
  int dv;
};
Step Left(Step d) { return {-d.dv, d.du}; }
Step Right(Step d) { return {d.dv, -d.du}; }

// The pixel whose centre is corner + 0.5·d + 0.5·side (side = the left or right normal): the
// pixel ahead of a corner on that side of the walking direction d.
bool Ahead(const BinaryImage& image, int x, int y, Step d, Step side) {
  // Centre = (x + (d.du + side.du)/2, y + (d.dv + side.dv)/2); the pixel index is its floor.
  const int i = x + ((d.du + side.du) >= 0 ? (d.du + side.du) / 2 : -1);
  const int j = y + ((d.dv + side.dv) >= 0 ? (d.dv + side.dv) / 2 : -1);
  return image.At(i, j);
}

}  // namespace

double SignedArea(const std::vector<Point2>& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point2& a = polygon[k];
    const Point2& b = polygon[(k + 1) % polygon.size()];
    twice += a.u * b.v - b.u * a.v;
  }
  return 0.5 * twice;
}

double ClosedLength(const std::vector<Point2>& polygon) {
  double length = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point2& a = polygon[k];
    const Point2& b = polygon[(k + 1) % polygon.size()];
    length += std::hypot(b.u - a.u, b.v - a.v);
  }
  return length;
}

BinaryImage LargestPiece(const BinaryImage& image) {
  // Label 8-connected pieces by flood fill; keep the largest.
  std::vector<int> label(image.pixels.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<int> stack;
  for (int j = 0; j < image.height; ++j) {
    for (int i = 0; i < image.width; ++i) {
      const std::size_t start = image.Index(i, j);
      if (!image.pixels[start] || label[start] >= 0) continue;
      const int id = static_cast<int>(sizes.size());
      sizes.push_back(0);
      label[start] = id;
      stack.assign(1, static_cast<int>(start));
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        ++sizes[id];
        const int pi = p % image.width;
        const int pj = p / image.width;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            if (!image.At(pi + di, pj + dj)) continue;
            const std::size_t q = image.Index(pi + di, pj + dj);
            if (label[q] >= 0) continue;
            label[q] = id;
            stack.push_back(static_cast<int>(q));
          }
        }
      }
    }
  }
  BinaryImage piece = image;
  if (sizes.size() <= 1) return piece;
  int best = 0;
  for (int id = 1; id < static_cast<int>(sizes.size()); ++id) {
    if (sizes[id] > sizes[best]) best = id;
  }
  for (std::size_t k = 0; k < piece.pixels.size(); ++k) piece.pixels[k] = label[k] == best;
  return piece;
}

Outline TraceOutline(const BinaryImage& full) {
  const BinaryImage image = LargestPiece(full);
  int i0 = -1;
  int j0 = -1;
  for (int j = 0; j < image.height && i0 < 0; ++j) {
    for (int i = 0; i < image.width; ++i) {
      if (image.At(i, j)) {
        i0 = i;
        j0 = j;
        break;
      }
    }
  }
  if (i0 < 0) throw InputError("silhouette", "0 particle pixels", "has no outline to trace");

  // Walk the pixel edges from the lower-left corner of pixel (i0, j0) eastwards: the pixel below
  // is background (it is the lowest row), so this edge is on the outer boundary.
  std::vector<std::pair<int, int>> corners;
  int x = i0;
  int y = j0;
  Step d{1, 0};
  const int x_start = x;
  const int y_start = y;
  const Step d_start = d;
  const std::size_t limit = 4 * image.pixels.size() + 8;  // guards against a logic error only
  do {
    corners.emplace_back(x, y);
    x += d.du;
    y += d.dv;
    if (Ahead(image, x, y, d, Right(d))) {
      d = Right(d);
    } else if (!Ahead(image, x, y, d, Left(d))) {
      d = Left(d);
    }
  } while ((x != x_start || y != y_start || d.du != d_start.du || d.dv != d_start.dv) &&
           corners.size() < limit);

  Outline outline;
  const double h = image.pixel_size;
  outline.corners.reserve(corners.size());
  outline.boundary.reserve(corners.size());
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const auto [ax, ay] = corners[k];
    const auto [bx, by] = corners[(k + 1) % corners.size()];
    outline.corners.push_back({image.u0 + ax * h, image.v0 + ay * h});
    outline.boundary.push_back({image.u0 + 0.5 * (ax + bx) * h, image.v0 + 0.5 * (ay + by) * h});
  }
  outline.area = SignedArea(outline.corners);
  outline.perimeter = ClosedLength(outline.boundary);
  return outline;
}

}  // namespace interlock::morphology
