#include <beyond/core/error.hpp>
#include <beyond/eval/slurm.hpp>

#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <sstream>

namespace beyond {

std::string slurm_shard_dir(int k, int n) {
  return "shards/" + std::to_string(k) + "-of-" + std::to_string(n);
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

namespace {

std::string joined_quoted(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) out += " " + shell_quote(a);
  return out;
}

void check(const SlurmOptions& o) {
  if (o.shards < 1 || o.shards > 10000) throw UsageError("--shards must be in [1, 10000]");
  if (o.cpus < 1 || o.cpus > 1024) throw UsageError("--cpus must be in [1, 1024]");
  if (o.out_dir.empty()) throw UsageError("--out is required");
  if (o.episodes.empty()) throw UsageError("--episodes is required");
  if (o.pipeline.empty()) throw UsageError("--pipeline is required");
  for (const std::string* v : {&o.partition, &o.time, &o.mem, &o.account})
    if (v->find_first_of(" \t\n'\"") != std::string::npos)
      throw UsageError("slurm option \"" + *v + "\" must not contain spaces or quotes");
}

fs::path absolute_path(const fs::path& p) {
  return fs::absolute(p).lexically_normal();
}

/// A pipeline argument that names an existing file is made absolute (jobs run elsewhere).
std::string pipeline_arg(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? absolute_path(p).string() : p;
}

std::string sbatch_header(const SlurmOptions& o, const std::string& name, const fs::path& log) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << log.string() << "\n"
    << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  return s.str();
}

void write_script(const fs::path& p, const std::string& text) {
  write_file_atomic(p, text);
  ::chmod(p.c_str(), 0755);
}

}  // namespace

SlurmScripts write_slurm_scripts(const SlurmOptions& o) {
  check(o);
  const fs::path run = absolute_path(o.out_dir);
  SlurmScripts s;
  s.dir = run / "slurm";
  s.eval_script = s.dir / "eval.sbatch";
  s.report_script = s.dir / "report.sbatch";
  s.submit_script = s.dir / "submit.sh";
  fs::create_directories(s.dir / "logs");
  const std::string bin = shell_quote(absolute_path(o.beyond_bin).string());
  const int n = o.shards;

  std::ostringstream eval;
  eval << sbatch_header(o, "beyond-eval", s.dir / "logs" / "eval-%A_%a.out") << "#SBATCH --array=0-"
       << n - 1 << "\n"
       << "#SBATCH --cpus-per-task=" << o.cpus << "\n"
       << "#SBATCH --requeue\n"
       << "# Task k evaluates shard k/" << n << " into its own folder; --resume makes a requeued\n"
       << "# or resubmitted task continue where it stopped (no episode lost or repeated).\n"
       << "set -euo pipefail\n"
       << "k=${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\n"
       << "exec " << bin << " -q eval --episodes "
       << shell_quote(absolute_path(o.episodes).string()) << " --pipeline "
       << shell_quote(pipeline_arg(o.pipeline)) << " --scenes-dir "
       << shell_quote(absolute_path(o.scenes_dir).string()) << " --out "
       << shell_quote(run.string()) << "/shards/\"$k\"-of-" << n << " --shard \"$k\"/" << n
       << " --resume --threads \"${SLURM_CPUS_PER_TASK:-" << o.cpus << "}\""
       << joined_quoted(o.eval_args) << "\n";
  write_script(s.eval_script, eval.str());

  std::ostringstream report;
  report << sbatch_header(o, "beyond-report", s.dir / "logs" / "report-%j.out")
         << "#SBATCH --cpus-per-task=1\n"
         << "# Runs after every task of the array succeeded: merges the shards into one report.\n"
         << "set -euo pipefail\n"
         << "exec " << bin << " report --runs " << shell_quote((run / "shards").string())
         << " --out " << shell_quote((run / "report").string()) << joined_quoted(o.report_args)
         << "\n";
  write_script(s.report_script, report.str());

  std::ostringstream submit;
  submit << "#!/bin/bash\n"
         << "# Submits the eval array, then the report job once every task succeeded.\n"
         << "set -euo pipefail\n"
         << "array=$(sbatch --parsable " << shell_quote(s.eval_script.string()) << ")\n"
         << "array=${array%%;*}\n"
         << "report=$(sbatch --parsable --dependency=afterok:\"$array\" "
         << shell_quote(s.report_script.string()) << ")\n"
         << "echo \"eval array $array, report ${report%%;*}\"\n";
  write_script(s.submit_script, submit.str());
  return s;
}

std::string submit_slurm(const SlurmScripts& s) {
  const std::string cmd = shell_quote(s.submit_script.string()) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) throw Error("cannot run " + s.submit_script.string());
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) out += buf.data();
  const int status = ::pclose(p);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("submitting to Slurm failed (" + s.submit_script.string() + "): " + out);
  return out;
}

}  // namespace beyond
