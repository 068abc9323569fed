#include "study/store/record_codec.h"

#include <bit>
#include <limits>
#include <unordered_set>

namespace interlock {

void ByteWriter::PutU32(std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<char>(value >> (8 * i)));
}

void ByteWriter::PutU64(std::uint64_t value) {
  for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>(value >> (8 * i)));
}

void ByteWriter::PutF64(double value) { PutU64(std::bit_cast<std::uint64_t>(value)); }

void ByteWriter::PutString(std::string_view value) {
  PutU64(value.size());
  bytes_.append(value);
}

void ByteReader::Need(std::size_t size) const {
  if (size > bytes_.size() - position_) {
    throw StoreError("malformed journal record (" + std::to_string(size) + " bytes needed at " +
                     std::to_string(position_) + " of " + std::to_string(bytes_.size()) + ")");
  }
}

std::uint32_t ByteReader::GetU32() {
  Need(4);
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) {
    value |= std::uint32_t{static_cast<unsigned char>(bytes_[position_ + i])} << (8 * i);
  }
  position_ += 4;
  return value;
}

std::uint64_t ByteReader::GetU64() {
  Need(8);
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) {
    value |= std::uint64_t{static_cast<unsigned char>(bytes_[position_ + i])} << (8 * i);
  }
  position_ += 8;
  return value;
}

double ByteReader::GetF64() { return std::bit_cast<double>(GetU64()); }

std::string ByteReader::GetString() {
  const std::size_t size = GetCount(1);
  std::string value(bytes_.substr(position_, size));
  position_ += size;
  return value;
}

std::size_t ByteReader::GetCount(std::size_t min_element_bytes) {
  const std::uint64_t count = GetU64();
  const std::size_t left = bytes_.size() - position_;
  if (min_element_bytes > 0 && count > left / min_element_bytes) {
    throw StoreError("malformed journal record (count " + std::to_string(count) + " at " +
                     std::to_string(position_) + " exceeds the record)");
  }
  return static_cast<std::size_t>(count);
}

void EncodeProvenance(const Provenance& provenance, ByteWriter& writer) {
  writer.PutString(provenance.program_version);
  writer.PutString(provenance.git_revision);
  writer.PutString(provenance.build_type);
  writer.PutI64(provenance.threads);
  writer.PutI64(provenance.mpi_ranks);
  writer.PutString(provenance.host);
  writer.PutString(provenance.started);
  writer.PutString(provenance.finished);
  writer.PutU64(provenance.seeds.size());
  for (std::uint64_t seed : provenance.seeds) writer.PutU64(seed);
}

Provenance DecodeProvenance(ByteReader& reader) {
  Provenance provenance;
  provenance.program_version = reader.GetString();
  provenance.git_revision = reader.GetString();
  provenance.build_type = reader.GetString();
  provenance.threads = static_cast<int>(reader.GetI64());
  provenance.mpi_ranks = static_cast<int>(reader.GetI64());
  provenance.host = reader.GetString();
  provenance.started = reader.GetString();
  provenance.finished = reader.GetString();
  provenance.seeds.resize(reader.GetCount(8));
  for (std::uint64_t& seed : provenance.seeds) seed = reader.GetU64();
  return provenance;
}

namespace {

void EncodeDoubles(const std::vector<double>& values, ByteWriter& writer) {
  writer.PutU64(values.size());
  for (double value : values) writer.PutF64(value);
}

std::vector<double> DecodeDoubles(ByteReader& reader) {
  std::vector<double> values(reader.GetCount(8));
  for (double& value : values) value = reader.GetF64();
  return values;
}

EvaluationStatus DecodeStatus(ByteReader& reader) {
  const std::uint32_t code = reader.GetU32();
  if (code > static_cast<std::uint32_t>(EvaluationStatus::kSkipped)) {
    throw StoreError("malformed journal record (status " + std::to_string(code) + ")");
  }
  return static_cast<EvaluationStatus>(code);
}

}  // namespace

