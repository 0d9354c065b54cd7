// Internal: the one set of helpers for reading JSON at the input boundary
// (scene, cameras, guidance, reference files). Every failure is one line, an
// InputError that starts with the file's path (and where inside it).
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "guidefield/core/error.h"

namespace gf::json_util {

using nlohmann::json;

// A value quoted from input is cut after this many bytes in messages.
inline constexpr std::size_t kMaxQuotedBytes = 200;

// `text` with line breaks replaced by spaces, other control characters and
// invalid UTF-8 escaped and cut after kMaxQuotedBytes (PrintableText):
// messages stay on one printable line, whatever a file puts in a key or a name.
std::string OneLine(std::string text);

// How the items of a top-level list are named in messages: {"cameras",
// "camera"} names root["cameras"][3] "camera 3 (img_003)" (with its "name",
// if that came first), as the cameras loader does.
struct ListNaming {
  const char* key;
  const char* noun;
};

// Parses `text`, read from `path`. Malformed JSON is "<path>: malformed JSON:
// <the parser's message>". A number beyond the range of a double (1e999),
// which the parser refuses, is named: "<path>: view.fov_deg is not a finite
// number (1e999 is out of the range of a double)".
json Parse(const std::string& text, const std::string& path, const ListNaming* list = nullptr);

// Reads and parses a whole file; a missing file is "<path>: file not found".
json ParseFile(const std::string& path, const ListNaming* list = nullptr);

// Rejects keys not in `allowed` (a typo must not silently change a result):
// "<where>: unknown key "fov" (allowed: ...)". Also rejects a non-object.
void RequireOnlyKeys(const json& object, std::initializer_list<const char*> allowed, const std::string& where);

// One value; `label` names it in messages ("position[1]", "intrinsics.fx").
double FiniteValue(const json& value, const std::string& label, const std::string& where);
// An integer in [min, max] (JSON's 40.0 is not one).
int IntegerValue(const json& value, const std::string& label, int min, int max, const std::string& where);

// object[key]; a missing key is "<where>: <key> is missing" (the ...Or forms
// return `fallback` instead).
double FiniteNumber(const json& object, const char* key, const std::string& where);
double FiniteNumberOr(const json& object, const char* key, double fallback, const std::string& where);
// An integer in [-10^9, 10^9].
int IntegerOr(const json& object, const char* key, int fallback, const std::string& where);
std::string StringOr(const json& object, const char* key, const std::string& fallback, const std::string& where);

}  // namespace gf::json_util
