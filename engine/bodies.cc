#include "engine/bodies.h"

namespace interlock {
namespace {

template <typename T>
void PermuteArray(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  tmp.resize(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = a[order[k]];
  a.swap(tmp);
}

template <typename T>
void PermuteArray(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  std::vector<T> tmp;
  PermuteArray(a, order, tmp);
}

}  // namespace

void Bodies::Permute(const std::vector<std::uint32_t>& order) {
  std::vector<Vec3> vtmp;
  PermuteArray(position, order, vtmp);
  PermuteArray(velocity, order, vtmp);
  PermuteArray(angular_velocity, order, vtmp);
  PermuteArray(force, order, vtmp);
  PermuteArray(torque, order, vtmp);
  PermuteArray(applied_force, order, vtmp);
  std::vector<double> dtmp;
  PermuteArray(radius, order, dtmp);
  PermuteArray(inv_mass, order, dtmp);
  PermuteArray(inv_inertia, order, dtmp);
  PermuteArray(mass, order, dtmp);
  PermuteArray(inertia_scale, order, dtmp);
  PermuteArray(material, order);
  PermuteArray(id, order);
  PermuteArray(groups, order);
  PermuteArray(kinematic, order);
  PermuteArray(clump, order);
}

void Bodies::Reserve(std::size_t n) {
  position.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  inv_mass.reserve(n);
  inv_inertia.reserve(n);
  mass.reserve(n);
  material.reserve(n);
  id.reserve(n);
  groups.reserve(n);
  applied_force.reserve(n);
  kinematic.reserve(n);
  clump.reserve(n);
  inertia_scale.reserve(n);
}

}  // namespace interlock
