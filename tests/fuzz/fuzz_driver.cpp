#include "fuzz/fuzz_driver.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cxxabi.h>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <typeinfo>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/mutator.h"
#include "guidefield/core/error.h"
#include "test_util.h"

#ifndef GF_FUZZ_CORPUS
#error "GF_FUZZ_CORPUS must name tests/fuzz/corpus"
#endif
#ifndef GF_FUZZ_REGRESSIONS
#error "GF_FUZZ_REGRESSIONS must name tests/fuzz/regressions"
#endif

namespace fs = std::filesystem;

namespace gf::fuzz {
namespace {

using Clock = std::chrono::steady_clock;
// A case slower than this is a hang (loaders read inputs of a few KB in
// microseconds): it is killed and reported.
constexpr auto kHangLimit = std::chrono::seconds(5);
// A case's address space: a loader that believes a corrupt count and
// allocates for it fails with std::bad_alloc (a finding) rather than
// exhausting the machine.
constexpr rlim_t kCaseAddressSpace = rlim_t{8} << 30;
// Failing inputs kept per kind of failure, and kinds reported in detail.
constexpr std::size_t kKeptPerGroup = 3;
constexpr std::size_t kReportedGroups = 40;

using Files = std::vector<std::pair<std::string, std::string>>;  // name, bytes

// One valid input: a file, or a folder of files read together.
struct Seed {
  std::string name;
  bool folder = false;
  Files files;
};

std::vector<Seed> ReadSeeds(const std::string& root) {
  std::vector<Seed> seeds;
  if (!fs::is_directory(root)) return seeds;
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(root)) entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());  // directory order is not portable
  for (const fs::path& entry : entries) {
    Seed seed;
    seed.name = entry.filename().string();
    if (fs::is_directory(entry)) {
      seed.folder = true;
      std::vector<fs::path> files;
      for (const auto& file : fs::directory_iterator(entry)) files.push_back(file.path());
      std::sort(files.begin(), files.end());
      for (const fs::path& file : files) seed.files.emplace_back(file.filename().string(), test::ReadFile(file.string()));
    } else {
      seed.files.emplace_back(seed.name, test::ReadFile(entry.string()));
    }
    seeds.push_back(std::move(seed));
  }
  return seeds;
}

