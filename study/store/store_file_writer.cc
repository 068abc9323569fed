// Writes results.h5 from a StoreContents (see store_file.h).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "study/store/file_io.h"
#include "study/store/hdf5_util.h"
#include "study/store/store_file.h"
#include "study/store/store_seal.h"

namespace interlock {
namespace {

std::string IndexName(std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld", static_cast<long long>(index));
  return name;
}

void WriteProvenance(hid_t object, const Provenance& provenance) {
  WriteAttribute(object, "program_version", provenance.program_version);
  WriteAttribute(object, "git_revision", provenance.git_revision);
  WriteAttribute(object, "build_type", provenance.build_type);
  WriteAttribute(object, "threads", std::int64_t{provenance.threads});
  WriteAttribute(object, "mpi_ranks", std::int64_t{provenance.mpi_ranks});
  WriteAttribute(object, "host", provenance.host);
  WriteAttribute(object, "started", provenance.started);
  WriteAttribute(object, "finished", provenance.finished);
  WriteAttribute(object, "seeds", provenance.seeds);
}

// A series' link name: its own name when HDF5 can hold it as one, else series_K. The exact
// name is always in the dataset's 'name' attribute.
std::string SeriesLinkName(const TimeSeries& series, std::size_t k, std::set<std::string>& used) {
  std::string name = series.name;
  const bool usable = !name.empty() && name != "." && name.find('/') == std::string::npos &&
                      name.find('\0') == std::string::npos && !used.count(name);
  if (!usable) name = "series_" + std::to_string(k);
  while (used.count(name)) name += "_";
  used.insert(name);
  return name;
}

void WriteReplicate(hid_t parent, std::size_t r, const ReplicateResult& replicate) {
  Hid group = CreateGroup(parent, "replicate_" + std::to_string(r));
  WriteAttribute(group.get(), "seed", replicate.seed);
  WriteAttribute(group.get(), "value", replicate.value);
  WriteAttribute(group.get(), "status", static_cast<std::int64_t>(replicate.status));
  WriteAttribute(group.get(), "message", replicate.message);
  WriteAttribute(group.get(), "wall_seconds", replicate.wall_seconds);
  // Empty metrics and series groups are left out: each HDF5 object costs tens of microseconds
  // to write, and a full rewrite of a long study writes thousands.
  if (!replicate.metrics.empty()) {
    Hid metrics = CreateGroup(group.get(), "metrics");
    for (const auto& [name, value] : replicate.metrics) WriteAttribute(metrics.get(), name, value);
  }
  if (replicate.series.empty()) return;
  // Creation order is tracked so that the series come back in the order they were given.
  Hid series_group = CreateGroup(group.get(), "series", true);
  std::set<std::string> used;
  for (std::size_t k = 0; k < replicate.series.size(); ++k) {
    const TimeSeries& series = replicate.series[k];
    Hid dataset =
        WriteTwoColumns(series_group.get(), SeriesLinkName(series, k, used), series.x, series.y);
    WriteAttribute(dataset.get(), "name", series.name);
    WriteAttribute(dataset.get(), "x_label", series.x_label);
    WriteAttribute(dataset.get(), "y_label", series.y_label);
  }
}

void WriteSummary(hid_t object, const EvaluationRecord& record) {
  WriteAttribute(object, "index", record.index);
  WriteAttribute(object, "phase", record.phase);
  WriteAttribute(object, "objective", record.objective);
  WriteAttribute(object, "std_dev", record.std_dev);
  WriteAttribute(object, "std_error", record.std_error);
  WriteAttribute(object, "status", static_cast<std::int64_t>(record.status));
  WriteAttribute(object, "message", record.message);
  WriteAttribute(object, "wall_seconds", record.wall_seconds);
  WriteAttribute(object, "key", record.Key());
  WriteDataset(object, "point", record.point);
  WriteDataset(object, "labels", record.labels);
  // A dataset, not an attribute: a test's options (inline clump templates) may outgrow the
  // 64 KiB of an attribute. Absent in stores written before they were recorded.
  if (!record.resolved_parameters.empty()) {
    WriteScalarString(object, "resolved_parameters", record.resolved_parameters);
  }
}

void WriteEvaluation(hid_t parent, const EvaluationRecord& record) {
  Hid group = CreateGroup(parent, IndexName(record.index));
  WriteSummary(group.get(), record);
  WriteAttribute(group.get(), "replicate_count",
                 static_cast<std::int64_t>(record.replicates.size()));
  std::vector<std::uint64_t> seeds;
  std::vector<double> values;
  std::vector<std::int64_t> statuses;
  std::vector<double> wall_seconds;
  for (const ReplicateResult& replicate : record.replicates) {
    seeds.push_back(replicate.seed);
    values.push_back(replicate.value);
    statuses.push_back(static_cast<std::int64_t>(replicate.status));
    wall_seconds.push_back(replicate.wall_seconds);
  }
  WriteDataset(group.get(), "replicate_seeds", seeds);
  WriteDataset(group.get(), "replicate_values", values);
  WriteDataset(group.get(), "replicate_status", statuses);
  WriteDataset(group.get(), "replicate_wall_seconds", wall_seconds);
  for (std::size_t r = 0; r < record.replicates.size(); ++r) {
    WriteReplicate(group.get(), r, record.replicates[r]);
  }
}

// Columns over all evaluations, so that h5py/pandas get the whole history in a few reads
// instead of walking thousands of groups.
void WriteTable(hid_t file, const StoreContents& contents) {
  Hid table = CreateGroup(file, "table");
  std::vector<std::int64_t> index, status;
  std::vector<double> objective, std_dev, std_error, wall_seconds;
  std::vector<std::string> phase;
  for (const EvaluationRecord& record : contents.evaluations) {
    index.push_back(record.index);
    status.push_back(static_cast<std::int64_t>(record.status));
    objective.push_back(record.objective);
    std_dev.push_back(record.std_dev);
    std_error.push_back(record.std_error);
    wall_seconds.push_back(record.wall_seconds);
    phase.push_back(record.phase);
  }
  WriteDataset(table.get(), "index", index);
  WriteDataset(table.get(), "phase", phase);
  WriteDataset(table.get(), "objective", objective);
  WriteDataset(table.get(), "std_dev", std_dev);
  WriteDataset(table.get(), "std_error", std_error);
  WriteDataset(table.get(), "status", status);
  WriteDataset(table.get(), "wall_seconds", wall_seconds);
}

// The design variables' names: /design/variables/K/name of the stored config, else xK (a
// config that does not parse, or a store written without one).
std::vector<std::string> VariableNames(const StoreContents& contents) {
  std::size_t dims = 0;
  for (const EvaluationRecord& record : contents.evaluations) {
    dims = std::max(dims, record.point.size());
  }
  std::vector<std::string> names;
  nlohmann::json variables;
  try {
    variables = nlohmann::json::parse(contents.config_text).at("design").at("variables");
  } catch (const nlohmann::json::exception&) {
    // No usable design: the names below are the positional ones.
  }
  for (std::size_t i = 0; i < dims; ++i) {
    const bool named = variables.is_array() && i < variables.size() &&
                       variables[i].is_object() && variables[i].contains("name") &&
                       variables[i]["name"].is_string();
    names.push_back(named ? variables[i]["name"].get<std::string>() : "x" + std::to_string(i));
  }
  return names;
}

// The mean of `metric` over the replicates that succeeded and reported a finite value; NaN
// when none did (the same as the reports' report_stats::Of).
double MetricMean(const EvaluationRecord& record, const std::string& metric) {
  double sum = 0.0;
  int n = 0;
  for (const ReplicateResult& replicate : record.replicates) {
    if (replicate.status != EvaluationStatus::kOk) continue;
    const auto it = replicate.metrics.find(metric);
    if (it == replicate.metrics.end() || !std::isfinite(it->second)) continue;
    sum += it->second;
    ++n;
  }
  return n > 0 ? sum / n : std::nan("");
}

// A link name for a /summary column: `name` when HDF5 can hold it and it is free, else with
// '/' made '_' (or "column" for an empty or "." name), then "_" + `kind`, then "_" until free.
std::string SummaryLinkName(const std::string& name, const std::string& kind,
                            std::set<std::string>& used) {
  std::string link = name;
  for (char& c : link) {
    if (c == '/' || c == '\0') c = '_';
  }
  if (link.empty() || link == ".") link = "column";
  if (used.count(link)) link += "_" + kind;
  while (used.count(link)) link += "_";
  used.insert(link);
  return link;
}

// Marks a /summary column with what it is: attribute kind ("evaluation", "variable" or
// "metric") and name (the exact variable or metric name).
void MarkColumn(hid_t summary, const std::string& link, const std::string& kind,
                const std::string& name) {
  Hid dataset(Check(H5Dopen2(summary, link.c_str(), H5P_DEFAULT), "open summary/" + link),
              H5Dclose);
  WriteAttribute(dataset.get(), "kind", kind);
  WriteAttribute(dataset.get(), "name", name);
}

// One 1-d column per field, row i = evaluation i, made from the records alone, so that one
// loop gives a pandas DataFrame (docs/results-layout.md): index, phase, each design variable by
// its name (a categorical one's choice as text), objective, std_dev, std_error, replicates,
// status, wall_seconds, and each metric's mean over the replicates that succeeded (NaN where
// an evaluation has none). Creation order is tracked, so the columns come back in this order.
void WriteSummaryTable(hid_t file, const StoreContents& contents) {
  const std::vector<EvaluationRecord>& records = contents.evaluations;
  Hid summary = CreateGroup(file, "summary", true);
  std::set<std::string> used = {"index", "phase", "objective", "std_dev", "std_error",
                                "replicates", "status", "wall_seconds"};
  std::vector<std::int64_t> index, status, replicates;
  std::vector<double> objective, std_dev, std_error, wall_seconds;
  std::vector<std::string> phase;
  std::set<std::string> metric_names;
  for (const EvaluationRecord& record : records) {
    index.push_back(record.index);
    phase.push_back(record.phase);
    objective.push_back(record.objective);
    std_dev.push_back(record.std_dev);
    std_error.push_back(record.std_error);
    replicates.push_back(static_cast<std::int64_t>(record.replicates.size()));
    status.push_back(static_cast<std::int64_t>(record.status));
    wall_seconds.push_back(record.wall_seconds);
    for (const ReplicateResult& replicate : record.replicates) {
      for (const auto& [name, value] : replicate.metrics) metric_names.insert(name);
    }
  }
  WriteDataset(summary.get(), "index", index);
  WriteDataset(summary.get(), "phase", phase);
  const std::vector<std::string> variables = VariableNames(contents);
  for (std::size_t i = 0; i < variables.size(); ++i) {
    bool categorical = false;
    std::vector<double> values;
    std::vector<std::string> labels;
    for (const EvaluationRecord& record : records) {
      values.push_back(i < record.point.size() ? record.point[i] : std::nan(""));
      labels.push_back(i < record.labels.size() ? record.labels[i] : "");
      categorical = categorical || !labels.back().empty();
    }
    const std::string link = SummaryLinkName(variables[i], "variable", used);
    if (categorical) {
      WriteDataset(summary.get(), link, labels);
    } else {
      WriteDataset(summary.get(), link, values);
    }
    MarkColumn(summary.get(), link, "variable", variables[i]);
  }
  WriteDataset(summary.get(), "objective", objective);
  WriteDataset(summary.get(), "std_dev", std_dev);
  WriteDataset(summary.get(), "std_error", std_error);
  WriteDataset(summary.get(), "replicates", replicates);
  WriteDataset(summary.get(), "status", status);
  WriteDataset(summary.get(), "wall_seconds", wall_seconds);
  for (const char* field : {"index", "phase", "objective", "std_dev", "std_error", "replicates",
                            "status", "wall_seconds"}) {
    MarkColumn(summary.get(), field, "evaluation", field);
  }
  for (const std::string& metric : metric_names) {
    std::vector<double> means;
    for (const EvaluationRecord& record : records) means.push_back(MetricMean(record, metric));
    const std::string link = SummaryLinkName(metric, "metric", used);
    WriteDataset(summary.get(), link, means);
    MarkColumn(summary.get(), link, "metric", metric);
  }
}

void WriteContents(hid_t file, const StoreContents& contents) {
  WriteAttribute(file, "format", std::string(kStoreFormat));
  WriteAttribute(file, "format_version", kStoreFormatVersion);
  WriteAttribute(file, "study_name", contents.study_name);
  WriteAttribute(file, "config_sha256", contents.config_sha256);
  WriteProvenance(file, contents.EffectiveProvenance());
  WriteAttribute(file, "evaluation_count", static_cast<std::int64_t>(contents.evaluations.size()));
  WriteAttribute(file, "best_index", contents.best_index);
  WriteScalarString(file, "config", contents.config_text);

  Hid sessions = CreateGroup(file, "sessions");
  for (std::size_t s = 0; s < contents.sessions.size(); ++s) {
    Hid session = CreateGroup(sessions.get(), IndexName(static_cast<std::int64_t>(s)));
    WriteProvenance(session.get(), contents.sessions[s]);
  }
  Hid evaluations = CreateGroup(file, "evaluations");
  for (const EvaluationRecord& record : contents.evaluations) {
    WriteEvaluation(evaluations.get(), record);
  }
  WriteTable(file, contents);
  WriteSummaryTable(file, contents);
  if (contents.best_index >= 0 &&
      contents.best_index < static_cast<std::int64_t>(contents.evaluations.size())) {
    Hid best = CreateGroup(file, "best");
    WriteSummary(best.get(), contents.evaluations[static_cast<std::size_t>(contents.best_index)]);
  }
}

// Writes the file through the core driver: built in memory and written in one go at close, so
// that a full rewrite is a few large writes instead of thousands of small ones. The first
// 512 bytes are a user block, left for the seal.
void WriteHdf5File(const std::string& path, const StoreContents& contents) {
  Hid create(Check(H5Pcreate(H5P_FILE_CREATE), "file creation properties"), H5Pclose);
  Check(H5Pset_userblock(create.get(), kStoreSealSize), "user block");
  Hid access(Check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"), H5Pclose);
  Check(H5Pset_fapl_core(access.get(), std::size_t{1} << 20, 1), "core driver");
  // HDF5 1.8+ structures: checksummed superblock and object headers, compact groups.
  Check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "format bounds");
  // Creating the file is our own open(), so that a directory we cannot write to is an errno we
  // can name rather than HDF5's text.
  const int probe = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (probe < 0) ThrowIoError("cannot create " + path + ": ", errno);
  ::close(probe);
  Hid file(Check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, create.get(), access.get()), "create file"),
           H5Fclose);
  WriteContents(file.get(), contents);
  file.Close("write file");  // the core driver writes the file here: a full disk fails here
}

