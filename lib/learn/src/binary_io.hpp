#pragma once
// Internal: the little-endian binary writer and bounds-checked reader of the sample files.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace beyond {

template <class T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
void put_all(std::string& b, const std::vector<T>& v) {
  put<uint32_t>(b, static_cast<uint32_t>(v.size()));
  b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

struct SampleReader {
  const std::string& bytes;
  size_t pos;
  const fs::path& path;
  template <class T>
  T get() {
    if (pos + sizeof(T) > bytes.size())
      throw InputError(path.string(), "",
                       "truncated sample file (at byte " + std::to_string(pos) + ")");
    T v;
    std::memcpy(&v, bytes.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_all(uint64_t max) {
    const uint32_t k = get<uint32_t>();
    if (k > max || pos + static_cast<uint64_t>(k) * sizeof(T) > bytes.size())
      throw InputError(path.string(), "", "corrupt sample (at byte " + std::to_string(pos) + ")");
    std::vector<T> v(k);
    std::memcpy(v.data(), bytes.data() + pos, k * sizeof(T));
    pos += k * sizeof(T);
    return v;
  }
};

}  // namespace beyond
