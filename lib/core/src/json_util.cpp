#include <beyond/core/json_util.hpp>

namespace beyond {

JsonField JsonField::operator[](const std::string& key) const {
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!j_->is_object())
    throw InputError(file_, path_.empty() ? "<root>" : path_, "expected an object");
  auto it = j_->find(key);
  if (it == j_->end()) throw InputError(file_, child, "missing key");
  return JsonField(*it, file_, child);
}

JsonField JsonField::operator[](size_t index) const {
  const std::string child = path_ + "[" + std::to_string(index) + "]";
  if (!j_->is_array()) throw InputError(file_, path_, "expected an array");
  if (index >= j_->size()) throw InputError(file_, child, "index out of range");
  return JsonField((*j_)[index], file_, child);
}

size_t JsonField::size() const {
  if (!j_->is_array() && !j_->is_object()) fail("expected an array or object");
  return j_->size();
}

void JsonField::fail(const std::string& message) const {
  throw InputError(file_, path_.empty() ? "<root>" : path_, message);
}

std::string JsonField::as_string() const {
  if (!j_->is_string()) fail("expected a string");
  return j_->get<std::string>();
}

double JsonField::as_double() const {
  if (!j_->is_number()) fail("expected a number");
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("not a finite number");
  return v;
}

int64_t JsonField::as_int() const {
  if (j_->is_number_integer() || j_->is_number_unsigned()) return j_->get<int64_t>();
  if (j_->is_number_float()) {
    const double v = j_->get<double>();
    // Whole and within int64's range (converting a double outside it is undefined behaviour;
    // found by tests/fuzz/sidecar: an object id of 1.22e20).
    if (std::isfinite(v) && v == std::floor(v) && v >= -9223372036854775808.0 &&
        v < 9223372036854775808.0)
      return static_cast<int64_t>(v);
  }
  fail("expected an integer");
}

bool JsonField::as_bool() const {
  if (!j_->is_boolean()) fail("expected true or false");
  return j_->get<bool>();
}

Eigen::Vector3d JsonField::as_vec3() const {
  if (!j_->is_array() || j_->size() != 3) fail("expected [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const json& e = (*j_)[static_cast<size_t>(i)];
    // nlohmann writes NaN as null; reading null here means the file held a non-finite value.
    if (!e.is_number()) fail("coordinate " + std::to_string(i) + " is not a finite number");
    v[i] = e.get<double>();
    if (!std::isfinite(v[i])) fail("coordinate " + std::to_string(i) + " is not a finite number");
    // A coordinate beyond 1000 km is a corrupt file, not a building (and would overflow the
    // geometry downstream).
    if (std::abs(v[i]) > kMaxCoordinate)
      fail("coordinate " + std::to_string(i) + " is " + json(v[i]).dump() +
           ", out of range (expected |value| <= 1e6 m)");
  }
  return v;
}

bool is_valid_utf8(const std::string& s) {
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

}  // namespace beyond
