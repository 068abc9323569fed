#include "app/stop_signals.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <thread>

#include "study/store/store_write_lock.h"

namespace interlock::cli {
namespace {

// The resume hint: process-wide, because the signal thread reads what the command set.
std::mutex& HintMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string& Hint() {
  static std::string hint;
  return hint;
}

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

[[noreturn]] void StopOn(int signal_number) {
  // Wait for the write in progress; hold the lock until the process is gone.
  StoreWriteMutex().lock();
  RemoveTemporaryFilesOfOpenStores();
  const char* name = signal_number == SIGTERM ? "SIGTERM" : "SIGINT";
  std::string line = std::string("interlock: stopped by ") + name;
  const auto& directories = OpenStoreDirectories();
  if (!directories.empty()) {
    line += "; what finished is stored in " + directories.back();
    std::string hint;
    {
      const std::lock_guard lock(HintMutex());
      hint = Hint();
    }
    if (!hint.empty()) line += "; resume with: " + hint;
  }
  std::fflush(stdout);
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  _exit(128 + signal_number);
}

}  // namespace

void BlockStopSignals() {
  const sigset_t set = StopSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void UnblockStopSignals() {
  const sigset_t set = StopSignals();
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

void StartStopSignalThread() {
  std::thread([] {
    const sigset_t set = StopSignals();
    while (true) {
      int signal_number = 0;
      if (sigwait(&set, &signal_number) == 0) StopOn(signal_number);
    }
  }).detach();
}

void SetResumeHint(const std::string& command) {
  const std::lock_guard lock(HintMutex());
  Hint() = command;
}

}  // namespace interlock::cli
