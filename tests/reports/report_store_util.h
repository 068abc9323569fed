// Shared by the report tests: a real HDF5 result store holding one hand-made evaluation record,
// and a text search in a written file.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "study/store/result_store.h"

namespace interlock {

// A finished store in a fresh temporary directory (its path is returned) for study `name` and
// `config`, holding `record` as its only and best evaluation.
inline std::string StoreWith(const std::string& name, const std::string& config, EvaluationRecord record) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("interlock-plots-" + name + "-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  Provenance p;
  p.program_version = "test";
  p.started = "2026-12-13T00:00:00Z";
  auto store = ResultStore::Open(dir, config, name, p, OpenMode::kCreate);
  const std::int64_t index = store->Append(std::move(record)).index;
  store->SetBest(index);
  store->Finish("2026-12-13T00:00:01Z");
  return dir;
}

inline bool Contains(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str().find(text) != std::string::npos;
}

}  // namespace interlock
