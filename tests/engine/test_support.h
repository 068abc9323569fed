// Helpers shared by the engine unit tests: scene builders, brute-force references and state
// fingerprints. Header-only; everything lives in interlock::test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"

namespace interlock::test {

// An unordered pair of body ids, stored (smaller, larger).
using IdPair = std::pair<BodyId, BodyId>;

inline IdPair MakeIdPair(BodyId a, BodyId b) { return a < b ? IdPair{a, b} : IdPair{b, a}; }

// The engine's pair list as a set of id pairs. `duplicates` counts pairs listed more than once
// (a pair must be stored exactly once, from one side only).
inline std::set<IdPair> EnginePairs(const World& world, int* duplicates = nullptr) {
  const State& s = world.state();
  std::set<IdPair> out;
  int dup = 0;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const IdPair p = MakeIdPair(s.bodies.id[s.pairs.first[k]], s.bodies.id[s.pairs.second[k]]);
    if (!out.insert(p).second) ++dup;
  }
  if (duplicates) *duplicates = dup;
  return out;
}

// Every pair whose minimum-image surface gap is below `skin`, by the O(N²) definition.
// Pairs within `boundary` (relative) of the cut-off distance go to `borderline` instead: the
// engine computes the distance in a different order and may round them either way.
inline std::set<IdPair> BruteForcePairs(const World& world, double skin,
                                        std::set<IdPair>* borderline = nullptr,
                                        double boundary = 1e-12) {
  const Bodies& b = world.bodies();
  const Domain& d = world.domain();
  std::set<IdPair> out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (std::size_t j = i + 1; j < b.size(); ++j) {
      const double dist = Norm(d.MinimumImage(b.position[j] - b.position[i]));
      const double reach = b.radius[i] + b.radius[j] + skin;
      if (std::abs(dist - reach) <= boundary * reach) {
        if (borderline) borderline->insert(MakeIdPair(b.id[i], b.id[j]));
        continue;
      }
      if (dist < reach) out.insert(MakeIdPair(b.id[i], b.id[j]));
    }
  }
  return out;
}

// Set difference a \ b, for failure messages.
inline std::vector<IdPair> Missing(const std::set<IdPair>& a, const std::set<IdPair>& b,
                                   const std::set<IdPair>& ignore = {}) {
  std::vector<IdPair> out;
  for (const IdPair& p : a) {
    if (!b.count(p) && !ignore.count(p)) out.push_back(p);
  }
  return out;
}

inline std::string Describe(const std::vector<IdPair>& pairs, std::size_t max = 8) {
  std::ostringstream s;
  for (std::size_t k = 0; k < pairs.size() && k < max; ++k) {
    s << '(' << pairs[k].first << ',' << pairs[k].second << ") ";
  }
  if (pairs.size() > max) s << "... (" << pairs.size() << " in all)";
  return s.str();
}

// Fingerprint of the dynamic state (Bodies::Digest: ids, positions, velocities, spins).
inline std::uint64_t HashState(const World& world) { return world.bodies().Digest(); }

// Mean centre height and coordination: coarse physical observables of a bed.
inline double MeanHeight(const World& world) {
  const Bodies& b = world.bodies();
  double z = 0.0;
  for (const Vec3& p : b.position) z += p.z;
  return b.size() ? z / static_cast<double>(b.size()) : 0.0;
}

// A unique path in the temporary directory; removed by the test that made it.
inline std::string TempPath(const std::string& stem) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = stem;
  if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  name += "_" + std::to_string(::getpid()) + ".snap";
  return (std::filesystem::temp_directory_path() / name).string();
}

// A square lattice, `per_row` × `per_row` spheres per layer at `spacing` (a spacing below the
// diameter makes neighbours overlap), each centre jittered by up to ±`jitter` on every axis.
// Layer 0 sits 0.2 mm above z = r for r = 5 mm. For MakePourScene with box_length =
// per_row × spacing.
inline std::vector<Vec3> DenseLattice(int layers, int per_row, double spacing, double jitter,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Vec3> out;
  for (int k = 0; k < layers; ++k) {
    for (int j = 0; j < per_row; ++j) {
      for (int i = 0; i < per_row; ++i) {
        const double x = spacing * (i + 0.5) + u(rng);
        const double y = spacing * (j + 0.5) + u(rng);
        const double z = 0.0052 + spacing * k + u(rng);
        out.push_back({x, y, z});
      }
    }
  }
  return out;
}

// The pour-periodic scene (floor, periodic 0.16 m box, dt 1e-5 s) on a 16 × 16 × `layers`
// lattice at 10 mm spacing, compressed into overlaps by 0.1 mm jitter: coordination 2.7 at the
// start, so every body has several contacts (with shear history) from the first step. Local
// damping 0.3 keeps it from flying apart.
inline World DenseBed(int threads, bool spatial_sort = true, std::uint64_t seed = 3,
                      int layers = 3) {
  PourSceneOptions o;
  o.world.threads = threads;
  o.world.spatial_sort = spatial_sort;
  o.world.local_damping = 0.3;
  o.box_length = 0.16;
  return MakePourScene(DenseLattice(layers, 16, 0.010, 0.0001, seed), {}, o);
}

// A plain material (kn = 1e6, ks = 5e5, mu = 0.5, no damping) unless told otherwise.
inline Material PlainMaterial(const std::string& name = "grain") {
  Material m;
  m.name = name;
  m.density = 2650.0;
  return m;
}

}  // namespace interlock::test
