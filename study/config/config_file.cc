#include "study/config/config_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "study/config/config_error.h"
#include "study/config/json_limits.h"
#include "study/text/json_text.h"

namespace interlock {
namespace {

// "line L, column C" of the byte nlohmann's parse_error points at. Its `byte` is the 1-based
// count of bytes read when the error was found, i.e. the offending byte is text[byte - 1].
std::string LineAndColumn(const std::string& text, std::size_t byte) {
  return LineAndColumnOf(text, byte == 0 ? 0 : byte - 1);
}

// nlohmann's message starts "[json.exception.parse_error.101] parse error at line 1, column
// 2: "; only the part after that says what was wrong.
std::string ParserDetail(const std::string& message) {
  const std::size_t column = message.find("column");
  const std::size_t colon = message.find(": ", column == std::string::npos ? 0 : column);
  return colon == std::string::npos ? message : message.substr(colon + 2);
}

// Tracks the pointer of the container being parsed so that a repeated key can be located.
class DuplicateKeyFinder {
 public:
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_.push_back({event == Event::array_start, 0, {}, {}, ElementPointer()});
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        break;
      case Event::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second) {
          issues_.push_back({ChildPointer(frame.pointer, frame.key), "",
                             "duplicate key '" + frame.key +
                                 "' (a JSON parser keeps only the last; remove one)"});
        }
        break;
      }
      case Event::value:
        ElementPointer();
        break;
    }
    return true;
  }

  std::vector<ConfigIssue> TakeIssues() { return std::move(issues_); }

 private:
  struct Frame {
    bool is_array;
    std::size_t next_index;
    std::string key;
    std::set<std::string> keys;
    std::string pointer;
  };

  // The pointer of the element now starting inside the current container (advancing an
  // array's index).
  std::string ElementPointer() {
    if (frames_.empty()) return "";
    Frame& frame = frames_.back();
    if (frame.is_array) return ChildPointer(frame.pointer, frame.next_index++);
    return ChildPointer(frame.pointer, frame.key);
  }

  std::vector<Frame> frames_;
  std::vector<ConfigIssue> issues_;
};

}  // namespace

nlohmann::json ParseConfigText(const std::string& text, const std::string& file) {
  // Size, depth and number range first, on the text: the parser must never see a file that
  // could exhaust memory or overflow a double (json_limits.h).
  if (std::vector<ConfigIssue> limits = ScanJsonLimits(text); !limits.empty()) {
    throw ConfigError(file, std::move(limits));
  }
  DuplicateKeyFinder finder;
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text, std::ref(finder));
  } catch (const nlohmann::json::parse_error& error) {
    throw ConfigError(file, {{"", "",
                              "malformed JSON at " + LineAndColumn(text, error.byte) + ": " +
                                  ParserDetail(error.what())}});
  } catch (const nlohmann::json::exception& error) {
    // Anything else the parser refuses (the scan above catches the known cases): say so in
    // words, without the library's "[json.exception...]" tag.
    const std::string what = error.what();
    const std::size_t tag_end = what.find("] ");
    throw ConfigError(file, {{"", "",
                              "not a readable JSON document: " +
                                  (tag_end == std::string::npos ? what : what.substr(tag_end + 2))}});
  }
  std::vector<ConfigIssue> issues = finder.TakeIssues();
  if (!issues.empty()) throw ConfigError(file, std::move(issues));
  return document;
}

LoadedConfig LoadConfigFile(const std::string& path) {
  // A directory opens as a stream on Linux and then reads as nothing; say what it is.
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw ConfigError(path, {{"", "", "is a directory, not a config file"}});
  }
  // Refuse a huge file before reading it into memory (the text scan repeats the check for
  // text that does not come from a file).
  const JsonLimits limits;
  if (const std::uintmax_t size = std::filesystem::file_size(path, error);
      !error && size > limits.max_bytes) {
    throw ConfigError(path, {{"", "",
                              "the file has " + std::to_string(size) +
                                  " bytes; a config may have at most " +
                                  std::to_string(limits.max_bytes) + " (is this the right file?)"}});
  }
  errno = 0;
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    const std::string reason = errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : "";
    throw ConfigError(path, {{"", "", "cannot open the file for reading" + reason}});
  }
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  if (stream.bad()) throw ConfigError(path, {{"", "", "cannot read the file"}});
  LoadedConfig loaded;
  loaded.file = path;
  loaded.text = buffer.str();
  loaded.document = ParseConfigText(loaded.text, path);
  return loaded;
}

}  // namespace interlock
