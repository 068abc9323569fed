#include "study/store/evaluation_cache.h"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "study/store/file_io.h"
#include "study/store/result_store.h"
#include "study/store/sha256.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

constexpr const char* kEntrySuffix = ".json";
constexpr const char* kTempMarker = ".json.tmp.";

// What to do about an entry that cannot be used, after what is wrong with it.
[[noreturn]] void ThrowBadEntry(const std::string& path, const std::string& what) {
  throw EvaluationCacheError("evaluation cache entry " + path + " " + what +
                             ": delete the file (or empty the cache with `interlock cache "
                             "clear`), or run with --no-cache");
}

// 64 lowercase hex digits: the name of an entry (without its suffix).
bool IsHashName(const std::string& stem) {
  if (stem.size() != 64) return false;
  for (char c : stem) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

nlohmann::json OutcomeToJson(const CachedOutcome& o) {
  nlohmann::json series = nlohmann::json::array();
  for (const TimeSeries& s : o.series) {
    series.push_back({{"name", s.name}, {"x_label", s.x_label}, {"y_label", s.y_label},
                      {"x", s.x}, {"y", s.y}});
  }
  return {{"metrics", o.metrics}, {"series", series}, {"message", o.message},
          {"wall_seconds", o.wall_seconds}};
}

CachedOutcome OutcomeFromJson(const nlohmann::json& j) {
  CachedOutcome o;
  o.metrics = j.at("metrics").get<std::map<std::string, double>>();
  for (const nlohmann::json& s : j.at("series")) {
    o.series.push_back({s.at("name").get<std::string>(), s.at("x_label").get<std::string>(),
                        s.at("y_label").get<std::string>(), s.at("x").get<std::vector<double>>(),
                        s.at("y").get<std::vector<double>>()});
  }
  o.message = j.at("message").get<std::string>();
  o.wall_seconds = j.at("wall_seconds").get<double>();
  return o;
}

// Whether every number of the outcome survives JSON text (NaN and infinity do not: they would
// come back as null and make the entry unreadable).
bool AllFinite(const CachedOutcome& o) {
  for (const auto& [name, value] : o.metrics) {
    if (!std::isfinite(value)) return false;
  }
  for (const TimeSeries& s : o.series) {
    for (double v : s.x) if (!std::isfinite(v)) return false;
    for (double v : s.y) if (!std::isfinite(v)) return false;
  }
  return std::isfinite(o.wall_seconds);
}

}  // namespace

std::string CanonicalKeyText(const EvaluationKey& key) {
  nlohmann::json options = nlohmann::json::parse(key.resolved_options, nullptr,
                                                 /*allow_exceptions=*/false);
  if (options.is_discarded()) {
    throw EvaluationCacheError("the options of virtual test '" + key.test +
                               "' are not JSON, so its runs cannot be cached: " +
                               key.resolved_options);
  }
  // nlohmann::json objects are std::map: dump() sorts keys, and writes doubles in their
  // shortest round-trip form.
  const nlohmann::json text = {{"results_format", kResultsFormat}, {"test", key.test},
                               {"options", options}, {"seed", key.seed},
                               {"threads", key.threads}};
  return text.dump();
}

std::string EvaluationCache::EntryPath(const std::string& key_text) const {
  return (fs::path(directory_) / (Sha256Hex(key_text) + kEntrySuffix)).string();
}

std::optional<CachedOutcome> EvaluationCache::Find(const std::string& key_text) const {
  const std::string path = EntryPath(key_text);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (ec) ThrowIoError("cannot look up evaluation cache entry " + path + ": ", ec.value());
    return std::nullopt;
  }
  const std::string bytes = ReadWholeFile(path);  // StoreIoError naming the path
  const nlohmann::json entry = nlohmann::json::parse(bytes, nullptr, /*allow_exceptions=*/false);
  if (entry.is_discarded() || !entry.is_object()) {
    ThrowBadEntry(path, "is damaged (not a complete JSON object; truncated?)");
  }
  const auto key = entry.find("key");
  if (key == entry.end() || !key->is_string()) ThrowBadEntry(path, "has no key text");
  if (key->get<std::string>() != key_text) {
    ThrowBadEntry(path, "holds another evaluation than its name says (a foreign file, or a "
                        "hash collision)");
  }
  try {
    return OutcomeFromJson(entry.at("outcome"));
  } catch (const nlohmann::json::exception& e) {
    ThrowBadEntry(path, std::string("is damaged (") + e.what() + ")");
  }
}

void EvaluationCache::Store(const std::string& key_text, const CachedOutcome& outcome) const {
  if (!AllFinite(outcome)) return;  // not representable in the entry's text: not cached
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) ThrowIoError("cannot create the evaluation cache " + directory_ + ": ", ec.value());
  const std::string path = EntryPath(key_text);
  const nlohmann::json entry = {{"key", key_text}, {"outcome", OutcomeToJson(outcome)}};
  const std::string bytes = entry.dump() + "\n";
  std::string temp = path.substr(0, path.size() - std::string(kEntrySuffix).size()) +
                     kTempMarker + "XXXXXX";
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) ThrowIoError("cannot create " + temp + ": ", errno);
  int error = WriteAllAt(fd, bytes, 0);
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  ::close(fd);
  if (error == 0 && ::rename(temp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temp.c_str());
    ThrowIoError("cannot write evaluation cache entry " + path + ": ", error);
  }
  SyncDirectory(directory_);
}

std::size_t EvaluationCache::Clear(const std::string& directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) return 0;
  std::size_t removed = 0;
  std::vector<fs::path> doomed;
  for (const fs::directory_entry& e : fs::directory_iterator(directory, ec)) {
    const std::string name = e.path().filename().string();
    const std::string stem = name.substr(0, std::min<std::size_t>(name.size(), 64));
    if (!IsHashName(stem)) continue;
    const std::string rest = name.substr(stem.size());
    if (rest == kEntrySuffix) {
      doomed.push_back(e.path());
      ++removed;
    } else if (rest.rfind(kTempMarker, 0) == 0) {
      doomed.push_back(e.path());
    }
  }
  if (ec) ThrowIoError("cannot list the evaluation cache " + directory + ": ", ec.value());
  for (const fs::path& p : doomed) {
    if (!fs::remove(p, ec) && ec) ThrowIoError("cannot remove " + p.string() + ": ", ec.value());
  }
  if (fs::is_empty(directory, ec)) fs::remove(directory, ec);
  return removed;
}

}  // namespace interlock
