// World: scene building, validation, neighbour-list rebuilds and observers. The per-step
// stages are in world_step.cc.
#include "engine/world.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock {
namespace {

std::uint32_t PairKey(MaterialId a, MaterialId b) {
  if (a > b) std::swap(a, b);
  return static_cast<std::uint32_t>(a) * 65536u + b;
}

std::string BodyName(const Bodies& bodies, std::size_t slot) {
  return "body " + std::to_string(bodies.id[slot]);
}

}  // namespace

void WorldOptions::Validate() const {
  auto check = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok) throw InputError(std::string("options.") + name, FormatNumber(value), rule);
  };
  check(time_step >= 0.0 && std::isfinite(time_step), "time_step", time_step,
        "must be positive (or 0 for automatic)");
  check(time_step_safety > 0.0 && time_step_safety <= 1.0, "time_step_safety", time_step_safety,
        "must be in (0, 1]");
  check(IsFinite(gravity), "gravity", gravity.z, "must be finite");
  check(local_damping >= 0.0 && local_damping < 1.0, "local_damping", local_damping,
        "must be in [0, 1)");
  check(mass_scale > 0.0 && std::isfinite(mass_scale), "mass_scale", mass_scale,
        "must be positive");
  check(skin >= 0.0 && std::isfinite(skin), "skin", skin, "must be positive (or 0 for automatic)");
  check(threads >= 0, "threads", threads, "must be 0 (automatic) or positive");
  check(max_overlap_ratio > 0.0, "max_overlap_ratio", max_overlap_ratio, "must be positive");
  check(max_step_travel_ratio > 0.0, "max_step_travel_ratio", max_step_travel_ratio,
        "must be positive");
}

World::World(const WorldOptions& options, const Domain& domain) {
  model_.options = options;
  state_.domain = domain;
}

MaterialId World::AddMaterial(const Material& material) {
  if (model_.materials.size() >= 65535) {
    throw InputError("materials", std::to_string(model_.materials.size()), "at most 65535");
  }
  model_.materials.push_back(material);
  prepared_ = false;
  return static_cast<MaterialId>(model_.materials.size() - 1);
}

void World::SetPairProperties(MaterialId a, MaterialId b, const ContactProperties& properties) {
  model_.pair_properties[PairKey(a, b)] = properties;
  prepared_ = false;
}

void World::SetPairInteraction(MaterialId a, MaterialId b, bool interact) {
  std::vector<std::uint32_t>& inert = model_.inert_pairs;
  const std::uint32_t key = PairKey(a, b);
  const auto at = std::lower_bound(inert.begin(), inert.end(), key);
  const bool listed = at != inert.end() && *at == key;
  if (!interact && !listed) inert.insert(at, key);
  if (interact && listed) inert.erase(at);
  prepared_ = false;
  // The pairs change: rebuild at the next step, carrying the contact history of the others.
  if (state_.lists_valid) rebuild_pending_ = true;
}

BodyId World::AddSphere(const SphereSpec& sphere) {
  Bodies& b = state_.bodies;
  const BodyId id = state_.next_id++;
  b.position.push_back(sphere.position);
  b.velocity.push_back(sphere.velocity);
  b.angular_velocity.push_back(sphere.angular_velocity);
  b.force.push_back({});
  b.torque.push_back({});
  b.radius.push_back(sphere.radius);
  // Mass 0 means "from the material density"; masses and inertias are resolved (and
  // validated, with a clear message) in Prepare(), when every material is known.
  b.mass.push_back(sphere.mass);
  b.inv_mass.push_back(0.0);
  b.inv_inertia.push_back(0.0);
  b.material.push_back(sphere.material);
  b.id.push_back(id);
  b.groups.push_back(sphere.groups);
  b.applied_force.push_back({});
  b.kinematic.push_back(sphere.kinematic ? 1 : 0);
  b.clump.push_back(kNotInClump);
  b.inertia_scale.push_back(sphere.inertia_scale);
  // The lists are rebuilt at the next Prepare(); existing contacts keep their history (the new
  // body only appends slots, so the old pairs still name the same bodies).
  if (state_.lists_valid) rebuild_pending_ = true;
  state_.forces_valid = false;
  prepared_ = false;
  search_configured_ = false;
  return id;
}

