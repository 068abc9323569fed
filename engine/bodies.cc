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

template <typename T>
std::uint64_t Fnv1a(const std::vector<T>& v, std::uint64_t h) {
  const auto* p = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t k = 0; k < v.size() * sizeof(T); ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

}  // namespace

std::uint64_t Bodies::Digest() const {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis
  h = Fnv1a(id, h);
  h = Fnv1a(position, h);
  h = Fnv1a(velocity, h);
  return Fnv1a(angular_velocity, h);
}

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
