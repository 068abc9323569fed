// Snapshots: the whole Model and State in one binary file, so that a run restored from it
// continues bit for bit (the pair lists and their order are saved too, not rebuilt).
//
// Format: the magic "ILSNAP", a format version, then fields in a fixed order, each vector as a
// 64-bit count followed by its raw elements (little-endian x86-64 layout). The study layer
// stores these bytes inside its HDF5 files; the engine stays free of HDF5.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "engine/world.h"

namespace interlock {
namespace {

constexpr char kMagic[8] = {'I', 'L', 'S', 'N', 'A', 'P', '\0', '\0'};
// 3: parallel bonds; 4: clumps; 5: inertia_scale, clump free_dofs; 6: bond bending yield and its
// dissipation; 7: inert material pairs; 8: rolling resistance (the contact properties' two
// coefficients, each pair's and wall pair's moment); 9: a guided clump's held velocity; 10: the
// contact properties' shear rotation (engine/contact_properties.h). Versions 5 to 9 are still
// read (the new fields take their defaults), so that specimens prepared before stay usable.
constexpr std::uint32_t kVersion = 10;
constexpr std::uint32_t kOldestReadable = 5;

class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <typename T>
  void Put(const std::vector<T>& values) {
    Put<std::uint64_t>(values.size());
    if constexpr (std::is_same_v<T, bool>) {
      for (bool v : values) Put<std::uint8_t>(v);
    } else {
      out_.write(reinterpret_cast<const char*>(values.data()),
                 static_cast<std::streamsize>(values.size() * sizeof(T)));
    }
  }
  void Put(const std::string& s) {
    Put<std::uint64_t>(s.size());
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }

 private:
  std::ostream& out_;
};

class Reader {
 public:
  Reader(std::istream& in, const std::string& path) : in_(in), path_(path) {
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
    in_.seekg(0, std::ios::beg);
  }
  // Bytes not yet read: an array count is checked against it before anything is allocated.
  std::uint64_t Remaining() {
    return size_ - static_cast<std::uint64_t>(in_.tellg());
  }
  template <typename T>
  void Get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    in_.read(reinterpret_cast<char*>(&value), sizeof(T));
    Check();
  }
  template <typename T>
  void Get(std::vector<T>& values) {
    std::uint64_t n = 0;
    Get(n);
    if (n > Remaining() / sizeof(T)) Fail("an array is longer than the rest of the file");
    values.resize(n);
    in_.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(n * sizeof(T)));
    Check();
  }
  void Get(std::string& s) {
    std::uint64_t n = 0;
    Get(n);
    if (n > (1u << 20) || n > Remaining()) Fail("implausible string length");
    s.resize(n);
    in_.read(s.data(), static_cast<std::streamsize>(n));
    Check();
  }
  [[noreturn]] void Fail(const std::string& why) {
    throw std::runtime_error("snapshot '" + path_ + "' is not a valid Interlock snapshot: " + why);
  }

 private:
  void Check() {
    if (!in_) Fail("file ends early");
  }
  std::istream& in_;
  std::string path_;
  std::uint64_t size_ = 0;
};

