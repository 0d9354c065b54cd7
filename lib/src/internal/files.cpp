#include "internal/files.h"

#include <filesystem>
#include <fstream>

#include "guidefield/core/error.h"

namespace gf {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw RuntimeFailure(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RuntimeFailure(path + ": cannot write (" + ec.message() + ")");
  }
}

void MakeDirectories(const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw RuntimeFailure(directory + ": cannot create folder" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
}

}  // namespace gf
