// Installing geometry into a World: bodies and bonds one to one, a periodic sheet only in a
// matching periodic box, and a single TX190L rib pulled quasi-statically that stretches by F/K
// with the tension-only bond stiffness (its linear contacts open in tension, so the n + 1 bonds
// carry the load alone, in series).
#include "study/lab/geogrid/install_geogrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/error.h"
#include "study/lab/geogrid/micromechanics.h"
#include "study/lab/geogrid/tx_geogrid.h"
#include "study/lab/geogrid/tx_patches.h"

namespace interlock::geogrid {
namespace {

struct Scene {
  MaterialId material = 0;
  BondTypeId bond = 0;
};

// A polypropylene material with the product's contact stiffnesses and its bond type.
Scene AddGeogridTypes(World& world, const GeogridProduct& p) {
  const Micromechanics m = DeriveMicromechanics(p);
  Material material;
  material.name = p.name;
  material.density = p.density;
  material.contact.normal_stiffness = m.contact_normal_stiffness;
  material.contact.shear_stiffness = m.contact_shear_stiffness;
  Scene s;
  s.material = world.AddMaterial(material);
  s.bond = world.AddBondType(BondPropertiesFor(p, m));
  return s;
}

WorldOptions Quiet() {
  WorldOptions o;
  o.gravity = {0.0, 0.0, 0.0};
  o.threads = 1;
  return o;
}

Domain OpenBox(double half) {
  Domain d;
  d.lower = {-half, -half, -half};
  d.upper = {half, half, half};
  return d;
}

TEST(InstallGeogrid, SingleRibBodiesAndBonds) {
  const GeogridProduct& p = FindProduct("TX190L");
  const GeogridGeometry g = GenerateSingleRib(p);
  World world(Quiet(), OpenBox(0.1));
  const Scene s = AddGeogridTypes(world, p);
  const std::vector<BodyId> ids = InstallGeogrid(world, g, s.material, s.bond, 0x2u);
  ASSERT_EQ(ids.size(), g.size());
  EXPECT_EQ(world.bodies().size(), g.size());
  ASSERT_EQ(world.bonds().size(), g.bonds.size());
  for (std::size_t k = 0; k < g.bonds.size(); ++k) {
    EXPECT_EQ(world.bonds().body_a[k], ids[g.bonds[k].first]);
    EXPECT_EQ(world.bonds().body_b[k], ids[g.bonds[k].second]);
  }
  const std::size_t slot = world.IndexOf(ids[0]);
  EXPECT_EQ(world.bodies().groups[slot], 0x2u);
  EXPECT_DOUBLE_EQ(world.bodies().radius[slot], p.junction_radius);
  EXPECT_NO_THROW(world.Prepare());
}

TEST(InstallGeogrid, PeriodicSheetNeedsMatchingBox) {
  const GeogridProduct& p = FindProduct("TX190L");
  SheetOptions o;
  o.periods_x = 2;
  o.periods_y = 1;
  const GeogridGeometry g = GenerateTriaxialSheet(p, o);
  Domain d;
  d.lower = {g.box_lower.x, g.box_lower.y, -0.05};
  d.upper = {g.box_upper.x, g.box_upper.y, 0.05};
  d.periodic = {true, true, false};
  {
    World world(Quiet(), d);
    const Scene s = AddGeogridTypes(world, p);
    InstallGeogrid(world, g, s.material, s.bond, 1u);
    EXPECT_EQ(world.bodies().size(), g.size());
    EXPECT_EQ(world.bonds().size(), g.bonds.size());
    EXPECT_NO_THROW(world.Prepare());
  }
  Domain wrong = d;
  wrong.upper.x += 0.01;
  World world(Quiet(), wrong);
  const Scene s = AddGeogridTypes(world, p);
  try {
    InstallGeogrid(world, g, s.material, s.bond, 1u);
    FAIL() << "a box of the wrong length was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0.12 m"), std::string::npos) << e.what();
  }
}

TEST(InstallGeogrid, PeriodicSheetAtRestStaysAtRest) {
  // Bonds across the periodic faces are made by minimum image: an unloaded sheet feels no force.
  const GeogridProduct& p = FindProduct("TX130S");
  SheetOptions o;
  o.periods_x = 2;
  o.periods_y = 1;
  const GeogridGeometry g = GenerateTriaxialSheet(p, o);
  Domain d;
  d.lower = {g.box_lower.x, g.box_lower.y, -0.05};
  d.upper = {g.box_upper.x, g.box_upper.y, 0.05};
  d.periodic = {true, true, false};
  World world(Quiet(), d);
  const Scene s = AddGeogridTypes(world, p);
  const std::vector<BodyId> ids = InstallGeogrid(world, g, s.material, s.bond, 1u);
  const RunStatus status = world.Run(500);
  ASSERT_TRUE(status.ok()) << status.message;
  double largest = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec3 moved = d.MinimumImage(world.WrappedPosition(world.IndexOf(ids[i])) - g.position[i]);
    largest = std::max(largest, Norm(moved));
  }
  EXPECT_LT(largest, 1e-12);
  EXPECT_EQ(world.BrokenBondCount(), 0u);
}

TEST(InstallGeogrid, PulledRibStretchesByForceOverTargetStiffness) {
  const GeogridProduct& p = FindProduct("TX190L");
  const GeogridGeometry g = GenerateSingleRib(p);
  WorldOptions options = Quiet();
  options.local_damping = 0.7;  // quasi-static: PFC's local damping
  World world(options, OpenBox(0.1));
  const Scene s = AddGeogridTypes(world, p);
  const std::vector<BodyId> ids = InstallGeogrid(world, g, s.material, s.bond, 1u);
  // The load at 0.5% strain of the 60 mm rib: F = K·0.005·L = 135 N, 33 MPa on a bond.
  const double force = p.target_stiffness * 0.005 * p.rib_length;
  world.SetAppliedForce(ids[g.minus_x_edge[0]], {-force, 0.0, 0.0});
  world.SetAppliedForce(ids[g.plus_x_edge[0]], {force, 0.0, 0.0});
  auto length = [&] {
    return world.bodies().position[world.IndexOf(ids[1])].x -
           world.bodies().position[world.IndexOf(ids[0])].x;
  };
  double previous = 0.0, current = length();
  for (int block = 0; block < 200 && std::abs(current - previous) > 1e-4 * (current - p.rib_length);
       ++block) {
    const RunStatus status = world.Run(2000);
    ASSERT_TRUE(status.ok()) << status.message;
    previous = current;
    current = length();
  }
  const double stiffness = force / (current - p.rib_length);
  std::printf("TX190L rib: extension %.4g m under %.4g N, stiffness %.6g N/m (target %.6g)\n",
              current - p.rib_length, force, stiffness, p.target_stiffness);
  EXPECT_NEAR(stiffness / p.target_stiffness, 1.0, 2e-3);
  EXPECT_EQ(world.BrokenBondCount(), 0u);
}

}  // namespace
}  // namespace interlock::geogrid