// One function lists the fields for both directions, so reading and writing cannot drift apart.
template <typename IO, typename ModelT, typename StateT>
void Fields(IO& io, ModelT& model, StateT& state) {
  auto& o = model.options;
  io.Field(o.time_step);
  io.Field(o.time_step_safety);
  io.Field(o.gravity);
  io.Field(o.local_damping);
  io.Field(o.mass_scale);
  io.Field(o.skin);
  io.Field(o.hierarchical_grid);
  io.Field(o.spatial_sort);
  io.Field(o.track_energy);
  io.Field(o.threads);
  io.Field(o.max_overlap_ratio);
  io.Field(o.max_step_travel_ratio);
  io.Materials(model.materials);
  io.PairProperties(model.pair_properties);
  if (io.version >= 7) io.Field(model.inert_pairs);
  io.Walls(model.walls);
  io.BondTypes(model.bond_types);
  io.ClumpShapes(model.clump_shapes);

  io.Domain(state.domain);
  auto& b = state.bodies;
  io.Field(b.position);
  io.Field(b.velocity);
  io.Field(b.angular_velocity);
  io.Field(b.force);
  io.Field(b.torque);
  io.Field(b.radius);
  io.Field(b.inv_mass);
  io.Field(b.inv_inertia);
  io.Field(b.mass);
  io.Field(b.material);
  io.Field(b.id);
  io.Field(b.groups);
  io.Field(b.applied_force);
  io.Field(b.kinematic);
  io.Field(b.clump);
  io.Field(b.inertia_scale);
  auto& c = state.clumps;
  io.Field(c.position);
  io.Field(c.velocity);
  io.Field(c.orientation);
  io.Field(c.angular_momentum);
  io.Field(c.angular_velocity);
  io.Field(c.force);
  io.Field(c.torque);
  io.Field(c.contact_force);
  io.Field(c.inv_mass);
  io.Field(c.principal_inertia);
  io.Field(c.mass);
  io.Field(c.true_inertia);
  io.Field(c.momentum_pending);
  io.Field(c.first_pebble);
  io.Field(c.pebble_slot);
  io.Field(c.pebble_offset);
  io.Field(c.pebble_image);
  io.Field(c.pebble_body);
  io.Field(c.shape);
  io.Field(c.scale);
  io.Field(c.applied_force);
  io.Field(c.free_dofs);
  if (io.version >= 9) io.Field(c.held_velocity);
  io.Field(state.walls);
  io.Field(state.pairs.first);
  io.Field(state.pairs.second);
  io.Field(state.pairs.image);
  io.Field(state.pairs.shear);
  if (io.version >= 8) io.Field(state.pairs.rolling);
  io.Field(state.pairs.touching);
  io.Field(state.pairs.start);
  io.Field(state.pairs.coefficients);
  io.Field(state.wall_pairs.wall);
  io.Field(state.wall_pairs.body);
  io.Field(state.wall_pairs.shear);
  if (io.version >= 8) io.Field(state.wall_pairs.rolling);
  io.Field(state.wall_pairs.touching);
  auto& bl = state.bonds;
  io.Field(bl.body_a);
  io.Field(bl.body_b);
  io.Field(bl.slot_a);
  io.Field(bl.slot_b);
  io.Field(bl.image);
  io.Field(bl.type);
  io.Field(bl.radius);
  io.Field(bl.normal_force);
  io.Field(bl.shear_force);
  io.Field(bl.twist_moment);
  io.Field(bl.bending_moment);
  io.Field(bl.broken);
  io.Field(bl.broken_at_time);
  io.Field(bl.normal);
  io.Field(state.position_at_build);
  io.Field(state.lists_valid);
  io.Field(state.forces_valid);
  io.Field(state.time);
  io.Field(state.step);
  io.Field(state.next_id);
  auto& e = state.energy;
  io.Field(e.wall_work);
  io.Field(e.applied_work);
  io.Field(e.friction_dissipated);
  io.Field(e.dashpot_dissipated);
  io.Field(e.damping_dissipated);
  io.Field(e.bond_break_released);
  if (io.version >= 6) io.Field(e.bond_plastic_dissipated);
}

// Structs with padding (enums, bools) are written field by field so that the file holds no
// uninitialised bytes and the same state always gives the same file.
template <typename IO, typename ContactT>
void ContactFields(IO& io, ContactT& c) {
  io.Field(c.normal_stiffness);
  io.Field(c.shear_stiffness);
  io.Field(c.friction);
  io.Field(c.damping_input);
  io.Field(c.normal_damping);
  io.Field(c.shear_damping);
  io.Field(c.dashpot_mode);
  if (io.version >= 8) {
    io.Field(c.rolling_friction);
    io.Field(c.rolling_stiffness_ratio);
  }
  if (io.version >= 10) io.Field(c.shear_rotation);
}

