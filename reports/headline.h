// The report page's first screen: the answer to the study's question, from the store alone.
//  - optimize: the best design — for a cyclic plate study its gradation in mm and % (Dmax,
//    Dmin, fines), its rut with and without the geogrid at the confirmation fidelity ± s.e., the
//    benefit, Giroud & Han's rut for the same layer and the thesis's published ruts — beside
//    each reference design (BM50, BM70 by name); otherwise its variables and objective ± s.e.;
//  - calibrate: the target, the achieved value, the relative error and the parameters found;
//  - sweep: the metric against the swept variable(s), a small table;
// and the study's status (finished, or running / interrupted; how many evaluations failed or
// were skipped). Extrapolated ruts are labelled as such and shown only where the fit holds
// (reports/extrapolation.h).
#pragma once

#include <string>

#include "reports/extrapolation.h"
#include "study/config/study_spec.h"
#include "study/store/result_store.h"

namespace interlock {

// The headline as an HTML <section id="headline"> (escaped, self-contained).
std::string HeadlineHtml(const ResultStore& store, const StudySpec* spec);

}  // namespace interlock
