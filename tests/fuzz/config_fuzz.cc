// config_fuzz: mutates every shipped config and feeds the results to the real `interlock`
// binary, as a hostile but realistic user would, for a bounded time.
//
//   config_fuzz --interlock build/app/interlock --configs configs --seconds 60 [--seed 1]
//               [--run-seconds 1.5] [--keep DIR]
//
// Each case is one shipped config (a study or a suite, from configs/ and configs/examples/)
// with one to three random mutations: a value replaced by another type or an extreme (0, -1,
// 1e308, a 10,000-character string, a NUL byte, "../x", deep nesting), a key deleted or
// added, an array element dropped or repeated, a number scaled by up to 1e20; or, for one case
// in eight, a mutation of the text itself (cut short, a number beyond double range, 100,000
// levels of nesting, a control byte, a repeated key), or a string replaced by a config's file
// name (a suite that lists itself or another suite, a member twice). `interlock check` runs on
// every case; every case `check` accepts is then also given to `interlock run` for a short
// time. A finding:
//   crash        the process died of a signal (segfault, abort, out of memory);
//   hang         check did not finish within 20 s;
//   raw          a message carries library text instead of a config error ("[json.exception",
//                "filesystem error", "what():", "bad_alloc", HDF5's diagnostic stack);
//   status       check exited with something other than 0 (valid) or 2 (bad input);
//   disagreement check accepted the case but run refused it as bad input (exit 2, or a test
//                failing with "bad input" before its time was up).
// Each finding's case is saved under --keep (default: the work folder) with what happened. The
// program prints one line per finding and a summary, and exits 1 if there was any.
//
// Deterministic in its mutations for a given --seed; the number of cases depends on the
// machine's speed (the budget is time).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Options {
  std::string interlock;
  std::string configs;
  double seconds = 60.0;
  std::uint64_t seed = 1;
  double run_seconds = 1.5;
  std::string keep;
};