template <typename IO, typename DomainT>
void DomainFields(IO& io, DomainT& d) {
  io.Field(d.lower);
  io.Field(d.upper);
  for (int a = 0; a < 3; ++a) {
    std::uint8_t p = d.periodic[a];
    io.Field(p);
    if constexpr (!std::is_const_v<DomainT>) d.periodic[a] = p != 0;
  }
}

template <typename IO, typename MaterialT>
void MaterialFields(IO& io, MaterialT& m) {
  io.Field(m.name);
  io.Field(m.density);
  io.Contact(m.contact);
}

template <typename IO, typename WallT>
void WallFields(IO& io, WallT& s) {
  io.Field(s.name);
  io.Field(s.shape);
  io.Field(s.point);
  io.Field(s.normal);
  io.Field(s.axis_u);
  io.Field(s.axis_v);
  io.Field(s.half_u);
  io.Field(s.half_v);
  io.Field(s.velocity);
  io.Contact(s.contact);
}

template <typename IO, typename BondT>
void BondTypeFields(IO& io, BondT& p) {
  io.Field(p.name);
  io.Field(p.radius_multiplier);
  io.Field(p.normal_stiffness);
  io.Field(p.shear_stiffness);
  io.Field(p.tensile_strength);
  io.Field(p.shear_strength);
  io.Field(p.moment_contribution);
  if (io.version >= 6) io.Field(p.bending_yield_stress);
}

template <typename IO, typename ShapeT>
void ClumpShapeFields(IO& io, ShapeT& s) {
  io.Field(s.name);
  io.Field(s.pebbles);
  io.Field(s.mass_rule);
  io.Field(s.volume);
  io.Field(s.center_of_mass);
  io.Field(s.principal_inertia);
  io.Field(s.principal_frame);
  io.Field(s.body_offsets);
}

struct SaveIO {
  Writer& w;
  std::uint32_t version = kVersion;
  template <typename T>
  void Field(const T& v) {
    w.Put(v);
  }
  void Contact(const ContactProperties& c) { ContactFields(*this, c); }
  void Domain(const interlock::Domain& d) { DomainFields(*this, d); }
  void Materials(const std::vector<Material>& materials) {
    w.Put<std::uint64_t>(materials.size());
    for (const Material& m : materials) MaterialFields(*this, m);
  }
  void PairProperties(const std::unordered_map<std::uint32_t, ContactProperties>& pairs) {
    // Sorted by key so that the file does not depend on hash order.
    std::vector<std::pair<std::uint32_t, ContactProperties>> sorted(pairs.begin(), pairs.end());
    std::sort(sorted.begin(), sorted.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    w.Put<std::uint64_t>(sorted.size());
    for (const auto& [key, props] : sorted) {
      w.Put(key);
      Contact(props);
    }
  }
  void Walls(const std::vector<WallSpec>& walls) {
    w.Put<std::uint64_t>(walls.size());
    for (const WallSpec& s : walls) WallFields(*this, s);
  }
  void ClumpShapes(const std::vector<ClumpShape>& shapes) {
    w.Put<std::uint64_t>(shapes.size());
    for (const ClumpShape& s : shapes) ClumpShapeFields(*this, s);
  }
  void BondTypes(const std::vector<BondProperties>& types) {
    w.Put<std::uint64_t>(types.size());
    for (const BondProperties& p : types) BondTypeFields(*this, p);
  }
};

struct LoadIO {
  Reader& r;
  std::uint32_t version = kVersion;  // of the file being read
  template <typename T>
  void Field(T& v) {
    r.Get(v);
  }
  void Contact(ContactProperties& c) { ContactFields(*this, c); }
  void Domain(interlock::Domain& d) { DomainFields(*this, d); }
  void Materials(std::vector<Material>& materials) {
    std::uint64_t n = 0;
    r.Get(n);
    if (n > 65535) r.Fail("too many materials");
    materials.resize(n);
    for (Material& m : materials) MaterialFields(*this, m);
  }
  void PairProperties(std::unordered_map<std::uint32_t, ContactProperties>& pairs) {
    std::uint64_t n = 0;
    r.Get(n);
    if (n > (1u << 24)) r.Fail("too many pair entries");
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint32_t key = 0;
      ContactProperties props;
      r.Get(key);
      Contact(props);
      pairs[key] = props;
    }
  }
  void Walls(std::vector<WallSpec>& walls) {
    std::uint64_t n = 0;
    r.Get(n);
    if (n > 65535) r.Fail("too many walls");
    walls.resize(n);
    for (WallSpec& s : walls) WallFields(*this, s);
  }
  void ClumpShapes(std::vector<ClumpShape>& shapes) {
    std::uint64_t n = 0;
    r.Get(n);
    if (n > (1u << 24)) r.Fail("too many clump shapes");
    shapes.resize(n);
    for (ClumpShape& s : shapes) ClumpShapeFields(*this, s);
  }
  void BondTypes(std::vector<BondProperties>& types) {
    std::uint64_t n = 0;
    r.Get(n);
    if (n > 65535) r.Fail("too many bond types");
    types.resize(n);
    for (BondProperties& p : types) BondTypeFields(*this, p);
  }
};

