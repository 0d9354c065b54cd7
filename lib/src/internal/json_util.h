// Internal: strict reading of JSON objects at the input boundary. Every
// failure is an InputError that starts with the file's path.
#pragma once

#include <cmath>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"

namespace gf::json_util {

using nlohmann::json;

// Parses a whole file; a missing file or malformed JSON is an InputError.
json ParseFile(const std::string& path);

// Rejects keys not in `allowed` (a typo must not silently change a result).
void RequireOnlyKeys(const json& object, std::initializer_list<const char*> allowed,
                     const std::string& where);

// A finite number at `object[key]`; `where` names the object for messages.
double FiniteNumber(const json& object, const char* key, const std::string& where);
double FiniteNumberOr(const json& object, const char* key, double fallback, const std::string& where);
int IntegerOr(const json& object, const char* key, int fallback, const std::string& where);
std::string StringOr(const json& object, const char* key, const std::string& fallback,
                     const std::string& where);

}  // namespace gf::json_util
