// How the force stages split a list among OpenMP threads: fixed contiguous ranges, so that the
// same list and thread count always give each thread the same items (world_step.cc, "Parallel
// scheme").
#pragma once

#include <cstddef>
#include <utility>

namespace interlock {

// First item of thread t's range when n items are split among `threads`.
inline std::size_t ChunkBegin(std::size_t n, int t, int threads) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
}

// Thread t's range of body slots, [first, second). Every per-body stage (predict, contacts by
// first body, bonds by first body, integrate) uses this one split, so that a thread mostly
// writes the cache lines its own core wrote last; the spatial order (NeighborSearch::
// SpatialOrder) makes each range a slab of the whole system, so the work is shared evenly.
// (Weighting the split by each body's pairs, which the first range has about 10% more of —
// the pairs across slice boundaries are listed under the lower slot — measured no faster on
// the cyclic plate test.)
inline std::pair<std::size_t, std::size_t> ThreadBodyRange(std::size_t bodies, int t,
                                                           int threads) {
  return {ChunkBegin(bodies, t, threads), ChunkBegin(bodies, t + 1, threads)};
}

}  // namespace interlock
