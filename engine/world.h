// World: the DEM engine's one entry point — a Model (what does not change during a run) and a
// State (what does), advanced by a fixed stage pipeline.
//
//   Step():  predict (half kick + drift, skin test)
//            → neighbour rebuild when some body moved half a skin (wrap, sort, pair lists)
//            → contacts (linear model over the pair list, per-thread force buffers)
//            → bonds (parallel bonds over the bond list)
//            → walls (linear model over the wall pair list)
//            → integrate (reduce buffers, gravity, local damping, half kick, anomaly checks)
//
// Time integration is velocity Verlet (kick-drift-kick), the second-order symplectic scheme
// of LIGGGHTS' nve/sphere; PFC's central-difference scheme gives the same positions.
//
// The engine knows nothing of geogrids or studies. User errors found while building or
// preparing a scene throw InputError before the first step; numerical trouble during a run
// stops it and is returned as a RunStatus, never thrown from the loop.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/bodies.h"
#include "engine/clumps.h"
#include "engine/contact_properties.h"
#include "engine/domain.h"
#include "engine/energy.h"
#include "engine/neighbor_search.h"
#include "engine/pair_list.h"
#include "engine/parallel_bond.h"
#include "engine/run_status.h"
#include "engine/stage_timer.h"
#include "engine/walls.h"
#include "engine/world_options.h"

namespace interlock {

using MaterialId = std::uint16_t;
using WallId = std::uint16_t;

struct Material {
  std::string name;
  double density = 2650.0;  // [kg/m³]
  ContactProperties contact;  // properties of a contact between two bodies of this material
};

struct SphereSpec {
  Vec3 position;
  double radius = 0.005;  // [m]
  MaterialId material = 0;
  Vec3 velocity;
  Vec3 angular_velocity;
  std::uint32_t groups = 0;  // bit mask
  bool kinematic = false;    // moves at its velocity, unaffected by forces (e.g. a fixed sphere)
  double mass = 0.0;         // [kg]; 0 computes it from the material density
  // Inertial mass multiplier of this sphere [-], > 0 (Bodies::inertia_scale): 1 = none.
  double inertia_scale = 1.0;
};

// The immutable part of a scene (MuJoCo's mjModel).
struct Model {
  WorldOptions options;
  std::vector<Material> materials;
  // Explicit properties for a pair of materials, keyed by a*65536+b with a <= b.
  std::unordered_map<std::uint32_t, ContactProperties> pair_properties;
  // Pairs of materials (same keys, sorted) whose bodies never touch: left out of the lists.
  std::vector<std::uint32_t> inert_pairs;
  std::vector<WallSpec> walls;
  std::vector<BondProperties> bond_types;
  std::vector<ClumpShape> clump_shapes;
};

// The mutable part (MuJoCo's mjData): everything a snapshot saves.
struct State {
  Domain domain;
  Bodies bodies;
  std::vector<WallState> walls;
  PairList pairs;
  WallPairList wall_pairs;
  BondList bonds;
  Clumps clumps;
  std::vector<Vec3> position_at_build;  // positions at the last neighbour rebuild
  bool lists_valid = false;
  bool forces_valid = false;  // body force/torque hold the forces of the current positions
  double time = 0.0;
  std::int64_t step = 0;
  BodyId next_id = 0;
  EnergyLedger energy;
};

class World {
 public:
  World(const WorldOptions& options, const Domain& domain);

  // --- building a scene ---
  MaterialId AddMaterial(const Material& material);
  void SetPairProperties(MaterialId a, MaterialId b, const ContactProperties& properties);
  // Whether bodies of materials a and b touch (default: they do). With false their pairs are
  // left out of the neighbour list from the next step on (a rebuild is forced; the other
  // contacts keep their history): they pass through each
  // other and exchange no force — e.g. to make a reinforcement inert and see what its presence
  // alone did to a packing.
  void SetPairInteraction(MaterialId a, MaterialId b, bool interact);
  BodyId AddSphere(const SphereSpec& sphere);
  WallId AddWall(const WallSpec& wall);

  // --- parallel bonds (engine/parallel_bond.h) ---
  // Bonds may be added at any time; the time step is re-derived at the next Prepare().
  BondTypeId AddBondType(const BondProperties& properties);  // validated here
  // Bonds bodies a and b (stable ids) with a bond of the given type; the bond radius is
  // λ·min(Ra, Rb). Throws InputError for unknown ids, a == b, or an existing bond of the pair.
  std::size_t AddBond(BodyId a, BodyId b, BondTypeId type);
  // Bonds every pair of bodies that both belong to a group of `group_mask` and whose surfaces
  // are at most `gap_tolerance` apart (negative gaps, i.e. overlaps, included), across periodic
  // boundaries by minimum image. Returns the number of bonds made.
  std::size_t BondGroup(std::uint32_t group_mask, double gap_tolerance, BondTypeId type);

  // Validates the scene, resolves contact tables, fixes the time step and builds the lists.
  // Called by the first Step(); call it yourself to see errors or the time step early.
  void Prepare();

