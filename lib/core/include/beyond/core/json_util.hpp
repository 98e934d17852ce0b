#pragma once
/// @file Checked access to JSON fields: errors name the file and the field path.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace beyond {

/// A view of a JSON value that knows where it came from, for error messages.
class JsonField {
 public:
  JsonField(const json& j, std::string file, std::string path = "")
      : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  const json& value() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return j_->is_object() && j_->contains(key); }

  /// Child by key; throws InputError if missing.
  JsonField operator[](const std::string& key) const;
  /// Child by index; throws if out of range or not an array.
  JsonField operator[](size_t index) const;
  size_t size() const;

  [[noreturn]] void fail(const std::string& message) const;

  std::string as_string() const;
  double as_double() const;  ///< finite numbers only: NaN/inf are errors
  int64_t as_int() const;
  bool as_bool() const;
  /// [x, y, z], finite, each |value| <= kMaxCoordinate (1e6 m: larger is a corrupt file).
  Eigen::Vector3d as_vec3() const;
  static constexpr double kMaxCoordinate = 1e6;

  template <class T>
  T get_or(const std::string& key, T fallback) const {
    if (!has(key) || (*j_)[key].is_null()) return fallback;
    if constexpr (std::is_same_v<T, std::string>)
      return (*this)[key].as_string();
    else if constexpr (std::is_same_v<T, bool>)
      return (*this)[key].as_bool();
    else if constexpr (std::is_integral_v<T>)
      return static_cast<T>((*this)[key].as_int());
    else
      return static_cast<T>((*this)[key].as_double());
  }

 private:
  const json* j_;
  std::string file_;
  std::string path_;
};

/// True when `s` is valid UTF-8, as every string written into a JSON file must be (nlohmann
/// refuses to serialise anything else).
bool is_valid_utf8(const std::string& s);

}  // namespace beyond
