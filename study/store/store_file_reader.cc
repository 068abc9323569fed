// Reads results.h5 back into a StoreContents (see store_file.h). Every field is checked, so
// that a damaged or foreign file is a StoreError naming it, never a crash or a silent default.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "study/store/file_io.h"
#include "study/store/hdf5_util.h"
#include "study/store/store_file.h"
#include "study/store/store_seal.h"

namespace interlock {
namespace {

// Opens PATH read-only and checks that it is an Interlock store of a format we can read.
Hid OpenStoreFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw StoreError(path + " does not exist");
  const std::string bytes = ReadWholeFile(path);
  Hid access(Check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"), H5Pclose);
  // Close everything the file has open when the file is closed, even after a partial read.
  Check(H5Pset_fclose_degree(access.get(), H5F_CLOSE_STRONG), "close degree");
#if H5_VERSION_GE(1, 10, 7)
  // No HDF5 file lock: results.h5 is only ever replaced by rename, never written in place, and
  // HDF5's locks fail on some cluster file systems (Lustre, NFS).
  Check(H5Pset_file_locking(access.get(), false, true), "file locking");
#endif
  // A sealed file is checked before HDF5 parses it; an unsealed one must at least be HDF5. (A
  // writer only ever renames a complete sealed file over PATH, so what is opened next is
  // either the checked file or another complete one.)
  if (!CheckSeal(bytes, path) && H5Fis_hdf5(path.c_str()) <= 0) {
    throw StoreError(path + " is not an HDF5 file (not an Interlock result store)");
  }
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.get());
  if (id < 0) {
    std::string reason;
    try {
      Check(id, "open");
    } catch (const StoreError& error) {
      reason = error.what();
    }
    throw StoreError(path + " is damaged or truncated (HDF5: " + reason + ")");
  }
  Hid file(id, H5Fclose);
  try {
    if (!AttributeExists(file.get(), "format")) {
      throw StoreError(path +
                       " is an HDF5 file but not an Interlock result store (it has no "
                       "'format' attribute)");
    }
    const std::string format = ReadStringAttribute(file.get(), "format");
    if (format != kStoreFormat) {
      throw StoreError(path + " is an HDF5 file but not an Interlock result store (format '" +
                       format + "', expected '" + kStoreFormat + "')");
    }
    const std::int64_t version = ReadInt64Attribute(file.get(), "format_version");
    if (version < 1 || version > kStoreFormatVersion) {
      throw StoreError(path + " has format_version " + std::to_string(version) +
                       "; this Interlock reads up to " + std::to_string(kStoreFormatVersion) +
                       " (written by a newer Interlock?)");
    }
  } catch (const StoreError& error) {
    if (std::string(error.what()).find(path) != std::string::npos) throw;
    throw StoreError(path + " is not a readable Interlock result store: " + error.what());
  }
  return file;
}

Provenance ReadProvenance(hid_t object) {
  Provenance provenance;
  provenance.program_version = ReadStringAttribute(object, "program_version");
  provenance.git_revision = ReadStringAttribute(object, "git_revision");
  provenance.build_type = ReadStringAttribute(object, "build_type");
  provenance.threads = static_cast<int>(ReadInt64Attribute(object, "threads"));
  provenance.mpi_ranks = static_cast<int>(ReadInt64Attribute(object, "mpi_ranks"));
  provenance.host = ReadStringAttribute(object, "host");
  provenance.started = ReadStringAttribute(object, "started");
  provenance.finished = ReadStringAttribute(object, "finished");
  provenance.seeds = ReadUint64ArrayAttribute(object, "seeds");
  return provenance;
}

EvaluationStatus ToStatus(std::int64_t code) {
  if (code != static_cast<std::int64_t>(EvaluationStatus::kOk) &&
      code != static_cast<std::int64_t>(EvaluationStatus::kFailed) &&
      code != static_cast<std::int64_t>(EvaluationStatus::kSkipped)) {
    throw StoreError("unknown status code " + std::to_string(code));
  }
  return static_cast<EvaluationStatus>(code);
}

std::vector<std::string> LinkNamesInCreationOrder(hid_t group) {
  H5G_info_t info{};
  Check(H5Gget_info(group, &info), "group info");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    Check(size, "link name");
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    Check(H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name.data(),
                             name.size(), H5P_DEFAULT),
          "link name");
    name.resize(static_cast<std::size_t>(size));
    names.push_back(std::move(name));
  }
  return names;
}

