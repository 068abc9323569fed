// How the force stages split a list among OpenMP threads: fixed contiguous ranges, so that the
// same list and thread count always give each thread the same items (world_step.cc, "Parallel
// scheme").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace interlock {

// First item of thread t's range when n items are split among `threads`.
inline std::size_t ChunkBegin(std::size_t n, int t, int threads) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
}

// Splits bodies 0..n-1 into `threads` contiguous ranges of about equal work and returns the
// threads + 1 boundaries; every per-body stage (predict, contacts by first body, bonds by first
// body, integrate) uses this one split (World::ThreadBodyRange), so that a thread mostly writes
// the cache lines its own core wrote last, and the spatial order (NeighborSearch::
// SpatialOrder) makes each range a slab holding its share of every size. A body's work counts
// as `body_weight` plus the pairs it heads (pair_start: the pair list's CSR index, n + 1
// entries): the pairs that cross a slice boundary, the periodic one included, are listed under
// the lower slot, so an equal split by bodies gave the first thread about 10 % more contacts on
// the cyclic plate test. (On the sliced 2-thread dense bed the weighting took back 2 of the 6 %
// that slicing with an equal split had cost; the cyclic test ran as fast either way.)
inline std::vector<std::size_t> SplitByWork(const std::uint32_t* pair_start, std::size_t n,
                                            int threads, double body_weight) {
  std::vector<std::size_t> bounds(threads + 1, n);
  bounds[0] = 0;
  const double pairs = n ? static_cast<double>(pair_start[n] - pair_start[0]) : 0.0;
  const double total = body_weight * static_cast<double>(n) + pairs;
  double work = 0.0;
  int t = 1;
  for (std::size_t i = 0; i < n && t < threads; ++i) {
    work += body_weight + (pair_start[i + 1] - pair_start[i]);
    while (t < threads && work >= total * t / threads) bounds[t++] = i + 1;
  }
  return bounds;
}

}  // namespace interlock
