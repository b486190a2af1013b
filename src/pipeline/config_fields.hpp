#pragma once
// One list of fields per Config struct, walked by a reader (JSON -> struct, checking names and
// types) and by a writer (struct -> JSON): the file format cannot drift from the structs.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "facet/core/error.hpp"

namespace facet::pipeline::detail {

/// A name for each value of an enum, for the JSON file.
template <typename E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

/// Reads the fields of one JSON object into a struct; unknown keys are an error at Finish().
class FieldReader {
 public:
  FieldReader(const nlohmann::json& object, std::string path, std::string source)
      : object_(object), path_(std::move(path)), source_(std::move(source)) {
    if (!object_.is_object()) Fail(path_.empty() ? "the configuration" : path_, "expected an object");
  }

  template <typename T>
  void Field(const char* key, T& value) {
    const nlohmann::json* v = Take(key);
    if (v == nullptr) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (!v->is_boolean()) Fail(Path(key), "expected true or false");
      value = v->get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!v->is_number_integer() || (std::is_unsigned_v<T> && v->get<long long>() < 0))
        Fail(Path(key), std::is_unsigned_v<T> ? "expected a non-negative integer" : "expected an integer");
      value = v->get<T>();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v->is_number()) Fail(Path(key), "expected a number");
      value = v->get<T>();
    } else {
      static_assert(std::is_same_v<T, std::string>);
      if (!v->is_string()) Fail(Path(key), "expected a string");
      value = v->get<std::string>();
    }
  }

  template <typename E, std::size_t N>
  void Enum(const char* key, E& value, const EnumNames<E, N>& names) {
    const nlohmann::json* v = Take(key);
    if (v == nullptr) return;
    std::string list;
    for (const auto& [e, name] : names) {
      if (v->is_string() && v->get<std::string>() == name) {
        value = e;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    Fail(Path(key), "expected one of " + list + ", got " + v->dump());
  }

  /// The reader of a nested object (absent: an empty object, all defaults).
  FieldReader Child(const char* key) {
    const nlohmann::json* v = Take(key);
    static const nlohmann::json kEmpty = nlohmann::json::object();
    return FieldReader(v != nullptr ? *v : kEmpty, Path(key), source_);
  }

  /// Throws for any key that no Field/Enum/Child asked for.
  void Finish() const {
    for (const auto& [key, v] : object_.items()) {
      (void)v;
      if (!used_.contains(key)) {
        std::string known;
        for (const std::string& k : used_) known += (known.empty() ? "" : ", ") + k;
        Fail(Path(key.c_str()), "unknown key (known here: " + known + ")");
      }
    }
  }

 private:
  const nlohmann::json* Take(const char* key) {
    used_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  std::string Path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const std::string& where, const std::string& message) const {
    throw FormatError(source_, where, message);
  }

  const nlohmann::json& object_;
  std::string path_, source_;
  std::set<std::string> used_;
};

/// Writes the same fields into a JSON object.
class FieldWriter {
 public:
  explicit FieldWriter(nlohmann::json& object) : object_(object) { object_ = nlohmann::json::object(); }

  template <typename T>
  void Field(const char* key, const T& value) {
    object_[key] = value;
  }
  template <typename E, std::size_t N>
  void Enum(const char* key, const E& value, const EnumNames<E, N>& names) {
    for (const auto& [e, name] : names)
      if (e == value) object_[key] = std::string(name);
  }
  FieldWriter Child(const char* key) { return FieldWriter(object_[key]); }
  void Finish() const {}

 private:
  nlohmann::json& object_;
};

}  // namespace facet::pipeline::detail
