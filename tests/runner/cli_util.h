// Helpers for tests that run the real `interlock` executable (INTERLOCK_CLI) as a user would:
// its exit status and everything it printed, and a fresh folder per test and process.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace interlock::test {

struct CliResult {
  int status = -1;     // the exit status; -1 when the process did not exit (a signal)
  std::string output;  // stdout and stderr together
};

// Runs `interlock ARGS` through the shell (ARGS is shell text: quote paths with spaces).
inline CliResult RunInterlock(const std::string& args) {
  const std::string command = std::string(INTERLOCK_CLI) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// TMP/interlock-cli-NAME-PID, new and empty.
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("interlock-cli-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace interlock::test
