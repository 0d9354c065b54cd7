#include "cli_util.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "guidefield/error.h"

namespace gf::cli {

Pose ParsePose(const std::string& text, const std::string& argument) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (item.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(argument + ": '" + text + "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
    }
    values.push_back(value);
  }
  if (values.size() != 3 || (!text.empty() && text.back() == ',')) {
    throw InputError(argument + ": '" + text + "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
  }
  return {values[0], values[1], values[2]};
}

void MakeDirectory(const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw RuntimeFailure(directory + ": cannot create folder (" + ec.message() + ")");
  }
}

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw RuntimeFailure(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RuntimeFailure(path + ": cannot write (" + ec.message() + ")");
}

}  // namespace gf::cli
