// Result store: SHA-256, keys and replicate summaries; HDF5 round trip of every field; resume;
// the kCreate/kResume/kForce rules; foreign, damaged and truncated files; full disk; and
// processes killed with SIGKILL at random moments while appending.
#include "study/store/result_store.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "study/store/sha256.h"

namespace interlock {
namespace {

namespace fs = std::filesystem;

constexpr const char* kConfig = R"({"study": "unit", "design": {"x": [0, 1]}})";
constexpr const char* kOtherConfig = R"({"study": "other", "design": {"x": [0, 2]}})";

// A fresh directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "interlock-store-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string path() const { return path_.string(); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

Provenance MakeProvenance(const std::string& started = "2026-01-02T03:04:05Z") {
  Provenance provenance;
  provenance.program_version = "0.1.0";
  provenance.git_revision = "abc1234";
  provenance.build_type = "Release";
  provenance.threads = 8;
  provenance.mpi_ranks = 2;
  provenance.host = "node-17";
  provenance.started = started;
  provenance.seeds = {1, 2, std::numeric_limits<std::uint64_t>::max()};
  return provenance;
}

// Deterministic content from the index, so that a reader can check any record it finds.
EvaluationRecord MakeRecord(std::int64_t i, std::size_t series_rows = 4, int replicates = 2) {
  EvaluationRecord record;
  record.phase = i % 3 == 0 ? "design" : "search";
  record.point = {0.1 * static_cast<double>(i), 1.0 / (1.0 + static_cast<double>(i)), -0.0};
  record.labels = {"", "", i % 2 == 0 ? "BM50" : "BM70"};
  for (int r = 0; r < replicates; ++r) {
    ReplicateResult replicate;
    replicate.seed = 1000 + static_cast<std::uint64_t>(r);
    replicate.value = std::sin(static_cast<double>(i) + r);
    replicate.metrics = {{"rut_mm", 1.5 * static_cast<double>(i) + r}, {"cycles", 100.0 + r}};
    replicate.wall_seconds = 0.25 * r;
    replicate.status = (i % 7 == 3 && r == 1) ? EvaluationStatus::kFailed : EvaluationStatus::kOk;
    replicate.message =
        replicate.status == EvaluationStatus::kOk ? "" : "overlap anomaly at step 12";
    if (series_rows > 0) {
      TimeSeries series;
      series.name = "rut_vs_cycle";
      series.x_label = "cycle";
      series.y_label = "rut [m]";
      for (std::size_t k = 0; k < series_rows; ++k) {
        series.x.push_back(static_cast<double>(k));
        series.y.push_back(1e-3 * static_cast<double>(i) + 1e-6 * static_cast<double>(k * k));
      }
      replicate.series.push_back(series);
      series.name = "force/extension";  // a name HDF5 cannot use as a link name
      replicate.series.push_back(series);
    }
    record.replicates.push_back(replicate);
  }
  SummarizeReplicates(record);
  record.wall_seconds = 0.5 + static_cast<double>(i);
  // Every other record keeps no options, as a record of a store written before they were kept.
  if (i % 2 == 0) {
    record.resolved_parameters =
        R"({"fines_mass_fraction":0.4,"geogrid":{"product":"TX190L"},"seed_index":)" +
        std::to_string(i) + "}";
  }
  return record;
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool SameDoubles(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

// "" when equal (doubles bit for bit), else the first difference.
std::string Difference(const EvaluationRecord& a, const EvaluationRecord& b) {
  std::ostringstream out;
  if (a.index != b.index)
    out << "index " << a.index << " vs " << b.index;
  else if (a.phase != b.phase)
    out << "phase";
  else if (!SameDoubles(a.point, b.point))
    out << "point";
  else if (a.labels != b.labels)
    out << "labels";
  else if (!SameBits(a.objective, b.objective))
    out << "objective";
  else if (!SameBits(a.std_dev, b.std_dev))
    out << "std_dev";
  else if (!SameBits(a.std_error, b.std_error))
    out << "std_error";
  else if (a.status != b.status)
    out << "status";
  else if (a.message != b.message)
    out << "message";
  else if (!SameBits(a.wall_seconds, b.wall_seconds))
    out << "wall_seconds";
  else if (a.resolved_parameters != b.resolved_parameters)
    out << "resolved_parameters";
  else if (a.replicates.size() != b.replicates.size())
    out << "replicate count";
  else {
    for (std::size_t r = 0; r < a.replicates.size() && out.str().empty(); ++r) {
      const ReplicateResult& x = a.replicates[r];
      const ReplicateResult& y = b.replicates[r];
      if (x.seed != y.seed)
        out << "replicate " << r << " seed";
      else if (!SameBits(x.value, y.value))
        out << "replicate " << r << " value";
      else if (x.metrics.size() != y.metrics.size())
        out << "replicate " << r << " metrics";
      else if (!SameBits(x.wall_seconds, y.wall_seconds))
        out << "replicate " << r << " wall";
      else if (x.status != y.status)
        out << "replicate " << r << " status";
      else if (x.message != y.message)
        out << "replicate " << r << " message";
      else if (x.series.size() != y.series.size())
        out << "replicate " << r << " series count";
      else {
        for (const auto& [name, value] : x.metrics) {
          const auto found = y.metrics.find(name);
          if (found == y.metrics.end() || !SameBits(found->second, value)) {
            out << "replicate " << r << " metric " << name;
            break;
          }
        }
        for (std::size_t s = 0; s < x.series.size() && out.str().empty(); ++s) {
          const TimeSeries& p = x.series[s];
          const TimeSeries& q = y.series[s];
          if (p.name != q.name || p.x_label != q.x_label || p.y_label != q.y_label ||
              !SameDoubles(p.x, q.x) || !SameDoubles(p.y, q.y)) {
            out << "replicate " << r << " series " << s << " ('" << p.name << "' vs '" << q.name
                << "')";
          }
        }
      }
    }
  }
  return out.str();
}

void ExpectSameProvenance(const Provenance& a, const Provenance& b) {
  EXPECT_EQ(a.program_version, b.program_version);
  EXPECT_EQ(a.git_revision, b.git_revision);
  EXPECT_EQ(a.build_type, b.build_type);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.mpi_ranks, b.mpi_ranks);
  EXPECT_EQ(a.host, b.host);
  EXPECT_EQ(a.started, b.started);
  EXPECT_EQ(a.finished, b.finished);
  EXPECT_EQ(a.seeds, b.seeds);
}

std::unique_ptr<ResultStore> OpenStore(const std::string& directory, OpenMode mode,
                                       const std::string& config = kConfig,
                                       const StoreOptions& options = {}) {
  return ResultStore::Open(directory, config, "unit study", MakeProvenance(), mode, options);
}

// Message of the StoreError `call` throws ("" if it throws none; other exceptions fail).
template <typename Call>
std::string StoreErrorOf(Call call) {
  try {
    call();
  } catch (const StoreError& error) {
    return error.what();
  }
  return "";
}

// A copy of DIR/results.h5 alone in a new directory, so that reading it cannot use the journal.
std::string CopyStoreFileAlone(const std::string& store_path, const TempDir& into) {
  const std::string copy = into / "results.h5";
  fs::copy_file(store_path, copy, fs::copy_options::overwrite_existing);
  return copy;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(Sha256, MatchesFips180Vectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // 55 and 56 bytes: the padding spills into a second block from 56 on.
  EXPECT_EQ(Sha256Hex(std::string(55, 'a')),
            "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(Sha256Hex(std::string(56, 'a')),
            "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
}

TEST(EvaluationRecord, KeyIsBitExactAndIncludesSeeds) {
  EvaluationRecord a = MakeRecord(5);
  EvaluationRecord b = MakeRecord(5);
  EXPECT_EQ(a.Key(), b.Key());
  b.point[0] = std::nextafter(b.point[0], 1e9);
  EXPECT_NE(a.Key(), b.Key());
  b = a;
  b.point[2] = 0.0;  // a.point[2] is -0.0
  EXPECT_NE(a.Key(), b.Key());
  b = a;
  b.replicates[1].seed = 7;
  EXPECT_NE(a.Key(), b.Key());
  b = a;
  b.objective = 42.0;  // results do not enter the key
  b.labels[2] = "other";
  EXPECT_EQ(a.Key(), b.Key());
  EvaluationRecord one;
  one.point = {1.0};
  one.replicates.resize(1);
  one.replicates[0].seed = 255;
  EXPECT_EQ(one.Key(), "p:3ff0000000000000;s:ff");
}

TEST(EvaluationRecord, SummarizeUsesSucceededReplicates) {
  EvaluationRecord record;
  for (double value : {1.0, 2.0, 3.0, 100.0}) {
    ReplicateResult replicate;
    replicate.value = value;
    replicate.status = value == 100.0 ? EvaluationStatus::kFailed : EvaluationStatus::kOk;
    record.replicates.push_back(replicate);
  }
  SummarizeReplicates(record);
  EXPECT_EQ(record.status, EvaluationStatus::kOk);
  EXPECT_DOUBLE_EQ(record.objective, 2.0);
  EXPECT_DOUBLE_EQ(record.std_dev, 1.0);
  EXPECT_DOUBLE_EQ(record.std_error, 1.0 / std::sqrt(3.0));

  EvaluationRecord single;
  single.replicates.resize(1);
  single.replicates[0].value = 4.5;
  SummarizeReplicates(single);
  EXPECT_EQ(single.status, EvaluationStatus::kOk);
  EXPECT_EQ(single.objective, 4.5);
  EXPECT_EQ(single.std_dev, 0.0);
  EXPECT_EQ(single.std_error, 0.0);

  EvaluationRecord failed;
  failed.replicates.resize(2);
  for (ReplicateResult& replicate : failed.replicates) {
    replicate.status = EvaluationStatus::kFailed;
    replicate.message = "runaway body 3";
  }
  SummarizeReplicates(failed);
  EXPECT_EQ(failed.status, EvaluationStatus::kFailed);
  EXPECT_TRUE(std::isnan(failed.objective));
  EXPECT_NE(failed.message.find("runaway body 3"), std::string::npos) << failed.message;
}

TEST(ResultStore, RoundTripsEveryField) {
  TempDir dir;
  std::vector<EvaluationRecord> written;
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    written.push_back(store->Append(MakeRecord(0)));
    written.push_back(store->Append(MakeRecord(1, 5000, 3)));  // compressed series
    EvaluationRecord empty;  // no point, no replicates: failed, NaN objective
    SummarizeReplicates(empty);
    written.push_back(store->Append(empty));
    written.push_back(store->Append(MakeRecord(3)));  // a failed replicate
    store->SetBest(1);
    store->Finish("2026-01-02T04:00:00Z");
    EXPECT_TRUE(store->finished());
    EXPECT_EQ(store->last_checkpoint_error(), "");
  }
  ASSERT_EQ(written[2].status, EvaluationStatus::kFailed);
  ASSERT_EQ(written[3].replicates[1].status, EvaluationStatus::kFailed);

  TempDir alone;
  const std::string copy = CopyStoreFileAlone(dir / "results.h5", alone);
  // From the journal (beside results.h5) and from results.h5 alone: the same store.
  for (const std::string& path : {dir.path(), copy}) {
    SCOPED_TRACE(path);
    auto store = ResultStore::OpenReadOnly(path);
    ASSERT_EQ(store->evaluations().size(), written.size());
    for (std::size_t i = 0; i < written.size(); ++i) {
      EXPECT_EQ(Difference(store->evaluations()[i], written[i]), "") << "evaluation " << i;
      EXPECT_EQ(store->evaluations()[i].index, static_cast<std::int64_t>(i));
    }
    EXPECT_EQ(store->config_text(), kConfig);
    EXPECT_EQ(store->config_sha256(), Sha256Hex(kConfig));
    EXPECT_EQ(store->study_name(), "unit study");
    EXPECT_EQ(store->best_index(), 1);
    EXPECT_TRUE(store->finished());
    Provenance expected = MakeProvenance();
    expected.finished = "2026-01-02T04:00:00Z";
    ExpectSameProvenance(store->provenance(), expected);
    ASSERT_EQ(store->sessions().size(), 1u);
    EXPECT_EQ(store->sessions()[0].host, "node-17");
    EXPECT_THROW(store->Append(MakeRecord(9)), StoreError);
  }
}

TEST(ResultStore, ResumeReturnsTheSameRecordsAndContinues) {
  TempDir dir;
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    for (int i = 0; i < 5; ++i) store->Append(MakeRecord(i));
    store->SetBest(2);
  }
  {
    auto store = ResultStore::Open(dir.path(), kConfig, "unit study",
                                   MakeProvenance("2026-02-01T00:00:00Z"), OpenMode::kResume);
    ASSERT_EQ(store->evaluations().size(), 5u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(Difference(store->evaluations()[i],
                           [&] {
                             EvaluationRecord r = MakeRecord(i);
                             r.index = i;
                             return r;
                           }()),
                "");
    }
    EXPECT_EQ(store->best_index(), 2);
    EXPECT_FALSE(store->finished());
    const EvaluationRecord& appended = store->Append(MakeRecord(5));
    EXPECT_EQ(appended.index, 5);
    ASSERT_EQ(store->sessions().size(), 2u);
    EXPECT_EQ(store->provenance().started, "2026-01-02T03:04:05Z");  // the first session's
    EXPECT_EQ(store->sessions()[1].started, "2026-02-01T00:00:00Z");
    store->Finish("2026-02-01T01:00:00Z");
  }
  // results.h5 alone (journal deleted) resumes too, and the journal is rebuilt from it.
  fs::remove(dir / "results.journal");
  {
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    ASSERT_EQ(store->evaluations().size(), 6u);
    EXPECT_EQ(store->sessions().size(), 3u);
    store->Append(MakeRecord(6));
  }
  auto store = OpenStore(dir.path(), OpenMode::kResume);
  ASSERT_EQ(store->evaluations().size(), 7u);
  EXPECT_EQ(store->evaluations()[6].index, 6);
}

TEST(ResultStore, FindsByKey) {
  TempDir dir;
  auto store = OpenStore(dir.path(), OpenMode::kCreate);
  for (int i = 0; i < 20; ++i) store->Append(MakeRecord(i));
  const std::string key = MakeRecord(13).Key();
  const EvaluationRecord* found = store->Find(key);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->index, 13);
  EvaluationRecord other = MakeRecord(13);
  other.replicates[0].seed = 99;
  EXPECT_EQ(store->Find(other.Key()), nullptr);
  store.reset();
  auto resumed = OpenStore(dir.path(), OpenMode::kResume);
  ASSERT_NE(resumed->Find(key), nullptr);
  EXPECT_EQ(resumed->Find(key)->index, 13);
}

// A replicate that finished before the rest of its evaluation is durable on its own: a reopened
// store (kill, resume) still has it, bit for bit, until its evaluation is stored whole, and
// kForce forgets it.
TEST(ResultStore, AFinishedReplicateIsKeptUntilItsEvaluationIsStored) {
  TempDir dir;
  const EvaluationRecord whole = MakeRecord(4, 6, 3);
  const std::string key = whole.Key();
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    store->Append(MakeRecord(0));
    store->AppendReplicate({key, 2, whole.replicates[2]});
    EXPECT_NE(store->FindReplicate(key, 2), nullptr);
    EXPECT_EQ(store->FindReplicate(key, 1), nullptr);
    EXPECT_EQ(store->FindReplicate(MakeRecord(0).Key(), 2), nullptr);
  }
  {
    // Read-only (a report of a running study) and resumed both see it.
    EXPECT_NE(ResultStore::OpenReadOnly(dir.path())->FindReplicate(key, 2), nullptr);
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    const ReplicateResult* kept = store->FindReplicate(key, 2);
    ASSERT_NE(kept, nullptr);
    EvaluationRecord a, b;
    a.replicates = {*kept};
    b.replicates = {whole.replicates[2]};
    EXPECT_EQ(Difference(a, b), "");
    EXPECT_EQ(store->evaluations().size(), 1u);  // results.h5 holds whole evaluations only
    store->Append(whole);
    EXPECT_EQ(store->FindReplicate(key, 2), nullptr);
  }
  {
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    EXPECT_EQ(store->FindReplicate(key, 2), nullptr);  // its evaluation is stored
    ASSERT_EQ(store->evaluations().size(), 2u);
    store->AppendReplicate({MakeRecord(7).Key(), 0, MakeRecord(7).replicates[0]});
  }
  ASSERT_NE(OpenStore(dir.path(), OpenMode::kResume)->FindReplicate(MakeRecord(7).Key(), 0),
            nullptr);
  EXPECT_EQ(OpenStore(dir.path(), OpenMode::kForce)->FindReplicate(MakeRecord(7).Key(), 0),
            nullptr);
}

TEST(ResultStore, OpenModesCreateResumeForce) {
  TempDir dir;
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    store->Append(MakeRecord(0));
    // One writer per study: a second store on the same directory is refused while this lives.
    EXPECT_NE(StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume); }).find("in use"),
              std::string::npos);
  }
  EXPECT_TRUE(ResultStore::Exists(dir.path()));
  const std::string create_error = StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kCreate); });
  EXPECT_NE(create_error.find("use --resume or --force"), std::string::npos) << create_error;
  EXPECT_NE(create_error.find(dir.path()), std::string::npos) << create_error;

  const std::string resume_error =
      StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume, kOtherConfig); });
  EXPECT_NE(resume_error.find("holds another study's results"), std::string::npos) << resume_error;
  EXPECT_EQ(OpenStore(dir.path(), OpenMode::kResume)->evaluations().size(), 1u);

  {
    auto store = OpenStore(dir.path(), OpenMode::kForce, kOtherConfig);
    EXPECT_EQ(store->evaluations().size(), 0u);
    EXPECT_EQ(store->config_text(), kOtherConfig);
    store->Append(MakeRecord(1));
  }
  auto store = OpenStore(dir.path(), OpenMode::kResume, kOtherConfig);
  EXPECT_EQ(store->evaluations().size(), 1u);
  store.reset();

  // kResume where nothing is stored yet starts the study.
  TempDir empty;
  EXPECT_FALSE(ResultStore::Exists(empty.path()));
  EXPECT_EQ(OpenStore(empty / "new/sub", OpenMode::kResume)->evaluations().size(), 0u);
  EXPECT_TRUE(ResultStore::Exists(empty / "new/sub"));
}

