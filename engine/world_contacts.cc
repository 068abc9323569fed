// The contact stage of World's step pipeline (world_step.cc has the rest): every pair of the
// neighbour list is tested for overlap, and each contact's force comes from the linear model
// (engine/linear_contact.h), with rolling resistance where a contact kind has it.
//
// Parallel scheme (world_step.cc): each thread takes the pairs whose first body lies in its
// body range; a pair writes the force on both bodies, thread 0 into the body arrays and
// thread t > 0 into its own buffer.
//
// The pairs are taken in groups of at most kGroup, in list order (grouped by first body), and
// each group in three passes:
//   1. scan: a branch-free pass finds the touching pairs (a touching/not-touching branch would
//      mispredict about half the time) and releases the springs of contacts that just ended;
//   2. law: the contact law on the touching pairs, two at a time, one per SIMD lane
//      (engine/linear_contact_x2.h; the dense bed's law is bound by its dependency chain, and
//      two lanes put two chains in flight for one instruction stream); a group's odd last
//      contact, and every contact of a run with rolling resistance, by the scalar law;
//   3. apply: the forces and torques are added contact by contact, in list order, each body's
//      own sum gathered first and added once after its last pair, exactly as a one-contact-at-a-
//      time loop over the list would add them.
// A group spans several bodies, so the lanes are filled across body boundaries (a body has
// about two contacts in its half of the list). The law reads only positions, velocities and its
// own pair's spring, never a force, so computing it ahead of the apply pass changes no bit of
// the dynamics. Only the energy ledger's sums are taken in another order than the one-at-a-time
// loop's (a group's ended contacts before its contacts).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/format.h"
#include "engine/linear_contact.h"
#include "engine/linear_contact_x2.h"
#include "engine/rolling_resistance.h"
#include "engine/world.h"

