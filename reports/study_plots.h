// The study's plots (SVG, reports/plots/chart.h), from the result store alone, written by
// `interlock report` and at the end of every study beside the tables:
//  - convergence.svg: the objective against the evaluation in its reading unit (a rut in mm),
//    and the best so far (optimize, calibrate: the metric against its target; sweep with an
//    objective); failed and skipped evaluations as markers, confirmation runs named;
//  - design_points.svg: every design point on pairwise scatter plots coloured by the objective
//    (grey crosses: skipped or failed), the best design and the references ringed, the colour
//    bar with the metric's unit;
//  - cyclic plate: gradation_curves.svg (reports/gradation_curves.h), rut_vs_cycles.svg,
//    porosity_profile.svg and the renders of this study's frames (reports/cyclic_plots.h);
//  - force_extension.svg (rib tensile): each evaluation's curve against the target stiffness line;
//  - heap_profile.svg (angle of repose): the heap's surface profile with the fitted slope.
#pragma once

#include <string>

#include "reports/tables.h"
#include "study/config/study_spec.h"

namespace interlock {

// Writes the plots that apply to the study; lists them in `files`. Throws StoreError when a
// file cannot be written.
void WriteStudyPlots(const ResultStore& store, const StudySpec& spec, const std::string& directory,
                     ReportFiles& files);

}  // namespace interlock