// Writes an HDF5 file that is not an Interlock store: no 'format' attribute, or another one.
void WriteForeignHdf5(const std::string& path, const char* format) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t group = H5Gcreate2(file, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(group);
  if (format != nullptr) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(file, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, type, &format);
    H5Aclose(attribute);
    H5Sclose(space);
    H5Tclose(type);
  }
  H5Fclose(file);
}

TEST(ResultStore, RefusesForeignAndDamagedFiles) {
  TempDir good;
  {
    auto store = OpenStore(good.path(), OpenMode::kCreate);
    for (int i = 0; i < 10; ++i) store->Append(MakeRecord(i, 200));
    store->Finish("2026-01-02T05:00:00Z");
  }
  const std::string bytes = ReadFile(good / "results.h5");
  ASSERT_GT(bytes.size(), 4096u);

  struct Case {
    const char* name;
    std::function<void(const std::string&)> make;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"text", [](const std::string& p) { WriteFile(p, "hello, not HDF5\n"); }, "not an HDF5 file"},
      {"empty", [](const std::string& p) { WriteFile(p, ""); }, ""},
      {"no format", [](const std::string& p) { WriteForeignHdf5(p, nullptr); }, "no 'format'"},
      {"other format", [](const std::string& p) { WriteForeignHdf5(p, "netcdf"); }, "'netcdf'"},
      {"truncated", [&](const std::string& p) { WriteFile(p, bytes.substr(0, bytes.size() / 2)); },
       "truncated"},
      {"seal",
       [&](const std::string& p) {
         std::string damaged = bytes;
         damaged[9] ^= 1;
         WriteFile(p, damaged);
       },
       "seal"},
      {"superblock",
       [&](const std::string& p) {
         std::string damaged = bytes;
         for (std::size_t i = 520; i < 560; ++i) damaged[i] = static_cast<char>(0x5a ^ i);
         WriteFile(p, damaged);
       },
       "CRC-32"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    const std::string path = dir / "results.h5";
    c.make(path);
    const std::string read_error = StoreErrorOf([&] { ResultStore::OpenReadOnly(path); });
    EXPECT_NE(read_error, "");
    EXPECT_NE(read_error.find(path), std::string::npos) << read_error;
    EXPECT_NE(read_error.find(c.expected), std::string::npos) << read_error;
    // Neither resumed nor silently replaced...
    EXPECT_NE(StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume); }), "");
    EXPECT_NE(StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kCreate); }), "");
    // ...but --force replaces it.
    EXPECT_EQ(OpenStore(dir.path(), OpenMode::kForce)->evaluations().size(), 0u);
  }

  // A foreign results.h5 beside a good journal is not overwritten by kResume.
  WriteForeignHdf5(good / "results.h5", nullptr);
  const std::string beside = StoreErrorOf([&] { OpenStore(good.path(), OpenMode::kResume); });
  EXPECT_NE(beside.find("rebuild it from"), std::string::npos) << beside;
  fs::remove(good / "results.h5");  // as the message says: then it is rebuilt from the journal
  EXPECT_EQ(OpenStore(good.path(), OpenMode::kResume)->evaluations().size(), 10u);
  EXPECT_EQ(ResultStore::OpenReadOnly(good / "results.h5")->evaluations().size(), 10u);
}