void World::ResolveMasses() {
  Bodies& b = state_.bodies;
  const double scale = model_.options.mass_scale;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double r = b.radius[i];
    if (b.clump[i] != kNotInClump) continue;  // ResolveClumpMasses
    if (b.mass[i] == 0.0) {
      b.mass[i] = model_.materials[b.material[i]].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    const double inertia = 0.4 * b.mass[i] * r * r;  // solid sphere
    const double body_scale = scale * b.inertia_scale[i];
    b.inv_mass[i] = b.kinematic[i] ? 0.0 : 1.0 / (b.mass[i] * body_scale);
    b.inv_inertia[i] = b.kinematic[i] ? 0.0 : 1.0 / (inertia * body_scale);
  }
}

WallId World::AddWall(const WallSpec& wall) {
  model_.walls.push_back(wall);
  WallState ws;
  ws.velocity = wall.velocity;
  state_.walls.push_back(ws);
  state_.lists_valid = false;
  prepared_ = false;
  return static_cast<WallId>(model_.walls.size() - 1);
}

void World::ResolveContactTables() {
  const std::size_t m = model_.materials.size();
  pair_table_.assign(m * m, LinearCoefficients{});
  pair_interacts_.assign(m * m, 1);
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t b = 0; b < m; ++b) {
      const auto found = model_.pair_properties.find(PairKey(static_cast<MaterialId>(a),
                                                             static_cast<MaterialId>(b)));
      const Material& ma = model_.materials[a];
      const Material& mb = model_.materials[b];
      ContactProperties p;
      const std::string where = "pair ('" + ma.name + "', '" + mb.name + "')";
      if (found != model_.pair_properties.end()) {
        p = found->second;
      } else if (a == b) {
        p = ma.contact;
      } else {
        if (ma.contact.damping_input != mb.contact.damping_input) {
          throw InputError(where + " damping_input", "mixed",
                           "materials give damping differently (ratio vs absolute); set the "
                           "pair's properties explicitly");
        }
        p = MixContactProperties(ma.contact, mb.contact);
      }
      p.Validate(where);
      pair_table_[a * m + b] = LinearCoefficients::From(p);
      const std::uint32_t key = PairKey(static_cast<MaterialId>(a), static_cast<MaterialId>(b));
      if (std::binary_search(model_.inert_pairs.begin(), model_.inert_pairs.end(), key)) {
        pair_interacts_[a * m + b] = 0;
      }
    }
  }
  wall_table_.clear();
  for (const WallSpec& w : model_.walls) wall_table_.push_back(LinearCoefficients::From(w.contact));
  rolling_enabled_ = false;
  for (const LinearCoefficients& c : pair_table_) rolling_enabled_ |= c.rolling_friction > 0.0;
  for (const LinearCoefficients& c : wall_table_) rolling_enabled_ |= c.rolling_friction > 0.0;
  rotate_shear_enabled_ = false;
  for (const LinearCoefficients& c : pair_table_) rotate_shear_enabled_ |= c.rotate_shear;
}

