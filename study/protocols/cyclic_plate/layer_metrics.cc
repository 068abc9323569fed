#include "study/protocols/cyclic_plate/layer_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "study/lab/metrics/solid_fraction.h"

namespace interlock::cyclic {

double SolidVolumeInSlab(const World& world, std::uint32_t group_mask, double z0, double z1) {
  const Bodies& b = world.bodies();
  double volume = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask)) continue;
    volume += SphereVolumeBetween(b.position[i].z, b.radius[i], z0, z1);
  }
  return volume;
}

double SlabPorosity(const World& world, std::uint32_t group_mask, double z0, double z1) {
  const Domain& d = world.domain();
  const double area = (d.upper.x - d.lower.x) * (d.upper.y - d.lower.y);
  if (!(z1 > z0)) return 0.0;
  return 1.0 - SolidVolumeInSlab(world, group_mask, z0, z1) / (area * (z1 - z0));
}

std::vector<double> PorosityProfile(const World& world, std::uint32_t group_mask, double z0,
                                    double z1, double thickness) {
  std::vector<double> out;
  for (double z = z0; z < z1 - 1e-12; z += thickness) {
    out.push_back(SlabPorosity(world, group_mask, z, std::min(z + thickness, z1)));
  }
  return out;
}

double SurfaceHeight(const World& world, std::uint32_t group_mask, double column) {
  const Domain& d = world.domain();
  const double lx = d.upper.x - d.lower.x, ly = d.upper.y - d.lower.y;
  const int nx = std::max(1, static_cast<int>(std::lround(lx / column)));
  const int ny = std::max(1, static_cast<int>(std::lround(ly / column)));
  std::vector<double> top(static_cast<std::size_t>(nx) * ny,
                          -std::numeric_limits<double>::infinity());
  const Bodies& b = world.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask)) continue;
    const Vec3 p = d.Wrap(b.position[i]);
    const int cx = std::clamp(static_cast<int>((p.x - d.lower.x) / lx * nx), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((p.y - d.lower.y) / ly * ny), 0, ny - 1);
    double& t = top[static_cast<std::size_t>(cy) * nx + cx];
    t = std::max(t, p.z + b.radius[i]);
  }
  double sum = 0.0;
  int used = 0;
  for (double t : top) {
    if (std::isfinite(t)) {
      sum += t;
      ++used;
    }
  }
  return used > 0 ? sum / used : 0.0;
}

double HighestTopUnder(const World& world, std::uint32_t group_mask, double x, double y,
                       double radius) {
  const Domain& d = world.domain();
  const Bodies& b = world.bodies();
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask)) continue;
    const Vec3 delta = d.MinimumImage(Vec3{b.position[i].x - x, b.position[i].y - y, 0.0});
    const double reach = radius + b.radius[i];
    if (delta.x * delta.x + delta.y * delta.y < reach * reach) {
      best = std::max(best, b.position[i].z + b.radius[i]);
    }
  }
  return best;
}

double MeanHeight(const World& world, std::uint32_t group_mask) {
  const Bodies& b = world.bodies();
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask)) continue;
    sum += b.position[i].z;
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

double MaxSpeed(const World& world, std::uint32_t group_mask) {
  const Bodies& b = world.bodies();
  double best = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask) || b.kinematic[i]) continue;
    best = std::max(best, Norm(b.velocity[i]));
  }
  return best;
}

double RmsSpeed(const World& world, std::uint32_t group_mask) {
  const Bodies& b = world.bodies();
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!(b.groups[i] & group_mask) || b.kinematic[i]) continue;
    sum += SquaredNorm(b.velocity[i]);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace interlock::cyclic
