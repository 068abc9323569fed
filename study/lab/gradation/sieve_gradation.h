// A gradation as a sieve table, and particle diameters sampled from it.
//
// A gradation (particle size distribution) is what a sieve analysis reports: for each sieve
// opening the percentage of the sample's mass that passes it (ASTM C136 / AASHTO T 27). The
// table here is that cumulative curve by mass, from the smallest particle size (0 % passing) to
// the largest (100 % passing); within an interval between two sieves the curve is interpolated
// by an IntervalLaw (straight on the usual semi-logarithmic gradation chart by default).
//
// A size may appear twice in a row: the jump in percent passing between the two entries is mass
// at exactly that size (a single-size fraction). A binary mixture such as Peralta's (2016, §5.2:
// 60 % coarse spheres of Dmax and 40 % fine spheres of Dmin by mass) is then the degenerate table
//   sizes           Dmin  Dmin  Dmax  Dmax
//   percent passing    0    40    40   100
// (binary_mixture.h: BinaryMixtureTable), and every generator here handles it like any other.
//
// Sampling is stratified by interval: each interval receives its share of the solid volume
// exactly (to half a particle), and within an interval diameters are drawn by number from the
// density whose volume-weighted distribution is the interval's law, until the interval's volume
// is reached. Particles of one density have mass fractions equal to volume fractions, so the
// sample's cumulative volume curve follows the table's mass curve. Random numbers come from
// std::mt19937_64 seeded by the caller, mapped by uniform.h: deterministic on every platform.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace interlock::gradation {

struct SieveTable {
  std::vector<double> sizes;            // sieve openings [m], ascending (a size at most twice)
  std::vector<double> percent_passing;  // cumulative mass passing each sieve [%], 0 .. 100
};

// How percent passing varies with size inside one interval [a, b] of the table.
enum class IntervalLaw {
  // Linear in log d: mass uniform in log d, a straight segment on the semi-log gradation chart
  // (the usual way sieve curves are drawn and read; by number the density is ∝ d⁻⁴).
  kLogUniform,
  // Linear in d: mass uniform in d (by number ∝ d⁻³).
  kLinear,
};

struct SampleOptions {
  IntervalLaw interval_law = IntervalLaw::kLogUniform;  // within-interval interpolation
  // The most particles a sample may hold [-]; a table and volume that would need more (on
  // average, ExpectedParticleCount) are refused with an InputError before anything is drawn.
  std::int64_t max_particles = 5'000'000;
};

// Throws InputError naming `path`/sizes/i or `path`/percent_passing/i, the value and the rule:
// at least two sieves, one percentage per size, sizes finite, > 0 and ascending with no size
// more than twice, percentages within 0 .. 100 and non-decreasing, starting at 0 and ending at
// 100.
void Validate(const SieveTable& table, std::string_view path = "gradation/sieve");

// Throws InputError (`path`/interval_law, `path`/max_particles) for an unknown law or
// max_particles < 1.
void Validate(const SampleOptions& options, std::string_view path = "gradation/sample");

// The table's cumulative percent passing at `size` [m] under `law` (0 below the smallest size,
// 100 above the largest; at a size listed twice, the upper value: passing means d <= size).
// The table must be valid.
double PercentPassingAt(const SieveTable& table, double size,
                        IntervalLaw law = IntervalLaw::kLogUniform);

// Mean number of particles SampleParticles draws for `solid_volume` [m³] (from the mean particle
// volume of each interval's number density). The table must be valid.
double ExpectedParticleCount(const SieveTable& table, double solid_volume,
                             IntervalLaw law = IntervalLaw::kLogUniform);

// Diameters [m] whose volumes add up to `solid_volume` [m³] (to half a particle per interval)
// and whose volume-weighted size distribution follows `table`. The diameters come grouped by
// interval, finest first, in the order drawn. Deterministic for a given seed. Throws InputError
// for an invalid table or options, solid_volume not finite and > 0, or a sample that would need
// more than options.max_particles particles.
std::vector<double> SampleParticles(const SieveTable& table, double solid_volume,
                                    std::uint64_t seed, const SampleOptions& options = {});

// The inverse check: the percentage of the particles' total volume (= mass at one density) in
// particles with d <= sizes[k], for each k [%]. Throws InputError for no particles or a
// diameter that is not finite and > 0.
std::vector<double> PercentPassing(std::span<const double> diameters,
                                   std::span<const double> sizes);

}  // namespace interlock::gradation
