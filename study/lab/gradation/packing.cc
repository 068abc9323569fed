#include "study/lab/gradation/packing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>

#include "study/lab/gradation/input_check.h"
#include "study/lab/gradation/sphere_volume.h"
#include "study/lab/gradation/uniform.h"

namespace interlock::gradation {
namespace {

// At most this many grid cells (4 bytes each): for very wide gradations the cells grow beyond
// the smallest sphere rather than the grid beyond memory.
constexpr std::int64_t kMaxCells = std::int64_t{1} << 23;

// One axis of the cell grid.
struct Axis {
  double origin = 0.0;  // [m]
  double length = 0.0;  // [m]
  double width = 0.0;   // cell width [m]
  int cells = 1;
  bool periodic = false;

  // Cell indices covering [lo, hi] (wrapped on a periodic axis, clamped on a bounded one);
  // calls f(index) once per distinct cell.
  template <typename F>
  void ForRange(double lo, double hi, F&& f) const {
    auto first = static_cast<std::int64_t>(std::floor((lo - origin) / width));
    auto last = static_cast<std::int64_t>(std::floor((hi - origin) / width));
    if (periodic) {
      if (last - first + 1 >= cells) {
        for (int i = 0; i < cells; ++i) f(i);
        return;
      }
      for (std::int64_t i = first; i <= last; ++i) {
        f(static_cast<int>(((i % cells) + cells) % cells));
      }
      return;
    }
    first = std::clamp<std::int64_t>(first, 0, cells - 1);
    last = std::clamp<std::int64_t>(last, 0, cells - 1);
    for (std::int64_t i = first; i <= last; ++i) f(static_cast<int>(i));
  }
};

// Spheres listed per cell as singly linked lists in one pool (no per-cell allocations).
class CellGrid {
 public:
  CellGrid(const std::array<Axis, 3>& axes) : axes_(axes) {
    head_.assign(static_cast<std::size_t>(axes[0].cells) * axes[1].cells * axes[2].cells, -1);
  }

  // Lists sphere `id` in every cell that the cube centre ± reach touches.
  void Insert(std::int32_t id, const Vec3& centre, double reach) {
    ForCells(centre, reach, [&](std::size_t cell) {
      entries_.push_back({id, head_[cell]});
      head_[cell] = static_cast<std::int32_t>(entries_.size() - 1);
    });
  }

  // Calls f(id) for each sphere listed in a cell the cube centre ± reach touches (a sphere may
  // come more than once); stops and returns false as soon as f returns false.
  template <typename F>
  bool AllOf(const Vec3& centre, double reach, F&& f) const {
    bool ok = true;
    ForCells(centre, reach, [&](std::size_t cell) {
      for (std::int32_t e = head_[cell]; ok && e >= 0; e = entries_[e].next) {
        ok = f(entries_[e].id);
      }
    });
    return ok;
  }

 private:
  struct Entry {
    std::int32_t id;
    std::int32_t next;
  };

  template <typename F>
  void ForCells(const Vec3& c, double reach, F&& f) const {
    const auto nx = static_cast<std::size_t>(axes_[0].cells);
    const auto ny = static_cast<std::size_t>(axes_[1].cells);
    axes_[2].ForRange(c.z - reach, c.z + reach, [&](int k) {
      axes_[1].ForRange(c.y - reach, c.y + reach, [&](int j) {
        axes_[0].ForRange(c.x - reach, c.x + reach, [&](int i) {
          f((static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx +
            static_cast<std::size_t>(i));
        });
      });
    });
  }

  std::array<Axis, 3> axes_;
  std::vector<std::int32_t> head_;
  std::vector<Entry> entries_;
};

std::string PackingMessage(std::int64_t placed, std::int64_t requested, double reached,
                           double requested_fraction, std::int64_t attempts) {
  return "placed " + std::to_string(placed) + " of " + std::to_string(requested) +
         " spheres (solid fraction reached " + Number(reached) + " of " +
         Number(requested_fraction) + "): sphere " + std::to_string(placed + 1) +
         " (largest first) found no free place in " + std::to_string(attempts) +
         " trials; random sequential addition jams near solid fraction 0.38 for one size, so "
         "enlarge the region (a taller lift) or place fewer spheres";
}

}  // namespace

PackingError::PackingError(std::int64_t placed, std::int64_t requested,
                           double solid_fraction_reached, double solid_fraction_requested,
                           std::int64_t attempts_per_sphere)
    : InputError("packing", std::to_string(requested) + " spheres",
                 PackingMessage(placed, requested, solid_fraction_reached, solid_fraction_requested,
                                attempts_per_sphere)),
      placed_(placed),
      requested_(requested),
      solid_fraction_reached_(solid_fraction_reached),
      solid_fraction_requested_(solid_fraction_requested) {}

double PackingRegion::Volume() const {
  const Vec3 l = Lengths();
  return l.x * l.y * l.z;
}

void Validate(const PackingRegion& region, std::string_view path) {
  static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Require(std::isfinite(region.lower[a]), Path(path, std::string("lower/") + kAxis[a]),
            region.lower[a], "must be finite [m]");
    Require(std::isfinite(region.upper[a]) && region.upper[a] > region.lower[a],
            Path(path, std::string("upper/") + kAxis[a]), region.upper[a],
            "must be finite and above lower/" + std::string(kAxis[a]) + " = " +
                Number(region.lower[a]) + " m");
  }
}

void Validate(const PackingOptions& options, std::string_view path) {
  Require(std::isfinite(options.gap) && options.gap >= 0.0, Path(path, "gap"), options.gap,
          "must be a finite clearance >= 0 [m]");
  Require(options.attempts_per_sphere >= 1, Path(path, "attempts_per_sphere"),
          static_cast<double>(options.attempts_per_sphere), "must be >= 1");
}

PackingResult PackRandomLoose(std::span<const double> diameters, const PackingRegion& region,
                              std::uint64_t seed, const PackingOptions& options) {
  Validate(region);
  Validate(options);
  const Vec3 length = region.Lengths();
  const std::array<bool, 3> periodic{options.periodic_x, options.periodic_y, false};
  double dmin = 0.0, dmax = 0.0;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    const double d = diameters[i];
    const std::string where = "packing/diameters/" + std::to_string(i);
    Require(std::isfinite(d) && d > 0.0, where, d, "diameters must be finite and > 0 [m]");
    static constexpr std::array<const char*, 3> kAxis{"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      Require(d <= length[a], where, d,
              std::string("wider than the region along ") + kAxis[a] + " (" + Number(length[a]) +
                  " m)" + (periodic[a] ? ": the sphere would meet its own periodic image" : ""));
    }
    dmin = i == 0 ? d : std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const auto n = static_cast<std::int64_t>(diameters.size());
  if (n >= std::int64_t{1} << 30) {
    throw InputError("packing/diameters", std::to_string(n) + " spheres", "at most 2^30");
  }
  PackingResult result;
  result.centers.assign(diameters.size(), Vec3{});
  if (n == 0) return result;
  const double volume = region.Volume();
  const double requested_fraction = SolidVolume(diameters) / volume;
  if (!(requested_fraction < 1.0)) {
    throw InputError("packing/diameters", std::to_string(n) + " spheres",
                     "their solid volume is " + Number(requested_fraction) +
                         " times the region's: they cannot fit");
  }