ReplicateResult ReadReplicate(hid_t parent, std::size_t r) {
  Hid group = OpenGroup(parent, "replicate_" + std::to_string(r));
  ReplicateResult replicate;
  replicate.seed = ReadUint64Attribute(group.get(), "seed");
  replicate.value = ReadDoubleAttribute(group.get(), "value");
  replicate.status = ToStatus(ReadInt64Attribute(group.get(), "status"));
  replicate.message = ReadStringAttribute(group.get(), "message");
  replicate.wall_seconds = ReadDoubleAttribute(group.get(), "wall_seconds");
  // Empty metrics and series groups are not written.
  if (LinkExists(group.get(), "metrics")) {
    Hid metrics = OpenGroup(group.get(), "metrics");
    for (const std::string& name : AttributeNames(metrics.get())) {
      replicate.metrics[name] = ReadDoubleAttribute(metrics.get(), name);
    }
  }
  if (!LinkExists(group.get(), "series")) return replicate;
  Hid series_group = OpenGroup(group.get(), "series");
  for (const std::string& link : LinkNamesInCreationOrder(series_group.get())) {
    Hid dataset(Check(H5Dopen2(series_group.get(), link.c_str(), H5P_DEFAULT),
                      "open series '" + link + "'"),
                H5Dclose);
    TimeSeries series;
    series.name = ReadStringAttribute(dataset.get(), "name");
    series.x_label = ReadStringAttribute(dataset.get(), "x_label");
    series.y_label = ReadStringAttribute(dataset.get(), "y_label");
    ReadTwoColumns(dataset.get(), series.x, series.y);
    replicate.series.push_back(std::move(series));
  }
  return replicate;
}

EvaluationRecord ReadEvaluation(hid_t parent, const std::string& name) {
  Hid group = OpenGroup(parent, name);
  EvaluationRecord record;
  record.index = ReadInt64Attribute(group.get(), "index");
  record.phase = ReadStringAttribute(group.get(), "phase");
  record.objective = ReadDoubleAttribute(group.get(), "objective");
  record.std_dev = ReadDoubleAttribute(group.get(), "std_dev");
  record.std_error = ReadDoubleAttribute(group.get(), "std_error");
  record.status = ToStatus(ReadInt64Attribute(group.get(), "status"));
  record.message = ReadStringAttribute(group.get(), "message");
  record.wall_seconds = ReadDoubleAttribute(group.get(), "wall_seconds");
  record.point = ReadDoubles(group.get(), "point");
  record.labels = ReadStrings(group.get(), "labels");
  if (LinkExists(group.get(), "resolved_parameters")) {
    record.resolved_parameters = ReadScalarString(group.get(), "resolved_parameters");
  }
  const std::int64_t replicate_count = ReadInt64Attribute(group.get(), "replicate_count");
  if (replicate_count < 0 || replicate_count > 1000000) {
    throw StoreError("evaluation " + name + " has replicate_count " +
                     std::to_string(replicate_count));
  }
  for (std::int64_t r = 0; r < replicate_count; ++r) {
    record.replicates.push_back(ReadReplicate(group.get(), static_cast<std::size_t>(r)));
  }
  return record;
}

StoreContents ReadContents(hid_t file) {
  StoreContents contents;
  contents.study_name = ReadStringAttribute(file, "study_name");
  contents.config_sha256 = ReadStringAttribute(file, "config_sha256");
  contents.config_text = ReadScalarString(file, "config");
  const Provenance effective = ReadProvenance(file);
  contents.finished = effective.finished;
  const std::int64_t count = ReadInt64Attribute(file, "evaluation_count");
  contents.best_index = ReadInt64Attribute(file, "best_index");

  Hid sessions = OpenGroup(file, "sessions");
  H5G_info_t info{};
  Check(H5Gget_info(sessions.get(), &info), "sessions");
  char name[32];
  for (hsize_t s = 0; s < info.nlinks; ++s) {
    std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(s));
    Hid session = OpenGroup(sessions.get(), name);
    contents.sessions.push_back(ReadProvenance(session.get()));
  }
  if (contents.sessions.empty()) contents.sessions.push_back(effective);

  Hid evaluations = OpenGroup(file, "evaluations");
  Check(H5Gget_info(evaluations.get(), &info), "evaluations");
  if (count < 0 || static_cast<hsize_t>(count) != info.nlinks) {
    throw StoreError("evaluation_count is " + std::to_string(count) + " but /evaluations holds " +
                     std::to_string(info.nlinks));
  }
  for (std::int64_t i = 0; i < count; ++i) {
    std::snprintf(name, sizeof name, "%06lld", static_cast<long long>(i));
    EvaluationRecord record = ReadEvaluation(evaluations.get(), name);
    if (record.index != i) {
      throw StoreError("/evaluations/" + std::string(name) + " has index " +
                       std::to_string(record.index));
    }
    contents.evaluations.push_back(std::move(record));
  }
  if (contents.best_index < -1 || contents.best_index >= count) {
    throw StoreError("best_index " + std::to_string(contents.best_index) + " is out of range");
  }
  return contents;
}

}  // namespace

StoreFileHeader ReadStoreFileHeader(const std::string& path) {
  const Hdf5Quiet quiet;
  Hid file = OpenStoreFile(path);
  try {
    StoreFileHeader header;
    header.config_sha256 = ReadStringAttribute(file.get(), "config_sha256");
    header.evaluation_count = ReadInt64Attribute(file.get(), "evaluation_count");
    return header;
  } catch (const StoreError& error) {
    throw StoreError(path + " is damaged: " + error.what());
  }
}

StoreContents ReadStoreFile(const std::string& path) {
  const Hdf5Quiet quiet;
  Hid file = OpenStoreFile(path);
  try {
    return ReadContents(file.get());
  } catch (const StoreError& error) {
    throw StoreError(path + " is damaged: " + error.what());
  }
}

}  // namespace interlock