// Random damage anywhere in the file: StoreError or a read of the original content, never a crash
// or wrong data (each case runs in a child process, so that a crash inside HDF5 shows up as a
// failure here: HDF5 1.10 alone segfaults on some of these files).
TEST(ResultStore, SurvivesRandomDamageWithoutCrashing) {
  TempDir good;
  {
    auto store = OpenStore(good.path(), OpenMode::kCreate);
    for (int i = 0; i < 6; ++i) store->Append(MakeRecord(i, 50));
  }
  const std::string bytes = ReadFile(good / "results.h5");
  std::mt19937_64 random(12345);
  int refused = 0;
  for (int trial = 0; trial < 40; ++trial) {
    TempDir dir;
    std::string damaged = bytes;
    const std::size_t at = random() % (damaged.size() - 64);
    for (std::size_t i = 0; i < 64; ++i) damaged[at + i] = static_cast<char>(random());
    WriteFile(dir / "results.h5", damaged);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      int code = 0;
      try {
        // Read without a crash: then it must be the original content (the damage hit bytes
        // that hold nothing, such as the unused part of the seal's block).
        auto store = ResultStore::OpenReadOnly(dir / "results.h5");
        if (store->evaluations().size() != 6) code = 3;
        for (std::int64_t i = 0; i < 6 && code == 0; ++i) {
          EvaluationRecord expected = MakeRecord(i, 50);
          expected.index = i;
          if (!Difference(store->evaluations()[static_cast<std::size_t>(i)], expected).empty()) {
            code = 3;
          }
        }
      } catch (const StoreError&) {
        code = 1;
      } catch (...) {
        code = 2;
      }
      _exit(code);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "reading a file damaged at byte " << at
                                   << " killed the reader with signal " << WTERMSIG(status);
    ASSERT_NE(WEXITSTATUS(status), 2) << "damage at byte " << at << " threw a non-StoreError";
    ASSERT_NE(WEXITSTATUS(status), 3) << "damage at byte " << at << " was read as valid data";
    refused += WEXITSTATUS(status) == 1;
  }
  std::cout << "[ store    ] random damage: " << refused << " of 40 damaged files refused, the "
            << "rest read back unchanged\n";
}

