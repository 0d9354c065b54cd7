#include "internal/files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// This machine's name, in the names of temporary files and staging folders:
// a folder may be shared with other machines, whose pids mean nothing here.
const std::string& HostTag() {
  static const std::string tag = [] {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return std::string("host");
    std::string text(name);
    for (char& c : text) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return text;
  }();
  return tag;
}

// Removes what a killed process of this machine left in `folder`: the
// entries whose names hold `marker` + HostTag() + "-" + <pid> + `after_pid`
// and whose process is gone. Temporary files of WriteFileAtomically
// (".tmp.") and staging folders of StagedFolder (".partial-") are named so.
// Each folder is looked at once per process and marker: a folder of
// thousands of pictures is not listed once per picture.
void RemoveAbandoned(const std::string& folder, const std::string& marker, char after_pid) {
  namespace fs = std::filesystem;
  static std::mutex mutex;
  static std::set<std::string> done;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!done.insert(folder + '\0' + marker).second) return;
  }
  const std::string tag = marker + HostTag() + "-";
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t at = name.find(tag);
    if (at == std::string::npos) continue;
    const char* digits = name.data() + at + tag.size();
    std::uint64_t pid = 0;
    const auto [stop, error] = std::from_chars(digits, name.data() + name.size(), pid);
    if (error != std::errc() || stop == digits || *stop != after_pid || pid == 0 || pid > 0x7fffffff) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // running, or another user's
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

// A name no other writer uses: two threads or processes writing the same
// path at once each fill their own temporary file, and the last rename wins
// with a whole file.
std::string TemporaryPath(const std::string& path) {
  static std::atomic<unsigned long long> counter{0};
  return path + ".tmp." + HostTag() + "-" + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

[[noreturn]] void Fail(const std::string& path, const char* step, int error) {
  throw RuntimeFailure(path + ": cannot write (" + step + ": " +
                       std::error_code(error, std::generic_category()).message() + ")");
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) throw RuntimeFailure("(empty path): cannot write");
  {
    const std::filesystem::path as_path(path);
    RemoveAbandoned(as_path.has_parent_path() ? as_path.parent_path().string() : ".", ".tmp.", '.');
  }
  const std::string temporary = TemporaryPath(path);
  // 0666 before the umask, as any other program's new file; O_EXCL never
  // reuses a file left behind by a crash.
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Fail(path, "creating a temporary file beside it", errno);
  // From here on every failure removes the temporary file.
  auto fail = [&](const char* step, int error, bool close_fd) {
    if (close_fd) ::close(fd);
    ::unlink(temporary.c_str());
    Fail(path, step, error);
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno, true);
    }
    written += static_cast<std::size_t>(n);
  }
  // Without the fsync a crash soon after the rename can leave an empty or
  // partial file under the new name (the rename reaches the disk first).
  if (::fsync(fd) != 0) fail("flushing to disk", errno, true);
  if (::close(fd) != 0) fail("closing", errno, false);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("renaming into place", errno, false);
}

void RequireRegularFile(const std::string& path, const std::string& missing) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows links; a link loop is an error here
  if (ec && ec != std::errc::no_such_file_or_directory) {
    throw InputError(path + ": cannot open (" + ec.message() + ")");
  }
  if (!fs::exists(status)) throw InputError(path + ": " + missing);
  if (!fs::is_regular_file(status)) throw InputError(path + ": not a regular file (a folder, a device or a pipe)");
}

std::string ReadTextFile(const std::string& path) {
  RequireRegularFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path + ": error while reading file");
  return buffer.str();
}

void MakeDirectories(const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw RuntimeFailure(directory + ": cannot create folder" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
}

FileLock::FileLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) Fail(path, "opening the lock file", errno);
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno == EINTR) continue;
    const int error = errno;
    ::close(fd_);
    Fail(path, "locking", error);
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