  // The grid: cells about as wide as the smallest sphere plus the gap.
  const double h = std::max(dmin + options.gap, std::cbrt(volume / static_cast<double>(kMaxCells)));
  std::array<Axis, 3> axes;
  for (int a = 0; a < 3; ++a) {
    axes[a].origin = region.lower[a];
    axes[a].length = length[a];
    axes[a].cells = std::max(1, static_cast<int>(std::floor(length[a] / h)));
    axes[a].width = length[a] / axes[a].cells;
    axes[a].periodic = periodic[a];
  }
  CellGrid grid(axes);

  // Largest first; ties keep the input order (stable), so the order is fixed by the input.
  std::vector<std::int32_t> order(diameters.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t b) { return diameters[a] > diameters[b]; });

  auto separation = [&](const Vec3& p, const Vec3& q) {
    Vec3 d = q - p;
    for (int a = 0; a < 2; ++a) {
      if (periodic[a]) d[a] -= length[a] * std::round(d[a] / length[a]);
    }
    return d;
  };

  std::mt19937_64 rng(seed);
  double placed_volume = 0.0;
  const double half_gap = 0.5 * options.gap;
  for (std::int64_t rank = 0; rank < n; ++rank) {
    const std::int32_t id = order[static_cast<std::size_t>(rank)];
    const double r = 0.5 * diameters[id];
    bool placed = false;
    for (std::int64_t trial = 0; trial < options.attempts_per_sphere; ++trial) {
      ++result.attempts;
      Vec3 p;
      for (int a = 0; a < 3; ++a) {
        p[a] = periodic[a] ? UniformIn(rng, region.lower[a], region.upper[a])
                           : UniformIn(rng, region.lower[a] + r, region.upper[a] - r);
      }
      const bool free = grid.AllOf(p, r + half_gap, [&](std::int32_t other) {
        const double reach = r + 0.5 * diameters[other] + options.gap;
        return SquaredNorm(separation(p, result.centers[other])) >= reach * reach;
      });
      if (!free) continue;
      result.centers[id] = p;
      grid.Insert(id, p, r + half_gap);
      placed_volume += SphereVolume(diameters[id]);
      placed = true;
      break;
    }
    if (!placed) {
      throw PackingError(rank, n, placed_volume / volume, requested_fraction,
                         options.attempts_per_sphere);
    }
  }
  result.solid_fraction = placed_volume / volume;
  return result;
}

double SolidVolume(std::span<const double> diameters) {
  double sum = 0.0;
  for (double d : diameters) sum += SphereVolume(d);
  return sum;
}

double SolidFraction(std::span<const double> diameters, const PackingRegion& region) {
  return SolidVolume(diameters) / region.Volume();
}

double SolidFractionInSlab(std::span<const Vec3> centers, std::span<const double> diameters,
                           const PackingRegion& region, double z0, double z1) {
  if (centers.size() != diameters.size()) {
    throw InputError("packing/centers", std::to_string(centers.size()) + " centres",
                     "needs one centre per diameter (" + std::to_string(diameters.size()) + ")");
  }
  if (!(z1 > z0)) return 0.0;
  const Vec3 l = region.Lengths();
  double inside = 0.0;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    inside += SphereVolumeBetween(centers[i].z, 0.5 * diameters[i], z0, z1);
  }
  return inside / (l.x * l.y * (z1 - z0));
}

}  // namespace interlock::gradation