TEST(ResultStore, JournalTornTailIsIgnoredAndDamageIsRefused) {
  TempDir dir;
  std::uintmax_t size_two = 0;
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    store->Append(MakeRecord(0));
    store->Append(MakeRecord(1));
    size_two = fs::file_size(dir / "results.journal");
    store->Append(MakeRecord(2));
  }
  const std::uintmax_t size_three = fs::file_size(dir / "results.journal");
  const std::string journal = ReadFile(dir / "results.journal");
  // Every possible tear of the third record: two records survive, and appending continues.
  for (std::uintmax_t cut : {size_two + 1, size_two + 19, size_two + 23, size_two + 24,
                             (size_two + size_three) / 2, size_three - 1}) {
    SCOPED_TRACE(cut);
    // The journal alone (results.h5 beside it would hold the longer history: next test).
    fs::remove(dir / "results.h5");
    WriteFile(dir / "results.journal", journal.substr(0, cut));
    EXPECT_EQ(ResultStore::OpenReadOnly(dir.path())->evaluations().size(), 2u);
    {
      auto store = OpenStore(dir.path(), OpenMode::kResume);
      ASSERT_EQ(store->evaluations().size(), 2u);
      EXPECT_EQ(store->Append(MakeRecord(2)).index, 2);
    }
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    ASSERT_EQ(store->evaluations().size(), 3u);
    EXPECT_EQ(Difference(store->evaluations()[2],
                         [] {
                           EvaluationRecord r = MakeRecord(2);
                           r.index = 2;
                           return r;
                         }()),
              "");
  }
  // A zero-filled tail (power loss before the data reached the disk) is a torn tail too.
  fs::remove(dir / "results.h5");
  WriteFile(dir / "results.journal", journal.substr(0, size_two) + std::string(300, '\0'));
  EXPECT_EQ(OpenStore(dir.path(), OpenMode::kResume)->evaluations().size(), 2u);
  // Damage before the last record is refused, not skipped: records after it would be lost.
  std::string damaged = journal;
  damaged[size_two - 10] ^= 0x40;
  WriteFile(dir / "results.journal", damaged);
  const std::string error = StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume); });
  EXPECT_NE(error.find("results.journal is damaged"), std::string::npos) << error;
  // A damaged length field is caught by the header's own CRC, not taken for a torn last record
  // (which would silently cut off everything after it).
  damaged = journal;
  damaged[size_two + 14] ^= 0x01;  // the third record's length, now far past the end
  WriteFile(dir / "results.journal", damaged);
  EXPECT_NE(StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume); }).find("is damaged"),
            std::string::npos);
  WriteFile(dir / "results.journal", "garbage that is no journal at all, long enough to parse");
  EXPECT_NE(StoreErrorOf([&] {
              OpenStore(dir.path(), OpenMode::kResume);
            }).find("not an Interlock result journal"),
            std::string::npos);
}