namespace {

// Staging folders made by this process and their final folders, for
// WithFinalPaths. Kept after the StagedFolder is gone: its message is printed
// after it has cleaned up.
std::mutex& StagingMutex() {
  static std::mutex mutex;
  return mutex;
}
std::vector<std::pair<std::string, std::string>>& StagingNames() {
  static std::vector<std::pair<std::string, std::string>> names;
  return names;
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(path, ec));
}

}  // namespace

StagedFolder::StagedFolder(std::string directory) : directory_(std::move(directory)) {
  namespace fs = std::filesystem;
  if (directory_.empty()) directory_ = ".";
  while (directory_.size() > 1 && directory_.back() == '/') directory_.pop_back();
  static std::atomic<unsigned long long> counter{0};
  const std::string tag = ".partial-" + HostTag() + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  std::error_code ec;
  new_folder_ = !fs::exists(directory_, ec);
  const fs::path as_path(directory_);
  const std::string parent = as_path.has_parent_path() ? as_path.parent_path().string() : std::string(".");
  RemoveAbandoned(parent, ".partial-", '-');
  if (!new_folder_) RemoveAbandoned(directory_, ".partial-", '-');
  if (!new_folder_ && !fs::is_directory(directory_, ec)) {
    throw RuntimeFailure(directory_ + ": cannot write into it (not a folder)");
  }
  if (new_folder_) {
    staging_ = directory_ + tag;  // beside it: Commit renames the whole folder
    MakeDirectories(parent);
  } else {
    staging_ = directory_ + "/" + tag;
  }
  fs::create_directory(staging_, ec);
  if (ec) throw RuntimeFailure(directory_ + ": cannot write into it (" + ec.message() + ")");
  std::lock_guard<std::mutex> lock(StagingMutex());
  StagingNames().emplace_back(staging_, directory_);
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove_all(staging_, ignored);
}

void StagedFolder::Commit() {
  namespace fs = std::filesystem;
  if (committed_) return;
  std::error_code ec;
  if (new_folder_ && !Exists(directory_)) {
    fs::rename(staging_, directory_, ec);
    if (!ec) {
      committed_ = true;
      return;
    }
    // Made meanwhile by someone else: move entry by entry below.
    MakeDirectories(directory_);
  }
  for (fs::directory_iterator it(staging_, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path target = fs::path(directory_) / it->path().filename();
    std::error_code step;
    // A folder replaces a folder, but rename cannot over a non-empty one:
    // the old one is moved aside first and removed only once the new one is
    // in place (put back if it cannot be).
    const fs::path aside = target.string() + ".old" + staging_.substr(staging_.rfind(".partial-") + 8);
    const bool folder_over_folder = it->is_directory(step) && fs::is_directory(fs::symlink_status(target, step));
    if (folder_over_folder) fs::rename(target, aside, step);
    if (!step) fs::rename(it->path(), target, step);
    if (step) {
      std::error_code ignored;
      if (folder_over_folder) fs::rename(aside, target, ignored);
      // What was moved stays (each file whole); the rest goes with the staging folder.
      throw RuntimeFailure(target.string() + ": cannot move it into place (" + step.message() + ")");
    }
    if (folder_over_folder) fs::remove_all(aside, step);
  }
  if (ec) throw RuntimeFailure(staging_ + ": cannot list the new files (" + ec.message() + ")");
  fs::remove(staging_, ec);
  committed_ = true;
}

std::string WithFinalPaths(std::string message) {
  std::lock_guard<std::mutex> lock(StagingMutex());
  for (const auto& [staging, final_folder] : StagingNames()) {
    // Whole names only: "….partial-h-7-1" is not a part of "….partial-h-7-10".
    for (std::size_t at = message.find(staging); at != std::string::npos; at = message.find(staging, at + 1)) {
      const std::size_t after = at + staging.size();
      if (after < message.size() && std::isdigit(static_cast<unsigned char>(message[after]))) continue;
      message.replace(at, staging.size(), final_folder);
    }
  }
  return message;
}

}  // namespace gf