bool WriteAll(int fd, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = write(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The case's files on disk, under `directory`. Writing them is most of a
// case's cost, so only the files that differ from the last case's are
// written, in place.
class CaseFolder {
 public:
  explicit CaseFolder(std::string directory) : directory_(std::move(directory)) {}
  // Writes `files` in the shape of `seed` (a file, or a folder named like
  // it); returns the path the loader is given.
  std::string Write(const Seed& seed, const Files& files) {
    const std::string folder = seed.folder ? directory_ + "/" + seed.name : directory_;
    if (seed.name != seed_) {
      fs::remove_all(directory_);
      fs::create_directories(folder);
      on_disk_.clear();
      seed_ = seed.name;
    }
    for (const auto& [name, bytes] : files) {
      auto& written = on_disk_[name];
      if (written.has_value() && *written == bytes) continue;
      Overwrite(folder + "/" + name, bytes);
      written = bytes;
    }
    return seed.folder ? folder : folder + "/" + files.front().first;
  }

 private:
  // Writes `bytes` over the file in place, then cuts it to their length:
  // ext4 flushes a file truncated to zero when it is closed (auto_da_alloc),
  // which made writing a case with std::ofstream cost milliseconds.
  static void Overwrite(const std::string& path, const std::string& bytes) {
    if (bytes.empty()) fs::remove(path);  // a new empty file: nothing to flush
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT, 0644);
    if (fd < 0) throw std::runtime_error("cannot write " + path);
    const bool ok = WriteAll(fd, bytes.data(), bytes.size()) && ftruncate(fd, static_cast<off_t>(bytes.size())) == 0;
    close(fd);
    if (!ok) throw std::runtime_error("cannot write " + path);
  }

  std::string directory_;
  std::string seed_;
  std::map<std::string, std::optional<std::string>> on_disk_;
};

// Bytes as text for a report: printable ASCII kept, the rest \xNN.
std::string Printable(const std::string& bytes, std::size_t max = 300) {
  std::string out;
  for (std::size_t i = 0; i < bytes.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (bytes.size() > max) out += "...";
  return out;
}

std::string Demangle(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(abi::__cxa_demangle(name, nullptr, nullptr, &status), std::free);
  return status == 0 && demangled ? demangled.get() : name;
}

// The outcome of one input under the contract: "" if it holds, else the
// kind of failure and its detail.
struct Outcome {
  std::string kind;    // e.g. "message has a control character"; "" if fine
  std::string detail;  // the message or inconsistency
};

Outcome RunHere(const Target& target, const std::string& path) {
  try {
    const std::string problem = target.load(path);
    if (!problem.empty()) return {"accepted but inconsistent", problem};
    return {};
  } catch (const gf::Error& e) {
    const std::string problem = MessageProblem(e.what());
    if (!problem.empty()) return {"gf::Error message " + problem, e.what()};
    return {};
  } catch (const std::exception& e) {
    return {"exception " + Demangle(typeid(e).name()) + " (not a gf::Error)", e.what()};
  } catch (...) {
    return {"exception of a type not derived from std::exception", ""};
  }
}

// A length-prefixed message on a pipe.
bool Send(int fd, const std::string& message) {
  const std::uint64_t size = message.size();
  return WriteAll(fd, &size, sizeof size) && WriteAll(fd, message.data(), message.size());
}

// Reads exactly `size` bytes, waiting until `deadline` at most (none: no
// limit). False at the end of the pipe; sets *timed_out if the time ran out.
bool ReadExactly(int fd, void* data, std::size_t size, const Clock::time_point* deadline, bool* timed_out) {
  auto* bytes = static_cast<char*>(data);
  for (std::size_t done = 0; done < size;) {
    if (deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - Clock::now()).count();
      pollfd p{fd, POLLIN, 0};
      const int ready = left > 0 ? poll(&p, 1, static_cast<int>(left)) : 0;
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) {
        *timed_out = true;
        return false;
      }
    }
    const ssize_t n = read(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool Receive(int fd, std::string* message, const Clock::time_point* deadline, bool* timed_out) {
  std::uint64_t size = 0;
  if (!ReadExactly(fd, &size, sizeof size, deadline, timed_out)) return false;
  message->resize(static_cast<std::size_t>(size));
  return ReadExactly(fd, message->data(), message->size(), deadline, timed_out);
}

// Runs cases in a child process, so that a crash or a hang is reported like
// any other failure and the next case still runs. The child (forked once,
// and again after it dies: a fork per case costs more than most cases)
// reads paths from one pipe and answers each with its outcome on another;
// one that has not answered within kHangLimit is killed. Its address space
// is capped at kCaseAddressSpace.
class CaseRunner {
 public:
  explicit CaseRunner(const Target& target) : target_(target) {}
  ~CaseRunner() { Stop(false); }
  CaseRunner(const CaseRunner&) = delete;
  CaseRunner& operator=(const CaseRunner&) = delete;

  Outcome Run(const std::string& path) {
    if (child_ < 0) {
      const std::string problem = Start();
      if (!problem.empty()) return {"driver: cannot start the case process", problem};
    }
    std::string answer;
    bool timed_out = false;
    const Clock::time_point deadline = Clock::now() + kHangLimit;
    if (Send(requests_, path) && Receive(answers_, &answer, &deadline, &timed_out)) {
      const std::size_t split = answer.find('\0');
      return {answer.substr(0, split), split == std::string::npos ? "" : answer.substr(split + 1)};
    }
    const int status = Stop(timed_out);
    if (timed_out) return {"hang (no result after 5 s; killed)", ""};
    if (WIFSIGNALED(status)) {
      const int number = WTERMSIG(status);
      return {std::string("crash (signal ") + std::to_string(number) + ", " + strsignal(number) + ")", ""};
    }
    return {"the case process ended with status " + std::to_string(WEXITSTATUS(status)), ""};
  }

 private:
  std::string Start() {
    int requests[2], answers[2];
    if (pipe(requests) != 0) return std::strerror(errno);
    if (pipe(answers) != 0) {
      close(requests[0]);
      close(requests[1]);
      return std::strerror(errno);
    }
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t child = fork();
    if (child < 0) {
      for (int fd : {requests[0], requests[1], answers[0], answers[1]}) close(fd);
      return std::strerror(errno);
    }
    if (child == 0) {
      close(requests[1]);
      close(answers[0]);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
      // Not under a sanitizer: its shadow memory alone is terabytes of
      // address space, so the cap would fail every allocation.
      const rlimit limit{kCaseAddressSpace, kCaseAddressSpace};
      setrlimit(RLIMIT_AS, &limit);
#endif
      std::string path;
      while (Receive(requests[0], &path, nullptr, nullptr)) {
        const Outcome outcome = RunHere(target_, path);
        if (!Send(answers[1], outcome.kind + '\0' + outcome.detail)) break;
      }
      _exit(0);  // no atexit handlers, no GoogleTest teardown in the child
    }
    close(requests[0]);
    close(answers[1]);
    child_ = child;
    requests_ = requests[1];
    answers_ = answers[0];
    return "";
  }

  // Ends the child (killed first if `kill_it`); returns its wait status.
  int Stop(bool kill_it) {
    if (child_ < 0) return 0;
    if (kill_it) kill(child_, SIGKILL);
    close(requests_);  // a live child reads the end of its requests and exits
    close(answers_);
    int status = 0;
    while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    return status;
  }

  const Target& target_;
  pid_t child_ = -1;
  int requests_ = -1, answers_ = -1;
};

// The message with what varies between cases blanked (the scratch path,
// numbers, quoted input), to group failures into findings. Messages that
// break the contract's text rules come last: they are one known kind of
// finding, and would hide the others in the report.
std::string Signature(const Outcome& outcome, const std::string& scratch) {
  std::string text = outcome.detail;
  for (std::size_t at; (at = text.find(scratch)) != std::string::npos;) text.replace(at, scratch.size(), "<dir>");
  std::string out;
  char quote = 0;
  for (std::size_t i = 0; i < text.size() && out.size() < 120; ++i) {
    const char c = text[i];
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
      out += "<q>";
    } else if ((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+') {
      if (out.empty() || out.back() != '#') out += '#';
    } else if (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) {
      out += c;
    } else {
      out += '?';
    }
  }
  const bool text_rule = outcome.kind.rfind("gf::Error message", 0) == 0;
  return std::string(text_rule ? "2 " : "1 ") + outcome.kind + ": " + out;
}

}  // namespace

std::size_t CasesPerSeed(std::size_t default_cases) {
  const char* env = std::getenv("GF_FUZZ_CASES");
  if (!env || !*env) return default_cases;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(env, &end, 10);
  if (*end != '\0') {
    ADD_FAILURE() << "GF_FUZZ_CASES=" << env << " is not a number";
    return default_cases;
  }
  return static_cast<std::size_t>(n);
}

std::string MessageProblem(const std::string& message) {
  if (message.empty()) return "is empty";
  if (message.find('\n') != std::string::npos) return "is more than one line";
  for (unsigned char c : message) {
    if (c < 0x20 || c == 0x7f) return "has a control character";
  }
  // UTF-8 (RFC 3629): no overlong forms, no surrogates, nothing past U+10FFFF.
  const auto* s = reinterpret_cast<const unsigned char*>(message.data());
  const std::size_t n = message.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t extra = 0;
    unsigned char low = 0x80, high = 0xbf;  // range of the first continuation byte
    if (c < 0x80) {
      extra = 0;
    } else if (c >= 0xc2 && c <= 0xdf) {
      extra = 1;
    } else if (c >= 0xe0 && c <= 0xef) {
      extra = 2;
      if (c == 0xe0) low = 0xa0;
      if (c == 0xed) high = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      extra = 3;
      if (c == 0xf0) low = 0x90;
      if (c == 0xf4) high = 0x8f;
    } else {
      return "is not valid UTF-8";
    }
    for (std::size_t k = 1; k <= extra; ++k) {
      if (i + k >= n) return "is not valid UTF-8";
      const unsigned char lo = k == 1 ? low : 0x80, hi = k == 1 ? high : 0xbf;
      if (s[i + k] < lo || s[i + k] > hi) return "is not valid UTF-8";
    }
    i += 1 + extra;
  }
  return "";
}

std::size_t CheckSeeds(const Target& target) {
  const std::vector<Seed> seeds = ReadSeeds(std::string(GF_FUZZ_CORPUS) + "/" + target.name);
  if (seeds.empty()) {
    ADD_FAILURE() << "no seeds in " << GF_FUZZ_CORPUS << "/" << target.name;
    return 1;
  }
  std::size_t failing = 0;
  CaseFolder folder(test::ScratchDir() + "/case");
  for (const Seed& seed : seeds) {
    const std::string path = folder.Write(seed, seed.files);
    // In this process: a seed must load, not merely be refused well.
    try {
      const std::string problem = target.load(path);
      if (!problem.empty()) {
        ADD_FAILURE() << "seed " << seed.name << " loads inconsistently: " << problem;
        ++failing;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "seed " << seed.name << " does not load: " << e.what();
      ++failing;
    }
  }
  return failing;
}

std::size_t CheckRegressions(const Target& target) {
  const std::vector<Seed> inputs = ReadSeeds(std::string(GF_FUZZ_REGRESSIONS) + "/" + target.name);
  if (inputs.empty()) return 0;  // no findings kept for this loader
  std::size_t failing = 0;
  CaseFolder folder(test::ScratchDir() + "/case");
  CaseRunner runner(target);
  for (const Seed& input : inputs) {
    const Outcome outcome = runner.Run(folder.Write(input, input.files));
    if (!outcome.kind.empty()) {
      ADD_FAILURE() << "regression " << target.name << "/" << input.name << ": " << outcome.kind << ": "
                    << Printable(outcome.detail);
      ++failing;
    }
  }
  return failing;
}

std::size_t RunMutations(const Target& target, std::size_t default_cases) {
  const std::vector<Seed> seeds = ReadSeeds(std::string(GF_FUZZ_CORPUS) + "/" + target.name);
  if (seeds.empty()) {
    ADD_FAILURE() << "no seeds in " << GF_FUZZ_CORPUS << "/" << target.name;
    return 1;
  }
  const std::size_t cases = CasesPerSeed(default_cases);
  const std::string scratch = test::ScratchDir();
  CaseFolder folder(scratch + "/case");
  CaseRunner runner(target);

  // Failures grouped into findings by Signature: the first case of each is
  // reported, the first kKeptPerGroup inputs kept.
  struct Group {
    std::size_t count = 0;
    std::string first;
  };
  std::map<std::string, Group> groups;
  std::map<std::string, std::size_t> kinds;  // failures by Outcome::kind, for the summary line
  std::size_t failures = 0;

  for (const Seed& seed : seeds) {
    std::vector<std::size_t> mutable_files;
    for (std::size_t f = 0; f < seed.files.size(); ++f) {
      if (target.primary.empty() || seed.files[f].first == target.primary) mutable_files.push_back(f);
    }
    if (mutable_files.empty()) {
      ADD_FAILURE() << seed.name << " has no file " << target.primary;
      return 1;
    }
    const std::string seed_name = target.name + "/" + seed.name;

    for (std::size_t index = 0; index < cases; ++index) {
      const std::uint64_t case_seed = CaseSeed(seed_name, index);
      SplitMix64 pick(case_seed);
      const std::size_t f = mutable_files[pick.Below(mutable_files.size())];
      // Donors for splicing: the other seeds' files (of the same name, for
      // folder seeds).
      std::vector<std::string> donors;
      for (const Seed& other : seeds) {
        if (&other == &seed) continue;
        for (const auto& [name, bytes] : other.files) {
          if (!seed.folder || name == seed.files[f].first) donors.push_back(bytes);
        }
      }
      Files files = seed.files;
      files[f].second = Mutator(pick.Next(), donors).Mutate(files[f].second);
      if (target.fix && !pick.OneIn(8)) target.fix(files[f].second);

      const Outcome outcome = runner.Run(folder.Write(seed, files));
      if (outcome.kind.empty()) continue;

      ++failures;
      ++kinds[outcome.kind];
      char seed_hex[24];
      std::snprintf(seed_hex, sizeof seed_hex, "0x%016llx", static_cast<unsigned long long>(case_seed));
      const std::string keep = scratch + "/failures/" + seed.name + ".case" + std::to_string(index);
      Group& group = groups[Signature(outcome, scratch)];
      if (group.count < kKeptPerGroup) {
        fs::create_directories(keep);
        for (const auto& [name, bytes] : files) test::WriteFile(keep, name, bytes);
      }
      if (group.count == 0) {
        group.first = seed_name + " case " + std::to_string(index) + " (case seed " + seed_hex + ", file " +
                      files[f].first + "): " + outcome.kind + ": " + Printable(outcome.detail) +
                      "; input kept in " + keep;
      }
      ++group.count;
    }
  }

  std::size_t reported = 0;
  for (const auto& [signature, group] : groups) {
    if (reported++ == kReportedGroups) {
      ADD_FAILURE() << groups.size() - kReportedGroups << " more kinds of failure not shown";
      break;
    }
    ADD_FAILURE() << group.count << " case(s) like " << group.first;
  }
  std::string by_kind;
  for (const auto& [kind, count] : kinds) by_kind += "; " + std::to_string(count) + " " + kind;
  std::printf("[ fuzz     ] %s: %zu seeds x %zu cases, %zu failing%s\n", target.name.c_str(), seeds.size(), cases,
              failures, by_kind.c_str());
  return failures;
}

}  // namespace gf::fuzz