// A journal cut short (by hand, by a tool, by a full disk's repair) while results.h5 holds the
// longer history: the longer history wins, for reading and for resuming, and the journal is
// rebuilt from results.h5 -- never a silent roll-back to the shorter one.
TEST(ResultStore, AShortJournalNeverRollsBackTheLongerResultsH5) {
  TempDir dir;
  std::vector<std::uintmax_t> sizes;  // journal size after each evaluation
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    for (int i = 0; i < 10; ++i) {
      store->Append(MakeRecord(i));
      sizes.push_back(fs::file_size(dir / "results.journal"));
    }
    store->Finish("2026-01-02T05:00:00Z");
  }
  const std::string journal = ReadFile(dir / "results.journal");
  const std::string results = ReadFile(dir / "results.h5");
  // At a record boundary, inside a record, inside the header record, and empty.
  for (const std::uintmax_t cut : {sizes[3], sizes[3] + 30, std::uintmax_t{40}, std::uintmax_t{10},
                                   std::uintmax_t{0}}) {
    SCOPED_TRACE(cut);
    WriteFile(dir / "results.h5", results);
    WriteFile(dir / "results.journal", journal.substr(0, cut));
    {
      const auto read = ResultStore::OpenReadOnly(dir.path());
      EXPECT_EQ(read->evaluations().size(), 10u);
      EXPECT_TRUE(read->finished());
      EXPECT_NE(read->open_note().find("10 evaluations"), std::string::npos) << read->open_note();
      EXPECT_NE(read->open_note().find("results.journal"), std::string::npos);
    }
    {
      auto store = OpenStore(dir.path(), OpenMode::kResume);
      ASSERT_EQ(store->evaluations().size(), 10u);
      EXPECT_NE(store->open_note().find("rebuilt it from"), std::string::npos)
          << store->open_note();
      EXPECT_EQ(Difference(store->evaluations()[9],
                           [] {
                             EvaluationRecord r = MakeRecord(9);
                             r.index = 9;
                             return r;
                           }()),
                "");
      EXPECT_EQ(store->Append(MakeRecord(10)).index, 10);
    }
    // The rebuilt journal holds everything on its own.
    fs::remove(dir / "results.h5");
    const auto alone = ResultStore::OpenReadOnly(dir.path());
    EXPECT_EQ(alone->evaluations().size(), 11u);
    EXPECT_EQ(alone->open_note(), "");
  }

  // A journal whose history is not a prefix of results.h5's (another run of the same config):
  // neither file is taken over the other, and the message says which holds what.
  TempDir other;
  {
    auto store = OpenStore(other.path(), OpenMode::kCreate);
    store->Append(MakeRecord(50));
  }
  WriteFile(dir / "results.h5", results);
  fs::copy_file(other / "results.journal", dir / "results.journal",
                fs::copy_options::overwrite_existing);
  const std::string error = StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume); });
  EXPECT_NE(error.find("disagree at evaluation 0"), std::string::npos) << error;
  EXPECT_NE(error.find("results.h5 (10 evaluations)"), std::string::npos) << error;
  EXPECT_NE(error.find("results.journal (1 evaluation)"), std::string::npos) << error;
  EXPECT_EQ(ReadFile(dir / "results.h5"), results);  // nothing was overwritten
}

