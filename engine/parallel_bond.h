// The linear parallel-bond model (Potyondy & Cundall 2004, "A bonded-particle model for rock",
// §2.2, eqs. 4-13; Itasca PFC 5.0 "Linear Parallel Bond Model"; thesis §4.2, pp. 78-83).
//
// A parallel bond is a disc of cement of radius R̄ = λ·min(R1, R2) glued across the gap of two
// spheres, acting in parallel with the pair's linear contact. It carries a normal force F̄n
// (tension positive), a shear force F̄s, a twisting moment M̄t and a bending moment M̄b, each
// grown incrementally from the relative motion of the two spheres:
//
//   ΔF̄n = k̄n·Ā·Δδn     ΔF̄s = k̄s·Ā·Δδs     ΔM̄t = k̄s·J̄·Δθt     ΔM̄b = k̄n·Ī·Δθb      (P&C eq. 6-9)
//
// with Ā = πR̄², Ī = πR̄⁴/4, J̄ = πR̄⁴/2. The largest normal and shear stresses on the disc,
//
//   σ̄ = F̄n/Ā + β̄·|M̄b|·R̄/Ī        τ̄ = |F̄s|/Ā + β̄·|M̄t|·R̄/J̄                         (P&C eq. 12-13)
//
// (β̄ the moment-contribution factor of PFC), break the bond when σ̄ exceeds the tensile
// strength or τ̄ the shear strength; a broken bond carries nothing and the pair falls back to
// its linear contact alone.
//
// Optionally the bending moment yields instead of growing without bound: with a bending yield
// stress σ̄y, |M̄b| is capped at the full plastic moment of the disc's section,
//
//   M̄p = σ̄y·Z̄p,  Z̄p = 4R̄³/3   (plastic section modulus of a solid circle; Gere & Goodno 2009,
//                                 "Mechanics of Materials", §6.10)
//
// and the rotation beyond it is plastic (elastic–perfectly-plastic hinge, like Coulomb slip for
// the shear spring; the work M̄p·Δθp is booked as plastic dissipation). A ductile member — a
// polymer rib — bends past yield and keeps its axial strength, which the brittle P&C criterion
// with β̄ = 1 cannot represent: it breaks the bond at the first-yield moment σ̄c·Ī/R̄.
//
// Bonds live in their own list (not the neighbour list): they are few, permanent until they
// break, and must survive every neighbour rebuild and spatial sort, so they are keyed by body id
// and their slots are refreshed at each rebuild.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/bodies.h"
#include "engine/vec3.h"

namespace interlock {

using BondTypeId = std::uint16_t;

// Properties shared by a family of bonds (one per geogrid product, say). Defaults: no bond
// stiffness (must be given), unbreakable, full moment contribution (PFC's default β̄ = 1).
struct BondProperties {
  std::string name;
  double radius_multiplier = 1.0;  // λ: R̄ = λ·min(R1, R2); > 0
  double normal_stiffness = 0.0;   // k̄n, stress per normal displacement [Pa/m]; > 0
  double shear_stiffness = 0.0;    // k̄s, stress per shear displacement [Pa/m]; ≥ 0
  double tensile_strength = std::numeric_limits<double>::infinity();  // σ̄c [Pa]; > 0
  double shear_strength = std::numeric_limits<double>::infinity();    // τ̄c (cohesion) [Pa]; > 0
  double moment_contribution = 1.0;  // β̄ in [0, 1]
  // σ̄y [Pa]; > 0: |M̄b| ≤ σ̄y·4R̄³/3 (plastic bending). Infinity (default): elastic bending.
  double bending_yield_stress = std::numeric_limits<double>::infinity();
};

// Cross-section of one bond (from its radius), and the stiffnesses that act on it.
struct BondSection {
  double radius = 0.0;  // R̄ [m]
  double area = 0.0;    // Ā = πR̄² [m²]
  double inertia = 0.0;  // Ī = πR̄⁴/4 [m⁴]
  double polar = 0.0;    // J̄ = πR̄⁴/2 [m⁴]

  static BondSection OfRadius(double radius) {
    constexpr double kPi = 3.14159265358979323846;
    BondSection s;
    s.radius = radius;
    s.area = kPi * radius * radius;
    s.inertia = 0.25 * kPi * radius * radius * radius * radius;
    s.polar = 2.0 * s.inertia;
    return s;
  }
};

// The bonds of a World, as a structure of arrays. Index k is a bond's stable index (bonds are
// never removed; a broken bond stays in the list with broken = 1).
struct BondList {
  std::vector<BodyId> body_a, body_b;            // stable body ids
  std::vector<std::uint32_t> slot_a, slot_b;     // current slots (refreshed at each rebuild)
  std::vector<std::uint8_t> image;               // periodic image of b relative to a (pair_list.h)
  std::vector<BondTypeId> type;                  // index into Model::bond_types
  std::vector<double> radius;                    // R̄ [m], fixed when the bond is made
  std::vector<double> normal_force;              // F̄n, tension positive [N]
  std::vector<Vec3> shear_force;                 // F̄s acting on a [N]
  std::vector<double> twist_moment;              // M̄t about the normal, acting on a [N·m]
  std::vector<Vec3> bending_moment;              // M̄b acting on a [N·m]
  std::vector<std::uint8_t> broken;              // 1 once broken
  std::vector<double> broken_at_time;            // [s], NaN while intact
  std::vector<Vec3> normal;                      // unit normal a → b at the last bond stage

