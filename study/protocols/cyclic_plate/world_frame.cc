#include "study/protocols/cyclic_plate/world_frame.h"

#include <cmath>
#include <vector>

#include "engine/clumps.h"
#include "study/protocols/cyclic_plate/layer_specimen.h"

namespace interlock::cyclic {

Frame FrameOf(const World& world, int label) {
  Frame f;
  f.time = world.time();
  f.label = label;
  const Domain& d = world.domain();
  for (int a = 0; a < 3; ++a) {
    f.lower[a] = a == 0 ? d.lower.x : a == 1 ? d.lower.y : d.lower.z;
    f.upper[a] = a == 0 ? d.upper.x : a == 1 ? d.upper.y : d.upper.z;
  }
  const Bodies& b = world.bodies();
  std::vector<std::int64_t> point_of_slot(b.size(), -1);  // -1: left out
  for (std::size_t i = 0; i < b.size(); ++i) {
    const std::uint32_t g = b.groups[i];
    if (g & kSurchargeGroup) continue;
    point_of_slot[i] = static_cast<std::int64_t>(f.radius.size());
    const Vec3& x = b.position[i];
    const Vec3& v = b.velocity[i];
    f.points.insert(f.points.end(), {x.x, x.y, x.z});
    f.velocity.insert(f.velocity.end(), {v.x, v.y, v.z});
    f.radius.push_back(b.radius[i]);
    f.kind.push_back(g & kAggregateGroup ? 0 : g & kGeogridGroup ? 1 : g & kPlateGroup ? 2 : 3);
    f.clump.push_back(b.clump[i] == kNotInClump ? -1 : static_cast<std::int64_t>(b.clump[i]));
    f.group.push_back(g);
  }
  const BondList& bonds = world.bonds();
  const Vec3 half = 0.5 * d.Lengths();
  for (std::size_t k = 0; k < bonds.body_a.size(); ++k) {
    const std::size_t ia = world.IndexOf(bonds.body_a[k]), ib = world.IndexOf(bonds.body_b[k]);
    const std::int64_t a = point_of_slot[ia], c = point_of_slot[ib];
    if (a < 0 || c < 0) continue;
    // Positions are wrapped into the box: a bond whose ends sit on opposite sides crosses the
    // periodic boundary, and a line cell between them would span the box.
    const Vec3 gap = b.position[ib] - b.position[ia];
    if (std::abs(gap.x) > half.x || std::abs(gap.y) > half.y) continue;
    f.bonds.insert(f.bonds.end(), {a, c});
    f.bond_normal_force.push_back(bonds.normal_force[k]);
    f.bond_shear_force.push_back(Norm(bonds.shear_force[k]));
    f.bond_twist_moment.push_back(bonds.twist_moment[k]);
    f.bond_bending_moment.push_back(Norm(bonds.bending_moment[k]));
    f.bond_broken.push_back(bonds.broken[k]);
  }
  return f;
}

}  // namespace interlock::cyclic