struct Outcome {
  bool signaled = false;
  int signal = 0;
  int status = 0;
  bool timed_out = false;  // killed at the deadline
  std::string output;      // stdout and stderr together
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// What a child that could not start the binary prints (the binary missing, or being relinked):
// the harness's failure, not a finding.
constexpr const char* kExecFailed = "config_fuzz: exec failed\n";

// Runs `args` with its output to `log`, killing its process group at `deadline_s` (a timeout
// is then reported, not a failure of the child). Memory is capped at 4 GiB so that a config
// that makes interlock allocate without bound dies of bad_alloc here instead of taking the
// machine down.
Outcome Spawn(const std::vector<std::string>& args, const fs::path& log, double deadline_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    const int null_in = open("/dev/null", O_RDONLY);
    dup2(null_in, 0);
    rlimit memory{4ull << 30, 4ull << 30};
    setrlimit(RLIMIT_AS, &memory);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "%s", kExecFailed);
    _exit(127);
  }
  setpgid(pid, pid);
  Outcome out;
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > deadline_s && !out.timed_out) {
      out.timed_out = true;
      kill(-pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (WIFSIGNALED(status)) {
    out.signaled = !out.timed_out;
    out.signal = WTERMSIG(status);
  } else {
    out.status = WEXITSTATUS(status);
  }
  out.output = ReadFile(log);
  return out;
}

// Library text that must never reach a user: each is a message that escaped translation.
std::string RawLibraryText(const std::string& output) {
  for (const char* marker : {"[json.exception", "filesystem error", "what():", "bad_alloc",
                             "HDF5-DIAG", "terminate called", "std::", "basic_string"}) {
    if (output.find(marker) != std::string::npos) return marker;
  }
  return "";
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::size_t Below(std::size_t n) { return n == 0 ? 0 : rng_() % n; }
  bool Chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

  // One random node of the document (any depth), chosen uniformly over all nodes.
  json* RandomNode(json& root) {
    std::vector<json*> nodes;
    Collect(root, nodes);
    return nodes[Below(nodes.size())];
  }

  json ExtremeValue() {
    static const std::vector<json> values = {
        nullptr, true, false, 0, -1, 1, 0.5, 1e308, -1e308, 1e-320, 9007199254740993.0,
        std::uint64_t{18446744073709551615u}, std::int64_t{-9223372036854775807 - 1}, 1e20,
        1e-20, "", "abc", "../../../fuzz-escape", "..", ".", "/", "a/b", std::string("a\0b", 3),
        "\x01\x7f", "\xc3\x28", json::array(), json::object(), json::array({1, 2, 3}),
        json::array({"x"}), json{{"k", 1}}};
    if (Chance(0.05)) return std::string(10000, 'x');
    if (Chance(0.05)) {
      json nested = 1;
      for (int i = 0; i < 20; ++i) nested = json::array({nested});
      return nested;
    }
    return values[Below(values.size())];
  }

  // File names a string may be replaced by: a suite listing itself, another suite, a study
  // twice.
  void set_file_names(std::vector<std::string> names) { file_names_ = std::move(names); }

  // A number among the test's own parameters set to the edge of a typical range (0, 1, just
  // below or above 1, tiny, huge): where a test's checks and the engine's are most likely to
  // disagree (a damping ratio of 1, a shear stiffness of 0).
  bool MutateTestParameter(json& root) {
    if (!root.is_object() || !root.contains("test") || !root["test"].is_object()) return false;
    json& parameters = root["test"]["parameters"];
    if (!parameters.is_object()) return false;
    static const double edges[] = {0.0, -1.0, 1.0, 0.9999999, 1.0000001, 1e-12, 1e12, 0.5, 2.0};
    const double edge = edges[Below(std::size(edges))];
    if (Chance(0.5)) {
      // A contact or time-step parameter the engine validates, whether or not the config sets
      // it: into the parameters or one of their objects (the cyclic test's "aggregate").
      static const char* keys[] = {"normal_damping",   "shear_damping", "shear_stiffness",
                                   "normal_stiffness", "friction",      "rolling_friction",
                                   "density",          "time_step",     "time_step_safety"};
      std::vector<json*> objects = {&parameters};
      for (auto& [key, value] : parameters.items()) {
        if (value.is_object()) objects.push_back(&value);
      }
      (*objects[Below(objects.size())])[keys[Below(std::size(keys))]] = edge;
      return true;
    }
    std::vector<json*> numbers;
    CollectNumbers(parameters, numbers);
    if (numbers.empty()) return false;
    *numbers[Below(numbers.size())] = edge;
    return true;
  }

  void MutateTree(json& root) {
    if (Chance(0.3) && MutateTestParameter(root)) return;
    json* node = RandomNode(root);
    if (node->is_string() && !file_names_.empty() && Chance(0.3)) {
      *node = file_names_[Below(file_names_.size())];
      return;
    }
    switch (Below(7)) {
      case 0:
      case 1:
        *node = ExtremeValue();
        break;
      case 2:  // scale a number
        if (node->is_number()) {
          static const double factors[] = {-1, 0, 0.5, 2, 10, 1e3, 1e6, 1e20, 1e-6};
          *node = node->get<double>() * factors[Below(std::size(factors))];
        } else {
          *node = ExtremeValue();
        }
        break;
      case 3:  // delete a member or element
        if (node->is_object() && !node->empty()) {
          auto it = node->begin();
          std::advance(it, static_cast<long>(Below(node->size())));
          node->erase(it);
        } else if (node->is_array() && !node->empty()) {
          node->erase(Below(node->size()));
        }
        break;
      case 4:  // add an unknown key, or a copy of an element
        if (node->is_object()) {
          (*node)["fuzz_unknown_key"] = ExtremeValue();
        } else if (node->is_array() && !node->empty()) {
          node->push_back((*node)[Below(node->size())]);
        }
        break;
      case 5:  // the same value as text, or a number as a string
        if (node->is_number() || node->is_boolean()) *node = node->dump();
        else if (node->is_string()) *node = node->get<std::string>().size();
        break;
      case 6:  // a boundary of a typical range
        {
          static const double edges[] = {0.0, 1.0, 0.9999999, 1.0000001, -0.0, 2.0, 1e-12};
          *node = edges[Below(std::size(edges))];
        }
        break;
    }
  }

  std::string MutateText(std::string text) {
    switch (Below(6)) {
      case 0:
        return text.substr(0, Below(text.size()));
      case 1: {  // a number beyond double range in place of the first digit run
        const std::size_t at = text.find_first_of("0123456789", Below(text.size()));
        if (at != std::string::npos) text.insert(at, "1e400,");
        return text;
      }
      case 2: {  // deep nesting
        const std::size_t depth = Chance(0.5) ? 100000 : 200;
        return std::string(depth, '[') + std::string(depth, ']');
      }
      case 3: {
        const std::size_t at = Below(text.size());
        text.insert(at, 1, static_cast<char>(Below(32)));
        return text;
      }
      case 4: {  // a key repeated
        const std::size_t at = text.find("\"name\"");
        if (at != std::string::npos) text.insert(at, "\"name\": \"dup\", ");
        return text;
      }
      default:
        return text + std::string(Below(3) + 1, '}');
    }
  }

 private:
  static void CollectNumbers(json& node, std::vector<json*>& out) {
    if (node.is_number()) out.push_back(&node);
    if (node.is_object() || node.is_array()) {
      for (json& child : node) CollectNumbers(child, out);
    }
  }

  static void Collect(json& node, std::vector<json*>& out) {
    out.push_back(&node);
    if (node.is_object() || node.is_array()) {
      for (json& child : node) Collect(child, out);
    }
  }

  std::mt19937_64 rng_;
  std::vector<std::string> file_names_;
};

bool ParseArgs(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--interlock") o.interlock = next();
    else if (a == "--configs") o.configs = next();
    else if (a == "--seconds") o.seconds = std::atof(next().c_str());
    else if (a == "--seed") o.seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--run-seconds") o.run_seconds = std::atof(next().c_str());
    else if (a == "--keep") o.keep = next();
    else return false;
  }
  return !o.interlock.empty() && !o.configs.empty() && o.seconds > 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseArgs(argc, argv, o)) {
    std::fprintf(stderr,
                 "usage: config_fuzz --interlock BIN --configs DIR [--seconds 60] [--seed 1] "
                 "[--run-seconds 1.5] [--keep DIR]\n");
    return 2;
  }
  // A private copy of the configs, so that a suite's relative member paths resolve and
  // nothing is written into the source tree.
  const fs::path work = fs::temp_directory_path() /
                        ("interlock-config-fuzz-" + std::to_string(getpid()));
  fs::create_directories(work);
  const fs::path corpus = work / "configs";
  fs::copy(o.configs, corpus, fs::copy_options::recursive);
  const fs::path keep = o.keep.empty() ? work / "findings" : fs::path(o.keep);
  fs::create_directories(keep);
  std::vector<fs::path> seeds;
  for (const auto& entry : fs::recursive_directory_iterator(corpus)) {
    if (entry.path().extension() == ".json" && entry.path().parent_path().filename() != "schema")
      seeds.push_back(entry.path());
  }
  std::sort(seeds.begin(), seeds.end());
  if (seeds.empty()) {
    std::fprintf(stderr, "config_fuzz: no configs under %s\n", o.configs.c_str());
    return 2;
  }

  Mutator mutator(o.seed);
  std::vector<std::string> file_names = {"fuzz-case.json", "./fuzz-case.json"};
  for (const fs::path& seed : seeds) file_names.push_back(seed.filename().string());
  mutator.set_file_names(file_names);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  long cases = 0, accepted = 0, ran = 0, findings = 0;
  const fs::path log = work / "output.log";
  auto report = [&](const char* kind, const std::string& text, const std::string& detail,
                    const std::string& output) {
    ++findings;
    const fs::path saved = keep / ("case-" + std::to_string(cases) + ".json");
    WriteFile(saved, text);
    WriteFile(keep / ("case-" + std::to_string(cases) + ".txt"),
              std::string(kind) + ": " + detail + "\n" + output);
    std::printf("FINDING %s: %s (%s)\n", kind, detail.c_str(), saved.c_str());
    std::fflush(stdout);
  };
  while (elapsed() < o.seconds) {
    ++cases;
    const fs::path& seed_file = seeds[mutator.Below(seeds.size())];
    const std::string original = ReadFile(seed_file);
    std::string text;
    if (mutator.Chance(0.125)) {
      text = mutator.MutateText(original);
    } else {
      json doc = json::parse(original);
      const std::size_t mutations = 1 + mutator.Below(3);
      for (std::size_t m = 0; m < mutations; ++m) mutator.MutateTree(doc);
      // A run may write where the config says (the specimen cache): keep that in the work
      // folder, whatever the mutation did to the test's parameters.
      if (doc.is_object() && doc.contains("test") && doc["test"].is_object() &&
          doc["test"].contains("parameters") && doc["test"]["parameters"].is_object()) {
        doc["test"]["parameters"].erase("specimen_cache");
        doc["test"]["parameters"].erase("frames");
      }
      text = doc.dump(2, ' ', false, json::error_handler_t::replace);
    }
    // Beside its original, so that relative member paths resolve.
    const fs::path file = seed_file.parent_path() / "fuzz-case.json";
    WriteFile(file, text);
    const std::string name = seed_file.filename().string();

    const Outcome check = Spawn({o.interlock, "check", file.string()}, log, 20.0);
    if (check.status == 127 && check.output == kExecFailed) {
      std::fprintf(stderr, "config_fuzz: cannot run %s\n", o.interlock.c_str());
      return 2;
    }
    if (check.timed_out) {
      report("hang", text, "check of a mutated " + name + " ran past 20 s", check.output);
      continue;
    }
    if (check.signaled) {
      report("crash", text, "check of a mutated " + name + " died of signal " +
                                std::to_string(check.signal), check.output);
      continue;
    }
    if (const std::string raw = RawLibraryText(check.output); !raw.empty()) {
      report("raw", text, "check of a mutated " + name + " printed '" + raw + "'", check.output);
      continue;
    }
    if (check.status != 0 && check.status != 2) {
      report("status", text, "check of a mutated " + name + " exited " +
                                 std::to_string(check.status), check.output);
      continue;
    }
    if (check.status != 0) continue;
    ++accepted;
    ++ran;
    const fs::path out = work / "run";
    const Outcome run = Spawn({o.interlock, "run", file.string(), "--out", out.string(),
                               "--force", "--quiet"},
                              log, o.run_seconds);
    if (run.signaled) {
      report("crash", text, "run of a mutated " + name + " (accepted by check) died of signal " +
                                std::to_string(run.signal), run.output);
    } else if (const std::string raw = RawLibraryText(run.output); !raw.empty()) {
      report("raw", text, "run of a mutated " + name + " printed '" + raw + "'", run.output);
    } else if (!run.timed_out && run.status == 2) {
      report("disagreement", text, "check accepted a mutated " + name + ", run refused it",
             run.output);
    } else if (run.output.find("bad input") != std::string::npos) {
      report("disagreement", text,
             "check accepted a mutated " + name + ", a run failed on bad input", run.output);
    }
  }
  std::error_code ignored;
  fs::remove_all(corpus, ignored);
  fs::remove_all(work / "run", ignored);
  std::printf("config fuzz: %ld cases from %zu configs in %.0f s (seed %llu): %ld accepted by "
              "check, %ld of them also run; %ld findings%s%s\n",
              cases, seeds.size(), elapsed(), static_cast<unsigned long long>(o.seed), accepted,
              ran, findings, findings ? ", saved in " : "",
              findings ? keep.c_str() : "");
  if (findings == 0 && o.keep.empty()) fs::remove_all(work, ignored);
  return findings == 0 ? 0 : 1;
}