void EncodeEvaluation(const EvaluationRecord& record, ByteWriter& writer) {
  writer.PutI64(record.index);
  writer.PutString(record.phase);
  EncodeDoubles(record.point, writer);
  writer.PutU64(record.labels.size());
  for (const std::string& label : record.labels) writer.PutString(label);
  writer.PutF64(record.objective);
  writer.PutF64(record.std_dev);
  writer.PutF64(record.std_error);
  writer.PutU32(static_cast<std::uint32_t>(record.status));
  writer.PutString(record.message);
  writer.PutF64(record.wall_seconds);
  writer.PutU64(record.replicates.size());
  for (const ReplicateResult& replicate : record.replicates) EncodeReplicate(replicate, writer);
  writer.PutString(record.resolved_parameters);  // journal format 3
}

EvaluationRecord DecodeEvaluation(ByteReader& reader) {
  EvaluationRecord record;
  record.index = reader.GetI64();
  record.phase = reader.GetString();
  record.point = DecodeDoubles(reader);
  record.labels.resize(reader.GetCount(8));
  for (std::string& label : record.labels) label = reader.GetString();
  record.objective = reader.GetF64();
  record.std_dev = reader.GetF64();
  record.std_error = reader.GetF64();
  record.status = DecodeStatus(reader);
  record.message = reader.GetString();
  record.wall_seconds = reader.GetF64();
  record.replicates.resize(reader.GetCount(8));
  for (ReplicateResult& replicate : record.replicates) replicate = DecodeReplicate(reader);
  // Format 3 appends the resolved parameters; a record of an older journal ends before them.
  if (!reader.AtEnd()) record.resolved_parameters = reader.GetString();
  return record;
}

void EncodeReplicate(const ReplicateResult& replicate, ByteWriter& writer) {
  writer.PutU64(replicate.seed);
  writer.PutF64(replicate.value);
  writer.PutU64(replicate.metrics.size());
  for (const auto& [name, value] : replicate.metrics) {
    writer.PutString(name);
    writer.PutF64(value);
  }
  writer.PutU64(replicate.series.size());
  for (const TimeSeries& series : replicate.series) {
    writer.PutString(series.name);
    writer.PutString(series.x_label);
    writer.PutString(series.y_label);
    EncodeDoubles(series.x, writer);
    EncodeDoubles(series.y, writer);
  }
  writer.PutF64(replicate.wall_seconds);
  writer.PutU32(static_cast<std::uint32_t>(replicate.status));
  writer.PutString(replicate.message);
}

ReplicateResult DecodeReplicate(ByteReader& reader) {
  ReplicateResult replicate;
  replicate.seed = reader.GetU64();
  replicate.value = reader.GetF64();
  const std::size_t metric_count = reader.GetCount(16);
  for (std::size_t i = 0; i < metric_count; ++i) {
    std::string name = reader.GetString();
    replicate.metrics[std::move(name)] = reader.GetF64();
  }
  replicate.series.resize(reader.GetCount(40));
  for (TimeSeries& series : replicate.series) {
    series.name = reader.GetString();
    series.x_label = reader.GetString();
    series.y_label = reader.GetString();
    series.x = DecodeDoubles(reader);
    series.y = DecodeDoubles(reader);
  }
  replicate.wall_seconds = reader.GetF64();
  replicate.status = DecodeStatus(reader);
  replicate.message = reader.GetString();
  return replicate;
}

}  // namespace interlock

