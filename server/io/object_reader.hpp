#pragma once
// Step one of reading a JSON document (syntax): one object at a time, with the JSON pointer of
// every value it hands out, refusing fields nobody asked for. The instance reader and the drone
// profile reader share it; errors are Errors (wrong_type, missing_field, unknown_field,
// invalid_value for a number that is not finite) with the pointer.
#include <cmath>
#include <set>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace sunroute::io {

using nlohmann::json;

inline std::string type_name(const json& value) {
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

class ObjectReader {
 public:
  // `format`: where the fields are documented, for the unknown-field message.
  ObjectReader(const json& value, std::string pointer, std::string_view what,
               std::string_view format = "docs/CLI.md for the instance format")
      : value_(value), pointer_(std::move(pointer)), format_(format) {
    if (!value.is_object())
      fail(ErrorCode::wrong_type, std::string(what) + " must be an object, not " + type_name(value),
           pointer_);
  }

  std::string pointer(std::string_view key) const { return pointer_ + "/" + std::string(key); }
  bool has(std::string_view key) {
    known_.insert(std::string(key));
    return value_.contains(key);
  }
  const json& get(std::string_view key) {
    if (!has(key))
      fail(ErrorCode::missing_field, "missing required field \"" + std::string(key) + "\"",
           pointer(key));
    return value_.at(std::string(key));
  }

  double number(std::string_view key) { return as_number(get(key), pointer(key)); }
  double number(std::string_view key, double fallback) { return has(key) ? number(key) : fallback; }
  std::string string(std::string_view key) { return as_string(get(key), pointer(key)); }
  std::string string(std::string_view key, std::string fallback) {
    return has(key) ? string(key) : fallback;
  }
  bool boolean(std::string_view key, bool fallback) {
    if (!has(key)) return fallback;
    const json& value = get(key);
    if (!value.is_boolean())
      fail(ErrorCode::wrong_type,
           "\"" + std::string(key) + "\" must be true or false, not " + type_name(value),
           pointer(key));
    return value.get<bool>();
  }

  // Call after reading every field: anything left is unknown.
  void finish() const {
    for (const auto& [key, value] : value_.items())
      if (!known_.contains(key))
        fail(ErrorCode::unknown_field,
             "unknown field \"" + key + "\" (see " + std::string(format_) + ")", pointer(key));
  }

  static double as_number(const json& value, const std::string& pointer) {
    if (!value.is_number())
      fail(ErrorCode::wrong_type, "must be a number, not " + type_name(value), pointer);
    const double number = value.get<double>();
    if (!std::isfinite(number)) fail(ErrorCode::invalid_value, "must be a finite number", pointer);
    return number;
  }
  static std::string as_string(const json& value, const std::string& pointer) {
    if (!value.is_string())
      fail(ErrorCode::wrong_type, "must be a string, not " + type_name(value), pointer);
    return value.get<std::string>();
  }

 private:
  const json& value_;
  std::string pointer_;
  std::string_view format_;
  std::set<std::string> known_;
};

}  // namespace sunroute::io
