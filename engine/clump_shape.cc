// Mass properties of clump shapes, and the free-rotation step of a rigid body.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "engine/clumps.h"
#include "engine/error.h"
#include "engine/format.h"
#include "engine/free_rotation.h"

namespace interlock {
namespace {

void Validate(const ClumpShapeSpec& s) {
  const std::string where = "clump shape '" + s.name + "'";
  if (s.pebbles.empty()) throw InputError(where, "no pebbles", "a clump needs at least one pebble");
  for (std::size_t k = 0; k < s.pebbles.size(); ++k) {
    const Pebble& p = s.pebbles[k];
    if (!(p.radius > 0.0) || !std::isfinite(p.radius)) {
      throw InputError(where + " pebble " + std::to_string(k) + " radius", FormatNumber(p.radius),
                       "must be positive and finite");
    }
    if (!IsFinite(p.center)) {
      throw InputError(where + " pebble " + std::to_string(k) + " center", "not finite",
                       "must be finite");
    }
  }
  if (s.mass_rule == ClumpMassRule::kUnion && (s.voxels < 8 || s.voxels > 2000)) {
    throw InputError(where + " voxels", std::to_string(s.voxels), "must be in [8, 2000]");
  }
  // Connected: pebbles that touch or overlap are joined (union-find).
  std::vector<std::size_t> parent(s.pebbles.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t a = 0; a < s.pebbles.size(); ++a) {
    for (std::size_t b = a + 1; b < s.pebbles.size(); ++b) {
      const double reach = s.pebbles[a].radius + s.pebbles[b].radius;
      if (SquaredNorm(s.pebbles[b].center - s.pebbles[a].center) <= reach * reach * (1 + 1e-12)) {
        parent[find(a)] = find(b);
      }
    }
  }
  for (std::size_t k = 1; k < s.pebbles.size(); ++k) {
    if (find(k) != find(0)) {
      throw InputError(where + " pebble " + std::to_string(k), "detached",
                       "the shape is in two or more pieces: pebble " + std::to_string(k) +
                           " neither touches nor overlaps the piece of pebble 0");
    }
  }
}

// Volume, first and second moments of the union of the pebbles on a voxel grid (midpoint
// rule; each voxel's own second moment h²/12 per axis is included).
void UnionMoments(const ClumpShapeSpec& s, double& volume, Eigen::Vector3d& first,
                  Eigen::Matrix3d& second) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Pebble& p : s.pebbles) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.center[a] - p.radius);
      hi[a] = std::max(hi[a], p.center[a] + p.radius);
    }
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double h = extent / s.voxels;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h)));
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  auto centre = [&](int a, int i) { return lo[a] + (i + 0.5) * h; };
  for (const Pebble& p : s.pebbles) {
    int begin[3], end[3];
    for (int a = 0; a < 3; ++a) {
      begin[a] = std::max(0, static_cast<int>(std::floor((p.center[a] - p.radius - lo[a]) / h)));
      end[a] = std::min(n[a], static_cast<int>(std::ceil((p.center[a] + p.radius - lo[a]) / h)) + 1);
    }
    const double r2 = p.radius * p.radius;
    for (int k = begin[2]; k < end[2]; ++k) {
      const double dz = centre(2, k) - p.center.z;
      for (int j = begin[1]; j < end[1]; ++j) {
        const double dy = centre(1, j) - p.center.y;
        const double rest = r2 - dz * dz - dy * dy;
        if (rest < 0.0) continue;
        for (int i = begin[0]; i < end[0]; ++i) {
          const double dx = centre(0, i) - p.center.x;
          if (dx * dx <= rest) inside[(static_cast<std::size_t>(k) * n[1] + j) * n[0] + i] = 1;
        }
      }
    }
  }
  const double dv = h * h * h;
  volume = 0.0;
  first.setZero();
  second.setZero();
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        if (!inside[(static_cast<std::size_t>(k) * n[1] + j) * n[0] + i]) continue;
        const Eigen::Vector3d x(centre(0, i), centre(1, j), centre(2, k));
        volume += dv;
        first += dv * x;
        second += dv * (x * x.transpose() + (h * h / 12.0) * Eigen::Matrix3d::Identity());
      }
    }
  }
}

void SumMoments(const ClumpShapeSpec& s, double& volume, Eigen::Vector3d& first,
                Eigen::Matrix3d& second) {
  volume = 0.0;
  first.setZero();
  second.setZero();
  for (const Pebble& p : s.pebbles) {
    const double v = 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    const Eigen::Vector3d c(p.center.x, p.center.y, p.center.z);
    volume += v;
    first += v * c;
    // ∫ x xᵀ over a ball: V·(c cᵀ + r²/5·1).
    second += v * (c * c.transpose() + (p.radius * p.radius / 5.0) * Eigen::Matrix3d::Identity());
  }
}

}  // namespace

ClumpShape ComputeClumpShape(const ClumpShapeSpec& spec) {
  Validate(spec);
  double volume = 0.0;
  Eigen::Vector3d first;
  Eigen::Matrix3d second;
  if (spec.mass_rule == ClumpMassRule::kUnion) {
    UnionMoments(spec, volume, first, second);
  } else {
    SumMoments(spec, volume, first, second);
  }
  const Eigen::Vector3d com = first / volume;
  // Second moment about the centre of mass, then the inertia tensor per unit density:
  // I = tr(S)·1 − S with S = ∫ r rᵀ dV.
  const Eigen::Matrix3d s = second - volume * com * com.transpose();
  const Eigen::Matrix3d inertia = s.trace() * Eigen::Matrix3d::Identity() - s;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();  // columns: principal axes in the shape frame
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Quaterniond q(axes);

  ClumpShape shape;
  shape.name = spec.name;
  shape.pebbles = spec.pebbles;
  shape.mass_rule = spec.mass_rule;
  shape.volume = volume;
  shape.center_of_mass = {com.x(), com.y(), com.z()};
  shape.principal_inertia = {eigen.eigenvalues()(0), eigen.eigenvalues()(1),
                             eigen.eigenvalues()(2)};
  shape.principal_frame = Normalized(Quat{q.w(), q.x(), q.y(), q.z()});
  for (const Pebble& p : spec.pebbles) {
    shape.body_offsets.push_back(RotateInverse(shape.principal_frame, p.center - shape.center_of_mass));
  }
  return shape;
}

void RotateFree(Quat& orientation, Vec3& pi, const Vec3& inertia, double h) {
  free_rotation_detail::RotateFreeAny(orientation, pi, inertia, h);  // engine/free_rotation.h
}

}  // namespace interlock
