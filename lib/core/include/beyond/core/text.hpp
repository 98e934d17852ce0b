#pragma once
/// @file Small text helpers shared by the readers.
#include <string>

namespace beyond {

/// `s` with A-Z turned into a-z and every other byte (UTF-8 included) kept: the same whatever the
/// C locale, so names, categories and file extensions compare alike on every machine.
inline std::string lower_ascii(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

}  // namespace beyond
