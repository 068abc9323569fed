// Shared by the report tests: a real HDF5 result store holding one hand-made evaluation record,
// and a text search in a written file.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "study/store/result_store.h"

namespace interlock {

// A finished store in a fresh temporary directory (its path is returned) for study `name` and
// `config`, holding `records` in order, the first as the best.
inline std::string StoreWith(const std::string& name, const std::string& config,
                             std::vector<EvaluationRecord> records) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("interlock-plots-" + name + "-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  Provenance p;
  p.program_version = "test";
  p.started = "2026-12-13T00:00:00Z";
  auto store = ResultStore::Open(dir, config, name, p, OpenMode::kCreate);
  std::int64_t best = -1;
  for (EvaluationRecord& record : records) {
    const std::int64_t index = store->Append(std::move(record)).index;
    if (best < 0) best = index;
  }
  store->SetBest(best);
  store->Finish("2026-12-13T00:00:01Z");
  return dir;
}

// ... holding `record` as its only and best evaluation.
inline std::string StoreWith(const std::string& name, const std::string& config, EvaluationRecord record) {
  std::vector<EvaluationRecord> records;
  records.push_back(std::move(record));
  return StoreWith(name, config, std::move(records));
}

inline bool Contains(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str().find(text) != std::string::npos;
}

}  // namespace interlock
