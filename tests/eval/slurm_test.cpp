// beyond slurm's scripts: one array task per shard, each resuming its own shard folder, a report
// job after the whole array, arguments quoted for the shell. (.ci/slurm_test.sh runs them on a
// real Slurm.)
#include <beyond/core/error.hpp>
#include <beyond/eval/slurm.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

using namespace beyond;

namespace {
fs::path scratch() {
  const fs::path p = fs::temp_directory_path() / ("beyond_slurm_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST(Slurm, ScriptsRunOneResumableShardPerTaskThenTheReport) {
  const fs::path dir = scratch();
  SlurmOptions o;
  o.beyond_bin = "/opt/beyond/bin/beyond";
  o.episodes = dir / "episodes" / "set0";
  o.pipeline = "frontier";
  o.out_dir = dir / "run";
  o.scenes_dir = dir / "datasets";
  o.shards = 16;
  o.partition = "gpu";
  o.cpus = 4;
  o.mem = "8G";
  o.eval_args = {"--seed", "3", "--classes", "chair,bed"};
  o.report_args = {"--no-plots"};
  const SlurmScripts s = write_slurm_scripts(o);
  const std::string eval = read_file(s.eval_script);
  EXPECT_TRUE(has(eval, "#SBATCH --array=0-15\n"));
  EXPECT_TRUE(has(eval, "#SBATCH --partition=gpu\n"));
  EXPECT_TRUE(has(eval, "#SBATCH --cpus-per-task=4\n"));
  EXPECT_TRUE(has(eval, "#SBATCH --mem=8G\n"));
  EXPECT_TRUE(has(eval, "#SBATCH --requeue\n"));
  EXPECT_TRUE(has(eval, "--shard \"$k\"/16 --resume"));
  EXPECT_TRUE(has(eval, "/run'/shards/\"$k\"-of-16"));
  EXPECT_TRUE(has(eval, "'/opt/beyond/bin/beyond' -q eval"));
  EXPECT_TRUE(has(eval, " '--seed' '3' '--classes' 'chair,bed'"));
  const std::string report = read_file(s.report_script);
  EXPECT_TRUE(has(report, " report --runs '" + (dir / "run" / "shards").string() + "'"));
  EXPECT_TRUE(has(report, " '--no-plots'"));
  const std::string submit = read_file(s.submit_script);
  EXPECT_TRUE(has(submit, "--dependency=afterok:\"$array\""));
  struct stat st {};
  ASSERT_EQ(::stat(s.submit_script.c_str(), &st), 0);
  EXPECT_TRUE(st.st_mode & S_IXUSR);
  EXPECT_EQ(slurm_shard_dir(3, 16), "shards/3-of-16");
}

TEST(Slurm, QuotingAndBadOptions) {
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  SlurmOptions o;
  o.beyond_bin = "/bin/true";
  o.episodes = "e";
  o.pipeline = "random";
  o.out_dir = scratch() / "run";
  o.shards = 0;
  EXPECT_THROW(write_slurm_scripts(o), UsageError);
  o.shards = 2;
  o.partition = "a b";
  EXPECT_THROW(write_slurm_scripts(o), UsageError);
  EXPECT_FALSE(fs::exists(o.out_dir / "slurm" / "eval.sbatch"));
}
