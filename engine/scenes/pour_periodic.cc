#include "engine/scenes/pour_periodic.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace interlock {

std::vector<Vec3> ReadXyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::vector<Vec3> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Vec3 p;
    if (!(ls >> p.x >> p.y >> p.z)) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected three numbers \"x y z\" (metres)");
    }
    out.push_back(p);
  }
  if (out.empty()) throw std::runtime_error("'" + path + "' holds no positions");
  return out;
}

World MakePourScene(const std::vector<Vec3>& positions, const std::vector<double>& radii,
                    const PourSceneOptions& options) {
  double top = 0.0, r_max = options.radius;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    top = std::max(top, positions[i].z);
    if (!radii.empty()) r_max = std::max(r_max, radii[i]);
  }
  Domain domain;
  domain.lower = {0.0, 0.0, 0.0};
  domain.upper = {options.box_length, options.box_length, top + 1.0};
  domain.periodic = {true, true, false};
  WorldOptions wo = options.world;
  wo.time_step = options.time_step;
  wo.gravity = {0.0, 0.0, -9.81};
  World world(wo, domain);

  ContactProperties contact;
  contact.normal_stiffness = 1.0e6;
  contact.shear_stiffness = 0.5e6;
  contact.friction = 0.5;
  // LIGGGHTS' hooke model lets the dashpot pull (no tension clipping): PFC dashpot mode 0.
  contact.dashpot_mode = DashpotMode::kFull;
  contact.shear_rotation = options.shear_rotation;
  if (options.absolute_damping) {
    contact.damping_input = DampingInput::kAbsolute;
    contact.normal_damping = 11.35;
    contact.shear_damping = 11.35;
  } else {
    // 11.35 N·s/m for m* = m/2 of the 5 mm sphere: beta = c / (2·sqrt(m*·kn)) = 0.2155.
    contact.damping_input = DampingInput::kCriticalRatio;
    const double mass = options.density * 4.0 / 3.0 * std::numbers::pi * std::pow(0.005, 3);
    contact.normal_damping = 11.35 / (2.0 * std::sqrt(0.5 * mass * 1.0e6));
    contact.shear_damping = 11.35 / (2.0 * std::sqrt(0.5 * mass * 0.5e6));
  }
  const MaterialId grain = world.AddMaterial({"grain", options.density, contact});
  WallSpec floor;
  floor.name = "floor";
  floor.shape = WallShape::kPlane;
  floor.point = {0.0, 0.0, 0.0};
  floor.normal = {0.0, 0.0, 1.0};
  floor.contact = contact;
  world.AddWall(floor);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    SphereSpec s;
    s.position = positions[i];
    s.radius = radii.empty() ? options.radius : radii[i];
    s.material = grain;
    world.AddSphere(s);
  }
  return world;
}

void MakePolydisperseBed(const std::vector<Vec3>& positions, double radius, double size_ratio,
                         double box_length, std::uint64_t seed, std::vector<Vec3>& out_positions,
                         std::vector<double>& out_radii) {
  const double small = radius / size_ratio;
  const double volume_ratio = 1.0 / (size_ratio * size_ratio * size_ratio);
  // N_large·(1 + 9·volume_ratio) = N_bed keeps the solid volume with 90% small by number.
  const auto n_bed = static_cast<double>(positions.size());
  const auto n_large = static_cast<std::size_t>(std::llround(n_bed / (1.0 + 9.0 * volume_ratio)));
  const std::size_t n_small = 9 * n_large;
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> keep(positions.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i;
  std::shuffle(keep.begin(), keep.end(), rng);
  keep.resize(n_large);
  std::sort(keep.begin(), keep.end());

  out_positions.clear();
  out_radii.clear();
  double top = 0.0;
  for (std::size_t i : keep) {
    out_positions.push_back(positions[i]);
    out_radii.push_back(radius);
    top = std::max(top, positions[i].z + radius);
  }
  // Cell grid of size 2·radius over the bed for overlap checks (periodic in x and y).
  const double cell = 2.0 * radius;
  const int nxy = std::max(1, static_cast<int>(std::floor(box_length / cell)));
  const int nz = std::max(1, static_cast<int>(std::ceil(top / cell)));
  const double cxy = box_length / nxy;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nxy) * nxy * nz);
  auto cell_of = [&](const Vec3& p, int c[3]) {
    c[0] = std::clamp(static_cast<int>(p.x / cxy), 0, nxy - 1);
    c[1] = std::clamp(static_cast<int>(p.y / cxy), 0, nxy - 1);
    c[2] = std::clamp(static_cast<int>(p.z / cell), 0, nz - 1);
  };
  auto index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * nxy + y) * nxy + x;
  };
  auto insert = [&](std::uint32_t k) {
    int c[3];
    cell_of(out_positions[k], c);
    grid[index(c[0], c[1], c[2])].push_back(k);
  };
  for (std::uint32_t k = 0; k < out_positions.size(); ++k) insert(k);
  auto fits = [&](const Vec3& p) {
    int c[3];
    cell_of(p, c);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = (c[0] + dx + nxy) % nxy, y = (c[1] + dy + nxy) % nxy;
          for (std::uint32_t k : grid[index(x, y, z)]) {
            Vec3 d = out_positions[k] - p;
            d.x -= box_length * std::round(d.x / box_length);
            d.y -= box_length * std::round(d.y / box_length);
            const double reach = out_radii[k] + small;
            if (SquaredNorm(d) < reach * reach) return false;
          }
        }
      }
    }
    return true;
  };
  std::uniform_real_distribution<double> ux(0.0, box_length), uz(small, top - small);
  std::size_t placed = 0, attempts = 0;
  const std::size_t max_attempts = 1000 * n_small;
  while (placed < n_small && attempts < max_attempts) {
    ++attempts;
    const Vec3 p{ux(rng), ux(rng), uz(rng)};
    if (!fits(p)) continue;
    out_positions.push_back(p);
    out_radii.push_back(small);
    insert(static_cast<std::uint32_t>(out_positions.size() - 1));
    ++placed;
  }
  if (placed < n_small) {
    throw std::runtime_error("could not place " + std::to_string(n_small) +
                             " small spheres in the bed's pores (placed " +
                             std::to_string(placed) + ")");
  }
}

}  // namespace interlock
