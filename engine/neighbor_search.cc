#include "engine/neighbor_search.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace interlock {

void NeighborSearch::Configure(const std::vector<double>& radius,
                               const NeighborSearchOptions& options) {
  options_ = options;
  levels_.clear();
  level_of_.assign(radius.size(), 0);
  if (radius.empty()) return;
  const double skin = options.skin;
  const double r_max = *std::max_element(radius.begin(), radius.end());
  const double coarsest = 2.0 * r_max + skin;
  const int max_levels = options.hierarchical ? std::max(1, options.max_levels) : 1;

  // Level L has cells of coarsest / 2^L; a body goes to the finest level it fits.
  std::vector<int> raw_level(radius.size());
  std::vector<bool> used(max_levels, false);
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const double need = 2.0 * radius[i] + skin;
    int level = static_cast<int>(std::floor(std::log2(coarsest / need)));
    level = std::clamp(level, 0, max_levels - 1);
    while (level > 0 && coarsest / std::ldexp(1.0, level) < need) --level;  // rounding guard
    raw_level[i] = level;
    used[level] = true;
  }
  std::vector<int> compact(max_levels, -1);
  for (int l = 0; l < max_levels; ++l) {
    if (!used[l]) continue;
    compact[l] = static_cast<int>(levels_.size());
    levels_.emplace_back();
  }
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const int l = compact[raw_level[i]];
    level_of_[i] = static_cast<std::uint8_t>(l);
    levels_[l].max_radius = std::max(levels_[l].max_radius, radius[i]);
    levels_[l].body_count++;
  }
  for (Level& level : levels_) level.cell_size = 2.0 * level.max_radius + skin;
}

std::size_t NeighborSearch::total_cells() const {
  std::size_t total = 0;
  for (const Level& l : levels_) total += static_cast<std::size_t>(l.n[0]) * l.n[1] * l.n[2];
  return total;
}

std::size_t NeighborSearch::MemoryBytes() const {
  std::size_t bytes = level_of_.capacity() + cell_of_.capacity() * sizeof(std::uint32_t);
  for (const Level& l : levels_) {
    bytes += (l.cell_start.capacity() + l.items.capacity()) * sizeof(std::uint32_t);
  }
  for (std::size_t t = 0; t < thread_first_.size(); ++t) {
    bytes += (thread_first_[t].capacity() + thread_second_[t].capacity()) * sizeof(std::uint32_t) +
             thread_image_[t].capacity();
  }
  return bytes;
}

void NeighborSearch::CellOf(const Level& level, const Vec3& p, std::int32_t c[3]) const {
  for (int a = 0; a < 3; ++a) {
    auto k = static_cast<std::int32_t>(std::floor((p[a] - level.origin[a]) * level.inv_cell[a]));
    c[a] = std::clamp(k, 0, level.n[a] - 1);
  }
}

