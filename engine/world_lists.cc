// World: neighbour-list rebuilds (wrap, spatial sort, pair lists, history transfer).
#include <unordered_map>

#include "engine/thread_ranges.h"
#include "engine/world.h"

namespace interlock {
namespace {

// The work of a body's own passes (predict, integrate, its bonds) in pairs' worth of the
// contact stage: on the cyclic plate test the per-body stages and the contacts take about the
// same time, over 8,700 bodies and 23,600 pairs (engine/thread_ranges.h SplitByWork).
constexpr double kBodyWorkInPairs = 3.0;

}  // namespace

void World::RebuildLists() {
  StageClock clock(times_, Stage::kNeighbor);
  times_.neighbor_rebuilds++;
  Bodies& b = state_.bodies;
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) b.position[i] = state_.domain.Wrap(b.position[i]);

  std::vector<std::uint32_t> new_slot_of_old(n);
  if (model_.options.spatial_sort && n > 1) {
    // A clump's pebbles stay together (the clump pass reads and writes them as one).
    const std::vector<std::uint32_t> order =
        search_.SpatialOrder(b.position, state_.domain, &b.clump, state_.clumps.size());
    b.Permute(order);
    for (std::size_t k = 0; k < n; ++k) new_slot_of_old[order[k]] = static_cast<std::uint32_t>(k);
  } else {
    for (std::size_t k = 0; k < n; ++k) new_slot_of_old[k] = static_cast<std::uint32_t>(k);
  }

  RefreshBondSlots(new_slot_of_old);

  PairList old_pairs;
  std::swap(old_pairs, state_.pairs);
  WallPairList old_wall_pairs;
  std::swap(old_wall_pairs, state_.wall_pairs);
  if (!state_.clumps.position.empty()) RefreshClumps(new_slot_of_old);
  search_.BuildPairs(b.position, b.radius, state_.domain, state_.pairs);
  const std::size_t m = model_.materials.size();
  PairList& pairs = state_.pairs;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    pairs.coefficients[k] =
        static_cast<std::uint32_t>(b.material[pairs.first[k]] * m + b.material[pairs.second[k]]);
  }
  if (!state_.clumps.position.empty() || !model_.inert_pairs.empty()) DropExcludedPairs();
  BuildWallPairs();
  if (state_.lists_valid) TransferHistory(old_pairs, old_wall_pairs, new_slot_of_old);

  SplitBodies();
  AssignBondsToThreads();
  state_.position_at_build = b.position;
  for (WallState& w : state_.walls) w.displacement_at_build = w.displacement;
  max_displacement_sq_ = 0.0;
  state_.lists_valid = true;
}

void World::SplitBodies() {
  // Called where the pair list matches the bodies (after a rebuild, or by Prepare() with valid
  // lists): its CSR index has one entry per body and one more.
  body_split_ =
      SplitByWork(state_.pairs.start.data(), state_.bodies.size(), threads_, kBodyWorkInPairs);
}

void World::BuildWallPairs() {
  const Bodies& b = state_.bodies;
  WallPairList& out = state_.wall_pairs;
  out.Resize(0);
  WallContactGeometry g;
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (!WallGeometry(model_.walls[w], state_.walls[w], state_.domain, b.position[i],
                        b.radius[i], skin_, g)) {
        continue;
      }
      out.wall.push_back(static_cast<std::uint16_t>(w));
      out.body.push_back(static_cast<std::uint32_t>(i));
      out.shear.push_back({});
      out.rolling.push_back({});
      out.touching.push_back(0);
    }
  }
}

void World::TransferHistory(const PairList& old_pairs, const WallPairList& old_wall_pairs,
                            const std::vector<std::uint32_t>& new_slot_of_old) {
  // New pairs are grouped by first slot: index them so each old contact finds its pair by
  // scanning only the few pairs of one body.
  PairList& pairs = state_.pairs;
  const std::vector<std::uint32_t>& start = pairs.start;
  auto find = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    for (std::uint32_t p = start[a]; p < start[a + 1]; ++p) {
      if (pairs.second[p] == b) return p;
    }
    return -1;
  };
  for (std::size_t p = 0; p < old_pairs.size(); ++p) {
    if (!old_pairs.touching[p]) continue;
    const std::uint32_t a = new_slot_of_old[old_pairs.first[p]];
    const std::uint32_t b = new_slot_of_old[old_pairs.second[p]];
    std::int64_t q = find(a, b);
    if (q >= 0) {
      pairs.shear[q] = old_pairs.shear[p];
      pairs.rolling[q] = old_pairs.rolling[p];
      pairs.touching[q] = 1;
      continue;
    }
    q = find(b, a);
    if (q >= 0) {  // roles swapped: the stored shear force and moment act on `first`
      pairs.shear[q] = -old_pairs.shear[p];
      pairs.rolling[q] = -old_pairs.rolling[p];
      pairs.touching[q] = 1;
    }
  }
  std::unordered_map<std::uint64_t, std::size_t> wall_index;
  for (std::size_t p = 0; p < state_.wall_pairs.size(); ++p) {
    wall_index[(static_cast<std::uint64_t>(state_.wall_pairs.wall[p]) << 32) |
               state_.wall_pairs.body[p]] = p;
  }
  for (std::size_t p = 0; p < old_wall_pairs.size(); ++p) {
    if (!old_wall_pairs.touching[p]) continue;
    const std::uint64_t key = (static_cast<std::uint64_t>(old_wall_pairs.wall[p]) << 32) |
                              new_slot_of_old[old_wall_pairs.body[p]];
    const auto it = wall_index.find(key);
    if (it == wall_index.end()) continue;
    state_.wall_pairs.shear[it->second] = old_wall_pairs.shear[p];
    state_.wall_pairs.rolling[it->second] = old_wall_pairs.rolling[p];
    state_.wall_pairs.touching[it->second] = 1;
  }
}

}  // namespace interlock