// A study is its config's content: whitespace and key order do not make another study (existing
// stores, which record the hash of the verbatim text, stay resumable), a changed value does, and
// the refusal names the JSON pointer that changed and what --force would do.
TEST(ResultStore, ResumeComparesConfigsByContentAndNamesWhatChanged) {
  TempDir dir;
  OpenStore(dir.path(), OpenMode::kCreate)->Append(MakeRecord(0));
  const std::string reformatted = "{\n  \"design\": {\"x\": [0,   1]},\n  \"study\": \"unit\"\n}\n";
  {
    auto store = OpenStore(dir.path(), OpenMode::kResume, reformatted);
    EXPECT_EQ(store->evaluations().size(), 1u);
    EXPECT_EQ(store->config_text(), kConfig);  // the study keeps the text it started with
  }
  const std::string changed = R"({"study": "unit", "design": {"x": [0, 3]}})";
  const std::string error = StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume, changed); });
  EXPECT_NE(error.find("/design/x/1: 1 -> 3"), std::string::npos) << error;
  EXPECT_NE(error.find("--force to discard"), std::string::npos) << error;
  EXPECT_NE(error.find("1 evaluation"), std::string::npos) << error;
  const std::string long_value = R"({"study": "unit", "design": {"x": [0, 1]}, "note": ")" +
                                 std::string(200, 'n') + "\"}";
  const std::string cut = StoreErrorOf([&] { OpenStore(dir.path(), OpenMode::kResume, long_value); });
  EXPECT_NE(cut.find("/note: (absent) -> \"nnn"), std::string::npos) << cut;
  EXPECT_LT(cut.size(), 400u) << cut;
}

