// beyond: batch evaluation toolkit for object-goal navigation. Thin entry point: parses the
// command line, runs one subcommand, and maps errors to one line on stderr and an exit code.
#include "beyond_revision.hpp"
#include "command.hpp"

#include <beyond/core/error.hpp>
#include <beyond/core/log.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace beyond::cli {

namespace {
struct Entry {
  std::string name, description;
  Setup setup;
};
std::vector<Entry>& registry() {
  static std::vector<Entry> r;
  return r;
}
}  // namespace

bool register_command(const char* name, const char* description, Setup setup) {
  registry().push_back({name, description, std::move(setup)});
  return true;
}

}  // namespace beyond::cli

int main(int argc, char** argv) {
  using namespace beyond;
  CLI::App app{"beyond — batch evaluation of object-goal navigation (ObjectNav) pipelines"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok; 1 a threshold verdict failed (report --thresholds); 2 bad input or "
      "usage (one line naming the file and the field); 3 a runtime failure.");
  app.set_version_flag("--version",
                       std::string("beyond ") + BEYOND_VERSION + " (git " + BEYOND_REVISION + ")");
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Print errors only");
  app.add_flag("-v,--verbose", verbose, "Print debug messages");

  auto& reg = cli::registry();
  std::sort(reg.begin(), reg.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, cli::Runner>> subs;
  for (auto& e : reg) {
    CLI::App* sub = app.add_subcommand(e.name, e.description);
    subs.emplace_back(sub, e.setup(*sub));
  }

  // No arguments: the subcommands, as --help shows them.
  if (argc <= 1) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s (see 'beyond --help')\n", e.what());
    return kExitBadInput;
  }
  set_log_level(quiet ? LogLevel::kError : verbose ? LogLevel::kDebug : LogLevel::kInfo);

  for (auto& [sub, run] : subs) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const InputError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    } catch (const UsageError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitBadInput;
    } catch (const Error& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitRuntime;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return kExitRuntime;
    }
  }
  return kExitBadInput;
}
