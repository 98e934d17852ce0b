#pragma once
/// @file Typed errors raised at io boundaries. The CLI maps them to one line and an exit code.
#include <stdexcept>
#include <string>

namespace beyond {

/// Base of all errors this library throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a missing, corrupt or inconsistent file. what() is
/// "<file>: <field>: <message>" (the field part is left out when empty).
class InputError : public Error {
 public:
  InputError(std::string file, std::string field, const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

/// Bad usage: an option value out of range or an inconsistent set of options.
class UsageError : public Error {
 public:
  using Error::Error;
};

/// Process exit codes of the CLI (documented in the README and `beyond --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitVerdictFailed = 1,  ///< the command ran but its verdict is "fail" (a threshold check)
  kExitBadInput = 2,       ///< bad input file or usage (InputError, UsageError, parse errors)
  kExitRuntime = 3,        ///< a runtime failure (I/O, a library error, an unexpected exception)
};

}  // namespace beyond
