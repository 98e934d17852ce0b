#include <beyond/core/params.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace beyond {

json to_json(const ParamInfo& p) {
  json j{{"key", p.key},
         {"type", p.type},
         {"range", p.range},
         {"default", p.default_value},
         {"doc", p.doc}};
  if (!p.unit.empty()) j["unit"] = p.unit;
  return j;
}

namespace params_detail {

std::string fmt_number(double v) {
  if (!std::isfinite(v)) return v != v ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  // %g takes an exponent once it reaches the precision ("2e+01" for 20, "1e+03" for 1000):
  // print those without one (more digits only, so it still reads back the same).
  if (const char* e = std::strchr(buf, 'e')) {
    const int exponent = std::atoi(e + 1);
    if (exponent >= 0 && exponent < 17) std::snprintf(buf, sizeof buf, "%.*g", exponent + 1, v);
  }
  return buf;
}

std::string interval(double lo, double hi, bool lo_open, bool hi_open) {
  return std::string(lo_open ? "(" : "[") + fmt_number(lo) + ", " + fmt_number(hi) +
         (hi_open ? ")" : "]");
}

std::string one_of(const std::vector<std::string>& values) {
  std::string out = "one of: ";
  for (size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + values[i];
  return out;
}

std::string shown(const json& v) {
  if (v.is_number_float()) return fmt_number(v.get<double>());
  const std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

void fail(const std::string& file, const std::string& field, const std::string& what,
          const std::string& expected) {
  throw InputError(file, field, what + " (expected " + expected + ")");
}

double read_number(const json& v, const std::string& file, const std::string& field, double lo,
                   double hi, bool lo_open, bool hi_open) {
  const std::string expected = "a number in " + interval(lo, hi, lo_open, hi_open);
  if (!v.is_number()) fail(file, field, shown(v) + " is not a number", expected);
  const double x = v.get<double>();
  const bool in = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  if (!in) fail(file, field, shown(v) + " is out of range", expected);
  return x;
}

long long read_integer(const json& v, const std::string& file, const std::string& field,
                       long long lo, long long hi) {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  // JSON has one number type: an integral float (4.0, as some writers put it) is an integer.
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x) || x != std::floor(x))
      fail(file, field, shown(v) + " is not an integer", expected);
    if (x < static_cast<double>(lo) || x > static_cast<double>(hi) || std::abs(x) >= 9.2e18)
      fail(file, field, shown(v) + " is out of range", expected);
    return static_cast<long long>(x);
  }
  if (!v.is_number_integer()) fail(file, field, shown(v) + " is not an integer", expected);
  // Unsigned values above the signed range read as out of range, never wrap.
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    fail(file, field, shown(v) + " is out of range", expected);
  const long long x = v.get<long long>();
  if (x < lo || x > hi) fail(file, field, shown(v) + " is out of range", expected);
  return x;
}

bool read_bool(const json& v, const std::string& file, const std::string& field) {
  if (!v.is_boolean()) fail(file, field, shown(v) + " is not a boolean", "true or false");
  return v.get<bool>();
}

std::string read_string(const json& v, const std::string& file, const std::string& field,
                        const std::string& expected) {
  if (!v.is_string()) fail(file, field, shown(v) + " is not a string", expected);
  return v.get<std::string>();
}

std::string read_choice(const json& v, const std::string& file, const std::string& field,
                        const std::vector<std::string>& values) {
  if (!v.is_string()) fail(file, field, shown(v) + " is not a string", one_of(values));
  const std::string s = v.get<std::string>();
  for (const auto& x : values)
    if (x == s) return s;
  fail(file, field, shown(v) + " is not a known value", one_of(values));
}

}  // namespace params_detail

}  // namespace beyond
