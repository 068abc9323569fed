// A prepared specimen on disk: one HDF5 file holding the engine's snapshot of the World (bit for
// bit what World::SaveSnapshot writes, as a byte dataset), the preparation record (JSON text),
// and the bodies as plain datasets (position, radius, groups, ids) that any HDF5 tool, h5py or
// ParaView's reader can open without Interlock.
//
//   /                 attribute format = "interlock-specimen-1"
//   /record           scalar string: the JSON preparation record (lifts, porosities, timings)
//   /engine_snapshot  uint8[n]: the World snapshot (engine/snapshot.cc format)
//   /bodies/x, y, z, radius [m], groups, id
//
// Written to a temporary name and renamed, so an interrupted run never leaves a torn file.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/world.h"

namespace interlock::cyclic {

void SaveSpecimenFile(const std::string& path, const World& world, const nlohmann::json& record);

// False when `path` does not exist; throws StoreError/runtime_error for a damaged file.
bool LoadSpecimenFile(const std::string& path, World* world, nlohmann::json* record);

}  // namespace interlock::cyclic
