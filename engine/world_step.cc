// The step pipeline of World (see world.h): predict → neighbour → contacts → bonds → walls →
// integrate (the contact stage is in world_contacts.cc, the bond stage in world_bond_stage.cc).
//
// Parallel scheme: each OpenMP thread owns one contiguous range of body slots
// (ThreadBodyRange, fixed between rebuilds) in every stage: it integrates those bodies, and
// takes the contacts and bonds whose first body is one of them (wall contacts are split by
// their own list). A pair writes the force on both of its bodies, so thread 0 writes into the
// body arrays and thread t > 0 into its own buffer; the integrate stage adds the buffers in
// thread order. No atomics, no races, and the same thread count always gives the same sums in
// the same order.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/format.h"
#include "engine/linear_contact.h"
#include "engine/local_damping.h"
#include "engine/rolling_resistance.h"
#include "engine/thread_ranges.h"
#include "engine/world.h"

namespace interlock {
namespace {

constexpr std::uint32_t kNoBody = std::numeric_limits<std::uint32_t>::max();

// The first half of a velocity Verlet step for body i: half kick with the forces f, tq of the
// last step, clear them for the contact stage, drift. Shared by the predict stage and by the
// integrate stage when it runs straight on into the next step (World::Run), so that both give
// the same bits. Returns the squared displacement since the last rebuild.
inline double PredictBody(Bodies& b, const Vec3* position_at_build, std::size_t i, const Vec3& f,
                          const Vec3& tq, double dt, double travel_ratio_sq,
                          std::uint32_t& runaway) {
  const double half_dt = 0.5 * dt;
  // Component by component: built as one Vec3 temporary, the new velocity went through the
  // stack as two halves read back as one (a stalled store-to-load forward, a third of the
  // integrate stage's time). Same arithmetic, same bits.
  Vec3& vel = b.velocity[i];
  const double kick = half_dt * b.inv_mass[i];
  const double vx = vel.x + kick * f.x, vy = vel.y + kick * f.y, vz = vel.z + kick * f.z;
  vel.x = vx;
  vel.y = vy;
  vel.z = vz;
  const Vec3 v{vx, vy, vz};
  b.angular_velocity[i] += (half_dt * b.inv_inertia[i]) * tq;
  b.force[i] = Vec3{};
  b.torque[i] = Vec3{};
  const Vec3 step = dt * v;
  b.position[i] += step;
  const double r = b.radius[i];
  if (SquaredNorm(step) > travel_ratio_sq * r * r) runaway = std::min(runaway, std::uint32_t(i));
  return SquaredNorm(b.position[i] - position_at_build[i]);
}

}  // namespace

RunStatus World::Step() { return Run(1); }

RunStatus World::Run(std::int64_t steps) {
  if (!prepared_) Prepare();
  RunStatus status;
  for (std::int64_t k = 0; k < steps; ++k) {
    // Inside a run, each step's integrate pass goes straight on into the next step's predict
    // (one sweep over the bodies instead of two); the last step of the run stops at the
    // synchronous state that observers and snapshots see.
    const bool run_on = k + 1 < steps;
    status = RunStatus{};
    if (model_.options.track_energy) {
      StepImpl<true>(status, run_on);
    } else {
      StepImpl<false>(status, run_on);
    }
    if (!status.ok()) break;
  }
  return status;
}

void World::ComputeInitialForces() {
  // Velocity Verlet's first half kick needs the forces of the initial positions. Evaluate them
  // with a zero time step: no shear increment, no kick, nothing added to the ledger.
  const double dt = dt_;
  dt_ = 0.0;
  Bodies& b = state_.bodies;
  std::fill(b.force.begin(), b.force.end(), Vec3{});
  std::fill(b.torque.begin(), b.torque.end(), Vec3{});
  RunStatus ignored;
  ForceStages<false>(ignored);
  IntegrateStage<false>(ignored, false);
  dt_ = dt;
  state_.forces_valid = true;
}

template <bool kTrackEnergy>
void World::StepImpl(RunStatus& status, bool run_on) {
  if (predicted_) {  // the previous step's integrate pass already did this step's predict
    predicted_ = false;
    status = pending_status_;
    pending_status_ = RunStatus{};
  } else {
    PredictStage(status);
  }
  {
    const double half_skin = 0.5 * skin_;
    bool rebuild = max_displacement_sq_ > half_skin * half_skin;
    for (const WallState& w : state_.walls) {
      rebuild = rebuild || SquaredNorm(w.displacement - w.displacement_at_build) >
                               half_skin * half_skin;
    }
    if (rebuild) RebuildLists();
  }
  ForceStages<kTrackEnergy>(status);
  IntegrateStage<kTrackEnergy>(status, run_on && status.ok());
  state_.time += dt_;
  state_.step++;
  if (!status.ok()) status.step = state_.step;
}

template <bool kTrackEnergy>
void World::ForceStages(RunStatus& status) {
  if (rotate_shear_enabled_) {
    if (rolling_enabled_) {
      ContactStage<kTrackEnergy, true, true>(status);
    } else {
      ContactStage<kTrackEnergy, false, true>(status);
    }
  } else if (rolling_enabled_) {
    ContactStage<kTrackEnergy, true, false>(status);
  } else {
    ContactStage<kTrackEnergy, false, false>(status);
  }
  if (!state_.bonds.body_a.empty()) BondStage<kTrackEnergy>();
  if (rolling_enabled_) {
    WallStage<kTrackEnergy, true>();
  } else {
    WallStage<kTrackEnergy, false>();
  }
}

void World::PredictStage(RunStatus& status) {
  StageClock clock(times_, Stage::kPredict);
  Bodies& b = state_.bodies;
  const double dt = dt_;
  const double travel_ratio_sq =
      model_.options.max_step_travel_ratio * model_.options.max_step_travel_ratio;
  double max_sq = 0.0;
  std::uint32_t runaway = kNoBody;
  const bool has_clumps = !state_.clumps.position.empty();  // no per-body read without clumps
#pragma omp parallel num_threads(threads_) reduction(max : max_sq) reduction(min : runaway)
  {
    const auto [begin, end] = ThreadBodyRange(omp_get_thread_num());
    for (std::size_t i = begin; i < end; ++i) {
      if (has_clumps && b.clump[i] != kNotInClump) continue;  // pebbles follow their clump
      const Vec3 f = b.force[i], tq = b.torque[i];
      max_sq = std::max(max_sq, PredictBody(b, state_.position_at_build.data(), i, f, tq, dt,
                                            travel_ratio_sq, runaway));
    }
  }
  if (!state_.clumps.position.empty()) max_sq = std::max(max_sq, ClumpPredict());
  FinishPredict(max_sq, runaway, status);
}

void World::FinishPredict(double max_displacement_sq, std::uint32_t runaway, RunStatus& status) {
  Bodies& b = state_.bodies;
  const double dt = dt_;
  max_displacement_sq_ = max_displacement_sq;
  for (WallState& w : state_.walls) w.displacement += dt * w.velocity;
  if (runaway != kNoBody && status.ok()) {
    status.anomaly = Anomaly::kRunaway;
    status.body = b.id[runaway];
    status.message = "body " + std::to_string(b.id[runaway]) + " moved " +
                     FormatNumber(Norm(b.velocity[runaway]) * dt) + " m in one step (radius " +
                     FormatNumber(b.radius[runaway]) +
                     " m): the run is unstable. Reduce the time step (now " + FormatNumber(dt) +
                     " s, critical " + FormatNumber(critical_dt_) +
                     " s), soften the contacts or add damping.";
  }
}

template <bool kTrackEnergy, bool kRolling>
void World::WallStage() {
  StageClock clock(times_, Stage::kWalls);
  Bodies& b = state_.bodies;
  WallPairList& wp = state_.wall_pairs;
  const std::size_t count = wp.size();
  const std::size_t wall_count = model_.walls.size();
  const double dt = dt_;
  const int threads = threads_;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    Vec3* force = t == 0 ? b.force.data() : force_buffers_[t - 1].data();
    Vec3* torque = t == 0 ? b.torque.data() : torque_buffers_[t - 1].data();
    std::vector<Vec3>& wall_force = wall_force_buffers_[t];
    std::fill(wall_force.begin(), wall_force.end(), Vec3{});
    ContactDissipation dissipation;
    double wall_work = 0.0;
    WallContactGeometry g;
    const std::size_t begin = ChunkBegin(count, t, threads);
    const std::size_t end = ChunkBegin(count, t + 1, threads);
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint32_t i = wp.body[k];
      const std::uint16_t w = wp.wall[k];
      const bool near = WallGeometry(model_.walls[w], state_.walls[w], state_.domain,
                                     b.position[i], b.radius[i], 0.0, g);
      if (!near || g.overlap <= 0.0 || b.inv_mass[i] == 0.0) {
        if (wp.touching[k]) {
          if constexpr (kTrackEnergy) {
            dissipation.slip += 0.5 * SquaredNorm(wp.shear[k]) / wall_table_[w].ks;
          }
          wp.touching[k] = 0;
          wp.shear[k] = Vec3{};
          if constexpr (kRolling) {
            if constexpr (kTrackEnergy) {
              const double kr = RollingStiffness(wall_table_[w], b.radius[i]);
              if (kr > 0.0) dissipation.slip += 0.5 * SquaredNorm(wp.rolling[k]) / kr;
            }
            wp.rolling[k] = Vec3{};
          }
        }
        continue;
      }
      const Vec3 arm = g.contact_point - b.position[i];
      const Vec3 v_body = b.velocity[i] + Cross(b.angular_velocity[i], arm);
      const Vec3 v_wall = state_.walls[w].velocity;
      // A wall does not spin: the twist is half the body's spin about the normal. The wall
      // stage is a small share of a step: each contact reads its wall's shear rotation.
      const Vec3 f = LinearContactForce<kTrackEnergy, true>(
          wall_table_[w], g.normal, g.overlap, v_wall - v_body, b.angular_velocity[i], Vec3{},
          b.inv_mass[i], dt, wp.shear[k], &dissipation);
      wp.touching[k] = 1;
      force[i] += f;
      torque[i] += Cross(arm, f);
      if constexpr (kRolling) {
        // The wall does not rotate: the relative rotation is the body's own, R̄ its radius.
        if (wall_table_[w].rolling_friction > 0.0) {
          torque[i] += RollingResistanceMoment<kTrackEnergy>(
              wall_table_[w], g.normal, wall_table_[w].kn * g.overlap, -b.angular_velocity[i],
              b.radius[i], dt, wp.rolling[k], &dissipation);
        }
      }
      wall_force[w] -= f;
      if constexpr (kTrackEnergy) wall_work += Dot(f, v_wall) * dt;
    }
    if constexpr (kTrackEnergy) {
      thread_energy_[t].dashpot_dissipated += dissipation.dashpot;
      thread_energy_[t].friction_dissipated += dissipation.slip;
      thread_energy_[t].wall_work += wall_work;
    }
  }
  for (std::size_t w = 0; w < wall_count; ++w) {
    Vec3 total;
    for (int t = 0; t < threads; ++t) total += wall_force_buffers_[t][w];
    state_.walls[w].force = total;
  }
}

