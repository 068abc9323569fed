// SettledPorosityMatch: the search for the compaction stop that gives a layer its target
// porosity at rest. The "layer" here is a model of the preparation: compaction from the poured
// porosity ends at the stop or at the refusal porosity, whichever comes first, and the final
// settling then moves the porosity by `settling(after)` (the shifts the full-size BM50 twin
// showed: −0.0014 packing after a stop mid-compaction).
#include "study/protocols/cyclic_plate/settled_porosity_match.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace interlock::cyclic {
namespace {

struct ModelLayer {
  double poured = 0.378;
  double refusal = 0.360;
  std::function<double(double)> settling = [](double) { return -0.0014; };

  SettledTry Compact(double stop) const {
    SettledTry t;
    t.stop_porosity = stop;
    t.compacted = stop < poured;
    const double after = t.compacted ? std::max(stop, refusal) : poured;
    t.refused = t.compacted && refusal > stop;
    t.settled_porosity = after + settling(after);
    return t;
  }
};

// Runs the search as PrepareSpecimen does; returns the settled porosity of the kept try.
double Search(SettledPorosityMatch& match, const ModelLayer& layer) {
  double stop = match.FirstStop();
  while (match.Add(layer.Compact(stop))) stop = match.NextStop();
  return match.tries()[match.BestTry()].settled_porosity;
}

TEST(SettledPorosityMatch, AConstantSettlingShiftIsCorrectedOnTheSecondTry) {
  const ModelLayer layer;
  SettledPorosityMatch match(0.3715, 5e-4, 4, layer.poured);
  EXPECT_EQ(match.FirstStop(), 0.3715);
  const double settled = Search(match, layer);
  EXPECT_EQ(match.outcome(), "matched");
  ASSERT_EQ(match.tries().size(), 2u);
  EXPECT_NEAR(match.tries()[1].stop_porosity, 0.3715 + 0.0014, 1e-12);
  EXPECT_NEAR(settled, 0.3715, 1e-12);
}

TEST(SettledPorosityMatch, ASettlingShiftThatVariesWithDensityConvergesByTheSecant) {
  ModelLayer layer;
  // Looser layers pack more as they settle: the shift is −0.0005 at 0.365, −0.0035 at 0.375.
  layer.settling = [](double after) { return -0.0005 - 0.3 * (after - 0.365); };
  SettledPorosityMatch match(0.3700, 1e-4, 6, layer.poured);
  const double settled = Search(match, layer);
  EXPECT_EQ(match.outcome(), "matched");
  EXPECT_LE(match.tries().size(), 4u);
  EXPECT_NEAR(settled, 0.3700, 1e-4);
}

TEST(SettledPorosityMatch, ALayerPouredDenserThanTheTargetIsNotCompactedAndStopsThere) {
  ModelLayer layer;
  layer.poured = 0.369;
  SettledPorosityMatch match(0.3715, 5e-4, 4, layer.poured);
  const double settled = Search(match, layer);
  EXPECT_EQ(match.outcome(), "poured denser");
  ASSERT_EQ(match.tries().size(), 1u);
  EXPECT_FALSE(match.tries()[0].compacted);
  EXPECT_NEAR(settled, 0.369 - 0.0014, 1e-12);
}

TEST(SettledPorosityMatch, AStopAboveThePouredPorosityIsTriedAsNoCompactionOnce) {
  // The first stop settles 0.0014 too dense; undoing that would need a stop above the poured
  // porosity, so the next try is no compaction at all, which is still too dense: the end.
  ModelLayer layer;
  layer.poured = 0.372;
  SettledPorosityMatch match(0.3715, 5e-4, 6, layer.poured);
  Search(match, layer);
  ASSERT_EQ(match.tries().size(), 2u);
  EXPECT_TRUE(match.tries()[0].compacted);
  EXPECT_FALSE(match.tries()[1].compacted);
  EXPECT_EQ(match.tries()[1].stop_porosity, layer.poured);
  EXPECT_EQ(match.outcome(), "poured denser");
  EXPECT_EQ(match.BestTry(), 1u);  // 0.3706 beats 0.3701
}

TEST(SettledPorosityMatch, ALayerRefusingLooserThanTheTargetEndsAtOnce) {
  ModelLayer layer;
  layer.refusal = 0.375;
  layer.settling = [](double) { return 0.0006; };  // at refusal the layer rebounds
  SettledPorosityMatch match(0.3715, 5e-4, 4, layer.poured);
  const double settled = Search(match, layer);
  EXPECT_EQ(match.outcome(), "refused looser");
  ASSERT_EQ(match.tries().size(), 1u);
  EXPECT_NEAR(settled, 0.3756, 1e-12);
}

TEST(SettledPorosityMatch, AnErraticLayerUsesItsTriesAndKeepsTheClosest) {
  // The settling shift alternates in sign with the try: no stop can be trusted.
  ModelLayer layer;
  int call = 0;
  const double shifts[] = {-0.004, 0.003, -0.0025, 0.002, -0.0015};
  layer.settling = [&](double) { return shifts[call++]; };
  SettledPorosityMatch match(0.3715, 5e-4, 5, layer.poured);
  const double settled = Search(match, layer);
  EXPECT_EQ(match.outcome(), "tries exhausted");
  EXPECT_EQ(match.tries().size(), 5u);
  double closest = 1.0;
  for (const SettledTry& t : match.tries()) {
    closest = std::min(closest, std::abs(t.settled_porosity - 0.3715));
  }
  EXPECT_EQ(std::abs(settled - 0.3715), closest);
}

}  // namespace
}  // namespace interlock::cyclic