void World::ComputeTimeStep() {
  // Critical time step of each body: sqrt(m/k) for translation and sqrt(I/(ks·r²)) for
  // rotation, k the stiffest contact it can meet (PFC 5.0, "Timestep Determination"; the
  // exact limit of one undamped linear contact, 2·sqrt(m*/k), is at least 1.41x larger for two
  // equal spheres, margin for several contacts acting at once).
  const Bodies& b = state_.bodies;
  const std::size_t m = model_.materials.size();
  std::vector<double> k_normal(m, 0.0), k_shear(m, 0.0), k_wall_rolling(m, 0.0);
  std::vector<bool> present(m, false);
  std::vector<double> largest_radius(m, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    present[b.material[i]] = true;
    largest_radius[b.material[i]] = std::max(largest_radius[b.material[i]], b.radius[i]);
  }
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t c = 0; c < m; ++c) {
      if (!present[c]) continue;
      k_normal[a] = std::max(k_normal[a], pair_table_[a * m + c].kn);
      k_shear[a] = std::max(k_shear[a], pair_table_[a * m + c].ks);
    }
    for (const LinearCoefficients& w : wall_table_) {
      k_normal[a] = std::max(k_normal[a], w.kn);
      k_shear[a] = std::max(k_shear[a], w.ks);
      k_wall_rolling[a] = std::max(k_wall_rolling[a], w.rolling_stiffness_per_r2);
    }
  }
  // The stiffest rolling spring body i can meet (engine/rolling_resistance.h): kr = (kr/R̄²)·R̄²,
  // R̄ = r·r_c/(r + r_c) largest against the largest partner r_c of each material, R̄ = r on a
  // wall. (Bounding R̄ by r alone would halve the step of equal spheres for nothing.)
  auto rolling_stiffness = [&](std::size_t i) {
    const std::uint16_t a = b.material[i];
    const double r = b.radius[i];
    double k = k_wall_rolling[a] * r * r;
    for (std::size_t c = 0; c < m; ++c) {
      const double per_r2 = pair_table_[a * m + c].rolling_stiffness_per_r2;
      if (!present[c] || per_r2 == 0.0) continue;
      const double r_eff = r * largest_radius[c] / (r + largest_radius[c]);
      k = std::max(k, per_r2 * r_eff * r_eff);
    }
    return k;
  };
  // Bonds add their stiffness to that of the stiffest contact (a bonded sphere feels all of
  // its bonds at once, plus possibly one contact).
  std::vector<double> bond_translational(b.size(), 0.0), bond_rotational(b.size(), 0.0);
  AddBondStiffness(bond_translational, bond_rotational);
  critical_dt_ = std::numeric_limits<double>::infinity();
  std::size_t limiting = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] == 0.0) continue;
    const std::uint16_t mat = b.material[i];
    const double k = std::max(k_normal[mat], k_shear[mat]) + bond_translational[i];
    if (k <= 0.0) continue;
    // A pebble counts as the whole sphere it is, on its own: a clump is heavier and stiffer
    // in inertia than any of its pebbles, so this is on the safe side.
    const bool pebble = b.clump[i] != kNotInClump;
    const double r = b.radius[i];
    const double inv_mass = pebble ? 1.0 / (b.mass[i] * model_.options.mass_scale) : b.inv_mass[i];
    const double inv_inertia = pebble ? inv_mass / (0.4 * r * r) : b.inv_inertia[i];
    double dt = std::sqrt(1.0 / (inv_mass * k));
    const double k_rot = k_shear[mat] * r * r + (rolling_enabled_ ? rolling_stiffness(i) : 0.0) +
                         bond_rotational[i];
    if (inv_inertia > 0.0 && k_rot > 0.0) {
      dt = std::min(dt, std::sqrt(1.0 / (inv_inertia * k_rot)));
    }
    if (dt < critical_dt_) {
      critical_dt_ = dt;
      limiting = i;
    }
  }
  const double user = model_.options.time_step;
  if (user > 0.0) {
    if (user > critical_dt_) {
      throw InputError("options.time_step", FormatNumber(user),
                       "exceeds the critical time step " + FormatNumber(critical_dt_) +
                           " s (limited by " + BodyName(b, limiting) +
                           "); use a smaller step, softer contacts or mass scaling");
    }
    dt_ = user;
  } else {
    if (!std::isfinite(critical_dt_)) {
      throw InputError("options.time_step", "0",
                       "cannot be chosen automatically: no body can make a contact; give one");
    }
    dt_ = model_.options.time_step_safety * critical_dt_;
  }
}