TEST(ResultStore, UnwritableDirectoryIsAStoreError) {
  TempDir dir;
  WriteFile(dir / "plain-file", "x");
  const std::string error =
      StoreErrorOf([&] { OpenStore(dir / "plain-file/study", OpenMode::kCreate); });
  EXPECT_NE(error.find("plain-file"), std::string::npos) << error;
}

TEST(ResultStore, ReadOnlyDirectoryIsAStoreError) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  TempDir dir;
  fs::create_directories(dir / "locked");
  chmod((dir / "locked").c_str(), 0500);
  EXPECT_NE(StoreErrorOf([&] { OpenStore(dir / "locked", OpenMode::kCreate); }), "");
  chmod((dir / "locked").c_str(), 0700);
}

// A full disk, simulated with RLIMIT_FSIZE in a child: Append and Checkpoint fail with
// StoreError, and what was stored before is intact and resumable.
TEST(ResultStore, FullDiskFailsCleanlyAndKeepsWhatWasStored) {
  TempDir dir;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int code = 0;
    try {
      auto store = OpenStore(dir.path(), OpenMode::kCreate);
      for (int i = 0; i < 5; ++i) store->Append(MakeRecord(i));
      store->Checkpoint();
      signal(SIGXFSZ, SIG_IGN);
      const rlim_t limit = fs::file_size(dir / "results.journal") + 64;
      const rlimit limits{limit, limit};
      setrlimit(RLIMIT_FSIZE, &limits);
      try {
        store->Append(MakeRecord(5, 20000));  // far beyond the limit
        code |= 1;
      } catch (const StoreError& error) {
        if (std::string(error.what()).find("cannot append") == std::string::npos) code |= 2;
        // A file system's refusal, not the user's input: the CLI makes it exit status 1.
        if (dynamic_cast<const StoreIoError*>(&error) == nullptr) code |= 2;
      }
      if (store->evaluations().size() != 5) code |= 4;
      try {
        store->Checkpoint();  // results.h5.tmp cannot grow past the limit either
        code |= 8;
      } catch (const StoreError&) {
      }
    } catch (...) {
      code |= 16;
    }
    _exit(code);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << WTERMSIG(status);
  ASSERT_EQ(WEXITSTATUS(status), 0) << "failure bits " << WEXITSTATUS(status);
  EXPECT_FALSE(fs::exists(dir / "results.h5.tmp"));
  TempDir alone;
  EXPECT_EQ(ResultStore::OpenReadOnly(CopyStoreFileAlone(dir / "results.h5", alone))
                ->evaluations()
                .size(),
            5u);
  auto store = OpenStore(dir.path(), OpenMode::kResume);
  ASSERT_EQ(store->evaluations().size(), 5u);
  EXPECT_EQ(store->Append(MakeRecord(5)).index, 5);
}

