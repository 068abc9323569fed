#include "engine/scenes/settle_demo.h"

#include <random>

namespace interlock {

std::vector<Vec3> JitteredLattice(int layers, std::uint64_t seed) {
  constexpr double kRadius = 0.005, kSpacing = 0.012, kJitter = 0.0005;
  constexpr int kPerRow = 16;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-kJitter, kJitter);
  std::vector<Vec3> out;
  for (int k = 0; k < layers; ++k) {
    for (int j = 0; j < kPerRow; ++j) {
      for (int i = 0; i < kPerRow; ++i) {
        const double x = kSpacing / 2 + kSpacing * i + jitter(rng);
        const double y = kSpacing / 2 + kSpacing * j + jitter(rng);
        const double z = kRadius + 0.001 + kSpacing * k + jitter(rng);
        out.push_back({x, y, z});
      }
    }
  }
  return out;
}

}  // namespace interlock
