// beyond slurm: one evaluation as a Slurm job array (one shard per task, each resumable) plus a
// dependent report job that merges the shards (lib/eval/include/beyond/eval/slurm.hpp).
#include "command.hpp"

#include <beyond/agents/agent.hpp>
#include <beyond/core/error.hpp>
#include <beyond/eval/slurm.hpp>

#include <unistd.h>

#include <iostream>
#include <sstream>

namespace {

struct Options {
  beyond::SlurmOptions slurm;
  std::string episodes, out, scenes_dir = "datasets", eval_args, report_args;
  bool submit = false;
};

std::vector<std::string> split_args(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string a; in >> a;) out.push_back(a);
  return out;
}

/// The running binary's path (/proc/self/exe), so the jobs run this very build.
std::string self_path() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw beyond::Error("cannot find the beyond binary's path (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

int run(Options& a) {
  using namespace beyond;
  SlurmOptions& o = a.slurm;
  o.episodes = a.episodes;
  o.out_dir = a.out;
  o.scenes_dir = a.scenes_dir;
  o.eval_args = split_args(a.eval_args);
  o.report_args = split_args(a.report_args);
  o.beyond_bin = self_path();
  std::error_code ec;
  if (!fs::exists(o.episodes, ec)) throw InputError(o.episodes.string(), "", "no such episodes");
  (void)resolve_pipeline(o.pipeline);  // a bad name or preset file fails here, not in the jobs
  const SlurmScripts s = write_slurm_scripts(o);
  std::cout << "wrote " << s.eval_script.string() << " (array of " << o.shards << " tasks), "
            << s.report_script.string() << ", " << s.submit_script.string() << "\n";
  if (!a.submit) {
    std::cout << "submit with: " << s.submit_script.string() << "\n";
    return kExitOk;
  }
  std::cout << submit_slurm(s);
  return kExitOk;
}

beyond::cli::Runner setup(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--episodes", o->episodes, "Episode dataset folder or file")->required();
  sub.add_option("--pipeline", o->slurm.pipeline, "Pipeline: a built-in preset or a preset file")
      ->required();
  sub.add_option("--out", o->out, "Run folder: shards/, report/, slurm/ (scripts and logs)")
      ->required();
  sub.add_option("--shards", o->slurm.shards, "Array tasks (one shard each)")
      ->required()
      ->check(CLI::Range(1, 10000));
  sub.add_option("--scenes-dir", o->scenes_dir, "Folder scene_ids are relative to")
      ->capture_default_str();
  sub.add_option("--partition", o->slurm.partition, "#SBATCH --partition");
  sub.add_option("--time", o->slurm.time, "#SBATCH --time per task")->capture_default_str();
  sub.add_option("--cpus", o->slurm.cpus, "#SBATCH --cpus-per-task (eval --threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  sub.add_option("--mem", o->slurm.mem, "#SBATCH --mem");
  sub.add_option("--account", o->slurm.account, "#SBATCH --account");
  sub.add_option("--eval-args", o->eval_args,
                 "More beyond eval options for every shard, e.g. \"--seed 3 --sensor fast\"");
  sub.add_option("--report-args", o->report_args,
                 "More beyond report options, e.g. \"--no-plots --thresholds t.json\"");
  sub.add_flag("--submit", o->submit, "Submit with sbatch (the array, then the report job)");
  sub.footer("Exit codes: 0 ok, 2 bad input or usage, 3 sbatch failed.");
  return [o] { return run(*o); };
}

}  // namespace

BEYOND_COMMAND(slurm, "slurm",
               "Write (and --submit) a Slurm job array evaluating one shard per task, and a "
               "dependent job merging them into one report",
               setup);
