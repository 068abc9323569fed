#include "app/store_errors.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>

#include "app/commands.h"

namespace interlock::cli {
namespace {

// What the user can do about a file system's refusal.
std::string Advice(int error_number, const std::string& resume_command) {
  const std::string then =
      resume_command.empty() ? "" : ", then continue with: " + resume_command;
  switch (error_number) {
    case ENOSPC:
    case EDQUOT:
      return "free space on that file system or choose another --out" + then;
    case EROFS:
      return "the file system is mounted read-only: `interlock report` can read the store "
             "there; copy the directory to a writable place (or remount it) to run" +
             then;
    case EACCES:
    case EPERM:
      return "check the permissions of the directory, or choose another --out" + then;
    default:
      return "check the file system" + then;
  }
}

}  // namespace

int ReportStoreError(const StoreError& error, const std::string& resume_command) {
  std::fflush(stdout);
  if (const auto* io = dynamic_cast<const StoreIoError*>(&error)) {
    fmt::print(stderr, "error: {} (an I/O failure; what finished before is kept: {})\n",
               io->what(), Advice(io->error_number(), resume_command));
    return kExitRunFailed;
  }
  fmt::print(stderr, "error: {}\n", error.what());
  return kExitBadInput;
}

}  // namespace interlock::cli
