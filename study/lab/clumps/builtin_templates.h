// Built-in clump templates: the thesis's clump family, its surcharge clump and loading plate.
//
// Peralta (2016, §3.3 "Modeling aggregate morphology with clumps and results", Figures 3.9–3.12)
// starts from a three-pebble main unit, "one larger pebble in the middle and two smaller
// pebbles at the top and bottom of the main pebble" (Figure 3.9, front view), and raises the
// clump's angularity by adding "smaller additional pebbles ... to the mid-section of the
// middle pebble ... to create multiple peaks" (Figure 3.12, top views). Nine clumps of three
// to eleven pebbles were analysed (Table 3.4) and 3D printed (Table 3.5); clumps of one, three,
// five, six, nine and eleven pebbles were poured for the angle of repose (22°–36°).
//
// The thesis text gives no dimensions (its figures and table values are not in the text we
// have), so the proportions below are our choice, made so that every pebble the thesis names is
// visible in the silhouettes and every added pebble forms a separate peak:
//   - middle pebble radius R (0.01 m by default: a 36 mm clump, the thesis's 14–42 mm range);
//   - top and bottom pebbles of radius 0.7 R, centres 1.1 R above and below the middle centre
//     (they stand 0.8 R proud of the middle pebble: front view 3.6 R tall, 2 R wide, FE 1.8);
//   - mid-section pebbles of radius 0.33 R on the equator, centres 0.92 R from the axis (each
//     stands 0.25 R proud), placed on a 45° azimuth grid in the order 0°, 180°, 90°, 270°, 45°,
//     225°, 135°, 315°, so that each clump of the family holds the previous one plus one pebble
//     and the peaks spread round the equator (one peak, two opposite, a cross, then the
//     diagonals). Neighbours 45° apart keep a gap (centre distance 0.70 R > 0.66 R), so eight
//     pebbles still make eight peaks.
// Measured with study/lab/morphology/ (200 pixels) the family's AI rises at every added pebble, from
// 313° (3 pebbles) to 835° (11), and the 5- and 6-pebble clumps (458°, 527°) fall in the Georgia
// quarries' band of 443–551° (thesis Table 3.2, whose numbers our copy of the text lacks;
// the band is the issue's); a sphere gives 0°.
//
// "peralta-round-3" … "peralta-round-11" are the same family with a rounder main unit: the top
// and bottom pebbles 0.6 R from the middle centre instead of 1.1 R (2.6 R long, FE 1.31 for 3
// pebbles, 1.22 for 11; AI 112° to 761°, 7 and 8 pebbles in the Georgia band). The
// angle-of-repose test is why both ship (docs/repose-test-log.md; docs/guide.md "Clumps and aggregate
// shape"): heaps of the elongated family stand at 33–35° whatever the mid-section pebbles (its
// FE of 1.81 alone sets the angle), while the thesis's angle rises from 26° (3 pebbles) to 36°
// (11), only 4° above its spheres at 3 pebbles. The rounder family's mean angle rises at every
// added pebble (27.9° to 30.9°, four heaps of 2000 each). Pick "peralta-round-N" to reproduce
// the thesis's heaps, "peralta-N" for a more elongated stone.
// The surcharge clump "consisting of sixty-six pebbles" (thesis §5.3, used to densify each
// pair of lifts) and the 300 mm loading plate (§5.3, "an assembly of particles clumped
// together to simulate a circular plate") are flat discs of pebbles; see PebbleDisc().
#pragma once

#include <string>
#include <vector>

#include "study/lab/clumps/clump_template.h"

namespace interlock::clumps {

// Proportions of the thesis's clump family (see the note above); ratios are to the middle
// pebble's radius.
struct PeraltaFamilyOptions {
  std::string name_prefix = "peralta";  // members are named "<prefix>-<pebbles>"
  double middle_radius = 0.01;          // m
  double axial_radius_ratio = 0.7;      // top/bottom pebble radius / middle radius
  double axial_offset_ratio = 1.1;      // their centres' distance from the middle centre / R
  double mid_radius_ratio = 0.33;       // mid-section pebble radius / R
  double mid_offset_ratio = 0.92;       // their centres' distance from the clump axis (z) / R
  // Throws InputError naming the field unless the prefix is not empty, every ratio is positive
  // and finite and the pebbles overlap the middle pebble (offset < 1 + radius ratio).
  void Validate() const;
};

// The rounder reading of the family, named "peralta-round-N": the defaults above with the top
// and bottom pebbles 0.6 R from the middle centre (see the note above).
PeraltaFamilyOptions RoundUnitFamily();

// The thesis family member with `mid_pebbles` (0–8) mid-section pebbles: 3 + mid_pebbles
// pebbles in all, named "<name_prefix>-N" ("peralta-N" by default). The clump axis is z; the
// centre of the middle pebble is the origin.
ClumpTemplate PeraltaClump(int mid_pebbles, const PeraltaFamilyOptions& options = {});

// A flat disc of pebbles in the xy plane, centred on the origin: one centre pebble and rings
// k = 1..rings at radius k·ring_spacing, ring k holding ceil(2πk) equally spaced pebbles, the
// fewest that keep the spacing along the ring no larger than the spacing between rings.
// Neighbours overlap when ring_spacing < 2·pebble_radius (needed for a connected clump).
// 1, 8, 21, 40, 66, ... pebbles for 0, 1, 2, 3, 4 rings.
ClumpTemplate PebbleDisc(std::string name, int rings, double ring_spacing, double pebble_radius);

// The cyclic loading plate: a disc of outer diameter `diameter` (m; the thesis's 0.3 m by
// default) of pebbles of radius `pebble_radius` (m), rings 1.5 radii apart or a little closer so
// that the outermost pebbles reach the rim exactly. Thickness 2·pebble_radius. Throws InputError
// unless 0 < 2·pebble_radius <= diameter.
ClumpTemplate LoadingPlate(double diameter = 0.3, double pebble_radius = 0.01);

// The 66-pebble surcharge clump: a four-ring PebbleDisc (1 + 7 + 13 + 19 + 26 pebbles) of outer
// diameter `diameter` (m), pebble radius diameter/14, rings 1.5 radii apart. 0.3 m by default,
// the loading plate's size; scale it to the periodic box it compacts.
ClumpTemplate SurchargeClump(double diameter = 0.3);

// "sphere" (one pebble of radius 0.01 m), "peralta-3" … "peralta-11", "peralta-round-3" …
// "peralta-round-11", "surcharge-66", "loading-plate", in that order.
std::vector<std::string> BuiltinTemplateNames();
// Throws InputError("clump template", "\"name\"", "is not a built-in template (did you mean
// 'peralta-11'?) ...") for an unknown name.
ClumpTemplate BuiltinTemplate(const std::string& name);

}  // namespace interlock::clumps
