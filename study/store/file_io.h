// Small POSIX file helpers of the store: whole-file reads, full writes, fsync, locks, errno text.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace interlock {

// "No space left on device" for the current errno (or `error`).
std::string ErrnoText(int error);

// Throws StoreIoError(WHAT + ErrnoText(error), error): WHAT names the file and the operation
// ("cannot write DIR/results.h5.tmp: "), the rest is the system's reason.
[[noreturn]] void ThrowIoError(const std::string& what, int error);

// The whole content of PATH. Throws StoreError naming the path.
std::string ReadWholeFile(const std::string& path);

// Writes all of `bytes` at `offset` of `fd` (retrying short writes); returns 0 or the errno.
int WriteAllAt(int fd, std::string_view bytes, std::uint64_t offset);

// The directory holding PATH ("." for a bare file name).
std::string DirectoryOf(const std::string& path);

// fsync() of a file by path. Throws StoreError naming the path.
void SyncFile(const std::string& path);

// fsync() of a directory, so that a rename or creation in it survives a power loss.
void SyncDirectory(const std::string& directory);

// Whether another open file description holds an flock() on PATH (another process, or another
// store object of this one, writing the study). Missing files are not locked.
bool IsLockedByOther(const std::string& path);

}  // namespace interlock
