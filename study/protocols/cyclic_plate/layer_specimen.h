// LayerSpecimen: the granular layer of the cyclic plate test, prepared as the thesis prepared it
// (Peralta 2016, §5.3.2 "Preparation and cyclic loading test"), ready to be loaded.
//
//   box        periodic in x and y, px × py whole periods of the geogrid lattice (a × a√3, a the
//              rib length), so that a periodic sheet closes on itself; the subgrade a plane wall
//              at z = 0 with kn = ks = 4.9e6 N/m (the thesis's; E ≈ 25 MPa, CBR 1.7, Chen and
//              McDowell 2014).
//   particles  the binary mixture's counts for the layer volume at the target porosity
//              (study/lab/gradation/binary_mixture.h), split evenly over the lifts.
//   lifts      each lift placed as a loose random cloud (random sequential addition,
//              gradation/packing.h) just above the current surface and poured under gravity with
//              PFC's local damping until every particle is nearly at rest.
//   surcharge  after lift `geogrid_lift` (2), the surcharge clump (a raft of pebbles covering the
//              whole periodic cross-section, weight = surcharge_pressure × box area; see
//              SurchargeRaft in the .cc for why not the thesis's 66-pebble clump) is dropped on the
//              layer and left until it settles, then parked: lifted above the specimen and held
//              there by a force equal to its weight (the engine does not remove bodies; a
//              parked clump touches nothing and costs 66 pebbles' worth of bookkeeping).
//   geogrid    (stabilized specimens) the periodic TX sheet generated just above the highest
//              particle and dropped onto the layer by gravity.
//   upper      the remaining lifts poured the same way, on the geogrid — the thesis copied lifts
//              1–2 shifted up 135 mm because pouring onto the geogrid was slow in PFC with its
//              small time step; with selective mass scaling (below) pouring them is as fast, and
//              gives lifts 3–4 their own packing.
//   compaction the surcharge placed on the top lift and kept until refusal (the porosity stops
//              falling: compaction_monitor.h) or until compaction_porosity; the layer must then be
//              at most target_porosity + porosity_tolerance (else PreparationError, with the
//              porosity reached); the surcharge is parked and the specimen settles until
//              particle speeds are below settle_speed. Compacting only while the layer is above
//              target + tolerance (compact_to_refusal = false, the thesis's rule read literally)
//              skipped the compaction of lifts 3–4 whenever the pour was already that dense,
//              and left the layer loose over the geogrid (docs/guide.md, "compacted").
// Preparation friction: lifts are poured and compacted with friction `preparation_friction`
// (0.1) and the aggregate's own friction is restored before the final settling — the usual way
// to reach a dense state in DEM without changing the particles (e.g. Thornton 2000; Yade's
// compaction scripts), since frictional spheres poured at rest lock into a loose packing.
//
// Selective mass scaling. The geogrid's 1–2 mm spheres with their stiff bonds limit the critical
// time step about 70x below the aggregate's (the thesis: "once the geogrid was in place, the
// time step decreased significantly"). Their inertial mass (not their weight) is multiplied by
// (dt_aggregate / dt_geogrid)², so that the geogrid no longer sets the time step. This slows
// the geogrid's own vibrations (their period grows by the same factor as the step, to about a
// millisecond), which stay well under the milliseconds over which a load cycle develops; the
// cyclic test checks it by running a case with a smaller scale (see the docs/guide.md).
//
// Snapshots: the state after the lower lifts (shared by the stabilized and unstabilized
// specimens of one gradation and seed) and the prepared specimen are saved in `cache_dir` as
// HDF5 specimen files (specimen_file.h: the engine snapshot, the JSON record, the bodies), keyed by a hash of every parameter they depend on and the seed;
// a later preparation with the same key loads them instead of pouring again.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/error.h"
#include "engine/world.h"
#include "study/lab/gradation/binary_mixture.h"
#include "study/lab/gradation/sieve_gradation.h"
#include "study/protocols/shared/geogrid_specimen.h"

