#include "internal/json_util.h"

#include "internal/files.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace gf::json_util {
namespace {

// nlohmann refuses a number that overflows a double (1e999) while parsing,
// with a message that does not say where. This second pass re-parses with a
// SAX handler that tracks the path to the current value and, on that error,
// describes it, e.g. "view.fov_deg" or "camera 3 (img_003): position[1]".
class NumberOverflowLocator : public nlohmann::json_sax<json> {
 public:
  explicit NumberOverflowLocator(const ListNaming* list) : list_(list) {}

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t& value) override {
    // Remember an item's name for the message.
    if (!stack_.empty() && !stack_.back().is_array && stack_.back().key == "name") {
      stack_.back().name = value;
      stack_.back().has_name = true;
    }
    return Value();
  }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& value) override {
    stack_.back().key = value;
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t, const std::string& last_token, const json::exception& e) override {
    located_ = true;
    overflow_ = e.id == 406;
    token_ = last_token;
    return false;
  }

  // Message for the error found, or "" if none was (or it was not an overflow).
  std::string Describe() const {
    if (!located_ || !overflow_) return "";
    std::size_t first = 0;
    std::string where;
    // {"cameras": [ {...} ]}: name the item as its loader does.
    if (list_ && stack_.size() >= 2 && !stack_[0].is_array && stack_[0].key == list_->key && stack_[1].is_array) {
      where = std::string(list_->noun) + " " + std::to_string(Child(1));
      // The name is known only if it came before the bad number.
      if (stack_.size() >= 3 && !stack_[2].is_array && stack_[2].has_name) {
        where += " (" + OneLine(stack_[2].name) + ")";
      }
      where += ": ";
      first = 2;
    }
    std::string label;
    for (std::size_t i = first; i < stack_.size(); ++i) {
      if (stack_[i].is_array) {
        label += "[" + std::to_string(Child(i)) + "]";
      } else {
        label += (label.empty() ? "" : ".") + OneLine(stack_[i].key);
      }
    }
    if (label.empty()) label = "the value";
    return where + label + " is not a finite number (" + OneLine(token_) + " is out of the range of a double)";
  }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t count = 0;  // arrays: elements seen, including the current one
    std::string key;        // objects: the current key
    std::string name;       // objects: the value of "name", if seen
    bool has_name = false;
  };

  // Index of the current element of array frame i. Opening a container counts
  // it in its parent, so an enclosing frame's current element is count − 1;
  // the innermost frame's failing value was never delivered, so it is count.
  std::size_t Child(std::size_t i) const {
    const std::size_t count = stack_[i].count;
    return (i + 1 == stack_.size()) ? count : count - 1;
  }
  bool Value() {
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().count;
    return true;
  }
  bool Open(bool is_array) {
    Value();
    stack_.push_back(Frame{});
    stack_.back().is_array = is_array;
    return true;
  }
  bool Close() {
    stack_.pop_back();
    return true;
  }

  const ListNaming* list_;
  std::vector<Frame> stack_;
  bool located_ = false;
  bool overflow_ = false;
  std::string token_;
};

// "a positive integer" and the like, for messages.
std::string IntegerKind(int min, int max) {
  if (max == std::numeric_limits<int>::max()) {
    if (min == 1) return "a positive integer";
    if (min == 0) return "a non-negative integer";
  }
  return "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

}  // namespace

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return PrintableText(text, kMaxQuotedBytes);
}

json Parse(const std::string& text, const std::string& path, const ListNaming* list) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range 406 for 1e999
    if (e.id == 406) {
      NumberOverflowLocator locator(list);
      json::sax_parse(text, &locator);
      const std::string located = locator.Describe();
      if (!located.empty()) throw InputError(path + ": " + located);
    }
    std::string message = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; keep the rest.
    const std::size_t bracket = message.find("] ");
    if (message.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    throw InputError(path + ": malformed JSON: " + OneLine(message));
  }
}

json ParseFile(const std::string& path, const ListNaming* list) {
  RequireRegularFile(path, "file not found");
  return Parse(ReadTextFile(path), path, list);
}

void RequireOnlyKeys(const json& object, std::initializer_list<const char*> allowed, const std::string& where) {
  if (!object.is_object()) throw InputError(where + ": expected a JSON object (got " + object.type_name() + ")");
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* key : allowed) known = known || item.key() == key;
    if (!known) {
      std::string list;
      for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
      throw InputError(where + ": unknown key \"" + OneLine(item.key()) + "\" (allowed: " + list + ")");
    }
  }
}

double FiniteValue(const json& value, const std::string& label, const std::string& where) {
  if (!value.is_number()) {
    throw InputError(where + ": " + label + " is not a number (got " + value.type_name() + ")");
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(where + ": " + label + " is not a finite number");
  return number;
}

int IntegerValue(const json& value, const std::string& label, int min, int max, const std::string& where) {
  const std::string kind = IntegerKind(min, max);
  if (!value.is_number_integer()) {
    throw InputError(where + ": " + label + " must be " + kind + " (got " +
                     (value.is_number() ? std::string("a non-integer number") : value.type_name()) + ")");
  }
  // Unsigned first: a value above int64's range is stored unsigned.
  const bool in_range = value.is_number_unsigned()
                            ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(max) &&
                                  (min <= 0 || value.get<std::uint64_t>() >= static_cast<std::uint64_t>(min))
                            : value.get<std::int64_t>() >= min && value.get<std::int64_t>() <= max;
  if (!in_range) throw InputError(where + ": " + label + " must be " + kind + ", got " + value.dump());
  return value.get<int>();
}

double FiniteNumber(const json& object, const char* key, const std::string& where) {
  if (!object.contains(key)) throw InputError(where + ": " + key + " is missing");
  return FiniteValue(object.at(key), key, where);
}

double FiniteNumberOr(const json& object, const char* key, double fallback, const std::string& where) {
  return object.contains(key) ? FiniteNumber(object, key, where) : fallback;
}

int IntegerOr(const json& object, const char* key, int fallback, const std::string& where) {
  if (!object.contains(key)) return fallback;
  constexpr int kLimit = 1000000000;
  return IntegerValue(object.at(key), key, -kLimit, kLimit, where);
}

std::string StringOr(const json& object, const char* key, const std::string& fallback, const std::string& where) {
  if (!object.contains(key)) return fallback;
  const json& value = object.at(key);
  if (!value.is_string()) throw InputError(where + ": " + key + " must be a string");
  return value.get<std::string>();
}

}  // namespace gf::json_util
