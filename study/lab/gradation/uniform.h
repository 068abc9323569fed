// Platform-independent uniform deviates for the gradation generators.
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but the algorithms behind
// std::uniform_real_distribution are left to the library, so the same seed could give different
// particles with libstdc++ and libc++. These mappings use the generator's bits alone: the same
// seed gives the same gradation sample and the same packing on every platform (as
// study/protocols/compression/compression.cc draws its noise).
#pragma once

#include <random>

namespace interlock::gradation {

// Uniform in [0, 1): the top 53 bits of one draw scaled by 2^-53 (every double in the grid
// k·2^-53 equally likely).
inline double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform in [a, b) (a <= b); a when a == b.
inline double UniformIn(std::mt19937_64& rng, double a, double b) {
  return a + (b - a) * Uniform01(rng);
}

}  // namespace interlock::gradation