void NeighborSearch::Bin(const std::vector<Vec3>& position, const Domain& domain) {
  const std::size_t n_bodies = position.size();
  // Bounds of the open axes: the bodies' extent (walls, not the domain, confine them there).
  Vec3 lo = domain.lower, hi = domain.upper;
  for (int a = 0; a < 3; ++a) {
    if (domain.periodic[a] || n_bodies == 0) continue;
    double mn = position[0][a], mx = position[0][a];
    for (const Vec3& p : position) {
      mn = std::min(mn, p[a]);
      mx = std::max(mx, p[a]);
    }
    lo[a] = mn;
    hi[a] = mx;
  }
  for (Level& level : levels_) {
    double cell = level.cell_size;
    // Keep the dense cell array within a few cells per body: larger cells are always correct.
    const double cap = 8.0 * static_cast<double>(n_bodies) + 64.0;
    for (int attempt = 0; attempt < 64; ++attempt) {
      double total = 1.0;
      for (int a = 0; a < 3; ++a) {
        const double extent = std::max(hi[a] - lo[a], 0.0);
        level.n[a] = std::max(1, static_cast<int>(std::floor(extent / cell)));
        total *= level.n[a];
      }
      if (total <= cap) break;
      cell *= std::cbrt(total / cap) * 1.01;
    }
    for (int a = 0; a < 3; ++a) {
      const double extent = std::max(hi[a] - lo[a], 0.0);
      level.origin[a] = lo[a];
      level.inv_cell[a] = extent > 0.0 ? level.n[a] / extent : 0.0;
    }
    const std::size_t cells = static_cast<std::size_t>(level.n[0]) * level.n[1] * level.n[2];
    level.cell_start.assign(cells + 1, 0);
    level.items.resize(level.body_count);
  }
  cell_of_.resize(n_bodies);
  for (std::size_t i = 0; i < n_bodies; ++i) {
    Level& level = levels_[level_of_[i]];
    std::int32_t c[3];
    CellOf(level, position[i], c);
    const std::uint32_t cell = static_cast<std::uint32_t>((c[2] * level.n[1] + c[1]) * level.n[0] + c[0]);
    cell_of_[i] = cell;
    level.cell_start[cell + 1]++;
  }
  for (Level& level : levels_) {
    for (std::size_t k = 1; k < level.cell_start.size(); ++k) {
      level.cell_start[k] += level.cell_start[k - 1];
    }
  }
  // Counting sort, stable in slot order.
  std::vector<std::vector<std::uint32_t>> fill(levels_.size());
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    fill[l].assign(levels_[l].cell_start.begin(), levels_[l].cell_start.end() - 1);
  }
  for (std::size_t i = 0; i < n_bodies; ++i) {
    const int l = level_of_[i];
    levels_[l].items[fill[l][cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
}

namespace {

// SpatialOrder's `group` rule: see neighbor_search.h.
void KeepGroupsTogether(const std::vector<std::uint32_t>& group, std::size_t group_count,
                        std::vector<std::uint32_t>& order) {
  // Each body's key is its rank in `order`, or its group's first member's rank; a stable
  // counting sort by key then moves every member up behind the first one, and leaves the
  // relative order of everything else (and of the members) as it was.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const std::size_t n = order.size();
  std::vector<std::uint32_t> first_rank(group_count, kNone);
  std::vector<std::uint32_t> key(n);
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t g = group[order[k]];
    std::uint32_t rank = static_cast<std::uint32_t>(k);
    if (g < group_count) {
      if (first_rank[g] == kNone) first_rank[g] = rank;
      rank = first_rank[g];
    }
    key[k] = rank;
    start[rank + 1]++;
  }
  for (std::size_t k = 1; k <= n; ++k) start[k] += start[k - 1];
  std::vector<std::uint32_t> grouped(n);
  for (std::size_t k = 0; k < n; ++k) grouped[start[key[k]]++] = order[k];
  order.swap(grouped);
}

}  // namespace

std::vector<std::uint32_t> NeighborSearch::SpatialOrder(const std::vector<Vec3>& position,
                                                        const Domain& domain,
                                                        const std::vector<std::uint32_t>* group,
                                                        std::size_t group_count) {
  Bin(position, domain);
  // Slices first, then level, then cell. The slices are the coarsest grid's rows along y: a
  // horizontal axis, so that each slice holds a full-height column of every layer. Ordering by
  // level alone would put all the small spheres (a geogrid's) after all the large ones, and the
  // threads, which take contiguous ranges of slots, would get one kind each — the small
  // spheres' bonds and the stones' contacts would then be split unevenly among them, and a
  // thread would write forces into memory another core had just written (perf, the cyclic
  // plate test). With slices, every range of slots is a slab of the whole specimen.
  // With one size level there is nothing to interleave, and the plain cell order (z slowest)
  // keeps one thread boundary, a horizontal plane, where y-slices have two (one across the
  // periodic boundary): the 2-thread dense bed ran 4 % slower sliced.
  const Level& coarsest = levels_.front();
  const auto slices = levels_.size() > 1 ? static_cast<std::size_t>(coarsest.n[1]) : 1;
  std::vector<std::uint32_t> slice_of(position.size());
  std::vector<std::uint32_t> slice_start(slices + 1, 0);
  for (std::size_t i = 0; i < position.size(); ++i) {
    std::int32_t c[3];
    CellOf(coarsest, position[i], c);
    const std::uint32_t slice = slices > 1 ? static_cast<std::uint32_t>(c[1]) : 0;
    slice_of[i] = slice;
    slice_start[slice + 1]++;
  }
  for (std::size_t s = 1; s <= slices; ++s) slice_start[s] += slice_start[s - 1];
  // Counting sort by slice, stable in (level, cell) order.
  std::vector<std::uint32_t> order(position.size());
  for (const Level& level : levels_) {
    for (const std::uint32_t i : level.items) order[slice_start[slice_of[i]]++] = i;
  }
  if (group != nullptr && group_count > 0) KeepGroupsTogether(*group, group_count, order);
  // level_of_ follows the bodies.
  std::vector<std::uint8_t> permuted(level_of_.size());
  for (std::size_t k = 0; k < order.size(); ++k) permuted[k] = level_of_[order[k]];
  level_of_.swap(permuted);
  return order;
}

namespace {

// Neighbour cell indices along one axis: -1, 0, +1 around c, wrapped on periodic axes without
// repeating a cell when the axis has fewer than three cells.
int AxisNeighbors(int c, int n, bool periodic, int out[3]) {
  if (periodic) {
    if (n >= 3) {
      out[0] = (c + n - 1) % n;
      out[1] = c;
      out[2] = (c + 1) % n;
      return 3;
    }
    out[0] = 0;
    if (n == 2) out[1] = 1;
    return n;
  }
  int count = 0;
  for (int k = std::max(0, c - 1); k <= std::min(n - 1, c + 1); ++k) out[count++] = k;
  return count;
}

}  // namespace

void NeighborSearch::BuildPairs(const std::vector<Vec3>& position,
                                const std::vector<double>& radius, const Domain& domain,
                                PairList& pairs) {
  Bin(position, domain);
  const std::size_t n_bodies = position.size();
  const int threads = std::max(1, options_.threads);
  thread_first_.resize(threads);
  thread_second_.resize(threads);
  thread_image_.resize(threads);
  const Vec3 length = domain.Lengths();
  const Vec3 half = 0.5 * length;
  const double skin = options_.skin;

#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    auto& out_first = thread_first_[t];
    auto& out_second = thread_second_[t];
    auto& out_image = thread_image_[t];
    out_first.clear();
    out_second.clear();
    out_image.clear();
    const std::size_t begin = n_bodies * t / threads;
    const std::size_t end = n_bodies * (t + 1) / threads;
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 xi = position[i];
      const double ri = radius[i];
      const int own = level_of_[i];
      for (int b = 0; b <= own; ++b) {
        const Level& level = levels_[b];
        std::int32_t c[3];
        CellOf(level, xi, c);
        int nx[3], ny[3], nz[3];
        const int cx = AxisNeighbors(c[0], level.n[0], domain.periodic[0], nx);
        const int cy = AxisNeighbors(c[1], level.n[1], domain.periodic[1], ny);
        const int cz = AxisNeighbors(c[2], level.n[2], domain.periodic[2], nz);
        for (int kz = 0; kz < cz; ++kz) {
          for (int ky = 0; ky < cy; ++ky) {
            for (int kx = 0; kx < cx; ++kx) {
              const std::size_t cell =
                  (static_cast<std::size_t>(nz[kz]) * level.n[1] + ny[ky]) * level.n[0] + nx[kx];
              for (std::uint32_t k = level.cell_start[cell]; k < level.cell_start[cell + 1]; ++k) {
                const std::uint32_t j = level.items[k];
                if (b == own && j <= i) continue;
                Vec3 d = position[j] - xi;
                int image[3] = {0, 0, 0};
                for (int a = 0; a < 3; ++a) {
                  if (!domain.periodic[a]) continue;
                  if (d[a] > half[a]) {
                    d[a] -= length[a];
                    image[a] = -1;
                  } else if (d[a] < -half[a]) {
                    d[a] += length[a];
                    image[a] = 1;
                  }
                }
                const double reach = ri + radius[j] + skin;
                if (SquaredNorm(d) >= reach * reach) continue;
                out_first.push_back(static_cast<std::uint32_t>(i));
                out_second.push_back(j);
                out_image.push_back(
                    static_cast<std::uint8_t>((image[0] + 1) + 3 * (image[1] + 1) + 9 * (image[2] + 1)));
              }
            }
          }
        }
      }
    }
  }
  std::size_t total = 0;
  for (int t = 0; t < threads; ++t) total += thread_first_[t].size();
  pairs.Resize(total);
  std::size_t offset = 0;
  for (int t = 0; t < threads; ++t) {
    std::copy(thread_first_[t].begin(), thread_first_[t].end(), pairs.first.begin() + offset);
    std::copy(thread_second_[t].begin(), thread_second_[t].end(), pairs.second.begin() + offset);
    std::copy(thread_image_[t].begin(), thread_image_[t].end(), pairs.image.begin() + offset);
    offset += thread_first_[t].size();
  }
  std::fill(pairs.shear.begin(), pairs.shear.end(), Vec3{});
  std::fill(pairs.rolling.begin(), pairs.rolling.end(), Vec3{});
  std::fill(pairs.touching.begin(), pairs.touching.end(), 0);
  pairs.IndexByFirst(n_bodies);
}

}  // namespace interlock
