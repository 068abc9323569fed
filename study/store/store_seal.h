// The seal of results.h5: its first 512 bytes, an HDF5 user block (which HDF5, h5py and
// h5dump skip), hold a magic, the file's length and a CRC-32 of everything after the block.
//
// Why: HDF5 1.10 can crash (not just fail) on some damaged metadata, and checksums only part of
// it. The store checks the seal before HDF5 parses a byte, so a truncated or damaged results.h5
// is a StoreError naming what is wrong, never a crash. A file without a seal (another program's,
// or a repacked store whose user block was blanked as docs/results-layout.md says) is handed to
// HDF5 as it is and must prove itself by its 'format' attribute. h5repack (1.10.8) keeps the
// user block, so a repacked store carries a stale seal: it cannot be told from a truncated or
// damaged file and is refused, and the message points to the procedure.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace interlock {

inline constexpr std::size_t kStoreSealSize = 512;

// Writes the seal into the first kStoreSealSize bytes of `image` (a whole file image).
void SealImage(std::string& image);

// True if `bytes` (a whole file) carries a seal and matches it; false if it has no seal.
// StoreError naming `path` if it has a seal that does not match (truncated, extended, damaged).
bool CheckSeal(std::string_view bytes, const std::string& path);

}  // namespace interlock
