#include "internal/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "guidefield/core/error.h"

namespace gf {
namespace {

// A name no other writer uses: two threads or processes writing the same
// path at once each fill their own temporary file, and the last rename wins
// with a whole file.
std::string TemporaryPath(const std::string& path) {
  static std::atomic<unsigned long long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

[[noreturn]] void Fail(const std::string& path, const char* step, int error) {
  throw RuntimeFailure(path + ": cannot write (" + step + ": " +
                       std::error_code(error, std::generic_category()).message() + ")");
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) throw RuntimeFailure("(empty path): cannot write");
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

std::string ReadTextFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw InputError(path + ": missing file");
  if (!fs::is_regular_file(status)) throw InputError(path + ": not a regular file");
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

}  // namespace gf
