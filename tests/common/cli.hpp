#pragma once
// Running the beyond binary from a test: exit code, stdout, stderr.
#include <beyond/core/io.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace beyond::test {

struct CliResult {
  int rc;
  std::string out, err;
};

/// A fresh folder `name`_<pid> in the temporary directory (emptied, then made).
inline fs::path cli_work(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// Runs `beyond ARGS` (a shell command line), capturing its output under `work`.
inline CliResult run_beyond(const std::string& args, const fs::path& work) {
  const std::string cmd = std::string(BEYOND_BIN) + " " + args + " >" + (work / "out").string() +
                          " 2>" + (work / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(work / "out"),
          read_file(work / "err")};
}

/// Under `work`: one generated house (datasets/demo, seed 1) and its Sets 0-2 of the golden spec
/// (tests/fixtures/golden/spec.json: 1 episode per class and set, 8 per set) in episodes/, with
/// the navmesh cache in cache/. Returns false when a command failed.
inline bool make_small_episode_set(const fs::path& work) {
  const std::string spec = std::string(BEYOND_FIXTURES) + "/golden/spec.json";
  return run_beyond("-q gen-scenes --out " + (work / "datasets/demo").string() +
                        " --count 2 --train 1 --seed 1",
                    work)
                 .rc == 0 &&
         run_beyond("-q gen-episodes --scenes " + (work / "datasets/demo").string() +
                        " --split test --spec " + spec + " --out " + (work / "episodes").string() +
                        " --cache " + (work / "cache").string(),
                    work)
                 .rc == 0;
}

}  // namespace beyond::test