// HDF5 reports a failed write(2) as a page of internals ("errno = 28, error message = 'No space
// left on device', ... bytes actually written = 18446744073709551615"): the errno it names, or 0.
int ErrnoInHdf5Text(const std::string& text) {
  const std::size_t at = text.find("errno = ");
  if (at == std::string::npos) return 0;
  return std::atoi(text.c_str() + at + 8);
}

// Reads the written file back (from the page cache), seals it and syncs it.
void SealFile(const std::string& path, bool sync) {
  std::string image = ReadWholeFile(path);
  if (image.size() < kStoreSealSize + 8 || image.compare(kStoreSealSize, 4, "\x89HDF") != 0) {
    throw StoreError("the HDF5 data does not start after the user block as expected");
  }
  SealImage(image);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) ThrowIoError("cannot open " + path + ": ", errno);
  int error = WriteAllAt(fd, std::string_view(image).substr(0, kStoreSealSize), 0);
  if (error == 0 && sync && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) ThrowIoError("cannot write " + path + ": ", error);
}

}  // namespace

void WriteStoreFileAtomically(const std::string& path, const StoreContents& contents, bool sync) {
  const Hdf5Quiet quiet;
  const std::string temporary = path + ".tmp";
  try {
    try {
      WriteHdf5File(temporary, contents);
    } catch (const StoreIoError&) {
      throw;
    } catch (const StoreError& error) {
      if (const int number = ErrnoInHdf5Text(error.what()); number > 0) {
        ThrowIoError("cannot write " + temporary + ": ", number);
      }
      throw StoreError("cannot write " + path + ": " + error.what());
    }
    SealFile(temporary, sync);
    std::error_code rename_error;
    std::filesystem::rename(temporary, path, rename_error);
    if (rename_error) {
      ThrowIoError("cannot rename " + temporary + " to " + path + ": ", rename_error.value());
    }
    if (sync) SyncDirectory(DirectoryOf(path));
  } catch (const StoreError&) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace interlock
