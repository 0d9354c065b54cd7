#include "scene/io/mesh_scan.h"

#include <cctype>
#include <filesystem>
#include <string>

#include "scene/io/mesh_scan_common.h"

namespace gf::detail {

void ValidateMeshFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  void (*validate)(mesh_scan::Source&) = nullptr;
  if (ext == ".ply") {
    validate = mesh_scan::ValidatePly;
  } else if (ext == ".obj") {
    validate = mesh_scan::ValidateObj;
  } else if (ext == ".off") {
    validate = mesh_scan::ValidateOff;
  } else if (ext == ".stl") {
    validate = mesh_scan::ValidateStl;
  } else {
    return;
  }
  mesh_scan::Source src(path);
  validate(src);
}

}  // namespace gf::detail