double World::SkinFor(const Domain& d) const {
  const WorldOptions& o = model_.options;
  const Bodies& b = state_.bodies;
  double r_max = 0.0, r_sum = 0.0;
  for (double r : b.radius) {
    r_max = std::max(r_max, r);
    r_sum += r;
  }
  double skin = o.skin > 0.0 ? o.skin : (b.size() ? 0.2 * r_sum / b.size() : 0.0);
  const Vec3 length = d.Lengths();
  for (int a = 0; a < 3; ++a) {
    if (!d.periodic[a] || b.size() == 0) continue;
    // Two largest diameters: below that a sphere could touch two images of another.
    if (length[a] < 4.0 * r_max) {
      throw InputError("domain length[" + std::to_string(a) + "]", FormatNumber(length[a]),
                       "a periodic length must be at least two largest diameters (" +
                           FormatNumber(4.0 * r_max) + " m)");
    }
    // The pair list also needs each pair within reach of one image only.
    const double room = 0.5 * length[a] - 2.0 * r_max;
    if (skin > room) {
      if (o.skin > 0.0) {
        throw InputError("options.skin", FormatNumber(o.skin),
                         "too large for the periodic length " + FormatNumber(length[a]) +
                             " m; at most " + FormatNumber(room));
      }
      skin = room;
    }
  }
  return skin;
}

void World::Prepare() {
  const WorldOptions& o = model_.options;
  o.Validate();
  const Bodies& b = state_.bodies;
  const Domain& d = state_.domain;
  for (int a = 0; a < 3; ++a) {
    if (!(d.upper[a] > d.lower[a])) {
      throw InputError("domain upper[" + std::to_string(a) + "]", FormatNumber(d.upper[a]),
                       "must exceed lower = " + FormatNumber(d.lower[a]));
    }
  }
  for (std::size_t k = 0; k < model_.materials.size(); ++k) {
    const Material& mat = model_.materials[k];
    const std::string where = "material '" + mat.name + "'";
    if (!(mat.density > 0.0) || !std::isfinite(mat.density)) {
      throw InputError(where + " density", FormatNumber(mat.density), "must be positive");
    }
    mat.contact.Validate(where);
  }
  for (std::size_t w = 0; w < model_.walls.size(); ++w) {
    model_.walls[w].Validate("wall " + std::to_string(w) + " '" + model_.walls[w].name + "'");
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    const std::string where = BodyName(b, i);
    if (!(b.radius[i] > 0.0) || !std::isfinite(b.radius[i])) {
      throw InputError(where + " radius", FormatNumber(b.radius[i]), "must be positive");
    }
    if (b.material[i] >= model_.materials.size()) {
      throw InputError(where + " material", std::to_string(b.material[i]),
                       "unknown material id (" + std::to_string(model_.materials.size()) +
                           " defined)");
    }
    if (!(b.inertia_scale[i] > 0.0) || !std::isfinite(b.inertia_scale[i])) {
      throw InputError(where + " inertia_scale", FormatNumber(b.inertia_scale[i]),
                       "must be positive and finite");
    }
    if (!(b.mass[i] >= 0.0) || !std::isfinite(b.mass[i])) {
      throw InputError(where + " mass", FormatNumber(b.mass[i]),
                       "must be positive (or 0 for the material's density)");
    }
    if (!IsFinite(b.position[i]) || !IsFinite(b.velocity[i])) {
      throw InputError(where + " position", FormatNumber(b.position[i].x),
                       "position and velocity must be finite");
    }
    for (int a = 0; a < 3; ++a) {
      if (d.periodic[a]) continue;
      if (b.position[i][a] < d.lower[a] || b.position[i][a] > d.upper[a]) {
        throw InputError(where + " position[" + std::to_string(a) + "]",
                         FormatNumber(b.position[i][a]),
                         "outside the non-periodic domain [" + FormatNumber(d.lower[a]) + ", " +
                             FormatNumber(d.upper[a]) + "]");
      }
    }
  }
  ResolveMasses();
  ResolveClumpMasses();
  ResolveContactTables();
  ResolveBondTable();
  ComputeTimeStep();

  skin_ = SkinFor(d);

  threads_ = o.threads > 0 ? o.threads : omp_get_max_threads();
  force_buffers_.assign(threads_ - 1, std::vector<Vec3>(b.size()));
  torque_buffers_.assign(threads_ - 1, std::vector<Vec3>(b.size()));
  wall_force_buffers_.assign(threads_, std::vector<Vec3>(model_.walls.size()));
  thread_energy_.assign(threads_, EnergyLedger{});

  if (!search_configured_) {
    NeighborSearchOptions so;
    so.skin = skin_;
    so.hierarchical = o.hierarchical_grid;
    so.threads = threads_;
    search_.Configure(b.radius, so);
    search_configured_ = true;
  }
  prepared_ = true;
  if (!state_.lists_valid || rebuild_pending_) {
    RebuildLists();  // splits the work among the threads as well
  } else {
    SplitBodies();  // the thread count or the bonds may have changed
    AssignBondsToThreads();
  }
  rebuild_pending_ = false;
  if (!state_.forces_valid) ComputeInitialForces();
}

