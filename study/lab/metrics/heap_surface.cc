#include "study/lab/metrics/heap_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace interlock {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Line {
  double slope = kNaN, intercept = kNaN;
};

// Least squares h = intercept + slope·r.
Line FitLine(const std::vector<double>& r, const std::vector<double>& h) {
  const auto n = static_cast<double>(r.size());
  if (r.size() < 2) return {};
  double mr = 0.0, mh = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    mr += r[i];
    mh += h[i];
  }
  mr /= n;
  mh /= n;
  double srr = 0.0, srh = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    srr += (r[i] - mr) * (r[i] - mr);
    srh += (r[i] - mr) * (h[i] - mh);
  }
  if (!(srr > 0.0)) return {};
  Line line;
  line.slope = srh / srr;
  line.intercept = mh - line.slope * mr;
  return line;
}

// The median of a copy.
double Median(std::vector<double> v) {
  const std::size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  const double upper = v[n / 2];
  if (n % 2) return upper;
  return 0.5 *
         (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2)));
}

// FitLine, then drop the points whose residual exceeds 3 robust standard deviations (1.4826 ×
// the median absolute residual, at least 1 µm) and fit again, until no point is dropped or
// fewer than `min_points` would remain. A bin near the axis holds few particles, and its
// highest may be a pebble deep in the heap: one such point would tilt a sector's line.
Line FitLineRobust(std::vector<double>& r, std::vector<double>& h, std::size_t min_points) {
  Line line = FitLine(r, h);
  for (int pass = 0; pass < 10 && std::isfinite(line.slope); ++pass) {
    std::vector<double> residual(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      residual[i] = std::abs(h[i] - (line.intercept + line.slope * r[i]));
    }
    const double limit = std::max(3.0 * 1.4826 * Median(residual), 1e-6);
    std::vector<double> kept_r, kept_h;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (residual[i] <= limit) {
        kept_r.push_back(r[i]);
        kept_h.push_back(h[i]);
      }
    }
    if (kept_r.size() == r.size() || kept_r.size() < min_points) break;
    r.swap(kept_r);
    h.swap(kept_h);
    line = FitLine(r, h);
  }
  return line;
}

double AngleDeg(double slope) { return std::atan(-slope) * 180.0 / std::numbers::pi; }

// The centre radius of bin b.
double BinRadius(std::size_t b, double bin_width) {
  return (static_cast<double>(b) + 0.5) * bin_width;
}

void CheckInputs(const std::vector<SurfaceSphere>& spheres, const HeapFitOptions& o) {
  if (spheres.empty()) throw std::invalid_argument("FitHeapSurface: no spheres");
  if (o.sectors < 1) throw std::invalid_argument("FitHeapSurface: sectors must be >= 1");
  if (!(o.bin_width > 0.0)) throw std::invalid_argument("FitHeapSurface: bin_width must be > 0");
  if (!(o.fit_lower >= 0.0 && o.fit_lower < o.fit_upper && o.fit_upper <= 1.0)) {
    throw std::invalid_argument("FitHeapSurface: need 0 <= fit_lower < fit_upper <= 1");
  }
}

// fit.highest_top, and the axis: the volume centroid (x, y) of the spheres whose tops are in
// the upper half.
void FindAxis(const std::vector<SurfaceSphere>& spheres, const HeapFitOptions& o, HeapFit& fit) {
  for (const SurfaceSphere& s : spheres) {
    fit.highest_top = std::max(fit.highest_top, s.centre.z + s.radius - o.floor_height);
  }
  double w = 0.0, x = 0.0, y = 0.0;
  for (const SurfaceSphere& s : spheres) {
    if (s.centre.z + s.radius - o.floor_height < 0.5 * fit.highest_top) continue;
    const double v = s.radius * s.radius * s.radius;
    w += v;
    x += v * s.centre.x;
    y += v * s.centre.y;
  }
  fit.centre_x = x / w;
  fit.centre_y = y / w;
}

// The surface height over each radial bin of each sector: top[sector * bins + bin], -inf where
// no sphere reaches.
struct SectorTops {
  std::size_t sectors = 0;
  std::size_t bins = 0;
  std::vector<double> top;
};

constexpr double kNone = -std::numeric_limits<double>::infinity();

// The surface height over each bin's centre radius, per sector: the highest point there of
// any sphere whose centre lies in the sector, each sphere seen along the radial line through
// its centre (height z + sqrt(R² − (r_bin − r)²) for |r_bin − r| <= R).
SectorTops SurfaceTops(const std::vector<SurfaceSphere>& spheres, const HeapFitOptions& o,
                       const HeapFit& fit) {
  double r_max = 0.0;
  for (const SurfaceSphere& s : spheres) {
    r_max = std::max(r_max,
                     std::hypot(s.centre.x - fit.centre_x, s.centre.y - fit.centre_y) + s.radius);
  }
  SectorTops grid;
  grid.bins = static_cast<std::size_t>(std::floor(r_max / o.bin_width)) + 1;
  grid.sectors = static_cast<std::size_t>(o.sectors);
  const std::size_t bins = grid.bins, sectors = grid.sectors;
  grid.top.assign(sectors * bins, kNone);
  const double two_pi = 2.0 * std::numbers::pi;
  for (const SurfaceSphere& s : spheres) {
    const double dx = s.centre.x - fit.centre_x, dy = s.centre.y - fit.centre_y;
    const double r = std::hypot(dx, dy);
    double phi = std::atan2(dy, dx);
    if (phi < 0.0) phi += two_pi;
    const auto sector =
        std::min(sectors - 1, static_cast<std::size_t>(std::floor(phi / two_pi * o.sectors)));
    const double first = std::max(0.0, std::floor((r - s.radius) / o.bin_width));
    const auto last =
        std::min(bins - 1, static_cast<std::size_t>(std::floor((r + s.radius) / o.bin_width)));
    for (auto b = static_cast<std::size_t>(first); b <= last; ++b) {
      const double d = BinRadius(b, o.bin_width) - r;
      if (std::abs(d) > s.radius) continue;
      const double h = s.centre.z - o.floor_height + std::sqrt(s.radius * s.radius - d * d);
      double& t = grid.top[sector * bins + b];
      t = std::max(t, h);
    }
  }
  return grid;
}

