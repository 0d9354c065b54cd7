#include "cli_util.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "guidefield/core/error.h"
#include "internal/files.h"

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
    const bool hexadecimal = item.find_first_of("xX") != std::string::npos;  // strtod reads 0x10 as 16
    if (item.empty() || hexadecimal || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(argument + ": '" + text + "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
    }
    values.push_back(value);
  }
  if (values.size() != 3 || (!text.empty() && text.back() == ',')) {
    throw InputError(argument + ": '" + text + "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
  }
  return {values[0], values[1], values[2]};
}

void MakeDirectory(const std::string& directory) { MakeDirectories(directory); }

void WriteTextFile(const std::string& path, const std::string& text) { WriteFileAtomically(path, text); }

}  // namespace gf::cli