template <bool kTrackEnergy>
void World::IntegrateStage(RunStatus& status, bool run_on) {
  StageClock clock(times_, Stage::kIntegrate);
  Bodies& b = state_.bodies;
  const double half_dt = 0.5 * dt_;
  const double dt = dt_;
  const Vec3 gravity = model_.options.gravity;
  const double alpha = model_.options.local_damping;
  const int buffers = threads_ - 1;
  const double travel_ratio_sq =
      model_.options.max_step_travel_ratio * model_.options.max_step_travel_ratio;
  const Vec3* position_at_build = state_.position_at_build.data();
  std::uint32_t bad = kNoBody, runaway = kNoBody;
  double damping_dissipated = 0.0, applied_work = 0.0, max_sq = 0.0;
  const bool has_clumps = !state_.clumps.position.empty();  // no per-body read without clumps
#pragma omp parallel num_threads(threads_) reduction(min : bad, runaway) \
    reduction(+ : damping_dissipated, applied_work) reduction(max : max_sq)
  {
    const auto [begin, end] = ThreadBodyRange(omp_get_thread_num());
    for (std::size_t i = begin; i < end; ++i) {
      // A pebble: ClumpIntegrate gathers its force once the threads' buffers are summed in; on
      // one thread there is nothing to sum, and the pebble is not touched at all.
      const bool pebble = has_clumps && b.clump[i] != kNotInClump;
      if (pebble && buffers == 0) continue;
      Vec3 f = b.force[i];
      Vec3 tq = b.torque[i];
      for (int t = 0; t < buffers; ++t) {
        f += force_buffers_[t][i];
        tq += torque_buffers_[t][i];
        force_buffers_[t][i] = Vec3{};  // ready for the next step's contact stage
        torque_buffers_[t][i] = Vec3{};
      }
      if (pebble) {
        b.force[i] = f;
        b.torque[i] = tq;
        continue;
      }
      if (b.inv_mass[i] > 0.0) {
        f += b.applied_force[i] + b.mass[i] * gravity;
        if constexpr (kTrackEnergy) {
          applied_work += Dot(b.applied_force[i], b.velocity[i]) * dt;
        }
      }
      if (alpha > 0.0) {  // engine/local_damping.h
        const double power =
            ApplyLocalDamping(alpha, b.velocity[i], b.angular_velocity[i], f, tq);
        if constexpr (kTrackEnergy) damping_dissipated += power * dt;
      }
      b.force[i] = f;
      b.torque[i] = tq;
      b.velocity[i] += (half_dt * b.inv_mass[i]) * f;
      b.angular_velocity[i] += (half_dt * b.inv_inertia[i]) * tq;
      // One test catches a NaN or infinity in any component (inf - inf is NaN as well); a bad
      // position shows up in the velocity through the forces one step later.
      const Vec3 vw = b.velocity[i] + b.angular_velocity[i];
      if (!std::isfinite(vw.x + vw.y + vw.z)) {
        bad = std::min(bad, static_cast<std::uint32_t>(i));
      }
      if (run_on) {
        max_sq = std::max(max_sq, PredictBody(b, position_at_build, i, f, tq, dt,
                                              travel_ratio_sq, runaway));
      }
    }
  }
  std::uint32_t bad_clump = kNotInClump;
  if (!state_.clumps.position.empty()) {
    max_sq = std::max(max_sq, ClumpIntegrate<kTrackEnergy>(bad_clump, run_on));
  }
  if (run_on) {
    predicted_ = true;
    FinishPredict(max_sq, runaway, pending_status_);
  }
  if (bad_clump != kNotInClump && bad == kNoBody) {
    bad = state_.clumps.pebble_slot[state_.clumps.first_pebble[bad_clump]];
  }
  if constexpr (kTrackEnergy) {
    EnergyLedger& e = state_.energy;
    for (const EnergyLedger& t : thread_energy_) {
      e.dashpot_dissipated += t.dashpot_dissipated;
      e.friction_dissipated += t.friction_dissipated;
      e.wall_work += t.wall_work;
    }
    std::fill(thread_energy_.begin(), thread_energy_.end(), EnergyLedger{});
    e.damping_dissipated += damping_dissipated;
    e.applied_work += applied_work;
  }
  if (bad != kNoBody && status.ok()) {
    status.anomaly = Anomaly::kNotFinite;
    status.body = b.id[bad];
    status.message = "body " + std::to_string(b.id[bad]) +
                     " has a non-finite velocity: the run blew up (or an applied force is not "
                     "finite). Reduce the time step (now " + FormatNumber(dt) + " s, critical " +
                     FormatNumber(critical_dt_) + " s) or check the contact stiffnesses.";
  }
}

}  // namespace interlock