  // --- rigid clumps (engine/clumps.h) ---
  // Computes the shape's mass properties (InputError for a bad shape, naming the pebble).
  ClumpShapeId AddClumpShape(const ClumpShapeSpec& spec);
  // Places a clump: its pebbles become bodies (ids returned by PebblesOf) flagged as members.
  ClumpId AddClump(const ClumpSpec& spec);
  const Clumps& clumps() const { return state_.clumps; }
  const ClumpShape& clump_shape(ClumpShapeId id) const { return model_.clump_shapes.at(id); }
  std::vector<BodyId> PebblesOf(ClumpId clump) const;
  ClumpId ClumpOf(BodyId body) const;  // kNotInClump for a free sphere
  void SetClumpVelocity(ClumpId clump, const Vec3& velocity);
  void SetClumpAngularVelocity(ClumpId clump, const Vec3& angular_velocity);
  void SetClumpAppliedForce(ClumpId clump, const Vec3& force);
  // Which degrees of freedom the clump keeps (ClumpDof bits; e.g. kClumpMoveZ alone: a guided
  // plate that only moves vertically). The locked translations move at the components of
  // `held_velocity` (default zero), whatever the forces: with no bit free, the clump is driven
  // at that velocity (a plate raised by a jack at a set speed), and Run() may take many steps.
  // InputError for bits beyond kAllDofs or a velocity that is not finite.
  void SetClumpFreeDofs(ClumpId clump, std::uint8_t dofs, const Vec3& held_velocity = {});
  // Moves a clump (centre of mass and principal-frame orientation) at rest there: e.g. a
  // loading plate lifted above the surface between cycles. Its contacts are re-found.
  void SetClumpPose(ClumpId clump, const Vec3& center_of_mass, const Quat& orientation);

  // --- running ---
  RunStatus Step();
  RunStatus Run(std::int64_t steps);  // stops at the first anomaly

  // --- changing a running scene ---
  void SetWallVelocity(WallId wall, const Vec3& velocity);
  void SetBodyVelocity(BodyId id, const Vec3& velocity);
  void SetBodyAngularVelocity(BodyId id, const Vec3& angular_velocity);
  void SetAppliedForce(BodyId id, const Vec3& force);
  // Changes PFC's local damping coefficient for the steps that follow (e.g. 0.7 while a
  // specimen is prepared, 0 for the dynamic test on it). Throws InputError outside [0, 1).
  void SetLocalDamping(double alpha);
  // Changes WorldOptions::time_step_safety for the steps that follow (the step is recomputed at
  // the next Prepare(); no effect while options.time_step is set). E.g. a specimen prepared at
  // one safety and loaded at another, after a convergence check in the time step. Throws
  // InputError outside (0, 1].
  void SetTimeStepSafety(double safety);
  // OpenMP threads for the steps that follow (0: omp_get_max_threads()), e.g. for a world loaded
  // from a snapshot saved by a run with another count. Results depend on the count.
  void SetThreads(int threads);
  // Sets Bodies::inertia_scale of every free sphere in any of the groups (> 0, finite; the time
  // step is recomputed at the next Prepare()). Throws InputError for a bad scale.
  void SetInertiaScale(std::uint32_t group_mask, double scale);
  // Changes the periodic box; with remap, positions scale affinely with it.
  void ResizeDomain(const Vec3& lower, const Vec3& upper, bool remap_positions);

  // --- observing ---
  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  const Bodies& bodies() const { return state_.bodies; }
  const Domain& domain() const { return state_.domain; }
  double time_step() const { return dt_; }
  double critical_time_step() const { return critical_dt_; }
  double time() const { return state_.time; }
  std::int64_t step_count() const { return state_.step; }
  const WallState& wall(WallId w) const { return state_.walls.at(w); }
  std::size_t IndexOf(BodyId id) const;  // throws std::out_of_range for an unknown id
  Vec3 WrappedPosition(std::size_t slot) const {
    return state_.domain.Wrap(state_.bodies.position[slot]);
  }
  int thread_count() const { return threads_; }
  // The body slots [first, second) thread t integrates, and whose contacts and bonds it takes
  // (after Prepare(); engine/thread_ranges.h SplitByWork).
  std::pair<std::size_t, std::size_t> ThreadBodyRange(int t) const {
    return {body_split_.at(t), body_split_.at(t + 1)};
  }
  double skin() const { return skin_; }
  const StageTimes& stage_times() const { return times_; }
  void ResetStageTimes() { times_ = StageTimes{}; }
  const NeighborSearch& neighbor_search() const { return search_; }
  const BondList& bonds() const { return state_.bonds; }
  BondReport BondStateAt(std::size_t bond) const;  // forces, stresses, geometry of one bond
  std::size_t BrokenBondCount() const;

  // Number of touching sphere-sphere pairs; coordination number = 2·this / bodies.
  std::size_t ContactCount() const;
  double CoordinationNumber() const;
  EnergyReport Energy() const;
  // Bytes held by the engine's arrays (bodies, lists, grid, buffers), for memory budgets.
  std::size_t MemoryBytes() const;

