// The keys under which the specimen cache keeps a preparation's snapshots, and the JSON record
// saved beside each (layer_specimen.h, "Snapshots").
//
// A key is every parameter a snapshot depends on, written exactly (hexadecimal floats) with the
// seed; the cache names the file by the key's SHA-256. A parameter added later is appended only
// when it differs from the behaviour before it existed, so that specimens cached before keep
// their keys.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "study/protocols/cyclic_plate/layer_specimen.h"

namespace interlock::cyclic {

// Everything the lower lifts depend on (they are shared by a stabilized specimen and its twin),
// the preparation's thread count included.
std::string SpecimenBaseKey(const SpecimenSpec& s, std::uint64_t seed);

// ... and the rest of the preparation (the geogrid, when there is one): the prepared specimen.
std::string PreparedSpecimenKey(const SpecimenSpec& s, std::uint64_t seed);

// The preparation's record (lifts, porosities, geogrid, surcharge, times) as saved with a
// snapshot, and read back into `p` (fields absent from older records take their defaults).
nlohmann::json SpecimenRecordJson(const PreparedSpecimen& p);
void ReadSpecimenRecord(const nlohmann::json& j, PreparedSpecimen& p);

}  // namespace interlock::cyclic