// Each sector's surface: from its first occupied bin outward up to the first two empty bins
// in a row; bins beyond are dropped (set to -inf in grid). Fills the mean profile, the height
// and peak radius of `fit`, and returns the peak's bin.
std::size_t TrimAndProfile(SectorTops& grid, const HeapFitOptions& o, HeapFit& fit) {
  const std::size_t bins = grid.bins, sectors = grid.sectors;
  std::vector<double>& top = grid.top;
  std::vector<double> profile_sum(bins, 0.0);
  std::vector<int> profile_count(bins, 0);
  std::size_t farthest = 0;
  for (std::size_t s = 0; s < sectors; ++s) {
    int empty_run = 0;
    bool started = false;
    for (std::size_t b = 0; b < bins; ++b) {
      const std::size_t k = s * bins + b;
      if (!std::isfinite(top[k])) {
        if (started && ++empty_run >= 2) {
          std::fill(top.begin() + static_cast<std::ptrdiff_t>(k),
                    top.begin() + static_cast<std::ptrdiff_t>((s + 1) * bins), kNone);
          break;
        }
        continue;
      }
      started = true;
      empty_run = 0;
      profile_sum[b] += top[k];
      profile_count[b] += 1;
      farthest = std::max(farthest, b);
    }
  }
  std::size_t peak_bin = 0;
  for (std::size_t b = 0; b <= farthest && b < bins; ++b) {
    if (profile_count[b] == 0) continue;
    fit.profile_radius.push_back(BinRadius(b, o.bin_width));
    fit.profile_height.push_back(profile_sum[b] / profile_count[b]);
    if (fit.profile_height.back() > fit.height) {
      fit.height = fit.profile_height.back();
      peak_bin = b;
    }
  }
  fit.peak_radius = BinRadius(peak_bin, o.bin_width);
  return peak_bin;
}

// The flank of each sector beyond the peak, between fit_lower and fit_upper of the height, and
// its line: the sectors' angles, their mean and spread, and the pooled line of all flanks.
void FitFlanks(const SectorTops& grid, std::size_t peak_bin, const HeapFitOptions& o,
               HeapFit& fit) {
  const std::size_t bins = grid.bins, sectors = grid.sectors;
  const std::vector<double>& top = grid.top;
  const double lower = std::max(o.fit_lower * fit.height, o.min_height);
  const double upper = o.fit_upper * fit.height;
  std::vector<double> all_r, all_h;
  std::vector<double> angles;
  for (std::size_t s = 0; s < sectors; ++s) {
    std::vector<double> r, h;
    for (std::size_t b = peak_bin; b < bins; ++b) {
      const std::size_t k = s * bins + b;
      if (std::isfinite(top[k]) && top[k] >= lower && top[k] <= upper) {
        r.push_back(BinRadius(b, o.bin_width));
        h.push_back(top[k]);
      }
    }
    double angle = kNaN;
    const auto min_points = static_cast<std::size_t>(std::max(2, o.min_points));
    if (r.size() >= min_points) {
      const Line line = FitLineRobust(r, h, min_points);
      if (std::isfinite(line.slope)) {
        angle = AngleDeg(line.slope);
        angles.push_back(angle);
      }
    }
    fit.sector_angle_deg.push_back(angle);
    all_r.insert(all_r.end(), r.begin(), r.end());
    all_h.insert(all_h.end(), h.begin(), h.end());
  }
  fit.sectors_fitted = static_cast<int>(angles.size());
  if (angles.empty()) {
    fit.angle_deg = fit.angle_std_deg = kNaN;
  } else {
    double mean = 0.0;
    for (double a : angles) mean += a;
    mean /= static_cast<double>(angles.size());
    double var = 0.0;
    for (double a : angles) var += (a - mean) * (a - mean);
    fit.angle_deg = mean;
    fit.angle_std_deg =
        angles.size() > 1 ? std::sqrt(var / static_cast<double>(angles.size() - 1)) : 0.0;
  }
  const Line pooled =
      FitLineRobust(all_r, all_h, static_cast<std::size_t>(std::max(2, o.min_points)));
  fit.flank_points = static_cast<int>(all_r.size());
  fit.pooled_angle_deg = std::isfinite(pooled.slope) ? AngleDeg(pooled.slope) : kNaN;
  fit.base_radius =
      (std::isfinite(pooled.slope) && pooled.slope < 0.0) ? -pooled.intercept / pooled.slope : kNaN;
}

}  // namespace

HeapFit FitHeapSurface(const std::vector<SurfaceSphere>& spheres, const HeapFitOptions& o) {
  CheckInputs(spheres, o);
  HeapFit fit;
  FindAxis(spheres, o, fit);
  SectorTops grid = SurfaceTops(spheres, o, fit);
  const std::size_t peak_bin = TrimAndProfile(grid, o, fit);
  FitFlanks(grid, peak_bin, o, fit);
  return fit;
}

}  // namespace interlock