  // --- snapshots (bit-for-bit checkpoints) ---
  void SaveSnapshot(const std::string& path) const;
  static World LoadSnapshot(const std::string& path);

 private:
  void ResolveMasses();
  double SkinFor(const Domain& domain) const;  // validates periodic lengths
  void ResolveContactTables();
  void ComputeTimeStep();
  void RebuildLists();
  void TransferHistory(const PairList& old_pairs, const WallPairList& old_wall_pairs,
                       const std::vector<std::uint32_t>& new_slot_of_old);
  void BuildWallPairs();
  void ComputeInitialForces();
  void RefreshBondSlots(const std::vector<std::uint32_t>& new_slot_of_old);
  void ResolveBondTable();
  // Adds each intact bond's translational and rotational stiffness to its two bodies.
  void AddBondStiffness(std::vector<double>& translational, std::vector<double>& rotational) const;
  double BondStrainEnergy() const;
  // Clumps: inertial masses (mass scaling), pebble slots and periodic images after a rebuild,
  // and the per-step passes over clumps (run after the per-sphere passes).
  void ResolveClumpMasses();
  void RefreshClumps(const std::vector<std::uint32_t>& new_slot_of_old);
  // Drops the pairs that never make a contact: pebbles of one clump, inert material pairs.
  void DropExcludedPairs();
  double ClumpPredict();  // returns the largest squared pebble displacement since the rebuild
  // Returns, when run_on, the largest squared pebble displacement after the next predict.
  template <bool kTrackEnergy>
  double ClumpIntegrate(std::uint32_t& bad_clump, bool run_on);

  template <bool kTrackEnergy>
  void StepImpl(RunStatus& status, bool run_on);
  // kRolling: some contact kind has rolling resistance (rolling_enabled_); without it the
  // stages compile to the plain linear model's loop (SIMD lanes, world_contacts.cc).
  // kRotateShear: some pair kind rotates its shear spring (rotate_shear_enabled_,
  // ShearRotation::kRotate); without it the law has no rotation branch at all.
  template <bool kTrackEnergy, bool kRolling, bool kRotateShear>
  void ContactStage(RunStatus& status);
  template <bool kTrackEnergy>
  void BondStage();  // world_bond_stage.cc
  template <bool kTrackEnergy, bool kRolling>
  void WallStage();
  template <bool kTrackEnergy>
  void ForceStages(RunStatus& status);  // contacts, bonds, walls
  template <bool kTrackEnergy>
  void IntegrateStage(RunStatus& status, bool run_on);
  void PredictStage(RunStatus& status);
  void SplitBodies();           // body_split_ (world_lists.cc)
  void AssignBondsToThreads();  // bond_order_, bond_thread_start_ (world_bonds.cc)
  void FinishPredict(double max_displacement_sq, std::uint32_t runaway, RunStatus& status);

  Model model_;
  State state_;

  // Derived at Prepare() (not saved: recomputed from Model and State).
  bool prepared_ = false;
  int threads_ = 1;
  double dt_ = 0.0;
  double critical_dt_ = 0.0;
  double skin_ = 0.0;
  std::vector<LinearCoefficients> pair_table_;  // materials² entries
  std::vector<std::uint8_t> pair_interacts_;    // materials² entries: 0 for inert pairs
  std::vector<LinearCoefficients> wall_table_;  // one per wall
  std::vector<BondCoefficients> bond_table_;    // one per bond type
  // The work split of every per-body stage: thread t owns body slots body_split_[t] up to
  // body_split_[t + 1] (SplitBodies). Derived from the pair list, so redone at each rebuild.
  std::vector<std::size_t> body_split_;
  // The bond stage's work split: thread t takes bonds bond_order_[bond_thread_start_[t]] up to
  // bond_order_[bond_thread_start_[t + 1]], those whose first body lies in its range of slots
  // (the same range the integrate stage gives it), in bond order. Redone when slots change.
  std::vector<std::uint32_t> bond_order_;
  std::vector<std::size_t> bond_thread_start_;
  bool rolling_enabled_ = false;  // some pair or wall entry has rolling_friction > 0
  bool rotate_shear_enabled_ = false;  // some pair entry has ShearRotation::kRotate
  NeighborSearch search_;
  bool search_configured_ = false;
  bool rebuild_pending_ = false;  // the domain changed: rebuild at the next Prepare()
  double max_displacement_sq_ = 0.0;  // since the last rebuild, from the predict stage
  // Inside Run(), the integrate pass also performs the next step's predict; its findings
  // (a runaway body) belong to that next step.
  bool predicted_ = false;
  RunStatus pending_status_;
  StageTimes times_;

  // Per-thread scratch of the force stages: thread t > 0 accumulates into buffer t-1.
  std::vector<std::vector<Vec3>> force_buffers_, torque_buffers_;
  std::vector<std::vector<Vec3>> wall_force_buffers_;
  std::vector<EnergyLedger> thread_energy_;
};

}  // namespace interlock
