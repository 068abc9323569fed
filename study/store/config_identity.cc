#include "study/store/config_identity.h"

#include <nlohmann/json.hpp>
#include <optional>

namespace interlock {
namespace {

std::optional<nlohmann::json> Parse(const std::string& text) {
  nlohmann::json document = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false,
                                                  /*ignore_comments=*/true);
  if (document.is_discarded()) return std::nullopt;
  return document;
}

std::string Cut(std::string text, std::size_t limit = 60) {
  if (text.size() > limit) text = text.substr(0, limit - 3) + "...";
  return text;
}

// The value at `pointer` in `document`, dumped; "(absent)" where there is none.
std::string ValueAt(const nlohmann::json& document, const std::string& pointer) {
  try {
    const nlohmann::json::json_pointer at(pointer);
    if (!document.contains(at)) return "(absent)";
    return Cut(document.at(at).dump());
  } catch (const nlohmann::json::exception&) {
    return "(absent)";
  }
}

}  // namespace

std::string CanonicalConfig(const std::string& text) {
  const std::optional<nlohmann::json> document = Parse(text);
  return document ? document->dump() : text;
}

bool SameStudyConfig(const std::string& a, const std::string& b) {
  return a == b || CanonicalConfig(a) == CanonicalConfig(b);
}

std::string DescribeConfigChange(const std::string& stored, const std::string& now,
                                 std::size_t limit) {
  const std::optional<nlohmann::json> before = Parse(stored), after = Parse(now);
  if (!before || !after) return "the config text differs";
  const nlohmann::json patch = nlohmann::json::diff(*before, *after);
  std::string text;
  std::size_t shown = 0;
  for (const nlohmann::json& operation : patch) {
    if (shown == limit) break;
    const std::string pointer = operation.value("path", std::string());
    text += (shown ? "; " : "") + (pointer.empty() ? std::string("/") : pointer) + ": " +
            ValueAt(*before, pointer) + " -> " + ValueAt(*after, pointer);
    ++shown;
  }
  if (patch.size() > shown) text += " (and " + std::to_string(patch.size() - shown) + " more)";
  return text.empty() ? "the config text differs" : text;
}

}  // namespace interlock
