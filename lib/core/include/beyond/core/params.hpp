#pragma once
/// @file One table-driven parameter facility for every config struct (modules, sensors, bodies,
/// specs): each field is declared once, with its key, unit, default (the struct's own
/// initialiser), range and a one-line doc; parsing, range checks, `to_json` and the
/// `--describe` listing all come from that one declaration.
///
/// Errors have one format: `<file>: <prefix><key>: <what> (expected <range>)`, e.g.
///   `my.json: params.navigation.inflation: 1.5 is out of range (expected a number in [0, 1])`
///   `my.json: params.foo: unknown parameter (expected one of: depth, planner)`
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

/// One parameter as --describe prints it.
struct ParamInfo {
  std::string key;
  std::string type;   ///< "number", "integer", "bool", "string", "number or null"
  std::string range;  ///< "[0, 1]", "(0, 2]", "one of: a, b", "true or false"
  std::string unit;   ///< "m", "deg", "cells", "" (none)
  std::string doc;    ///< one line
  json default_value;
};
json to_json(const ParamInfo& p);

namespace params_detail {
/// "1", "0.25", "1e-06": the shortest form that reads back the same.
std::string fmt_number(double v);
/// "[lo, hi]" with "(" / ")" for open ends.
std::string interval(double lo, double hi, bool lo_open, bool hi_open);
/// "one of: a, b, c".
std::string one_of(const std::vector<std::string>& values);
/// The value as it appears in an error: numbers as numbers, strings quoted, others dumped.
std::string shown(const json& v);
/// Throws InputError(file, prefix + key, what + " (expected " + expected + ")").
[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& what,
                       const std::string& expected);
double read_number(const json& v, const std::string& file, const std::string& field, double lo,
                   double hi, bool lo_open, bool hi_open);
long long read_integer(const json& v, const std::string& file, const std::string& field,
                       long long lo, long long hi);
bool read_bool(const json& v, const std::string& file, const std::string& field);
/// Any string; `expected` names what the field holds in the error ("a string").
std::string read_string(const json& v, const std::string& file, const std::string& field,
                        const std::string& expected = "a string");
std::string read_choice(const json& v, const std::string& file, const std::string& field,
                        const std::vector<std::string>& values);
}  // namespace params_detail

/// The parameter table of config struct T (one row per field).
template <class T>
class ParamTable {
 public:
  using Self = ParamTable<T>;

