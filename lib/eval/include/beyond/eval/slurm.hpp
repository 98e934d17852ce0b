#pragma once
/// @file `beyond slurm`: one evaluation split into a Slurm job array. Task k of N runs
///   beyond eval --shard k/N --resume --out RUN/shards/k-of-N ...
/// (so a requeued or failed-and-resubmitted task continues its own shard without losing or
/// repeating an episode), and a job that depends on the whole array (afterok) runs
///   beyond report --runs RUN/shards --out RUN/report
/// which merges the shards into one run. The scripts land in RUN/slurm/ (eval.sbatch,
/// report.sbatch, submit.sh) so they can be inspected, edited and submitted by hand.
#include <beyond/core/io.hpp>

#include <string>
#include <vector>

namespace beyond {

struct SlurmOptions {
  fs::path beyond_bin;   ///< the beyond binary the jobs run (absolute)
  fs::path episodes;     ///< --episodes of every shard
  std::string pipeline;  ///< --pipeline (a built-in name or a preset file)
  fs::path out_dir;      ///< RUN
  fs::path scenes_dir = "datasets";
  int shards = 1;                 ///< N, [1, 10000]
  std::string partition;          ///< #SBATCH --partition (empty: the cluster's default)
  std::string time = "04:00:00";  ///< #SBATCH --time per task
  int cpus = 2;                   ///< #SBATCH --cpus-per-task (eval --threads)
  std::string mem;                ///< #SBATCH --mem (empty: the cluster's default)
  std::string account;            ///< #SBATCH --account (empty: none)
  /// Further `beyond eval` arguments for every shard (e.g. "--seed", "3", "--sensor", "fast").
  std::vector<std::string> eval_args;
  /// Further `beyond report` arguments (e.g. "--no-plots").
  std::vector<std::string> report_args;
};

struct SlurmScripts {
  fs::path dir;            ///< RUN/slurm
  fs::path eval_script;    ///< the job array
  fs::path report_script;  ///< the dependent report job
  fs::path submit_script;  ///< submits both (sbatch --parsable, --dependency=afterok)
};

/// The shard folder of task k of n, relative to RUN: "shards/<k>-of-<n>".
std::string slurm_shard_dir(int k, int n);
/// `s` quoted for a POSIX shell (single quotes).
std::string shell_quote(const std::string& s);
/// Writes the three scripts (atomically; paths made absolute). @throws UsageError for bad
/// options.
SlurmScripts write_slurm_scripts(const SlurmOptions& options);
/// Runs submit.sh: returns its output (the two job ids). @throws Error when sbatch fails.
std::string submit_slurm(const SlurmScripts& scripts);

}  // namespace beyond
