// The analytic binary packing estimates: ideal mixing against McGeary's (1961) numbers, and the
// linear packing model's trends (denser with a larger size ratio; the peak near 30 % fines, in
// the 20-40 % McGeary reports, thesis §5.2).
#include "study/lab/gradation/binary_packing_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "engine/error.h"

namespace interlock::gradation {
namespace {

TEST(BinaryPackingModel, DefaultsAreValid) { EXPECT_NO_THROW(Validate(BinaryPackingOptions{})); }

TEST(BinaryPackingModel, IdealMixingMatchesMcGeary) {
  EXPECT_DOUBLE_EQ(IdealBinaryPackingFraction(0.0), 0.625);
  EXPECT_DOUBLE_EQ(IdealBinaryPackingFraction(1.0), 0.625);
  // y* = (1/0.625 − 1) / (1/0.625 − 1 + 1/0.625) = 0.6 / 2.2 = 0.2727, φ = 0.859.
  EXPECT_NEAR(IdealBinaryPackingFraction(0.6 / 2.2), 0.859, 0.001);
  EXPECT_LT(IdealBinaryPackingFraction(0.2), IdealBinaryPackingFraction(0.6 / 2.2));
  EXPECT_LT(IdealBinaryPackingFraction(0.4), IdealBinaryPackingFraction(0.6 / 2.2));
}

TEST(BinaryPackingModel, LinearModelTendsToIdealMixing) {
  for (double y : {0.1, 0.27, 0.5, 0.9}) {
    EXPECT_NEAR(BinaryPackingFraction(y, 1e7), IdealBinaryPackingFraction(y), 1e-3) << y;
  }
  // Equal sizes: no gain from mixing.
  for (double y : {0.0, 0.3, 1.0}) EXPECT_NEAR(BinaryPackingFraction(y, 1.0), 0.625, 1e-12);
}

TEST(BinaryPackingModel, DenserWithALargerSizeRatio) {
  double previous = 0.625;
  for (double ratio : {1.5, 2.1, 3.0, 5.0, 7.0, 10.0, 20.0, 100.0}) {
    const DensestBinaryMixture best = DensestBinaryPacking(ratio);
    EXPECT_GT(best.packing_fraction, previous) << ratio;
    previous = best.packing_fraction;
  }
  EXPECT_LT(previous, 0.86);  // bounded by ideal mixing
}

TEST(BinaryPackingModel, PeakNearThirtyPercentFines) {
  for (double ratio : {2.1, 3.0, 7.0, 20.0}) {
    const DensestBinaryMixture best = DensestBinaryPacking(ratio);
    EXPECT_GT(best.fines_fraction, 0.25) << ratio;
    EXPECT_LT(best.fines_fraction, 0.40) << ratio;
  }
  // The thesis's PSR 2.1 at its 40 % fines is within 2 % of the model's densest mixture
  // (0.683 against 0.692 at 32 % fines).
  EXPECT_GT(BinaryPackingFraction(0.4, 2.1), 0.98 * DensestBinaryPacking(2.1).packing_fraction);
}

TEST(BinaryPackingModel, ClosedFormPeakIsTheScanMaximum) {
  for (double ratio : {1.3, 2.1, 7.0}) {
    for (const BinaryPackingOptions& o : {BinaryPackingOptions{}, BinaryPackingOptions{0.60, 0.64},
                                          BinaryPackingOptions{0.64, 0.55}}) {
      const DensestBinaryMixture best = DensestBinaryPacking(ratio, o);
      double scan = 0.0;
      for (int i = 0; i <= 10'000; ++i) {
        scan = std::max(scan, BinaryPackingFraction(i / 1e4, ratio, o));
      }
      // The peak is a kink: a scan with step 1e-4 comes within ~1e-5 below it.
      EXPECT_GE(best.packing_fraction, scan - 1e-12) << ratio;
      EXPECT_NEAR(best.packing_fraction, scan, 5e-5) << ratio;
      EXPECT_NEAR(BinaryPackingFraction(best.fines_fraction, ratio, o), best.packing_fraction,
                  1e-12);
    }
  }
}

TEST(BinaryPackingModel, BadInputNamesTheField) {
  auto where = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  EXPECT_EQ(where([] { BinaryPackingFraction(1.5, 2.0); }), "packing_model/fines_fraction");
  EXPECT_EQ(where([] { BinaryPackingFraction(0.4, 0.5); }), "packing_model/size_ratio");
  const BinaryPackingOptions too_dense{1.2, 0.6};
  EXPECT_EQ(where([&] { IdealBinaryPackingFraction(0.4, too_dense); }),
            "packing_model/coarse_packing");
  EXPECT_EQ(where([] { DensestBinaryPacking(2.0, {0.6, 0.0}); }), "packing_model/fine_packing");
}

}  // namespace
}  // namespace interlock::gradation