namespace interlock::cyclic {

// Group bits of the specimen's bodies.
constexpr std::uint32_t kAggregateGroup = 1u << 0;
constexpr std::uint32_t kGeogridGroup = 1u << 1;
constexpr std::uint32_t kSurchargeGroup = 1u << 2;
constexpr std::uint32_t kPlateGroup = 1u << 3;

// Material ids of the specimen's world.
constexpr MaterialId kAggregateMaterial = 0;
constexpr MaterialId kGeogridMaterial = 1;
constexpr MaterialId kSteelMaterial = 2;  // surcharge and loading plate

// The aggregate's linear contact (thesis §5.3 gives none for its spheres). kn = 2e7 N/m is the
// secant stiffness of a Hertz contact between two 14 mm limestone spheres (E ≈ 50 GPa,
// ν ≈ 0.25) at 500 N, the order of the contact forces under the 40 kN plate: 1.3e7–2e7 N/m
// (Johnson 1985, eq. 4.23). A softer 5e6 N/m let single particles under the rigid plate
// overlap it by more than half their radius.
// Every field is set from the cyclic_plate declaration (SpecimenSpecOf, cyclic_plate_options.cc),
// which alone holds the defaults: `interlock describe cyclic_plate` prints them.
struct AggregateContact {
  double density{};  // [kg/m³] (limestone)
  double normal_stiffness{};  // kn [N/m]
  double shear_stiffness{};  // ks [N/m]
  double friction{};  // μ [-] (the thesis's aggregate friction, §3.3)
  double normal_damping{};  // fraction of critical damping [-]
  // Rolling resistance μr of every contact the stone makes with stone, geogrid or steel (and of
  // geogrid–plate contacts, which share the stone's law; engine/rolling_resistance.h, PFC's
  // rrlinear; the subgrade wall has none), a stand-in for
  // the angularity spheres lack (Ai et al. 2011). 0 (default): spheres roll freely, as in the
  // thesis's linear model. Like `friction`, it is switched on with the aggregate's friction
  // before the final settling: the lifts are poured and compacted without it.
  double rolling_friction{};  // μr [-]
  // How every contact the stone makes (with stone, geogrid, steel and the subgrade) carries its
  // shear spring into the turned contact plane, from the first lift on (docs/shear-rotation.md):
  // kProject (default) the engine's original projection, kRotate keeping |Fs| with the twist.
  ShearRotation shear_rotation{};
};

// Set from the cyclic_plate declaration as AggregateContact is (SpecimenSpecOf), apart from
// compaction_stop_porosity, which the twin's porosity match sets.
struct SpecimenSpec {
  gradation::BinaryMixtureSpec mixture;  // its rib_length is the geogrid product's
  // A general gradation instead of the binary mixture (sampled by gradation::SampleParticles
  // for the layer's solid volume at target_porosity, the particles dealt evenly to the lifts).
  std::optional<gradation::SieveTable> sieve;
  std::int64_t max_particles{};  // a sieve sample needing more is refused
  double layer_thickness{};  // [m] (thesis: 250 mm)
  double target_porosity{};  // of the whole layer, sets the particle counts [-]
  double porosity_tolerance{};  // the prepared layer is at most target + this [-]
  // After the last lift the surcharge compacts the layer (study/protocols/cyclic_plate/compaction_monitor.h):
  //  - compact_to_refusal (default): always, until the porosity fell by less than
  //    refusal_porosity_change over refusal_window (the same compactive effort for a stabilized
  //    specimen and its twin), or until compaction_porosity when that is set;
  //  - otherwise only while the porosity is above target + tolerance (the thesis's rule; the
  //    behaviour before refusal existed), or above compaction_porosity when that is set.
  // A layer still above target + tolerance (or compaction_porosity) at the end is a
  // PreparationError.
  bool compact_to_refusal{};
  double refusal_porosity_change{};  // [-]
  double refusal_window{};  // simulated, surcharge resting [s]
  // Compaction ends at this porosity (0: none; refusal, or target + tolerance) [-]. Lower than
  // both cases' poured porosity, it brings a stabilized specimen and its twin to one density.
  double compaction_porosity{};  // Compaction to refusal also ends at this porosity if it gets there first (0: none) [-]; not
  // a requirement, and the final settling still moves the layer from it (the twin's rule is
  // settled_porosity_target, below, which proposes these stops itself).
  double compaction_stop_porosity = 0.0;
  // The porosity the layer is to have at rest, after the final settling (0: none) [-]: the
  // compaction and settling are redone from the state before compaction, with stop porosities
  // proposed by SettledPorosityMatch (settled_porosity_match.h), until the settled porosity is
  // within settled_porosity_tolerance, in at most settled_porosity_tries. Not a requirement: a
  // layer poured denser, or refusing looser, keeps the closest it got. The twin of a stabilized
  // specimen gets the stabilized one's settled porosity (twin_compaction "same_porosity").
  // Replaces compaction_stop_porosity when set; needs compact_to_refusal and no
  // compaction_porosity.
  double settled_porosity_target{};
  double settled_porosity_tolerance{};  // [-]
  int settled_porosity_tries{};
  int periods_x{};  // box: periods_x × a along x ...
  int periods_y{};  // ... and periods_y × a√3 along y
  int lifts{};
  int geogrid_lift{};  // the geogrid lies on this lift; also where the first surcharge acts
  bool stabilized{};
  GeogridSpecimen geogrid;            // product, bond and contact properties
  double geogrid_inertia_scale{};  // 0: (dt_aggregate / dt_geogrid)², at least 1
  AggregateContact aggregate;
  double subgrade_stiffness{};  // kn = ks of the subgrade wall [N/m]
  double subgrade_friction{};
  double preparation_friction{};  // aggregate friction while lifts are poured/compacted
  double preparation_damping{};  // PFC local damping during preparation [-]
  double pour_solid_fraction{};  // of the loose cloud a lift starts as [-]
  double surcharge_pressure{};  // surcharge weight / box area [Pa]
  double settle_speed{};  // "at rest": rms particle speed below this [m/s]
  double max_settle_time{};  // per pour or settle stage, simulated [s]
  double max_compaction_time{};  // final surcharge stage, simulated [s]
  double time_step_safety{};  // fraction of the critical step [-]
  int threads{};

