// results.h5: writing a StoreContents out whole, and reading one back. The layout is in
// docs/results-layout.md and the comment at the top of result_store.h.
#pragma once

#include <cstdint>
#include <string>

#include "study/store/store_contents.h"

namespace interlock {

// Writes `contents` to PATH.tmp, syncs it (if `sync`), and renames it over PATH, so that PATH is
// at every moment either the previous complete file or the new complete file. On failure the
// temporary file is removed, PATH is untouched, and StoreError names the path.
void WriteStoreFileAtomically(const std::string& path, const StoreContents& contents, bool sync);

// What Open needs to decide about an existing results.h5 without reading it all.
struct StoreFileHeader {
  std::string config_sha256;
  std::int64_t evaluation_count = 0;
};

// StoreError naming PATH if it is missing, not HDF5, damaged, truncated, not an Interlock
// store (no or another 'format' attribute) or of a newer format_version.
StoreFileHeader ReadStoreFileHeader(const std::string& path);
StoreContents ReadStoreFile(const std::string& path);

}  // namespace interlock