  std::size_t size() const { return body_a.size(); }
  void Resize(std::size_t n) {
    body_a.resize(n);
    body_b.resize(n);
    slot_a.resize(n);
    slot_b.resize(n);
    image.resize(n);
    type.resize(n);
    radius.resize(n);
    normal_force.resize(n);
    shear_force.resize(n);
    twist_moment.resize(n);
    bending_moment.resize(n);
    broken.resize(n);
    broken_at_time.resize(n, std::numeric_limits<double>::quiet_NaN());
    normal.resize(n);
  }
};

// What an observer wants to know about one bond (World::BondStateAt).
struct BondReport {
  BodyId body_a = 0, body_b = 0;
  bool broken = false;
  double normal_force = 0.0;   // tension positive [N]
  double shear_force = 0.0;    // |F̄s| [N]
  double twist_moment = 0.0;   // |M̄t| [N·m]
  double bending_moment = 0.0;  // |M̄b| [N·m]
  double normal_stress = 0.0;  // σ̄ of P&C eq. 12 (tension positive) [Pa]
  double shear_stress = 0.0;   // τ̄ of P&C eq. 13 [Pa]
  Vec3 normal;                 // unit normal a → b
  Vec3 midpoint;               // bond centre (wrapped into the box) [m]
};

// Bond stiffnesses resolved per type for the inner loop.
struct BondCoefficients {
  double radius_multiplier = 1.0;
  double normal_stiffness = 0.0;  // k̄n [Pa/m]
  double shear_stiffness = 0.0;   // k̄s [Pa/m]
  double tensile_strength = 0.0;
  double shear_strength = 0.0;
  double moment_contribution = 1.0;
  double bending_yield_stress = std::numeric_limits<double>::infinity();
};

// The full plastic bending moment of a bond disc of radius R̄ (see the file comment).
inline double PlasticBendingMoment(double yield_stress, double radius) {
  return yield_stress * (4.0 / 3.0) * radius * radius * radius;
}

// The largest normal and shear stresses on the bond disc (P&C 2004 eqs. 12-13).
inline void BondStresses(const BondCoefficients& c, const BondSection& s, double normal_force,
                         const Vec3& shear_force, double twist_moment, const Vec3& bending_moment,
                         double& sigma, double& tau) {
  sigma = normal_force / s.area + c.moment_contribution * Norm(bending_moment) * s.radius / s.inertia;
  tau = Norm(shear_force) / s.area + c.moment_contribution * std::abs(twist_moment) * s.radius / s.polar;
}

// The break test of the bond stage, BondStresses' σ̄ > σ̄c or τ̄ > τ̄c without a division or a
// square root (the stage's latency chain; sqrt and div take 15-20 cycles each). With
// Ī = ĀR̄²/4 and J̄ = ĀR̄²/2, multiplying eqs. 12-13 by ĀR̄ > 0 gives
//
//   σ̄·ĀR̄ = F̄n·R̄ + 4β̄|M̄b|      τ̄·ĀR̄ = |F̄s|·R̄ + 2β̄|M̄t|,
//
// so σ̄ > σ̄c ⇔ 4β̄|M̄b| > σ̄c·ĀR̄ − F̄n·R̄ =: h, true when h < 0 and else when 16β̄²|M̄b|² > h²
// (both sides ≥ 0), and likewise for τ̄ with |F̄s|·R̄. It agrees with BondStresses up to
// rounding (a stress within an ulp or so of its strength; tests/engine/bond_break_test.cc pins
// the agreement).
inline bool BondBreaks(const BondCoefficients& c, const BondSection& s, double normal_force,
                       double shear_force_sq, double twist_moment, double bending_moment_sq) {
  const double ar = s.area * s.radius;
  const double beta = c.moment_contribution;
  const double h_tension = c.tensile_strength * ar - normal_force * s.radius;
  if (h_tension < 0.0 || 16.0 * beta * beta * bending_moment_sq > h_tension * h_tension) {
    return true;
  }
  const double h_shear = c.shear_strength * ar - 2.0 * beta * std::abs(twist_moment);
  return h_shear < 0.0 || shear_force_sq * s.radius * s.radius > h_shear * h_shear;
}

// Elastic energy stored in a bond's springs: F̄n²/(2k̄nĀ) + |M̄b|²/(2k̄nĪ) + |F̄s|²/(2k̄sĀ) +
// M̄t²/(2k̄sJ̄) (the shear terms vanish with k̄s = 0).
inline double BondEnergy(double normal_stiffness, double shear_stiffness, const BondSection& s,
                         double normal_force, const Vec3& shear_force, double twist_moment,
                         const Vec3& bending_moment) {
  double e = 0.5 * normal_force * normal_force / (normal_stiffness * s.area) +
             0.5 * SquaredNorm(bending_moment) / (normal_stiffness * s.inertia);
  if (shear_stiffness > 0.0) {
    e += 0.5 * SquaredNorm(shear_force) / (shear_stiffness * s.area) +
         0.5 * twist_moment * twist_moment / (shear_stiffness * s.polar);
  }
  return e;
}

}  // namespace interlock
