// The bond stage of World's step pipeline (world_step.cc calls it): the parallel-bond law of
// engine/parallel_bond.h (Potyondy & Cundall 2004, eqs. 6-13) on every intact bond.
//
// Same parallel scheme as the contact stage: each thread takes its bonds (bond_order_,
// bond_thread_start_) and writes into its own force buffer. And the same three passes as the
// contact stage (engine/world_contacts.cc says why): up to kGroup intact bonds are gathered
// in the thread's order, their law runs two bonds at a time in SIMD lanes (engine/vec3x2.h;
// the law's chain of square root, division, projections and plastic return is what bounds it),
// and the forces are applied bond by bond in that order, so the sums are those of a
// one-bond-at-a-time loop. Each lane's arithmetic is the scalar law's, in the same order; the
// rare branches (a plastic return, a break) are lane selects or scalar code per lane.
#include <omp.h>

#include <cmath>

#include "engine/vec3x2.h"
#include "engine/world.h"

namespace interlock {
namespace {

constexpr std::uint32_t kGroup = 64;

// One bond's outcome, from the law pass to the apply pass.
struct BondOutcome {
  Vec3 force;         // on body a; b receives its negative
  Vec3 moment;        // on body a; b receives its negative
  Vec3 normal_cross;  // n × force
  double lever_a = 0.0, lever_b = 0.0;
};

}  // namespace

template <bool kTrackEnergy>
void World::BondStage() {
  StageClock clock(times_, Stage::kBonds);
  Bodies& b = state_.bodies;
  BondList& bl = state_.bonds;
  const auto shifts = ImageShifts(state_.domain);
  const double dt = dt_;
  const double break_time = state_.time + dt_;
  const int threads = threads_;
  const BondCoefficients* table = bond_table_.data();
  double released = 0.0, plastic = 0.0;
#pragma omp parallel num_threads(threads) reduction(+ : released, plastic)
  {
    const int t = omp_get_thread_num();
    Vec3* force = t == 0 ? b.force.data() : force_buffers_[t - 1].data();
    Vec3* torque = t == 0 ? b.torque.data() : torque_buffers_[t - 1].data();
    const std::uint32_t* order = bond_order_.data();
    std::uint32_t group[kGroup];
    BondOutcome outcome[kGroup];

    // A bond that breaks this step: its energy is released and its forces vanish.
    const auto break_bond = [&](std::uint32_t k, const BondCoefficients& c,
                                const BondSection& sec, double& fn, Vec3& fs, double& mt,
                                Vec3& mb) {
      if constexpr (kTrackEnergy) {
        released += BondEnergy(c.normal_stiffness, c.shear_stiffness, sec, fn, fs, mt, mb);
      }
      bl.broken[k] = 1;
      bl.broken_at_time[k] = break_time;
      fn = 0.0;
      fs = Vec3{};
      mt = 0.0;
      mb = Vec3{};
    };

    // The law for group[h], one bond (the source of the lane version's steps).
    const auto scalar_law = [&](std::uint32_t h) __attribute__((always_inline)) {
      const std::uint32_t k = group[h];
      const std::uint32_t i = bl.slot_a[k], j = bl.slot_b[k];
      const BondCoefficients& c = table[bl.type[k]];
      const BondSection sec = BondSection::OfRadius(bl.radius[k]);
      const Vec3 d = b.position[j] - b.position[i] + shifts[bl.image[k]];
      const double dist = Norm(d);
      const Vec3 n = (1.0 / dist) * d;
      bl.normal[k] = n;
      // Contact point in the middle of the gap (PFC): lever arms along ±n.
      const double gap = dist - b.radius[i] - b.radius[j];
      const double lever_i = b.radius[i] + 0.5 * gap;
      const double lever_j = b.radius[j] + 0.5 * gap;
      const Vec3 wi = b.angular_velocity[i], wj = b.angular_velocity[j];
      // Velocity of j's side of the contact point relative to i's (as in the contact stage).
      const Vec3 v_rel = b.velocity[j] - b.velocity[i] - Cross(lever_i * wi + lever_j * wj, n);
      const double dn = Dot(v_rel, n) * dt;              // Δδn, opening positive
      const Vec3 ds = dt * (v_rel - Dot(v_rel, n) * n);  // Δδs
      const Vec3 dtheta = dt * (wj - wi);
      const double dtheta_t = Dot(dtheta, n);       // Δθt, twist
      const Vec3 dtheta_b = dtheta - dtheta_t * n;  // Δθb, bending
      // Shear force and bending moment are vectors in the bond plane: carry them into the
      // current plane (first-order rotation, as for the contact's shear spring), then add the
      // increments of P&C 2004 eqs. 6-9. Signs: the quantities act on body a and drag it along
      // the motion of b relative to a.
      double fn = bl.normal_force[k] + c.normal_stiffness * sec.area * dn;
      Vec3 fs = bl.shear_force[k] - Dot(bl.shear_force[k], n) * n;
      fs += (c.shear_stiffness * sec.area) * ds;
      double mt = bl.twist_moment[k] + c.shear_stiffness * sec.polar * dtheta_t;
      Vec3 mb = bl.bending_moment[k] - Dot(bl.bending_moment[k], n) * n;
      const double bending_stiffness = c.normal_stiffness * sec.inertia;  // k̄n·Ī
      mb += bending_stiffness * dtheta_b;
      if (std::isfinite(c.bending_yield_stress)) {
        // Plastic hinge: return the moment to the yield surface |M̄b| = M̄p, as Coulomb slip
        // returns the shear force; the plastic rotation is (|M̄b trial| − M̄p)/(k̄n·Ī).
        const double limit = PlasticBendingMoment(c.bending_yield_stress, sec.radius);
        const double trial = Norm(mb);
        if (trial > limit) {
          if constexpr (kTrackEnergy) plastic += limit * (trial - limit) / bending_stiffness;
          mb *= limit / trial;
        }
      }
      if (BondBreaks(c, sec, fn, SquaredNorm(fs), mt, SquaredNorm(mb))) {
        break_bond(k, c, sec, fn, fs, mt, mb);
      }
      bl.normal_force[k] = fn;
      bl.shear_force[k] = fs;
      bl.twist_moment[k] = mt;
      bl.bending_moment[k] = mb;
      BondOutcome& out = outcome[h];
      out.force = fn * n + fs;
      out.moment = mt * n + mb;
      out.normal_cross = Cross(n, out.force);
      out.lever_a = lever_i;
      out.lever_b = lever_j;
    };

    // The same steps for group[h] and group[h + 1], lane-wise, with the same bits.
    const auto lane_law = [&](std::uint32_t h) __attribute__((always_inline)) {
      const std::uint32_t k0 = group[h], k1 = group[h + 1];
      const std::uint32_t i0 = bl.slot_a[k0], j0 = bl.slot_b[k0];
      const std::uint32_t i1 = bl.slot_a[k1], j1 = bl.slot_b[k1];
      const BondCoefficients& c0 = table[bl.type[k0]];
      const BondCoefficients& c1 = table[bl.type[k1]];
      const BondSection sec0 = BondSection::OfRadius(bl.radius[k0]);
      const BondSection sec1 = BondSection::OfRadius(bl.radius[k1]);
      const Vec3x2 d = Vec3x2::Pack(b.position[j0], b.position[j1]) -
                       Vec3x2::Pack(b.position[i0], b.position[i1]) +
                       Vec3x2::Pack(shifts[bl.image[k0]], shifts[bl.image[k1]]);
      const Double2 dist = Sqrt(Dot(d, d));
      const Vec3x2 n = (1.0 / dist) * d;
      bl.normal[k0] = n.Lane(0);
      bl.normal[k1] = n.Lane(1);
      const Double2 ri{b.radius[i0], b.radius[i1]};
      const Double2 rj{b.radius[j0], b.radius[j1]};
      const Double2 gap = dist - ri - rj;
      const Double2 lever_i = ri + 0.5 * gap;
      const Double2 lever_j = rj + 0.5 * gap;
      const Vec3x2 wi = Vec3x2::Pack(b.angular_velocity[i0], b.angular_velocity[i1]);
      const Vec3x2 wj = Vec3x2::Pack(b.angular_velocity[j0], b.angular_velocity[j1]);
      const Vec3x2 v_rel = Vec3x2::Pack(b.velocity[j0], b.velocity[j1]) -
                           Vec3x2::Pack(b.velocity[i0], b.velocity[i1]) -
                           Cross(lever_i * wi + lever_j * wj, n);
      const Double2 vn = Dot(v_rel, n);
      const Double2 dn = vn * dt;
      const Vec3x2 ds = Broadcast(dt) * (v_rel - vn * n);
      const Vec3x2 dtheta = Broadcast(dt) * (wj - wi);
      const Double2 dtheta_t = Dot(dtheta, n);
      const Vec3x2 dtheta_b = dtheta - dtheta_t * n;
      const Double2 normal_area{c0.normal_stiffness * sec0.area, c1.normal_stiffness * sec1.area};
      const Double2 shear_area{c0.shear_stiffness * sec0.area, c1.shear_stiffness * sec1.area};
      const Double2 shear_polar{c0.shear_stiffness * sec0.polar,
                                c1.shear_stiffness * sec1.polar};
      const Double2 bending_stiffness{c0.normal_stiffness * sec0.inertia,
                                      c1.normal_stiffness * sec1.inertia};
      Double2 fn = Double2{bl.normal_force[k0], bl.normal_force[k1]} + normal_area * dn;
      const Vec3x2 fs_old = Vec3x2::Pack(bl.shear_force[k0], bl.shear_force[k1]);
      Vec3x2 fs = fs_old - Dot(fs_old, n) * n;
      fs = fs + shear_area * ds;
      Double2 mt = Double2{bl.twist_moment[k0], bl.twist_moment[k1]} + shear_polar * dtheta_t;
      const Vec3x2 mb_old = Vec3x2::Pack(bl.bending_moment[k0], bl.bending_moment[k1]);
      Vec3x2 mb = mb_old - Dot(mb_old, n) * n;
      mb = mb + bending_stiffness * dtheta_b;
      // Plastic hinge, where a lane's bond type has a finite yield stress and its trial moment
      // exceeds the limit (an infinite limit is never exceeded).
      const Double2 limit{PlasticBendingMoment(c0.bending_yield_stress, sec0.radius),
                          PlasticBendingMoment(c1.bending_yield_stress, sec1.radius)};
      const Double2 trial = Sqrt(Dot(mb, mb));
      const Mask2 yields = trial > limit;
      if (AnyLane(yields)) {
        if constexpr (kTrackEnergy) {
          const Double2 work = limit * (trial - limit) / bending_stiffness;
          if (yields[0]) plastic += work[0];
          if (yields[1]) plastic += work[1];
        }
        mb = Select(yields, (limit / trial) * mb, mb);
      }
      const Double2 fs_sq = Dot(fs, fs);
      const Double2 mb_sq = Dot(mb, mb);
      for (int lane = 0; lane < 2; ++lane) {
        const std::uint32_t k = lane == 0 ? k0 : k1;
        const BondCoefficients& c = lane == 0 ? c0 : c1;
        const BondSection& sec = lane == 0 ? sec0 : sec1;
        double fn_lane = fn[lane], mt_lane = mt[lane];
        Vec3 fs_lane = fs.Lane(lane), mb_lane = mb.Lane(lane);
        if (BondBreaks(c, sec, fn_lane, fs_sq[lane], mt_lane, mb_sq[lane])) {
          break_bond(k, c, sec, fn_lane, fs_lane, mt_lane, mb_lane);
          fn[lane] = fn_lane;  // all zero now
          mt[lane] = mt_lane;
          fs.SetLane(lane, fs_lane);
          mb.SetLane(lane, mb_lane);
        }
        bl.normal_force[k] = fn_lane;
        bl.shear_force[k] = fs_lane;
        bl.twist_moment[k] = mt_lane;
        bl.bending_moment[k] = mb_lane;
      }
      const Vec3x2 f = fn * n + fs;
      const Vec3x2 m = mt * n + mb;
      const Vec3x2 nf = Cross(n, f);
      for (int lane = 0; lane < 2; ++lane) {
        BondOutcome& out = outcome[h + lane];
        out.force = f.Lane(lane);
        out.moment = m.Lane(lane);
        out.normal_cross = nf.Lane(lane);
        out.lever_a = lever_i[lane];
        out.lever_b = lever_j[lane];
      }
    };

    const std::size_t end = bond_thread_start_[t + 1];
    std::size_t q = bond_thread_start_[t];
    while (q < end) {
      std::uint32_t count = 0;
      for (; q < end && count < kGroup; ++q) {
        const std::uint32_t k = order[q];
        if (!bl.broken[k]) group[count++] = k;
      }
      std::uint32_t h = 0;
      for (; h + 1 < count; h += 2) lane_law(h);
      for (; h < count; ++h) scalar_law(h);
      for (h = 0; h < count; ++h) {
        const std::uint32_t k = group[h];
        const std::uint32_t i = bl.slot_a[k], j = bl.slot_b[k];
        const BondOutcome& out = outcome[h];
        force[i] += out.force;
        force[j] -= out.force;
        // Torques about the centres: arm_i × f + m and arm_j × (-f) - m, with arm_i = lever_i·n
        // and arm_j = -lever_j·n.
        torque[i] += out.lever_a * out.normal_cross + out.moment;
        torque[j] += out.lever_b * out.normal_cross - out.moment;
      }
    }
  }
  if constexpr (kTrackEnergy) {
    state_.energy.bond_break_released += released;
    state_.energy.bond_plastic_dissipated += plastic;
  }
  // A bond breaking is physics, not an anomaly: read it with BrokenBondCount().
}

template void World::BondStage<false>();
template void World::BondStage<true>();

}  // namespace interlock
