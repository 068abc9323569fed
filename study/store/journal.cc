#include "study/store/journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <filesystem>
#include <utility>

#include "study/store/crc32.h"
#include "study/store/file_io.h"
#include "study/store/result_store.h"

namespace interlock {
namespace {

constexpr std::uint32_t kRecordMagic = 0x314a4c49;  // "ILJ1" read as little-endian bytes
constexpr std::size_t kRecordHeaderSize = 24;
constexpr std::uint32_t kMaxRecordType = static_cast<std::uint32_t>(JournalRecordType::kReplicate);

std::uint32_t LoadU32(const char* p) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= std::uint32_t{static_cast<unsigned char>(p[i])} << (8 * i);
  return value;
}

std::uint64_t LoadU64(const char* p) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= std::uint64_t{static_cast<unsigned char>(p[i])} << (8 * i);
  return value;
}

void StoreLe(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>(value >> (8 * i)));
}

bool AllZero(std::string_view bytes) {
  for (char c : bytes) {
    if (c != 0) return false;
  }
  return true;
}

}  // namespace

std::string FrameJournalRecord(JournalRecordType type, std::string_view payload) {
  std::string framed;
  framed.reserve(kRecordHeaderSize + payload.size());
  StoreLe(framed, kRecordMagic, 4);
  StoreLe(framed, static_cast<std::uint32_t>(type), 4);
  StoreLe(framed, payload.size(), 8);
  // The header has its own CRC, so that a damaged length is recognised before it is followed
  // (a length running past the end of the file would otherwise pass for a torn last record).
  StoreLe(framed, Crc32(std::string_view(framed).substr(4, 12)), 4);
  StoreLe(framed, Crc32(payload), 4);
  framed.append(payload);
  return framed;
}

JournalScan ScanJournal(const std::string& path, bool accept_cut_header) {
  const std::string bytes = ReadWholeFile(path);
  JournalScan scan;
  scan.file_size = bytes.size();
  std::size_t offset = 0;
  while (offset < bytes.size()) {
    const std::string_view rest = std::string_view(bytes).substr(offset);
    // A record cut short by the end of the file is a torn last write: stop, keep what precedes.
    if (rest.size() < kRecordHeaderSize) break;
    const std::uint32_t magic = LoadU32(rest.data());
    const std::uint32_t type = LoadU32(rest.data() + 4);
    const std::uint64_t length = LoadU64(rest.data() + 8);
    const bool header_valid = magic == kRecordMagic && type >= 1 && type <= kMaxRecordType &&
                              LoadU32(rest.data() + 16) == Crc32(rest.substr(4, 12));
    // A whole, valid header whose payload runs past the end of the file: a torn last write.
    if (header_valid && length > rest.size() - kRecordHeaderSize) break;
    const bool valid =
        header_valid && LoadU32(rest.data() + 20) == Crc32(rest.substr(kRecordHeaderSize, length));
    if (!valid) {
      // A power loss can leave the unsynced tail zero-filled; anything else is damage, and
      // silently dropping the records after it would lose finished evaluations.
      if (AllZero(rest)) break;
      if (offset == 0) {
        throw StoreError(path + " is not an Interlock result journal (bad first record)");
      }
      throw StoreError(path + " is damaged at byte " + std::to_string(offset) + " of " +
                       std::to_string(bytes.size()) + " (" + std::to_string(scan.records.size()) +
                       " whole records before it); move it away to resume from results.h5, or "
                       "use --force to start over");
    }
    scan.records.push_back(JournalRecord{static_cast<JournalRecordType>(type),
                                         std::string(rest.substr(kRecordHeaderSize, length))});
    offset += kRecordHeaderSize + length;
    scan.valid_size = offset;
  }
  if (scan.records.empty() && accept_cut_header) {
    scan.header_cut = true;  // the loop only ends without a record at a tear or a zero tail
    return scan;
  }
  if (scan.records.empty() || scan.records.front().type != JournalRecordType::kHeader) {
    throw StoreError(path + " is not an Interlock result journal (no header record)");
  }
  return scan;
}

JournalWriter::JournalWriter(std::string path, int fd, std::uint64_t size, bool sync,
                             double sync_max_fraction)
    : path_(std::move(path)),
      fd_(fd),
      size_(size),
      sync_(sync),
      sync_max_fraction_(std::max(sync_max_fraction, 1e-6)),
      last_sync_end_(std::chrono::steady_clock::now()) {}