// Array lengths that must agree, checked before the world is rebuilt from them.
void CheckConsistent(const Model& model, const State& state, Reader& r) {
  const Bodies& b = state.bodies;
  const std::size_t n = b.position.size();
  const bool bodies_ok = b.velocity.size() == n && b.angular_velocity.size() == n &&
                         b.force.size() == n && b.torque.size() == n && b.radius.size() == n &&
                         b.inv_mass.size() == n && b.inv_inertia.size() == n &&
                         b.mass.size() == n && b.material.size() == n && b.id.size() == n &&
                         b.groups.size() == n && b.applied_force.size() == n &&
                         b.kinematic.size() == n && b.clump.size() == n &&
                         b.inertia_scale.size() == n;
  if (!bodies_ok) r.Fail("body arrays of different lengths");
  for (std::uint16_t m : b.material) {
    if (m >= model.materials.size()) r.Fail("a body refers to an unknown material");
  }
  if (state.walls.size() != model.walls.size()) r.Fail("wall state and wall list differ");
  const PairList& p = state.pairs;
  const std::size_t pairs = p.first.size();
  if (p.second.size() != pairs || p.image.size() != pairs || p.shear.size() != pairs ||
      p.rolling.size() != pairs || p.touching.size() != pairs || p.coefficients.size() != pairs) {
    r.Fail("pair arrays of different lengths");
  }
  const std::size_t materials = model.materials.size();
  for (std::size_t k = 0; k < pairs; ++k) {
    if (p.first[k] >= n || p.second[k] >= n || p.image[k] >= 27 ||
        p.coefficients[k] >= materials * materials) {
      r.Fail("a pair refers to a body, image or material that does not exist");
    }
  }
  if (state.lists_valid) {
    if (p.start.size() != n + 1 || state.position_at_build.size() != n) {
      r.Fail("neighbour-list index does not match the bodies");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (p.start[i] > p.start[i + 1] || p.start[i + 1] > pairs) r.Fail("corrupt pair index");
    }
  }
  const Clumps& c = state.clumps;
  const std::size_t clumps = c.position.size();
  const bool clumps_ok =
      c.velocity.size() == clumps && c.orientation.size() == clumps &&
      c.angular_momentum.size() == clumps && c.angular_velocity.size() == clumps &&
      c.force.size() == clumps && c.torque.size() == clumps && c.inv_mass.size() == clumps &&
      c.contact_force.size() == clumps &&
      c.principal_inertia.size() == clumps && c.mass.size() == clumps &&
      c.true_inertia.size() == clumps && c.momentum_pending.size() == clumps &&
      c.shape.size() == clumps && c.scale.size() == clumps && c.applied_force.size() == clumps &&
      c.free_dofs.size() == clumps && c.held_velocity.size() == clumps &&
      c.first_pebble.size() == (clumps ? clumps + 1 : 0) &&
      c.pebble_offset.size() == c.pebble_slot.size() &&
      c.pebble_image.size() == c.pebble_slot.size() &&
      c.pebble_body.size() == c.pebble_slot.size();
  if (!clumps_ok) r.Fail("clump arrays of different lengths");
  for (std::size_t k = 0; k < clumps; ++k) {
    if (c.shape[k] >= model.clump_shapes.size() || c.first_pebble[k] > c.first_pebble[k + 1] ||
        c.first_pebble[k + 1] > c.pebble_slot.size()) {
      r.Fail("a clump refers to a shape or pebbles that do not exist");
    }
  }
  for (std::size_t p = 0; p < c.pebble_slot.size(); ++p) {
    if (c.pebble_slot[p] >= n || b.id[c.pebble_slot[p]] != c.pebble_body[p]) {
      r.Fail("a pebble refers to a body that does not exist");
    }
  }
  for (std::uint32_t k : b.clump) {
    if (k != kNotInClump && k >= clumps) r.Fail("a body refers to a clump that does not exist");
  }
  const BondList& bl = state.bonds;
  const std::size_t bonds = bl.body_a.size();
  if (bl.body_b.size() != bonds || bl.slot_a.size() != bonds || bl.slot_b.size() != bonds ||
      bl.image.size() != bonds || bl.type.size() != bonds || bl.radius.size() != bonds ||
      bl.normal_force.size() != bonds || bl.shear_force.size() != bonds ||
      bl.twist_moment.size() != bonds || bl.bending_moment.size() != bonds ||
      bl.broken.size() != bonds || bl.broken_at_time.size() != bonds ||
      bl.normal.size() != bonds) {
    r.Fail("bond arrays of different lengths");
  }
  for (std::size_t k = 0; k < bonds; ++k) {
    if (bl.slot_a[k] >= n || bl.slot_b[k] >= n || bl.image[k] >= 27 ||
        bl.type[k] >= model.bond_types.size() || b.id[bl.slot_a[k]] != bl.body_a[k] ||
        b.id[bl.slot_b[k]] != bl.body_b[k]) {
      r.Fail("a bond refers to a body, image or bond type that does not exist");
    }
  }
  const WallPairList& w = state.wall_pairs;
  if (w.body.size() != w.wall.size() || w.shear.size() != w.wall.size() ||
      w.rolling.size() != w.wall.size() || w.touching.size() != w.wall.size()) {
    r.Fail("wall pair arrays of different lengths");
  }
  for (std::size_t k = 0; k < w.wall.size(); ++k) {
    if (w.wall[k] >= model.walls.size() || w.body[k] >= n) r.Fail("a wall pair is out of range");
  }
}

}  // namespace