void World::SetWallVelocity(WallId wall, const Vec3& velocity) {
  state_.walls.at(wall).velocity = velocity;
}

std::size_t World::IndexOf(BodyId id) const {
  // Ids are handed out in increasing order and never reused; slots move with spatial sorting.
  const auto& ids = state_.bodies.id;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == id) return i;
  }
  throw std::out_of_range("no body with id " + std::to_string(id));
}

void World::SetBodyVelocity(BodyId id, const Vec3& velocity) {
  state_.bodies.velocity[IndexOf(id)] = velocity;
}

void World::SetBodyAngularVelocity(BodyId id, const Vec3& angular_velocity) {
  state_.bodies.angular_velocity[IndexOf(id)] = angular_velocity;
}

void World::SetLocalDamping(double alpha) {
  WorldOptions changed = model_.options;
  changed.local_damping = alpha;
  changed.Validate();
  model_.options = changed;
}

void World::SetTimeStepSafety(double safety) {
  WorldOptions changed = model_.options;
  changed.time_step_safety = safety;
  changed.Validate();
  model_.options = changed;
  prepared_ = false;
}

void World::SetThreads(int threads) {
  if (threads == model_.options.threads) return;
  WorldOptions changed = model_.options;
  changed.threads = threads;
  changed.Validate();
  model_.options = changed;
  prepared_ = false;  // per-thread buffers are sized in Prepare()
  search_configured_ = false;
  if (state_.lists_valid) rebuild_pending_ = true;
}

void World::SetInertiaScale(std::uint32_t group_mask, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw InputError("inertia_scale", FormatNumber(scale), "must be positive and finite");
  }
  Bodies& b = state_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if ((b.groups[i] & group_mask) && b.clump[i] == kNotInClump) b.inertia_scale[i] = scale;
  }
  prepared_ = false;
}

void World::SetAppliedForce(BodyId id, const Vec3& force) {
  state_.bodies.applied_force[IndexOf(id)] = force;
}

void World::ResizeDomain(const Vec3& lower, const Vec3& upper, bool remap_positions) {
  Domain resized = state_.domain;
  resized.lower = lower;
  resized.upper = upper;
  for (int a = 0; a < 3; ++a) {
    if (!(upper[a] > lower[a])) {
      throw InputError("domain upper[" + std::to_string(a) + "]", FormatNumber(upper[a]),
                       "must exceed lower = " + FormatNumber(lower[a]));
    }
  }
  const double skin = SkinFor(resized);  // validates the new periodic lengths first
  Domain& d = state_.domain;
  if (remap_positions) {
    for (Vec3& p : state_.bodies.position) {
      const Vec3 q = d.Wrap(p);
      for (int a = 0; a < 3; ++a) {
        if (!d.periodic[a]) continue;
        p[a] = lower[a] + (q[a] - d.lower[a]) / (d.upper[a] - d.lower[a]) * (upper[a] - lower[a]);
      }
    }
  }
  d = resized;
  // Cells and images change: the lists are rebuilt, keeping the contact history. The skin may
  // have to shrink so that a pair still reaches only one periodic image.
  rebuild_pending_ = true;
  if (prepared_) {
    if (skin != skin_) {
      skin_ = skin;
      search_configured_ = false;
      prepared_ = false;
      Prepare();
    } else {
      RebuildLists();
      rebuild_pending_ = false;
    }
  }
}

}  // namespace interlock
