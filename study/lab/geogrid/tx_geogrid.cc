#include "study/lab/geogrid/tx_geogrid.h"

#include <cmath>

#include "engine/domain.h"
#include "engine/error.h"
#include "engine/format.h"
#include "study/lab/geogrid/lattice.h"

namespace interlock::geogrid {
namespace {

// The cell count along one axis from a count and/or a requested length.
int ResolvePeriods(const char* axis, int periods, double box, double period) {
  const std::string periods_field = std::string("sheet/periods_") + axis;
  const std::string box_field = std::string("sheet/box_") + axis;
  if (periods < 0) {
    throw InputError(periods_field, std::to_string(periods), "must be at least 1 (or 0 with box)");
  }
  if (box < 0.0 || !std::isfinite(box)) {
    throw InputError(box_field, FormatNumber(box), "must be positive [m] (0: not requested)");
  }
  if (box == 0.0) {
    if (periods == 0) {
      throw InputError(periods_field, "0",
                       std::string("give periods_") + axis + " ≥ 1 or box_" + axis + " > 0");
    }
    return periods;
  }
  const int from_box = WholePeriods(box_field, box, period);
  if (periods != 0 && periods != from_box) {
    throw InputError(periods_field, std::to_string(periods),
                     "disagrees with box_" + std::string(axis) + " = " + FormatNumber(box) +
                         " m (" + std::to_string(from_box) + " periods of " + FormatNumber(period) +
                         " m); set it to 0 to take the box's");
  }
  return from_box;
}

}  // namespace

int WholePeriods(const std::string& where, double length, double period) {
  const double q = length / period;
  const double nearest = std::round(q);
  if (nearest >= 1.0 && std::abs(q - nearest) <= 1e-9 * q) return static_cast<int>(nearest);
  std::string rule;
  if (q < 1.0) {
    rule = "shorter than one period of " + FormatNumber(period) +
           " m; the shortest valid length is " + FormatNumber(period) + " m";
  } else {
    const double below = std::floor(q), above = below + 1.0;
    rule = "not a whole number of periods of " + FormatNumber(period) +
           " m; nearest valid lengths " + FormatNumber(below * period) + " m (" +
           FormatNumber(below) + " periods) and " + FormatNumber(above * period) + " m (" +
           FormatNumber(above) + " periods)";
  }
  throw InputError(where, FormatNumber(length) + " m", rule);
}

GeogridGeometry GenerateTriaxialSheet(const GeogridProduct& p, const SheetOptions& o) {
  p.Validate("geogrid product '" + p.name + "'");
  const double a = p.rib_length;
  const double h = 0.5 * std::sqrt(3.0) * a;  // spacing of junction rows
  const int px = ResolvePeriods("x", o.periods_x, o.box_x, a);
  const int py = ResolvePeriods("y", o.periods_y, o.box_y, 2.0 * h);
  for (double v : {o.origin_x, o.origin_y, o.height}) {
    if (!std::isfinite(v))
      throw InputError("sheet origin/height", FormatNumber(v), "must be finite");
  }

  // Junction rows k = 0..2py−1 at y = (k + 1/2)·h; even rows start at x = a/4, odd rows half a
  // rib further. Junction (i, k) has index k·px + i.
  const int rows = 2 * py;
  JunctionLattice lattice;
  lattice.junction.reserve(static_cast<std::size_t>(rows) * px);
  for (int k = 0; k < rows; ++k) {
    for (int i = 0; i < px; ++i) {
      const double x = o.origin_x + (i + 0.25 + 0.5 * (k % 2)) * a;
      lattice.junction.push_back({x, o.origin_y + (k + 0.5) * h, o.height});
    }
  }
  auto index = [&](int i, int k) {
    i = ((i % px) + px) % px;
    k = ((k % rows) + rows) % rows;
    return static_cast<std::uint32_t>(k * px + i);
  };
  const Vec3 east{1.0, 0.0, 0.0};
  const Vec3 north_east{0.5, 0.5 * std::sqrt(3.0), 0.0};
  const Vec3 north_west{-0.5, 0.5 * std::sqrt(3.0), 0.0};
  // Each junction owns its 0°, 60° and 120° ribs; the other three belong to its neighbours.
  // In the row above, x + a/2 is column i on an even row and i + 1 on an odd one.
  for (int k = 0; k < rows; ++k) {
    const int odd = k % 2;
    for (int i = 0; i < px; ++i) {
      const std::uint32_t from = index(i, k);
      lattice.edges.push_back({from, index(i + 1, k), east});
      lattice.edges.push_back({from, index(i + odd, k + 1), north_east});
      lattice.edges.push_back({from, index(i - 1 + odd, k + 1), north_west});
    }
  }

  Domain box;
  box.lower = {o.origin_x, o.origin_y, o.height - p.junction_radius};
  box.upper = {o.origin_x + px * a, o.origin_y + py * 2.0 * h, o.height + p.junction_radius};
  box.periodic = {true, true, false};

  GeogridGeometry g;
  PlaceSpheres(p, lattice, &box, g);
  g.box_lower = box.lower;
  g.box_upper = box.upper;
  g.periodic = true;
  g.periods_x = px;
  g.periods_y = py;
  g.aperture_count = 4u * static_cast<std::size_t>(px) * static_cast<std::size_t>(py);
  return g;
}

}  // namespace interlock::geogrid
