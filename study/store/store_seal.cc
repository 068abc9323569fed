#include "study/store/store_seal.h"

#include <cstdint>

#include "study/store/crc32.h"
#include "study/store/result_store.h"

namespace interlock {
namespace {

// Layout of the seal: magic (8 bytes), file length (u64), CRC-32 of bytes [512, length) (u32),
// CRC-32 of the 20 bytes before it (u32), a line of text for whoever opens the file in an
// editor, zeros.
constexpr std::string_view kSealMagic = "ILSEAL01";
constexpr std::string_view kSealNote =
    "\nInterlock result store: HDF5 from byte 512; this block seals length and CRC-32.\n";

void PutLe(std::string& image, std::size_t at, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) image[at + i] = static_cast<char>(value >> (8 * i));
}

std::uint64_t GetLe(std::string_view bytes, std::size_t at, int count) {
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i) {
    value |= std::uint64_t{static_cast<unsigned char>(bytes[at + i])} << (8 * i);
  }
  return value;
}

// A repacked file (h5repack, h5copy...) keeps our user block and so a seal that no longer
// matches; it cannot be told from a damaged one, so it is refused, with the way out.
constexpr std::string_view kRepackHint =
    "; if an HDF5 tool such as h5repack rewrote it (they keep the old seal), blank its user "
    "block as docs/results-layout.md (\"Copying and repacking\") says to read it";

}  // namespace

void SealImage(std::string& image) {
  image.replace(0, kSealMagic.size(), kSealMagic);
  PutLe(image, 8, image.size(), 8);
  PutLe(image, 16, Crc32(std::string_view(image).substr(kStoreSealSize)), 4);
  PutLe(image, 20, Crc32(std::string_view(image).substr(0, 20)), 4);
  image.replace(24, kSealNote.size(), kSealNote);
}

bool CheckSeal(std::string_view bytes, const std::string& path) {
  if (bytes.size() < 24 || bytes.substr(0, kSealMagic.size()) != kSealMagic) return false;
  if (GetLe(bytes, 20, 4) != Crc32(bytes.substr(0, 20))) {
    throw StoreError(path + " is damaged (its seal in the first 512 bytes does not match)" +
                     std::string(kRepackHint));
  }
  const std::uint64_t length = GetLe(bytes, 8, 8);
  if (length != bytes.size()) {
    throw StoreError(path + " is " + (bytes.size() < length ? "truncated" : "extended") + " (" +
                     std::to_string(bytes.size()) + " bytes, " + std::to_string(length) +
                     " when written)" + std::string(kRepackHint));
  }
  if (GetLe(bytes, 16, 4) != Crc32(bytes.substr(kStoreSealSize))) {
    throw StoreError(path +
                     " is damaged (CRC-32 mismatch: changed since it was written, by damage "
                     "or by another program)" + std::string(kRepackHint));
  }
  return true;
}

}  // namespace interlock
