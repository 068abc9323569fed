// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits.
//
// The store identifies a study by the SHA-256 of its verbatim config text (config_sha256), so
// that --resume refuses another study's directory. A self-contained implementation avoids a
// dependency (OpenSSL) for one 100-line function; speed does not matter here.
#pragma once

#include <string>
#include <string_view>

namespace interlock {

std::string Sha256Hex(std::string_view data);

}  // namespace interlock
