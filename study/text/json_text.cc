#include "study/text/json_text.h"

namespace interlock {

std::string EscapePointerToken(std::string_view token) {
  std::string escaped;
  escaped.reserve(token.size());
  for (char c : token) {
    if (c == '~') {
      escaped += "~0";
    } else if (c == '/') {
      escaped += "~1";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

std::string ChildPointer(const std::string& parent, std::string_view token) {
  return parent + "/" + EscapePointerToken(token);
}

std::string ChildPointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

std::string CutText(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return std::string(text);
  const std::string ellipsis = "...";
  std::size_t cut = max_chars > ellipsis.size() ? max_chars - ellipsis.size() : 0;
  // Back up over UTF-8 continuation bytes (10xxxxxx) to a character boundary.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + ellipsis;
}

std::string CompactJson(const nlohmann::json& value, std::size_t max_chars) {
  // replace: a config with invalid UTF-8 must still produce a readable message, not a throw.
  return CutText(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), max_chars);
}

}  // namespace interlock
