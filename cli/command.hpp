#pragma once
/// @file Subcommand registry. Each cli/cmd_*.cpp registers itself with BEYOND_COMMAND; the
/// setup function declares the subcommand's options and returns the function that runs it.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace beyond::cli {

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

bool register_command(const char* name, const char* description, Setup setup);

/// --doors open|closed|as-modelled (beyond::DoorMode), for the commands that load scenes.
inline void add_doors_option(CLI::App& sub, std::string& doors) {
  sub.add_option("--doors", doors,
                 "Door leaves of a model without a sidecar (IFC: drawn closed): open leaves them "
                 "out, closed fills each door's bounds, as-modelled keeps them")
      ->check(CLI::IsMember({"open", "closed", "as-modelled"}))
      ->capture_default_str();
}

}  // namespace beyond::cli

#define BEYOND_COMMAND(ident, name, description, setup) \
  static const bool beyond_cmd_##ident = ::beyond::cli::register_command(name, description, setup)
