// When an extrapolated rut is a figure to show. The cyclic test fits a power law a·N^b to a run's
// own rut curve and evaluates it at extrapolate_to cycles (study/lab/metrics/rut_fit.h): an
// extrapolation, not a run, which the reports label as such and withhold ("—" with a footnote)
// where the fit does not hold there.
#pragma once

namespace interlock {

// The minimum R² of the fit for its extrapolation to be shown: below it the power law does not
// describe the curve it extends.
inline constexpr double kMinExtrapolationR2 = 0.9;

// Finite, within the layer (a rut larger than the layer thickness is no rut of this layer) and
// from a fit with R² ≥ kMinExtrapolationR2. NaN thickness or R²: that check is skipped.
bool ExtrapolationShown(double rut, double r_squared, double layer_thickness);

// The footnote the reports print under a withheld figure.
inline constexpr const char* kExtrapolationFootnote =
    "not shown: the power-law fit does not hold there (R² below 0.9, or a rut beyond the layer "
    "thickness)";

}  // namespace interlock