void World::SaveSnapshot(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write snapshot '" + path + "'");
  Writer w(out);
  out.write(kMagic, sizeof(kMagic));
  w.Put(kVersion);
  SaveIO io{w};
  Fields(io, model_, state_);
  out.flush();
  if (!out) throw std::runtime_error("writing snapshot '" + path + "' failed (disk full?)");
}

World World::LoadSnapshot(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open snapshot '" + path + "'");
  Reader r(in, path);
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) r.Fail("wrong magic number");
  std::uint32_t version = 0;
  r.Get(version);
  if (version < kOldestReadable || version > kVersion) {
    r.Fail("format version " + std::to_string(version) + " (this build reads " +
           std::to_string(kOldestReadable) + " to " + std::to_string(kVersion) + ")");
  }
  Model model;
  State state;
  LoadIO io{r, version};
  Fields(io, model, state);
  if (version < 8) {  // no rolling resistance then: every stored moment is zero
    state.pairs.rolling.assign(state.pairs.first.size(), Vec3{});
    state.wall_pairs.rolling.assign(state.wall_pairs.wall.size(), Vec3{});
  }
  if (version < 9) {  // guides were fixed then
    state.clumps.held_velocity.assign(state.clumps.position.size(), Vec3{});
  }
  CheckConsistent(model, state, r);
  World world(model.options, state.domain);
  world.model_ = std::move(model);
  world.state_ = std::move(state);
  world.Prepare();
  return world;
}

}  // namespace interlock
