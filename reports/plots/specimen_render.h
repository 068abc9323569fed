// Still images of a specimen without ParaView (Cairo PNG), from a frame (study/store/frame_file.h):
//  - a vertical cross-section through the box's centre (the plane y = centre): every sphere the
//    plane cuts drawn as the disc of the cut, shaded, coloured by kind (aggregate, geogrid,
//    plate) — the thesis's Figures 5.8-5.11 view;
//  - the geogrid seen from above, its bonds as lines coloured by normal force (tension red,
//    compression blue, white near zero), the thesis's Figures 5.14-5.17 view.
#pragma once

#include <string>

#include "study/store/frame_file.h"

namespace interlock::plots {

// Throws std::runtime_error when the file cannot be written.
void RenderCrossSectionPng(const Frame& frame, const std::string& title, const std::string& path);
// Returns false (and writes nothing) when the frame has no geogrid.
bool RenderGeogridPng(const Frame& frame, const std::string& title, const std::string& path);

// The renders' scale bar [m]: the longest of 10, 20, 50, 100, 200 and 500 mm that fits in a
// fifth of a view `width_m` wide (at least 10 mm).
double ScaleBarLength(double width_m);

}  // namespace interlock::plots
