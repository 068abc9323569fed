#include "study/lab/morphology/morphology.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "engine/error.h"

namespace interlock::morphology {

void MorphologyOptions::Validate() const {
  silhouette.Validate();
  angularity.Validate();
  texture.Validate();
}

MorphologyReport Analyze(const std::vector<clumps::Pebble>& pebbles,
                         const MorphologyOptions& options) {
  options.Validate();
  if (pebbles.empty()) throw InputError("pebbles", "0 pebbles", "needs at least one pebble");
  for (std::size_t i = 0; i < pebbles.size(); ++i) {
    if (!IsFinite(pebbles[i].position) || !std::isfinite(pebbles[i].radius) ||
        pebbles[i].radius <= 0.0) {
      throw InputError("pebble " + std::to_string(i), fmt::format("radius {}", pebbles[i].radius),
                       "needs a finite position and a positive, finite radius");
    }
  }
  MorphologyReport report;
  double area_sum = 0.0;
  std::vector<ViewDimensions> dimensions;
  for (std::size_t k = 0; k < kViews.size(); ++k) {
    const BinaryImage image = RenderSilhouette(pebbles, kViews[k], options.silhouette);
    const Outline outline = TraceOutline(image);
    ViewReport& view = report.views[k];
    view.view = kViews[k];
    view.area = outline.area;
    view.perimeter = outline.perimeter;
    view.angularity_deg = OutlineAngularity(outline, options.angularity);
    view.dimensions = MeasureDimensions(outline);
    view.surface_texture = SurfaceTexture(image, options.silhouette.resolution, options.texture);
    dimensions.push_back(view.dimensions);
    area_sum += view.area;
    report.angularity_index_deg += view.angularity_deg * view.area;
    report.surface_texture_index += view.surface_texture * view.area;
  }
  report.angularity_index_deg /= area_sum;
  report.surface_texture_index /= area_sum;
  report.flat_elongated_ratio = FlatElongatedRatio(dimensions, options.fe_width);
  report.flat_elongated_literal = FlatElongatedRatio(dimensions, FeWidth::kPerpendicularToLongest);
  return report;
}

}  // namespace interlock::morphology