  double Dmax() const;  // the largest particle diameter [m]
  double BoxX() const;  // periods_x · rib length [m]
  double BoxY() const;  // periods_y · rib length · √3 [m]
  // Throws InputError ("<path>/field") for a parameter out of range, a Dmax larger than the
  // layer thickness or the box, or a geogrid lift outside 0 .. lifts.
  void Validate(const std::string& path) const;
};

// The target porosity was not reached (thesis §5.3: "the surcharge clump was not removed until a
// target porosity was attained"); a user-input problem, reported with what was reached.
class PreparationError : public InputError {
 public:
  using InputError::InputError;
};

struct LiftRecord {
  int index = 0;            // 1-based
  int spheres = 0;
  double bottom = 0.0;      // [m]
  double top = 0.0;         // surface height after the lift settled [m]
  double porosity = 0.0;    // of the slab bottom..top once the specimen is prepared [-]
  double simulated_time = 0.0;  // [s]
};

struct PreparedSpecimen {
  explicit PreparedSpecimen(World w) : world(std::move(w)) {}
  World world;
  std::vector<LiftRecord> lifts;
  gradation::ParticleCounts counts;
  double surface_height = 0.0;  // [m]
  double layer_porosity = 0.0;  // 1 − solid / (area × surface height) [-]
  double geogrid_height = 0.0;  // mean centre height of the geogrid spheres [m] (0: none)
  int geogrid_spheres = 0;
  int geogrid_bonds = 0;
  double geogrid_inertia_scale = 1.0;
  ClumpId surcharge = 0;
  Quat surcharge_orientation;  // its principal frame when lying flat
  double time_step = 0.0;          // [s]
  double simulated_time = 0.0;     // preparation [s]
  double wall_seconds = 0.0;       // preparation, this process (0 when loaded) [s]
  double prepared_wall_seconds = 0.0;  // wall time when it was prepared [s]
  // The final compaction: the layer's porosity before it, the simulated time under the
  // surcharge (0: not compacted), and how it ended ("refusal", "porosity reached", "time limit",
  // "not needed"; "" in specimens cached before this was recorded).
  double porosity_before_compaction = 0.0;
  double porosity_after_compaction = 0.0;  // before the final settling
  double compaction_time = 0.0;  // [s]
  std::string compaction_end;
  // With settled_porosity_target: how many compactions were tried and why the search ended
  // (SettledPorosityMatch::outcome; "" without a target).
  int compaction_tries = 1;
  std::string settled_match;
  bool from_cache = false;
  std::string snapshot_path;  // the HDF5 specimen file; "" when not cached
};

// Prepares (or loads from cache_dir, "" for none) the specimen of `spec` for `seed`. Throws
// InputError for bad parameters or a gradation that cannot fit the box (PackingError),
// PreparationError when the target porosity is not reached.
// `log`, when given, receives a line per preparation stage (what was done, simulated and wall
// time, porosity).
PreparedSpecimen PrepareSpecimen(const SpecimenSpec& spec, std::uint64_t seed,
                                 const std::string& cache_dir,
                                 const std::function<void(const std::string&)>& log = {});

}  // namespace interlock::cyclic
