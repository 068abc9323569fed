#include "study/lab/clumps/clump_template.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

#include "engine/error.h"

namespace interlock::clumps {
namespace {

std::string FormatVec(const Vec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

// Disjoint-set forest over pebble indices (path halving), for the connectivity rule.
class Components {
 public:
  explicit Components(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t Find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(std::size_t a, std::size_t b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<std::size_t> parent_;
};

// Touching counts as connected: a relative slack of 1e-9 keeps pebbles placed exactly tangent
// (as the built-in plates are) connected despite rounding in their coordinates.
bool Connected(const Pebble& a, const Pebble& b) {
  const double reach = a.radius + b.radius;
  return SquaredNorm(a.position - b.position) <= reach * reach * (1.0 + 1e-9);
}

}  // namespace

double Extent::LargestSide() const {
  const Vec3 s = Size();
  return std::max({s.x, s.y, s.z});
}

std::optional<TemplateProblem> ClumpTemplate::FindProblem() const {
  if (name.empty()) return TemplateProblem{std::nullopt, "name", "\"\"", "must not be empty"};
  if (pebbles.empty()) {
    return TemplateProblem{std::nullopt, "pebbles", "0 pebbles", "needs at least one pebble"};
  }
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    if (!IsFinite(pebbles[i].position)) {
      return TemplateProblem{i, "position", FormatVec(pebbles[i].position), "must be finite"};
    }
    const double r = pebbles[i].radius;
    if (!std::isfinite(r) || r <= 0.0) {
      return TemplateProblem{i, "radius", fmt::format("{}", r), "must be positive and finite (m)"};
    }
  }
  // A pebble a millionth of the largest is a typo, not a shape: scaled to a stone's size it
  // would round towards zero, which the engine refuses (and which check must then refuse too).
  double largest = 0.0;
  for (const Pebble& p : pebbles) largest = std::max(largest, p.radius);
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    if (pebbles[i].radius < kMinPebbleRadiusFraction * largest) {
      return TemplateProblem{i, "radius", fmt::format("{}", pebbles[i].radius),
                             fmt::format("must be at least {} of the largest pebble's radius ({})",
                                         kMinPebbleRadiusFraction, largest)};
    }
  }
  // O(n²) pairs: templates hold tens to a few hundred pebbles.
  Components components(pebbles.size());
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    for (std::size_t j = i + 1; j < pebbles.size(); ++j) {
      if (Connected(pebbles[i], pebbles[j])) components.Join(i, j);
    }
  }
  const std::size_t main_piece = components.Find(0);
  for (std::size_t i = 1; i < pebbles.size(); ++i) {
    if (components.Find(i) != main_piece) {
      return TemplateProblem{
          i, "",
          fmt::format("position {}, radius {}", FormatVec(pebbles[i].position), pebbles[i].radius),
          "neither overlaps nor touches the piece holding pebble 0 (directly or through other "
          "pebbles): a clump must be one connected body"};
    }
  }
  return std::nullopt;
}

void ClumpTemplate::Validate() const {
  const std::optional<TemplateProblem> problem = FindProblem();
  if (!problem) return;
  std::string where = "clump template '" + name + "'";
  if (problem->pebble) where += " pebble " + std::to_string(*problem->pebble);
  if (!problem->field.empty()) where += " " + problem->field;
  throw InputError(where, problem->value, problem->rule);
}

ClumpTemplate ClumpTemplate::Scaled(double target_size, SizeMeasure measure) const {
  if (!std::isfinite(target_size) || target_size <= 0.0) {
    throw InputError("clump template '" + name + "' target size", fmt::format("{}", target_size),
                     "must be positive and finite (m)");
  }
  Validate();
  const double size =
      measure == SizeMeasure::kLargestDimension ? LargestDimension() : VolumeEquivalentDiameter();
  const double factor = target_size / size;
  ClumpTemplate scaled = *this;
  for (Pebble& p : scaled.pebbles) {
    p.position *= factor;
    p.radius *= factor;
  }
  // A target size near the bottom of the double range can still underflow a pebble.
  scaled.Validate();
  return scaled;
}

Extent ClumpTemplate::Bounds() const { return PebbleBounds(pebbles); }
double ClumpTemplate::LargestDimension() const { return clumps::LargestDimension(pebbles); }
double ClumpTemplate::Volume() const { return UnionVolume(pebbles); }
double ClumpTemplate::VolumeEquivalentDiameter() const {
  return std::cbrt(6.0 * Volume() / std::numbers::pi);
}

Extent PebbleBounds(const std::vector<Pebble>& pebbles) {
  if (pebbles.empty()) return {};
  Extent e{pebbles[0].position, pebbles[0].position};
  for (const Pebble& p : pebbles) {
    for (int a = 0; a < 3; ++a) {
      e.lower[a] = std::min(e.lower[a], p.position[a] - p.radius);
      e.upper[a] = std::max(e.upper[a], p.position[a] + p.radius);
    }
  }
  return e;
}

double LargestDimension(const std::vector<Pebble>& pebbles) {
  // The farthest pair of surface points of two spheres lies on the line through their centres,
  // so the union's diameter is the largest |ci - cj| + ri + rj (i == j gives 2 ri).
  double largest = 0.0;
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    for (std::size_t j = i; j < pebbles.size(); ++j) {
      largest = std::max(largest, Norm(pebbles[i].position - pebbles[j].position) +
                                      pebbles[i].radius + pebbles[j].radius);
    }
  }
  return largest;
}

double UnionVolume(const std::vector<Pebble>& pebbles, int samples) {
  if (pebbles.empty() || samples < 1) return 0.0;
  const Extent e = PebbleBounds(pebbles);
  const double dx = (e.upper.x - e.lower.x) / samples;
  const double dy = (e.upper.y - e.lower.y) / samples;
  std::vector<std::pair<double, double>> chords;
  double volume = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double x = e.lower.x + (i + 0.5) * dx;
    for (int j = 0; j < samples; ++j) {
      const double y = e.lower.y + (j + 0.5) * dy;
      chords.clear();
      for (const Pebble& p : pebbles) {
        const double h2 = p.radius * p.radius - (x - p.position.x) * (x - p.position.x) -
                          (y - p.position.y) * (y - p.position.y);
        if (h2 > 0.0) {
          const double h = std::sqrt(h2);
          chords.emplace_back(p.position.z - h, p.position.z + h);
        }
      }
      // Length of the union of the column's chords: sort by start, merge overlaps.
      std::sort(chords.begin(), chords.end());
      double length = 0.0;
      double run_lo = 0.0;
      double run_hi = 0.0;
      bool open = false;
      for (const auto& [lo, hi] : chords) {
        if (open && lo <= run_hi) {
          run_hi = std::max(run_hi, hi);
          continue;
        }
        if (open) length += run_hi - run_lo;
        run_lo = lo;
        run_hi = hi;
        open = true;
      }
      if (open) length += run_hi - run_lo;
      volume += length;
    }
  }
  return volume * dx * dy;
}

}  // namespace interlock::clumps
