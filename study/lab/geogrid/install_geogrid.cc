#include "study/lab/geogrid/install_geogrid.h"

#include <cmath>
#include <string>

#include "engine/error.h"
#include "engine/format.h"

namespace interlock::geogrid {

std::vector<BodyId> InstallGeogrid(World& world, const GeogridGeometry& g, MaterialId material,
                                   BondTypeId bond_type, std::uint32_t groups,
                                   double inertia_scale) {
  if (g.periodic) {
    const Domain& d = world.domain();
    const char* axis_name[2] = {"x", "y"};
    for (int a = 0; a < 2; ++a) {
      const double sheet = g.box_upper[a] - g.box_lower[a];
      const double world_length = d.upper[a] - d.lower[a];
      if (!d.periodic[a] || std::abs(world_length - sheet) > 1e-9 * sheet) {
        throw InputError(std::string("world domain ") + axis_name[a],
                         d.periodic[a] ? FormatNumber(world_length) + " m" : "not periodic",
                         "a periodic geogrid sheet needs a domain periodic along " +
                             std::string(axis_name[a]) + " with the sheet's length " +
                             FormatNumber(sheet) + " m");
      }
    }
  }
  std::vector<BodyId> ids;
  ids.reserve(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    SphereSpec s;
    s.position = g.position[i];
    s.radius = g.radius[i];
    s.material = material;
    s.groups = groups;
    s.inertia_scale = inertia_scale;
    ids.push_back(world.AddSphere(s));
  }
  for (const auto& [a, b] : g.bonds) world.AddBond(ids[a], ids[b], bond_type);
  return ids;
}

}  // namespace interlock::geogrid
