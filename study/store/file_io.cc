#include "study/store/file_io.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "study/store/result_store.h"

namespace interlock {

std::string ErrnoText(int error) { return std::strerror(error); }

void ThrowIoError(const std::string& what, int error) {
  throw StoreIoError(what + ErrnoText(error), error);
}

std::string ReadWholeFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowIoError("cannot open " + path + ": ", errno);
  std::string bytes;
  std::array<char, 1 << 16> buffer;
  while (true) {
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      ThrowIoError("cannot read " + path + ": ", error);
    }
    if (got == 0) break;
    bytes.append(buffer.data(), static_cast<std::size_t>(got));
  }
  ::close(fd);
  return bytes;
}

int WriteAllAt(int fd, std::string_view bytes, std::uint64_t offset) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t wrote =
        ::pwrite(fd, bytes.data() + done, bytes.size() - done, static_cast<off_t>(offset + done));
    if (wrote < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (wrote == 0) return ENOSPC;
    done += static_cast<std::size_t>(wrote);
  }
  return 0;
}

namespace {

void SyncPath(const std::string& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) {
    ThrowIoError("cannot open " + std::string(what) + " " + path +
                     " to sync it: ", errno);
  }
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  // Some file systems refuse fsync on directories (EINVAL); the rename has happened anyway.
  if (result != 0 && error != EINVAL) {
    ThrowIoError("cannot sync " + std::string(what) + " " + path + ": ", error);
  }
}

}  // namespace

std::string DirectoryOf(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

void SyncFile(const std::string& path) { SyncPath(path, O_RDONLY, "file"); }

void SyncDirectory(const std::string& directory) {
  SyncPath(directory, O_RDONLY | O_DIRECTORY, "directory");
}

bool IsLockedByOther(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // also drops the shared lock we may just have taken
  return locked;
}

}  // namespace interlock
