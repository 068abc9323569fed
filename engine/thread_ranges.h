// How the force stages split a list among OpenMP threads: fixed contiguous ranges, so that the
// same list and thread count always give each thread the same items (world_step.cc, "Parallel
// scheme").
#pragma once

#include <cstddef>

namespace interlock {

// First item of thread t's range when n items are split among `threads`.
inline std::size_t ChunkBegin(std::size_t n, int t, int threads) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
}

}  // namespace interlock
