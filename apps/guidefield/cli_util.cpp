#include "cli_util.h"

#include "guidefield/core/units.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string_view>

#include "guidefield/core/error.h"
#include "internal/number.h"

namespace gf::cli {

std::optional<std::vector<double>> ParseNumbers(const std::string& text, std::size_t count) {
  std::vector<double> values;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = text.find(',', begin);
    const std::size_t length = comma == std::string::npos ? std::string::npos : comma - begin;
    const std::string_view item = TrimBlanks(std::string_view(text).substr(begin, length));
    double value = 0.0;
    if (values.size() == count || ParseDouble(item, &value) != NumberStatus::kOk) return std::nullopt;
    values.push_back(value);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (values.size() != count) return std::nullopt;
  return values;
}

Pose ParsePose(const std::string& text, const std::string& argument) {
  const std::optional<std::vector<double>> values = ParseNumbers(text, 3);
  if (!values) {
    throw InputError(argument + ": '" + text + "' is not X,Y,THETA (three finite numbers: metres, metres, degrees)");
  }
  for (double v : *values) {
    if (!WithinCoordinateLimit(v)) {
      throw InputError(argument + ": '" + text + "' is beyond 1e6 (the coordinate limit, metres and degrees)");
    }
  }
  return {(*values)[0], (*values)[1], (*values)[2]};
}

std::optional<int> ParseIndex(const std::string& text, std::size_t count) {
  if (count == 0) return std::nullopt;
  const std::size_t last = std::min<std::size_t>(count - 1, std::numeric_limits<int>::max());
  std::int64_t index = 0;
  if (ParseInteger(TrimBlanks(text), 0, static_cast<std::int64_t>(last), &index) != NumberStatus::kOk) {
    return std::nullopt;
  }
  return static_cast<int>(index);
}

}  // namespace gf::cli
