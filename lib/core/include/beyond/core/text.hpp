#pragma once
/// @file Small text helpers shared by the readers.
#include <cstdint>
#include <string>

namespace beyond {

/// `s` with A-Z turned into a-z and every other byte (UTF-8 included) kept: the same whatever the
/// C locale, so names, categories and file extensions compare alike on every machine.
inline std::string lower_ascii(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

/// The low `digits` hexadecimal digits of `v` (leading zeros kept), lower-case unless `upper`:
/// hashes in fingerprints and file headers, colours in semantic descriptors.
inline std::string hex_digits(uint64_t v, int digits = 16, bool upper = false) {
  const char* const set = upper ? "0123456789ABCDEF" : "0123456789abcdef";
  std::string s(static_cast<size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i, v >>= 4) s[static_cast<size_t>(i)] = set[v & 0xfu];
  return s;
}

}  // namespace beyond