namespace interlock {
namespace {

constexpr std::uint32_t kNoBody = std::numeric_limits<std::uint32_t>::max();

// Pairs per group: the pass buffers live on the stack (about 10 KB).
constexpr std::uint32_t kGroup = 64;

// One contact's outcome, from the law pass to the apply pass.
struct ContactOutcome {
  Vec3 force;         // on the first body; the second receives its negative
  Vec3 normal_cross;  // n × force: the torque per unit lever
  Vec3 rolling;       // rolling resistance moment on the first body
  double lever_first = 0.0, lever_second = 0.0;
  double dashpot = 0.0, slip = 0.0;  // ledger increments [J]
  bool apply = false;                // false: two kinematic bodies, no force
};

}  // namespace

template <bool kTrackEnergy, bool kRolling, bool kRotateShear>
void World::ContactStage(RunStatus& status) {
  StageClock clock(times_, Stage::kContacts);
  Bodies& b = state_.bodies;
  PairList& p = state_.pairs;
  const auto shifts = ImageShifts(state_.domain);
  const double dt = dt_;
  const double overlap_ratio = model_.options.max_overlap_ratio;
  const int threads = threads_;
  std::uint32_t bad_pair = kNoBody;

#pragma omp parallel num_threads(threads) reduction(min : bad_pair)
  {
    const int t = omp_get_thread_num();
    Vec3* __restrict force = t == 0 ? b.force.data() : force_buffers_[t - 1].data();
    Vec3* __restrict torque = t == 0 ? b.torque.data() : torque_buffers_[t - 1].data();
    // Thread 0's arrays (the body arrays) were zeroed by the predict stage; buffers by the
    // integrate stage of the previous step. Each thread takes its range of first bodies
    // (ThreadBodyRange), the integrate stage's. (Splitting the contacts by pair count alone,
    // with a boundary of their own, was slower on the cyclic plate test.)
    const auto [body_begin, body_end] = ThreadBodyRange(t);
    const std::uint32_t* start = p.start.data();

    // Raw pointers: the compiler must not assume the force writes alias the inputs.
    const Vec3* __restrict x = b.position.data();
    const Vec3* __restrict v = b.velocity.data();
    const Vec3* __restrict w = b.angular_velocity.data();
    const double* __restrict radius = b.radius.data();
    const double* __restrict inv_mass = b.inv_mass.data();
    const std::uint32_t* __restrict coefficients = p.coefficients.data();
    const std::uint32_t* __restrict second = p.second.data();
    const std::uint8_t* __restrict image = p.image.data();
    std::uint8_t* __restrict touching = p.touching.data();
    Vec3* __restrict shear = p.shear.data();
    Vec3* __restrict rolling = p.rolling.data();
    const LinearCoefficients* __restrict table = pair_table_.data();
    ContactDissipation dissipation;

    // The group's touching pairs (pass 1 → 2) and their outcomes (pass 2 → 3).
    std::uint32_t hit_pair[kGroup];
    std::uint32_t hit_body[kGroup];
    Vec3 hit_d[kGroup];
    double hit_dist_sq[kGroup];
    ContactOutcome outcome[kGroup];
    // The group's segments: runs of one body's pairs. A body's pairs may be split between
    // groups; its sum is added after its last segment.
    std::uint32_t segment_body[kGroup];
    std::uint32_t segment_hit_end[kGroup];
    bool segment_ends_body[kGroup];

    // The scalar law for hit h (the source of the lane version's steps).
    const auto scalar_law = [&](std::uint32_t h) __attribute__((always_inline)) {
      const std::uint32_t k = hit_pair[h];
      const std::uint32_t i = hit_body[h];
      const std::uint32_t j = second[k];
      ContactOutcome& out = outcome[h];
      const double inv_mass_sum = inv_mass[i] + inv_mass[j];
      out.apply = inv_mass_sum != 0.0;
      if (!out.apply) return;  // two kinematic bodies exchange no force
      const double ri = radius[i];
      const double rj = radius[j];
      const double dist = std::sqrt(hit_dist_sq[h]);
      const Vec3 normal = (1.0 / dist) * hit_d[h];
      const double overlap = ri + rj - dist;
      if (overlap > overlap_ratio * std::min(ri, rj)) bad_pair = std::min(bad_pair, k);
      // Contact point at the middle of the overlap (PFC): lever arms lever·n from i and
      // -lever·n from j. Relative velocity of j's contact point with respect to i's:
      // v_j - v_i + w_j × arm_j - w_i × arm_i = v_j - v_i - (lever_i·w_i + lever_j·w_j) × n.
      const double lever_i = ri - 0.5 * overlap;
      const double lever_j = rj - 0.5 * overlap;
      const Vec3 relative_velocity = v[j] - v[i] - Cross(lever_i * w[i] + lever_j * w[j], normal);
      const LinearCoefficients& c = table[coefficients[k]];
      ContactDissipation increments;
      out.force = LinearContactForce<kTrackEnergy, kRotateShear>(
          c, normal, overlap, relative_velocity, w[i], w[j], inv_mass_sum, dt, shear[k],
          &increments);
      // Torques: arm_i × f = lever_i·(n × f); arm_j × (-f) = lever_j·(n × f).
      out.normal_cross = Cross(normal, out.force);
      out.lever_first = lever_i;
      out.lever_second = lever_j;
      if constexpr (kRolling) {
        out.rolling = Vec3{};
        if (c.rolling_friction > 0.0) {
          out.rolling = RollingResistanceMoment<kTrackEnergy>(
              c, normal, c.kn * overlap, w[j] - w[i], ri * rj / (ri + rj), dt, rolling[k],
              &increments);
        }
      }
      out.dashpot = increments.dashpot;
      out.slip = increments.slip;
    };

    // The same steps for hits h and h + 1, lane-wise (engine/linear_contact_x2.h), with the
    // same bits.
    const auto lane_law = [&](std::uint32_t h) __attribute__((always_inline)) {
      const std::uint32_t k0 = hit_pair[h], k1 = hit_pair[h + 1];
      const std::uint32_t i0 = hit_body[h], i1 = hit_body[h + 1];
      const std::uint32_t j0 = second[k0], j1 = second[k1];
      const Double2 inv_mass_sum{inv_mass[i0] + inv_mass[j0], inv_mass[i1] + inv_mass[j1]};
      if (inv_mass_sum[0] == 0.0 || inv_mass_sum[1] == 0.0) {  // kinematic bodies: rare
        scalar_law(h);
        scalar_law(h + 1);
        return;
      }
      const Double2 ri{radius[i0], radius[i1]};
      const Double2 rj{radius[j0], radius[j1]};
      const Double2 dist = Sqrt(Double2{hit_dist_sq[h], hit_dist_sq[h + 1]});
      const Vec3x2 normal = (1.0 / dist) * Vec3x2::Pack(hit_d[h], hit_d[h + 1]);
      const Double2 overlap = ri + rj - dist;
      if (overlap[0] > overlap_ratio * std::min(ri[0], rj[0])) bad_pair = std::min(bad_pair, k0);
      if (overlap[1] > overlap_ratio * std::min(ri[1], rj[1])) bad_pair = std::min(bad_pair, k1);
      const Double2 lever_i = ri - 0.5 * overlap;
      const Double2 lever_j = rj - 0.5 * overlap;
      const Vec3x2 spin_i = Vec3x2::Pack(w[i0], w[i1]);
      const Vec3x2 spin_j = Vec3x2::Pack(w[j0], w[j1]);
      const Vec3x2 relative_velocity = Vec3x2::Pack(v[j0], v[j1]) - Vec3x2::Pack(v[i0], v[i1]) -
                                       Cross(lever_i * spin_i + lever_j * spin_j, normal);
      const LinearCoefficientsX2 c =
          LinearCoefficientsX2::Pack(table[coefficients[k0]], table[coefficients[k1]]);
      Vec3x2 shear_force = Vec3x2::Pack(shear[k0], shear[k1]);
      ContactDissipationX2 increments;
      const Vec3x2 f = LinearContactForceX2<kTrackEnergy, kRotateShear>(
          c, normal, overlap, relative_velocity, spin_i, spin_j, inv_mass_sum, dt, shear_force,
          &increments);
      const Vec3x2 nf = Cross(normal, f);
      shear[k0] = shear_force.Lane(0);
      shear[k1] = shear_force.Lane(1);
      for (int lane = 0; lane < 2; ++lane) {
        ContactOutcome& out = outcome[h + lane];
        out.apply = true;
        out.force = f.Lane(lane);
        out.normal_cross = nf.Lane(lane);
        out.lever_first = lever_i[lane];
        out.lever_second = lever_j[lane];
        if constexpr (kTrackEnergy) {
          out.dashpot = increments.dashpot[lane];
          out.slip = increments.sliding[lane] ? increments.slip[lane] : 0.0;
        }
      }
    };

    // The body whose sum is being gathered (it may continue from one group into the next).
    Vec3 force_i, torque_i;
    std::size_t i = body_begin;
    std::uint32_t next_pair = i < body_end ? start[i] : 0;
    while (i < body_end) {
      // Pass 1: scan up to kGroup pairs, body by body.
      std::uint32_t pairs = 0, hits = 0, segments = 0;
      while (i < body_end && pairs < kGroup) {
        const std::uint32_t body_pairs_end = start[i + 1];
        if (next_pair == body_pairs_end) {  // no partner in reach (most of a dilute flow)
          ++i;
          if (i < body_end) next_pair = start[i];
          continue;
        }
        const std::uint32_t end = std::min(body_pairs_end, next_pair + (kGroup - pairs));
        const Vec3 xi = x[i];
        const double ri = radius[i];
        for (std::uint32_t k = next_pair; k < end; ++k) {
          const std::uint32_t j = second[k];
          const Vec3 d = x[j] - xi + shifts[image[k]];
          const double dist_sq = SquaredNorm(d);
          const double reach = ri + radius[j];
          const bool in_contact = dist_sq < reach * reach;
          hit_pair[hits] = k;
          hit_body[hits] = static_cast<std::uint32_t>(i);
          hit_d[hits] = d;
          hit_dist_sq[hits] = dist_sq;
          hits += in_contact;
          if (touching[k] > static_cast<std::uint8_t>(in_contact)) {  // contact just ended
            // The shear spring is released with the contact: its energy leaves the system
            // (booked with friction, where PFC books the shear work).
            if constexpr (kTrackEnergy) {
              dissipation.slip += 0.5 * SquaredNorm(shear[k]) / table[coefficients[k]].ks;
            }
            touching[k] = 0;
            shear[k] = Vec3{};
            if constexpr (kRolling) {  // so is the rolling spring's
              if constexpr (kTrackEnergy) {
                const double kr =
                    RollingStiffness(table[coefficients[k]], ri * radius[j] / (ri + radius[j]));
                if (kr > 0.0) dissipation.slip += 0.5 * SquaredNorm(rolling[k]) / kr;
              }
              rolling[k] = Vec3{};
            }
          }
        }
        pairs += end - next_pair;
        next_pair = end;
        segment_body[segments] = static_cast<std::uint32_t>(i);
        segment_hit_end[segments] = hits;
        segment_ends_body[segments] = end == body_pairs_end;
        ++segments;
        if (end == body_pairs_end) {
          ++i;
          if (i < body_end) next_pair = start[i];
        }
      }

      // Pass 2: the law.
      std::uint32_t h = 0;
      if constexpr (!kRolling) {
        for (; h + 1 < hits; h += 2) lane_law(h);
      }
      for (; h < hits; ++h) scalar_law(h);

      // Pass 3: apply, in list order.
      h = 0;
      for (std::uint32_t s = 0; s < segments; ++s) {
        for (; h < segment_hit_end[s]; ++h) {
          const ContactOutcome& out = outcome[h];
          if (!out.apply) continue;
          const std::uint32_t k = hit_pair[h];
          const std::uint32_t j = second[k];
          touching[k] = 1;
          force_i += out.force;
          torque_i += out.lever_first * out.normal_cross;
          force[j] -= out.force;
          torque[j] += out.lever_second * out.normal_cross;
          if constexpr (kRolling) {
            torque_i += out.rolling;
            torque[j] -= out.rolling;
          }
          if constexpr (kTrackEnergy) {
            dissipation.slip += out.slip;
            dissipation.dashpot += out.dashpot;
          }
        }
        if (segment_ends_body[s]) {
          const std::uint32_t body = segment_body[s];
          force[body] += force_i;
          torque[body] += torque_i;
          force_i = Vec3{};
          torque_i = Vec3{};
        }
      }
    }
    if constexpr (kTrackEnergy) {
      thread_energy_[t].dashpot_dissipated += dissipation.dashpot;
      thread_energy_[t].friction_dissipated += dissipation.slip;
    }
  }
  if (bad_pair != kNoBody && status.ok()) {
    const std::uint32_t i = p.first[bad_pair], j = p.second[bad_pair];
    const double dist = Norm(b.position[j] - b.position[i] + shifts[p.image[bad_pair]]);
    status.anomaly = Anomaly::kExcessiveOverlap;
    status.body = b.id[i];
    status.message = "bodies " + std::to_string(b.id[i]) + " and " + std::to_string(b.id[j]) +
                     " overlap by " + FormatNumber(b.radius[i] + b.radius[j] - dist) +
                     " m, beyond " + FormatNumber(overlap_ratio) +
                     " of the smaller radius: the contacts are too soft for the load or the "
                     "bodies were placed overlapping. Stiffen the contacts or place them apart.";
  }
}

template void World::ContactStage<false, false, false>(RunStatus&);
template void World::ContactStage<false, true, false>(RunStatus&);
template void World::ContactStage<true, false, false>(RunStatus&);
template void World::ContactStage<true, true, false>(RunStatus&);
template void World::ContactStage<false, false, true>(RunStatus&);
template void World::ContactStage<false, true, true>(RunStatus&);
template void World::ContactStage<true, false, true>(RunStatus&);
template void World::ContactStage<true, true, true>(RunStatus&);

}  // namespace interlock
