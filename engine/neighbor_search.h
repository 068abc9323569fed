// NeighborSearch: builds the Verlet pair list with a hierarchy of cell grids.
//
// One grid sized by the largest sphere makes every small sphere test hundreds of neighbours
// when sizes differ by 10x or more (a 42 mm stone beside 2 mm geogrid spheres). Following
// Ogarko & Luding (2012, "A fast multilevel algorithm for contact detection of arbitrarily
// polydisperse objects", Comput. Phys. Commun. 183), spheres are sorted into levels whose cell
// sizes halve from one to the next; each sphere sits in the finest level its diameter fits,
// searches its own level's 27 cells for partners with a larger slot, and the 27 cells of every
// coarser level for all partners. A pair is thus found exactly once, from its smaller member.
//
// The search also yields a spatial order (slice along y, then level, then cell), which the
// World applies to the body arrays so that neighbours sit close in memory and each thread's
// contiguous range of slots is a slab holding every size (SpatialOrder).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/bodies.h"
#include "engine/domain.h"
#include "engine/pair_list.h"

namespace interlock {

struct NeighborSearchOptions {
  double skin = 0.0;          // [m] extra distance kept in the list
  bool hierarchical = true;   // false: one grid sized by the largest sphere (for comparison)
  int max_levels = 8;
  int threads = 1;
};

class NeighborSearch {
 public:
  // Assigns spheres to levels from their radii; call again whenever bodies are added.
  void Configure(const std::vector<double>& radius, const NeighborSearchOptions& options);

  // Bins the bodies (positions already wrapped) and returns the spatial order: slot k of the
  // sorted arrays should hold current slot order[k]. With `group` (one entry per body, values
  // below `group_count` naming a group, any other value none), the members of each group come
  // together, in their spatial order, where the group's first member falls: a rigid clump's
  // pebbles then share cache lines for the clump pass that gathers and moves them.
  std::vector<std::uint32_t> SpatialOrder(const std::vector<Vec3>& position,
                                          const Domain& domain,
                                          const std::vector<std::uint32_t>* group = nullptr,
                                          std::size_t group_count = 0);

  // Builds the pair list (no history) for the current positions (wrapped into the box).
  void BuildPairs(const std::vector<Vec3>& position, const std::vector<double>& radius,
                  const Domain& domain, PairList& pairs);

  int level_count() const { return static_cast<int>(levels_.size()); }
  std::size_t total_cells() const;
  std::size_t MemoryBytes() const;

 private:
  struct Level {
    double max_radius = 0.0;
    double cell_size = 0.0;        // requested (2·max_radius + skin)
    std::int32_t n[3] = {1, 1, 1};  // cells per axis
    Vec3 origin;                   // lower corner of the grid
    Vec3 inv_cell;                 // cells per metre on each axis
    std::vector<std::uint32_t> cell_start;  // CSR offsets into items, size cells+1
    std::vector<std::uint32_t> items;       // body slots, grouped by cell
    std::uint32_t body_count = 0;
  };

  void Bin(const std::vector<Vec3>& position, const Domain& domain);
  void CellOf(const Level& level, const Vec3& p, std::int32_t c[3]) const;

  NeighborSearchOptions options_;
  std::vector<Level> levels_;
  std::vector<std::uint8_t> level_of_;     // per body
  std::vector<std::uint32_t> cell_of_;     // per body, within its level
  std::vector<std::vector<std::uint32_t>> thread_first_, thread_second_;
  std::vector<std::vector<std::uint8_t>> thread_image_;
};

}  // namespace interlock
