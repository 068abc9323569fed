// Pair lists: the Verlet neighbour lists, which also carry each contact's history.
//
// A pair enters the list when the two surfaces are closer than the skin at a rebuild, so the
// list stays valid until some body has moved half a skin. Each pair is stored once (a "half"
// list); its shear spring force lives beside it, so the contact stage streams through one set of
// arrays with no hashing. Rebuilds carry the history of touching pairs over by body pair.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/domain.h"
#include "engine/vec3.h"

namespace interlock {

// Periodic image of a pair: code = (ix+1) + 3·(iy+1) + 9·(iz+1), ix..iz in {-1, 0, 1}; the
// separation is x[second] - x[first] + shift(code). Code 13 is "no shift".
constexpr std::uint8_t kNoImage = 13;

inline std::array<Vec3, 27> ImageShifts(const Domain& domain) {
  std::array<Vec3, 27> shifts{};
  const Vec3 length = domain.Lengths();
  for (int code = 0; code < 27; ++code) {
    const int ix = code % 3 - 1, iy = (code / 3) % 3 - 1, iz = code / 9 - 1;
    shifts[code] = {ix * length.x, iy * length.y, iz * length.z};
  }
  return shifts;
}

struct PairList {
  std::vector<std::uint32_t> first;   // body slot
  std::vector<std::uint32_t> second;  // body slot
  std::vector<std::uint8_t> image;    // periodic image code of second relative to first
  std::vector<Vec3> shear;            // shear spring force acting on `first` [N]
  std::vector<Vec3> rolling;          // rolling resistance moment acting on `first` [N·m]
  std::vector<std::uint8_t> touching;  // 1 while the surfaces overlap
  // Index of the pair's contact coefficients (material_first·materials + material_second),
  // set at each rebuild so that the contact stage reads it in sequence.
  std::vector<std::uint32_t> coefficients;
  // Pairs are grouped by `first`: those of body i are start[i] .. start[i+1]-1.
  std::vector<std::uint32_t> start;

  std::size_t size() const { return first.size(); }
  // Rebuilds `start` from `first` (ascending) for `bodies` bodies.
  void IndexByFirst(std::size_t bodies) {
    start.assign(bodies + 1, 0);
    for (std::uint32_t f : first) start[f + 1]++;
    for (std::size_t k = 1; k <= bodies; ++k) start[k] += start[k - 1];
  }
  void Resize(std::size_t n) {
    first.resize(n);
    second.resize(n);
    image.resize(n);
    shear.resize(n);
    rolling.resize(n);
    touching.resize(n);
    coefficients.resize(n);
  }
  void Clear() { Resize(0); }
};

struct WallPairList {
  std::vector<std::uint16_t> wall;
  std::vector<std::uint32_t> body;
  std::vector<Vec3> shear;  // shear spring force acting on the body [N]
  std::vector<Vec3> rolling;  // rolling resistance moment acting on the body [N·m]
  std::vector<std::uint8_t> touching;

  std::size_t size() const { return wall.size(); }
  void Resize(std::size_t n) {
    wall.resize(n);
    body.resize(n);
    shear.resize(n);
    rolling.resize(n);
    touching.resize(n);
  }
};

}  // namespace interlock
