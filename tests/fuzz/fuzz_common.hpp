#pragma once
/// @file What every fuzz target shares: the input as a file in a folder of this process (the
/// readers under test take paths), and the rule every reader promises: bad input is an
/// InputError or a UsageError (exit 2 in the CLI) and nothing else. Any other exception escapes
/// the target, and libFuzzer reports it as a crash with the input that caused it.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace beyond::fuzz {

/// A folder for this process's input files (libFuzzer's -jobs/-fork run several processes).
inline const fs::path& work_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("beyond-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `bytes` to work_dir()/name (replacing it) and returns the path.
inline fs::path write_input(const std::string& name, std::string_view bytes) {
  const fs::path path = work_dir() / name;
  write_file_atomic(path, std::string(bytes));
  return path;
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs `read`; true when it returned, false when it refused the input the documented way.
template <class F>
bool accepts(F&& read) {
  try {
    read();
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const UsageError&) {
    return false;
  }
}

/// A property the reader promises on accepted input (a round trip, a validation): a violation
/// is a crash that libFuzzer keeps.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property violated: %s\n", what);
    std::abort();
  }
}

}  // namespace beyond::fuzz