JournalWriter::JournalWriter(JournalWriter&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      size_(other.size_),
      sync_(other.sync_),
      sync_max_fraction_(other.sync_max_fraction_),
      unsynced_(other.unsynced_),
      last_sync_end_(other.last_sync_end_),
      last_sync_seconds_(other.last_sync_seconds_) {}

JournalWriter& JournalWriter::operator=(JournalWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    sync_ = other.sync_;
    sync_max_fraction_ = other.sync_max_fraction_;
    unsynced_ = other.unsynced_;
    last_sync_end_ = other.last_sync_end_;
    last_sync_seconds_ = other.last_sync_seconds_;
  }
  return *this;
}

JournalWriter::~JournalWriter() {
  if (fd_ < 0) return;
  if (unsynced_) SyncNow();
  ::close(fd_);  // also releases the flock
}

void JournalWriter::Lock(int fd, const std::string& path) {
  // One writer per study: a second `interlock run` on the same directory would interleave
  // records. The lock dies with the process, so kill -9 leaves nothing stale behind.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK) {
      throw StoreError(path + " is being written by another process (or another store object)");
    }
    ThrowIoError("cannot lock " + path + ": ", error);
  }
}

JournalWriter JournalWriter::Create(const std::string& path,
                                    const std::vector<JournalRecord>& records, bool sync,
                                    double sync_max_fraction) {
  if (records.empty() || records.front().type != JournalRecordType::kHeader) {
    throw StoreError("a journal must start with a header record");
  }
  const std::string temporary = path + ".tmp";
  std::string framed;
  for (const JournalRecord& record : records)
    framed += FrameJournalRecord(record.type, record.payload);
  {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) ThrowIoError("cannot create " + temporary + ": ", errno);
    int error = WriteAllAt(fd, framed, 0);
    if (error == 0 && sync && ::fdatasync(fd) != 0) error = errno;
    ::close(fd);
    if (error != 0) {
      ::unlink(temporary.c_str());
      ThrowIoError("cannot write " + temporary + ": ", error);
    }
  }
  std::error_code rename_error;
  std::filesystem::rename(temporary, path, rename_error);
  if (rename_error) {
    ::unlink(temporary.c_str());
    ThrowIoError("cannot rename " + temporary + " to " + path + ": ", rename_error.value());
  }
  if (sync) SyncDirectory(DirectoryOf(path));
  return OpenForAppend(path, framed.size(), sync, sync_max_fraction);
}

JournalWriter JournalWriter::OpenForAppend(const std::string& path, std::uint64_t valid_size,
                                           bool sync, double sync_max_fraction) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) ThrowIoError("cannot open " + path + " for writing: ", errno);
  Lock(fd, path);
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    const int error = errno;
    ::close(fd);
    ThrowIoError("cannot stat " + path + ": ", error);
  }
  if (static_cast<std::uint64_t>(info.st_size) != valid_size) {
    // Cut the torn tail of a killed writer, or the next record would follow garbage.
    if (::ftruncate(fd, static_cast<off_t>(valid_size)) != 0 || (sync && ::fdatasync(fd) != 0)) {
      const int error = errno;
      ::close(fd);
      ThrowIoError("cannot cut the torn tail off " + path + ": ", error);
    }
  }
  return JournalWriter(path, fd, valid_size, sync, sync_max_fraction);
}

int JournalWriter::SyncNow() {
  const auto start = std::chrono::steady_clock::now();
  if (::fdatasync(fd_) != 0) return errno;
  last_sync_end_ = std::chrono::steady_clock::now();
  last_sync_seconds_ = std::chrono::duration<double>(last_sync_end_ - start).count();
  unsynced_ = false;
  return 0;
}

void JournalWriter::Sync() {
  if (fd_ < 0 || !sync_ || !unsynced_) return;
  if (const int error = SyncNow(); error != 0) {
    ThrowIoError("cannot sync " + path_ + ": ", error);
  }
}

void JournalWriter::Append(JournalRecordType type, std::string_view payload) {
  if (fd_ < 0) throw StoreError("journal " + path_ + " is closed");
  const std::string framed = FrameJournalRecord(type, payload);
  int error = WriteAllAt(fd_, framed, size_);
  if (error == 0 && sync_) {
    unsynced_ = true;
    const double since =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_sync_end_).count();
    if (since * sync_max_fraction_ >= last_sync_seconds_) error = SyncNow();
  }
  if (error != 0) {
    // Leave no partial record behind: what the journal held before stays valid and complete.
    // (If even the truncation fails, the scan on the next open still ignores the torn tail.)
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0 && sync_) ::fdatasync(fd_);
    ThrowIoError("cannot append to " + path_ + ": ", error);
  }
  size_ += framed.size();
}

}  // namespace interlock
