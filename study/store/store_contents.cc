#include "study/store/store_contents.h"

namespace interlock {

Provenance StoreContents::EffectiveProvenance() const {
  Provenance provenance;
  if (!sessions.empty()) {
    provenance = sessions.back();
    provenance.started = sessions.front().started;
  }
  provenance.finished = finished;
  return provenance;
}

}  // namespace interlock