namespace interlock {
namespace {

constexpr const char* kJournalFormat = "interlock-journal";
// 2 added the kReplicate record, 3 the evaluation's resolved parameters (at the end of its
// record); a journal of an earlier version is read (and resumed) as it is.
constexpr std::uint32_t kJournalFormatVersion = 3;

}  // namespace

std::string EncodeJournalHeader(const StoreContents& contents) {
  ByteWriter writer;
  writer.PutString(kJournalFormat);
  writer.PutU32(kJournalFormatVersion);
  writer.PutString(contents.config_sha256);
  writer.PutString(contents.study_name);
  writer.PutString(contents.config_text);
  return std::move(writer.bytes());
}

std::string EncodeSession(const Provenance& provenance) {
  ByteWriter writer;
  EncodeProvenance(provenance, writer);
  return std::move(writer.bytes());
}

std::string EncodeEvaluation(const EvaluationRecord& record) {
  ByteWriter writer;
  EncodeEvaluation(record, writer);
  return std::move(writer.bytes());
}

std::string EncodeFinishedReplicate(const FinishedReplicate& finished) {
  ByteWriter writer;
  writer.PutString(finished.evaluation_key);
  writer.PutU64(finished.replicate);
  EncodeReplicate(finished.result, writer);
  return std::move(writer.bytes());
}

std::string EncodeBest(std::int64_t best_index) {
  ByteWriter writer;
  writer.PutI64(best_index);
  return std::move(writer.bytes());
}

std::string EncodeFinish(const std::string& finished_time) {
  ByteWriter writer;
  writer.PutString(finished_time);
  return std::move(writer.bytes());
}

std::vector<JournalRecord> JournalRecordsOf(const StoreContents& contents) {
  std::vector<JournalRecord> records;
  records.push_back({JournalRecordType::kHeader, EncodeJournalHeader(contents)});
  for (const Provenance& session : contents.sessions) {
    records.push_back({JournalRecordType::kSession, EncodeSession(session)});
  }
  for (const EvaluationRecord& record : contents.evaluations) {
    records.push_back({JournalRecordType::kEvaluation, EncodeEvaluation(record)});
  }
  for (const FinishedReplicate& finished : contents.finished_replicates) {
    records.push_back({JournalRecordType::kReplicate, EncodeFinishedReplicate(finished)});
  }
  if (contents.best_index >= 0) {
    records.push_back({JournalRecordType::kBest, EncodeBest(contents.best_index)});
  }
  if (!contents.finished.empty()) {
    records.push_back({JournalRecordType::kFinish, EncodeFinish(contents.finished)});
  }
  return records;
}

StoreContents ReplayJournal(const JournalScan& scan, const std::string& path) {
  StoreContents contents;
  for (std::size_t i = 0; i < scan.records.size(); ++i) {
    const JournalRecord& record = scan.records[i];
    try {
      ByteReader reader(record.payload);
      switch (record.type) {
        case JournalRecordType::kHeader: {
          if (i != 0) throw StoreError("a second header record");
          const std::string format = reader.GetString();
          const std::uint32_t version = reader.GetU32();
          if (format != kJournalFormat) throw StoreError("format '" + format + "'");
          if (version > kJournalFormatVersion) {
            throw StoreError("journal format version " + std::to_string(version) +
                             " (written by a newer Interlock?)");
          }
          contents.config_sha256 = reader.GetString();
          contents.study_name = reader.GetString();
          contents.config_text = reader.GetString();
          break;
        }
        case JournalRecordType::kSession:
          contents.sessions.push_back(DecodeProvenance(reader));
          contents.finished.clear();
          break;
        case JournalRecordType::kEvaluation: {
          EvaluationRecord evaluation = DecodeEvaluation(reader);
          if (evaluation.index != static_cast<std::int64_t>(contents.evaluations.size())) {
            throw StoreError("evaluation index " + std::to_string(evaluation.index) + " where " +
                             std::to_string(contents.evaluations.size()) + " was expected");
          }
          contents.evaluations.push_back(std::move(evaluation));
          contents.finished.clear();
          break;
        }
        case JournalRecordType::kBest: {
          const std::int64_t best = reader.GetI64();
          if (best < -1 || best >= static_cast<std::int64_t>(contents.evaluations.size())) {
            throw StoreError("best index " + std::to_string(best) + " out of range");
          }
          contents.best_index = best;
          break;
        }
        case JournalRecordType::kFinish:
          contents.finished = reader.GetString();
          break;
        case JournalRecordType::kReplicate: {
          FinishedReplicate finished;
          finished.evaluation_key = reader.GetString();
          finished.replicate = reader.GetU64();
          finished.result = DecodeReplicate(reader);
          contents.finished_replicates.push_back(std::move(finished));
          break;
        }
      }
      if (!reader.AtEnd()) throw StoreError("trailing bytes");
    } catch (const StoreError& error) {
      throw StoreError(path + " is damaged: record " + std::to_string(i) + ": " + error.what());
    }
  }
  DropStoredReplicates(contents);
  return contents;
}

void DropStoredReplicates(StoreContents& contents) {
  std::unordered_set<std::string> stored;
  for (const EvaluationRecord& evaluation : contents.evaluations) stored.insert(evaluation.Key());
  std::erase_if(contents.finished_replicates, [&](const FinishedReplicate& finished) {
    return stored.contains(finished.evaluation_key);
  });
}

}  // namespace interlock
