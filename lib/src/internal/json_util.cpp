#include "internal/json_util.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gf::json_util {

json ParseFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {  // parse_error, and out_of_range 406 for 1e999
    std::string message = e.what();
    // nlohmann prefixes "[json.exception.parse_error.101] "; keep the useful part.
    const auto bracket = message.find("] ");
    if (bracket != std::string::npos) message = message.substr(bracket + 2);
    throw InputError(path + ": malformed JSON: " + message);
  }
}

void RequireOnlyKeys(const json& object, std::initializer_list<const char*> allowed,
                     const std::string& where) {
  if (!object.is_object()) throw InputError(where + ": expected a JSON object");
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::string list;
      for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
      throw InputError(where + ": unknown key '" + item.key() + "' (allowed: " + list + ")");
    }
  }
}

double FiniteNumber(const json& object, const char* key, const std::string& where) {
  if (!object.contains(key)) throw InputError(where + ": missing '" + key + "'");
  const json& value = object.at(key);
  if (!value.is_number()) throw InputError(where + ": '" + key + "' must be a number");
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(where + ": '" + key + "' is not a finite number");
  return number;
}

double FiniteNumberOr(const json& object, const char* key, double fallback, const std::string& where) {
  return object.contains(key) ? FiniteNumber(object, key, where) : fallback;
}

int IntegerOr(const json& object, const char* key, int fallback, const std::string& where) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_number_integer()) throw InputError(where + ": '" + key + "' must be an integer");
  const long long number = value.get<long long>();
  if (number < -1000000000LL || number > 1000000000LL) {
    throw InputError(where + ": '" + key + "' is out of range");
  }
  return static_cast<int>(number);
}

std::string StringOr(const json& object, const char* key, const std::string& fallback,
                     const std::string& where) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_string()) throw InputError(where + ": '" + key + "' must be a string");
  return value.get<std::string>();
}

}  // namespace gf::json_util
