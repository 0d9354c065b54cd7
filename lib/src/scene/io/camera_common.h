// Internal: what the camera-file readers and writer share (camera_json.cpp,
// colmap.cpp): reading a whole file, the checks of rotations and intrinsics,
// and how cameras are named in messages.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"
#include "internal/json_util.h"
#include "internal/number.h"

namespace gf::detail::camera_io {

using json_util::json;
using json_util::OneLine;

// Cameras are named in messages as ParseCamera names them.
inline constexpr json_util::ListNaming kCameraList{"cameras", "camera"};

inline constexpr double kOrthonormalTolerance = 1e-6;
inline constexpr const char* kOmnidirectionalName = "omnidirectional";
inline constexpr const char* kPinholeName = "pinhole";

// Reads a whole file, or throws InputError "<path>: missing file" and the like.
inline std::string ReadWholeFile(const std::string& path) {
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

// ---------------------------------------------------------------------------
// Validation shared by loading and writing.

// max-abs of RᵀR − I.
inline double OrthonormalityError(const glm::dmat3& r) {
  const glm::dmat3 gram = glm::transpose(r) * r;
  double worst = 0.0;
  for (int col = 0; col < 3; ++col) {
    for (int row = 0; row < 3; ++row) {
      const double expected = (row == col) ? 1.0 : 0.0;
      worst = std::max(worst, std::abs(gram[col][row] - expected));
    }
  }
  return worst;
}

inline std::string FormatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

// Checks the rotation; `where` is the message prefix naming file and camera.
inline void ValidateRotation(const glm::dmat3& r, const std::string& where) {
  const double error = OrthonormalityError(r);
  if (!(error <= kOrthonormalTolerance)) {
    throw InputError(where + ": rotation is not orthonormal (max |R^T R - I| = " +
                     FormatNumber(error) + ", tolerance 1e-06)");
  }
  const double det = glm::determinant(r);
  if (!(det > 0.0)) {
    throw InputError(where + ": rotation has determinant " + FormatNumber(det) +
                     " (a reflection), expected +1");
  }
}

inline void ValidateIntrinsics(const PinholeIntrinsics& k, const std::string& where) {
  const std::pair<const char*, double> numbers[] = {
      {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
  for (const auto& [key, value] : numbers) {
    if (!std::isfinite(value)) {
      throw InputError(where + ": intrinsics." + key + " is not a finite number");
    }
  }
  if (!(k.fx > 0.0)) throw InputError(where + ": intrinsics.fx must be > 0, got " + FormatNumber(k.fx));
  if (!(k.fy > 0.0)) throw InputError(where + ": intrinsics.fy must be > 0, got " + FormatNumber(k.fy));
  if (k.width <= 0) {
    throw InputError(where + ": intrinsics.width must be a positive integer, got " +
                     std::to_string(k.width));
  }
  if (k.height <= 0) {
    throw InputError(where + ": intrinsics.height must be a positive integer, got " +
                     std::to_string(k.height));
  }
}

inline std::string CameraWhere(const std::string& path, std::size_t index, const std::string& name) {
  return path + ": camera " + std::to_string(index) + " (" + name + ")";
}

}  // namespace gf::detail::camera_io
