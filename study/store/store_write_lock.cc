#include "study/store/store_write_lock.h"

#include <unistd.h>

#include <algorithm>

namespace interlock {
namespace {

std::vector<std::string>& Directories() {
  static std::vector<std::string> directories;
  return directories;
}

}  // namespace

std::recursive_mutex& StoreWriteMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

const std::vector<std::string>& OpenStoreDirectories() { return Directories(); }

void RegisterOpenStore(const std::string& directory) { Directories().push_back(directory); }

void UnregisterOpenStore(const std::string& directory) {
  std::vector<std::string>& directories = Directories();
  const auto found = std::find(directories.begin(), directories.end(), directory);
  if (found != directories.end()) directories.erase(found);
}

void RemoveTemporaryFilesOfOpenStores() {
  for (const std::string& directory : Directories()) {
    for (const char* name : {"/results.h5.tmp", "/results.journal.tmp"}) {
      ::unlink((directory + name).c_str());
    }
  }
}

}  // namespace interlock