// The crash test: children append in a loop and are killed with SIGKILL at random moments
// (often in the middle of a results.h5 checkpoint, which they write up to 40% of the time). After
// each kill the store holds exactly a prefix 0..n-1 of what was appended, and results.h5 is a
// complete store of a prefix no longer than that.
TEST(ResultStore, SurvivesKillNineAtRandomMoments) {
  TempDir dir;
  constexpr std::int64_t kTarget = 3000;
  StoreOptions eager;
  eager.checkpoint_interval_s = 0.02;
  eager.checkpoint_max_fraction = 0.4;
  std::mt19937 random(20261213);
  std::int64_t previous = 0;
  for (int round = 0; round < 6; ++round) {
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(ready[0]);
      try {
        auto store = OpenStore(dir.path(), OpenMode::kResume, kConfig, eager);
        const char byte = 'r';
        if (write(ready[1], &byte, 1) != 1) _exit(3);
        for (auto i = static_cast<std::int64_t>(store->evaluations().size()); i < kTarget; ++i) {
          store->Append(MakeRecord(i, 8, 1));
          // A stand-in for the work of an evaluation, so that kills land among the appends.
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
      } catch (...) {
        _exit(2);
      }
      _exit(0);
    }
    close(ready[1]);
    char byte = 0;
    const bool started = read(ready[0], &byte, 1) == 1;
    close(ready[0]);
    const int delay_ms = std::uniform_int_distribution<int>(2, 150)(random);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(started) << "round " << round << ": the child did not open the store (status "
                         << status << ")";
    ASSERT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) != 0)
        << "round " << round << ": the child failed with " << WEXITSTATUS(status);

    // results.h5 alone: a complete store, of a prefix.
    TempDir alone;
    std::size_t checkpointed = 0;
    {
      auto store = ResultStore::OpenReadOnly(CopyStoreFileAlone(dir / "results.h5", alone));
      checkpointed = store->evaluations().size();
    }
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    const auto& records = store->evaluations();
    const auto n = static_cast<std::int64_t>(records.size());
    std::cout << "[ store    ] kill -9 after " << delay_ms << " ms: " << n
              << " evaluations in the journal, " << checkpointed << " in results.h5\n";
    ASSERT_GE(n, previous) << "round " << round << ": finished evaluations were lost";
    ASSERT_LE(static_cast<std::int64_t>(checkpointed), n);
    std::set<std::string> keys;
    for (std::int64_t i = 0; i < n; ++i) {
      EvaluationRecord expected = MakeRecord(i, 8, 1);
      expected.index = i;
      ASSERT_EQ(Difference(records[static_cast<std::size_t>(i)], expected), "")
          << "round " << round << ", evaluation " << i;
      ASSERT_TRUE(keys.insert(records[static_cast<std::size_t>(i)].Key()).second)
          << "duplicate at " << i;
    }
    previous = n;
  }
  ASSERT_GT(previous, 0) << "the children never got an evaluation stored";
  // Appending goes on where the killed children stopped.
  {
    auto store = OpenStore(dir.path(), OpenMode::kResume);
    for (std::int64_t i = previous; i < previous + 10; ++i) {
      EXPECT_EQ(store->Append(MakeRecord(i, 8, 1)).index, i);
    }
    store->Finish("2026-01-03T00:00:00Z");
  }
  auto store = ResultStore::OpenReadOnly(dir / "results.h5");
  ASSERT_EQ(static_cast<std::int64_t>(store->evaluations().size()), previous + 10);
  EvaluationRecord last = MakeRecord(previous + 9, 8, 1);
  last.index = previous + 9;
  EXPECT_EQ(Difference(store->evaluations().back(), last), "");
}

TEST(ResultStore, ThousandAppendsAreFast) {
  TempDir dir;
  auto store = OpenStore(dir.path(), OpenMode::kCreate);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 1000; ++i) {
    EvaluationRecord record;
    record.phase = "search";
    record.point = {0.001 * i, 0.5};
    record.replicates.resize(1);
    record.replicates[0].seed = 1;
    record.replicates[0].value = 0.25 * i;
    record.replicates[0].metrics = {{"f", 0.25 * i}};
    SummarizeReplicates(record);
    store->Append(std::move(record));
  }
  const double append_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  store->Finish("2026-01-02T06:00:00Z");
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ store    ] 1,000 Append calls (synced journal, checkpoints): " << append_seconds
            << " s; with Finish (full results.h5): " << total_seconds << " s\n";
  RecordProperty("append_1000_seconds", std::to_string(append_seconds));
  EXPECT_LT(total_seconds, 30.0);
  EXPECT_EQ(ResultStore::OpenReadOnly(dir / "results.h5")->evaluations().size(), 1000u);
}

TEST(ResultStore, H5dumpReadsAFinishedStore) {
  if (std::system("command -v h5dump > /dev/null 2>&1") != 0) GTEST_SKIP() << "no h5dump";
  TempDir dir;
  {
    auto store = OpenStore(dir.path(), OpenMode::kCreate);
    store->Append(MakeRecord(0, 3000));
    store->Append(MakeRecord(1));
    store->SetBest(0);
    store->Finish("2026-01-02T07:00:00Z");
  }
  const std::string header = "h5dump -H '" + (dir / "results.h5") + "' > /dev/null";
  EXPECT_EQ(std::system(header.c_str()), 0);
  const std::string full = "h5dump '" + (dir / "results.h5") + "' > /dev/null";
  EXPECT_EQ(std::system(full.c_str()), 0);
}

}  // namespace
}  // namespace interlock