  /// A real number in the interval; `unit` e.g. "m" (may be "").
  Self& number(const char* key, double T::*field, double lo, double hi, const char* unit,
               const char* doc, bool lo_open = false, bool hi_open = false) {
    const std::string range = params_detail::interval(lo, hi, lo_open, hi_open);
    Row r{key, "number", range, unit, doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      out.*field = params_detail::read_number(v, file, f, lo, hi, lo_open, hi_open);
    };
    r.write = [=](const T& v) { return json(v.*field); };
    r.check = [=](const T& v, const std::string& file, const std::string& f) {
      params_detail::read_number(json(v.*field), file, f, lo, hi, lo_open, hi_open);
    };
    rows_.push_back(std::move(r));
    return *this;
  }
  /// A real number, or null / absent for "unset" (the module derives it).
  Self& optional_number(const char* key, std::optional<double> T::*field, double lo, double hi,
                        const char* unit, const char* doc, bool lo_open = false) {
    const std::string range = params_detail::interval(lo, hi, lo_open, false) + " or null";
    Row r{key, "number or null", range, unit, doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      if (v.is_null())
        (out.*field).reset();
      else
        out.*field = params_detail::read_number(v, file, f, lo, hi, lo_open, false);
    };
    r.write = [=](const T& v) { return (v.*field) ? json(*(v.*field)) : json(nullptr); };
    r.check = [=](const T& v, const std::string& file, const std::string& f) {
      if (v.*field) params_detail::read_number(json(*(v.*field)), file, f, lo, hi, lo_open, false);
    };
    rows_.push_back(std::move(r));
    return *this;
  }
  /// An integer in [lo, hi].
  Self& integer(const char* key, int T::*field, long long lo, long long hi, const char* unit,
                const char* doc) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    Row r{key, "integer", range, unit, doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      out.*field = static_cast<int>(params_detail::read_integer(v, file, f, lo, hi));
    };
    r.write = [=](const T& v) { return json(v.*field); };
    r.check = [=](const T& v, const std::string& file, const std::string& f) {
      params_detail::read_integer(json(v.*field), file, f, lo, hi);
    };
    rows_.push_back(std::move(r));
    return *this;
  }
  Self& boolean(const char* key, bool T::*field, const char* doc) {
    Row r{key, "bool", "true or false", "", doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      out.*field = params_detail::read_bool(v, file, f);
    };
    r.write = [=](const T& v) { return json(v.*field); };
    r.check = [](const T&, const std::string&, const std::string&) {};
    rows_.push_back(std::move(r));
    return *this;
  }
  /// Free text (a command line, a name): any string.
  Self& text(const char* key, std::string T::*field, const char* doc) {
    Row r{key, "string", "any string", "", doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      out.*field = params_detail::read_string(v, file, f);
    };
    r.write = [=](const T& v) { return json(v.*field); };
    r.check = [](const T&, const std::string&, const std::string&) {};
    rows_.push_back(std::move(r));
    return *this;
  }
  /// A string from a closed set.
  Self& choice(const char* key, std::string T::*field, std::vector<std::string> values,
               const char* doc) {
    Row r{key, "string", params_detail::one_of(values), "", doc, {}, {}, {}};
    r.read = [=](const json& v, const std::string& file, const std::string& f, T& out) {
      out.*field = params_detail::read_choice(v, file, f, values);
    };
    r.write = [=](const T& v) { return json(v.*field); };
    r.check = [=](const T& v, const std::string& file, const std::string& f) {
      params_detail::read_choice(json(v.*field), file, f, values);
    };
    rows_.push_back(std::move(r));
    return *this;
  }

  /// Overrides the fields of `out` that `j` (an object) names. Unknown keys, wrong types and
  /// values out of range throw InputError(file, prefix + key, ...); `prefix` is e.g. "params.".
  void read(const json& j, const std::string& file, const std::string& prefix, T& out) const {
    if (!j.is_object())
      params_detail::fail(file, strip_dot(prefix), params_detail::shown(j) + " is not an object",
                          "an object with keys " + keys_text());
    for (auto it = j.begin(); it != j.end(); ++it) {
      const Row* row = find(it.key());
      if (row == nullptr)
        params_detail::fail(file, prefix + it.key(), "unknown parameter", keys_text());
      row->read(*it, file, prefix + it.key(), out);
    }
  }
  /// The part of object `j` (at `prefix`, e.g. "bins[0].") that this table reads, for structs
  /// with fields the table does not cover: the `extra` keys are left to the caller, any other
  /// key is an unknown parameter. With `null_is_default`, a null value counts as absent.
  json table_part(const json& j, const std::string& file, const std::string& prefix,
                  const std::vector<std::string>& extra, bool null_is_default = false) const {
    std::vector<std::string> valid;
    for (const Row& r : rows_) valid.push_back(r.key);
    valid.insert(valid.end(), extra.begin(), extra.end());
    if (!j.is_object())
      params_detail::fail(file, strip_dot(prefix), params_detail::shown(j) + " is not an object",
                          "an object with keys " + params_detail::one_of(valid));
    json part = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (has(it.key())) {
        if (!(null_is_default && it->is_null())) part[it.key()] = *it;
      } else if (std::find(extra.begin(), extra.end(), it.key()) == extra.end()) {
        params_detail::fail(file, prefix + it.key(), "unknown parameter",
                            params_detail::one_of(valid));
      }
    }
    return part;
  }
  /// `defaults` overridden by `j`.
  T parse(const json& j, const std::string& file, const std::string& prefix,
          T defaults = T{}) const {
    read(j, file, prefix, defaults);
    return defaults;
  }
  /// Range checks of every field (for values set in code rather than read).
  void validate(const T& v, const std::string& file, const std::string& prefix) const {
    for (const Row& r : rows_) r.check(v, file, prefix + r.key);
  }
  /// Every field, in table order.
  ordered_json to_json(const T& v) const {
    ordered_json j = ordered_json::object();
    for (const Row& r : rows_) j[r.key] = r.write(v);
    return j;
  }
  /// The rows with the defaults of `defaults`.
  std::vector<ParamInfo> describe(const T& defaults = T{}) const {
    std::vector<ParamInfo> out;
    for (const Row& r : rows_)
      out.push_back({r.key, r.type, r.range, r.unit, r.doc, r.write(defaults)});
    return out;
  }
  bool empty() const { return rows_.empty(); }
  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// "one of: a, b" over the keys, or "no parameters".
  std::string keys_text() const {
    if (rows_.empty()) return "no parameters";
    std::vector<std::string> k;
    for (const Row& r : rows_) k.push_back(r.key);
    return params_detail::one_of(k);
  }

 private:
  struct Row {
    std::string key, type, range, unit, doc;
    std::function<void(const json&, const std::string&, const std::string&, T&)> read;
    std::function<json(const T&)> write;
    std::function<void(const T&, const std::string&, const std::string&)> check;
  };
  const Row* find(const std::string& key) const {
    for (const Row& r : rows_)
      if (r.key == key) return &r;
    return nullptr;
  }
  static std::string strip_dot(const std::string& p) {
    return !p.empty() && p.back() == '.' ? p.substr(0, p.size() - 1) : p;
  }
  std::vector<Row> rows_;
};

}  // namespace beyond
