// External agents through the real binary and Debian's python3 (+ python3-numpy): the Python
// client's examples (random, forward-with-turns) run through `beyond eval --pipeline external
// --agent-cmd` and appear in `beyond report` next to a built-in pipeline; a crashing, a hanging
// (short timeout) and a garbage-answering agent make only their own episodes invalid
// ("agent_failed" with the reason) while the agent is restarted and the run goes on, and never
// leave a zombie; a killed external run resumes to the full set.
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "../common/cli.hpp"

using namespace beyond;

namespace {

using Clock = std::chrono::steady_clock;

const fs::path kPython = "/usr/bin/python3";  // Debian's, with python3-numpy
const fs::path kClientDir = fs::path(BEYOND_SOURCE_DIR) / "python";

const fs::path& work() {
  static const fs::path d = test::cli_work("beyond_cli_external");
  return d;
}

test::CliResult cli(const std::string& args) {
  return test::run_beyond(args, work());
}

/// Fails the test (with the way out) when Debian's python3 or its numpy is missing.
bool python_ready() {
  const std::string cmd = kPython.string() + " -c 'import numpy' >/dev/null 2>&1";
  if (std::system(cmd.c_str()) == 0) return true;
  ADD_FAILURE() << kPython << " with numpy is needed: apt-get install python3 python3-numpy "
                << "(make deps installs them)";
  return false;
}

/// The generated house and its Sets 0-2 (1 episode per class and set: 8 per set).
const fs::path& episodes() {
  static const fs::path e = [] {
    EXPECT_TRUE(test::make_small_episode_set(work()));
    return work() / "episodes";
  }();
  return e;
}

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

/// `python3 -B <script> <args>` as an --agent-cmd value (shell-quoted; -B: no __pycache__ in the
/// source tree).
std::string agent_cmd(const fs::path& script, const std::string& args = "") {
  return quoted(kPython.string() + " -B " + script.string() + (args.empty() ? "" : " " + args));
}

std::string eval_args(const std::string& pipeline, const std::string& run,
                      const std::string& extra = "", const std::string& set = "set0") {
  const fs::path& w = work();
  return "-q eval --episodes " + (episodes() / set).string() + " --pipeline " + pipeline +
         " --out " + (w / "runs" / run).string() + " --scenes-dir " + (w / "datasets").string() +
         " --cache " + (w / "cache").string() + " " + extra;
}

std::vector<json> result_lines(const std::string& run) {
  std::vector<json> out;
  std::istringstream in(read_file(work() / "runs" / run / "results.jsonl"));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(json::parse(line));
  return out;
}

/// The sorted lines of a run's results (bytes as written).
std::vector<std::string> sorted_lines(const fs::path& file) {
  std::vector<std::string> out;
  std::istringstream in(read_file(file));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  std::sort(out.begin(), out.end());
  return out;
}

/// A test agent script: the client's path, then `body`.
fs::path write_agent(const std::string& name, const std::string& body) {
  const fs::path p = work() / (name + ".py");
  write_file_atomic(p, "import os, sys, time\nsys.path.insert(0, " + quoted(kClientDir.string()) +
                           ")\nfrom beyond_agent import Agent, run\n" + body);
  return p;
}

/// A deterministic agent on the Python client: MOVE_FORWARD x9 then STOP (10 steps); at step 2
/// of every second episode a process serves, `failure` (a Python statement) runs instead.
fs::path failing_agent(const std::string& name, const std::string& failure) {
  return write_agent(name, R"(
class Failing(Agent):
    sensors = ("depth",)
    name = ")" + name + R"("

    def __init__(self):
        self.episodes = 0
        self.t = 0

    def reset(self):
        self.episodes += 1
        self.t = 0

    def act(self, observations):
        assert observations["depth"].shape[2] == 1
        if self.episodes % 2 == 0 and self.t == 2:
            )" + failure + R"(
        self.t += 1
        return "MOVE_FORWARD" if self.t < 10 else "STOP"

run(Failing())
)");
}

/// The same behaviour in the raw protocol (no client), answering `garbage` (Python bytes) at
/// step 2 of every second episode; actions by lower-case name and by id.
fs::path garbage_agent(const std::string& name, const std::string& garbage) {
  const fs::path p = work() / (name + ".py");
  write_file_atomic(p, R"(import json, sys
inp, out = sys.stdin.buffer, sys.stdout.buffer
def send(b):
    out.write(b)
    out.flush()
episodes = 0
while True:
    line = inp.readline()
    if not line:
        break
    m = json.loads(line)
    if m["type"] == "hello":
        send(b'{"type": "hello", "protocol": 1, "sensors": ["depth"]}\n')
    elif m["type"] == "reset":
        episodes += 1
        send(b'{"type": "ready"}\n')
    elif m["type"] == "step":
        for a in m["arrays"]:
            inp.read(a["nbytes"])
        if episodes % 2 == 0 and m["step"] == 2:
            send()" + garbage +
                           R"()
        else:
            send(b'{"action": "move_forward"}\n' if m["step"] < 9 else b'{"action": 0}\n')
    elif m["type"] == "close":
        break
)");
  return p;
}

/// The children of `pid` that are zombies (state Z), from /proc.
std::set<int> zombie_children(pid_t pid) {
  std::set<int> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t paren = stat.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(stat.substr(paren + 1));
    char state = 0;
    int ppid = 0;
    rest >> state >> ppid;
    if (ppid == pid && state == 'Z') out.insert(std::stoi(name));
  }
  return out;
}

/// Processes whose command line contains `needle`.
int processes_with(const std::string& needle) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    std::ifstream in(e.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(needle) != std::string::npos && cmd.find("/bin/sh") == std::string::npos) ++n;
  }
  return n;
}

/// `beyond ARGS` in the background: its pid (stdout and stderr to files under work()).
pid_t start_beyond(const std::string& args) {
  const std::string cmd = "exec " + std::string(BEYOND_BIN) + " " + args + " >" +
                          (work() / "bg.out").string() + " 2>" + (work() / "bg.err").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// What a background run did: its exit code and the zombies it left for more than a second.
struct Watched {
  int rc = -1;
  int lasting_zombies = 0;
};
/// Runs `beyond ARGS` while sampling its zombie children every 20 ms.
Watched run_watched(const std::string& args) {
  const pid_t pid = start_beyond(args);
  std::map<int, Clock::time_point> first_seen;
  std::set<int> lasting;
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    const auto now = Clock::now();
    const std::set<int> zombies = zombie_children(pid);
    for (auto it = first_seen.begin(); it != first_seen.end();)
      it = zombies.count(it->first) ? std::next(it) : first_seen.erase(it);
    for (int z : zombies) {
      const auto seen = first_seen.emplace(z, now).first->second;
      if (now - seen > std::chrono::seconds(1)) lasting.insert(z);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  Watched w;
  w.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  w.lasting_zombies = static_cast<int>(lasting.size());
  return w;
}

/// Checks a run of `failing_agent`: 8 episodes; those of the agent's 2nd, 4th, ... episode
/// invalid with "agent_failed" and an agent_error containing `reason`; the others valid.
void expect_failures(const std::string& run, const std::string& reason) {
  const std::vector<json> lines = result_lines(run);
  ASSERT_EQ(lines.size(), 8u);
  int failed = 0, valid = 0;
  for (const json& l : lines) {
    if (l["valid"].get<bool>()) {
      ++valid;
      EXPECT_FALSE(l.contains("agent_error")) << l.dump();
      EXPECT_EQ(l["steps"], 10) << l.dump();
      continue;
    }
    ++failed;
    EXPECT_EQ(l["invalid_reason"], "agent_failed") << l.dump();
    ASSERT_TRUE(l.contains("agent_error")) << l.dump();
    EXPECT_NE(l["agent_error"].get<std::string>().find("step 2: "), std::string::npos) << l.dump();
    EXPECT_NE(l["agent_error"].get<std::string>().find(reason), std::string::npos) << l.dump();
    EXPECT_EQ(l["steps"], 2) << l.dump();  // the two steps before the failure
    EXPECT_EQ(l["success"], 0.0);
    EXPECT_EQ(l["spl"], 0.0);
  }
  // One process serves the 8 episodes in order with --threads 1; each failure restarts it.
  EXPECT_EQ(failed, 4) << run;
  EXPECT_EQ(valid, 4) << run;
}

}  // namespace

TEST(ExternalAgent, PythonExamplesRunAndAppearInTheReport) {
  if (!python_ready()) return;
  const fs::path examples = kClientDir / "examples";
  const test::CliResult random =
      cli(eval_args("external", "py-random",
                    "--agent-cmd " + agent_cmd(examples / "random_agent.py") + " --threads 2"));
  ASSERT_EQ(random.rc, 0) << random.err;
  const test::CliResult forward =
      cli(eval_args("external", "py-forward",
                    "--agent-cmd " + agent_cmd(examples / "forward_turns.py") + " --threads 2"));
  ASSERT_EQ(forward.rc, 0) << forward.err;
  ASSERT_EQ(cli(eval_args("random", "random")).rc, 0);
  for (const char* run : {"py-random", "py-forward", "random"}) {
    const std::vector<json> lines = result_lines(run);
    EXPECT_EQ(lines.size(), 8u) << run;
    for (const json& l : lines) {
      EXPECT_TRUE(l["valid"].get<bool>()) << run << ": " << l.dump();
      EXPECT_FALSE(l.contains("agent_error")) << run << ": " << l.dump();
    }
  }
  // The forward-with-turns agent moves and uses its images (it stops near targets it sees).
  int moved = 0;
  for (const json& l : result_lines("py-forward")) moved += l["path_length"].get<double>() > 0.5;
  EXPECT_GE(moved, 4);
  // The run is named by the agent's hello; the manifest keeps the command.
  const json manifest = read_json(work() / "runs/py-forward/manifest.json");
  EXPECT_EQ(manifest["pipeline_name"], "external:forward_turns");
  EXPECT_NE(manifest["fingerprint"]["pipeline"]["params"]["command"].get<std::string>().find(
                "forward_turns.py"),
            std::string::npos);

  const fs::path report = work() / "report";
  const test::CliResult rep =
      cli("-q report --runs " + (work() / "runs").string() + " --out " + report.string() +
          " --format json,md --no-plots --no-maps --no-scene-stats");
  ASSERT_EQ(rep.rc, 0) << rep.err;
  const json agg = read_json(report / "aggregate.json");
  std::vector<std::string> pipelines = agg["pipelines"].get<std::vector<std::string>>();
  for (const char* p : {"external:forward_turns", "external:random_agent", "random"})
    EXPECT_NE(std::find(pipelines.begin(), pipelines.end(), p), pipelines.end())
        << p << " not in " << agg["pipelines"].dump();
  const std::string md = read_file(report / "report.md");
  EXPECT_NE(md.find("external:random_agent"), std::string::npos);

  // --describe starts the agent and shows the sensors of its hello.
  const test::CliResult d = cli("eval --describe external --json --agent-cmd " +
                                agent_cmd(examples / "forward_turns.py"));
  ASSERT_EQ(d.rc, 0) << d.err;
  EXPECT_EQ(json::parse(d.out)["needs"]["sensors"], json::array({"depth", "semantic"}));
}

TEST(ExternalAgent, ObservationsFollowHabitatConventions) {
  if (!python_ready()) return;
  // ObjectNav: objectgoal is the dataset's category id, and GPS + compass are Habitat's: an agent
  // that turns left, walks away and walks back by them alone ends where it started.
  const fs::path log = work() / "homing.log";
  const fs::path homing = write_agent("homing", R"(
import json, math
import numpy as np

class Homing(Agent):
    sensors = ()

    def __init__(self, log):
        self.log = open(log, "a")
        self.t = 0

    def reset(self):
        self.t = 0
        self.log.write(json.dumps([self.episode.object_category, self.episode.objectgoal]) + "\n")
        self.log.flush()

    def act(self, obs):
        assert obs["objectgoal"].tolist() == [self.episode.objectgoal]
        assert obs["gps"].shape == (2,) and obs["gps"].dtype == np.float32
        assert obs["compass"].shape == (1,) and "pointgoal_with_gps_compass" not in obs
        self.t += 1
        if self.t <= 3:
            return "TURN_LEFT"
        if self.t <= 9:
            return "MOVE_FORWARD"
        forward, right = (float(v) for v in obs["gps"])
        if math.hypot(forward, right) < 0.15 or self.t > 120:
            return "STOP"
        # The way home, from forward towards the left, relative to the heading (> 0 = left).
        a = math.atan2(right, -forward) - float(obs["compass"][0])
        a = (a + math.pi) % (2 * math.pi) - math.pi
        if abs(a) > math.radians(20):
            return "TURN_LEFT" if a > 0 else "TURN_RIGHT"
        return "MOVE_FORWARD"

run(Homing(sys.argv[1]))
)");
  ASSERT_EQ(cli(eval_args("external", "homing",
                          "--threads 1 --agent-cmd " + agent_cmd(homing, log.string()), "set1"))
                .rc,
            0);
  const std::vector<json> lines = result_lines("homing");
  ASSERT_EQ(lines.size(), 8u);
  int walked = 0;  // episodes that got away from the start (a wall may stop the others early)
  for (const json& l : lines) {
    ASSERT_TRUE(l["valid"].get<bool>()) << l.dump();
    walked += l["path_length"].get<double>() > 1.5;
    EXPECT_NEAR(l["distance_to_goal"].get<double>(), l["d_init"].get<double>(), 0.2) << l.dump();
  }
  EXPECT_GE(walked, 4);
  const json map = read_json(episodes() / "set1/set1.json.gz")["category_to_task_category_id"];
  std::istringstream in(read_file(log));
  int resets = 0;
  for (std::string line; std::getline(in, line); ++resets) {
    const json pair = json::parse(line);
    EXPECT_EQ(pair[1], map[pair[0].get<std::string>()]) << line;
  }
  EXPECT_EQ(resets, 8);

  // PointNav: pointgoal_with_gps_compass is [distance, angle > 0 to the left] in the agent's
  // frame: turning towards the angle and walking reaches the goal.
  ASSERT_EQ(cli("-q gen-episodes --task pointnav --per-set 4 --scenes " +
                (work() / "datasets/demo").string() + " --split test --spec " +
                std::string(BEYOND_FIXTURES) + "/golden/spec.json --out " +
                (work() / "pointnav").string() + " --cache " + (work() / "cache").string())
                .rc,
            0);
  const fs::path greedy = write_agent("greedy", R"(
import math

class Greedy(Agent):
    sensors = ("depth",)

    def act(self, obs):
        assert "objectgoal" not in obs and self.episode.task == "pointnav"
        distance, angle = (float(v) for v in obs["pointgoal_with_gps_compass"])
        if distance < 0.15:
            return "STOP"
        if abs(angle) > math.radians(20):
            return "TURN_LEFT" if angle > 0 else "TURN_RIGHT"
        return "MOVE_FORWARD"

run(Greedy())
)");
  const test::CliResult pn = cli("-q eval --episodes " + (work() / "pointnav/set0").string() +
                                 " --pipeline external --out " + (work() / "runs/greedy").string() +
                                 " --scenes-dir " + (work() / "datasets").string() + " --cache " +
                                 (work() / "cache").string() + " --agent-cmd " + agent_cmd(greedy));
  ASSERT_EQ(pn.rc, 0) << pn.err;
  int successes = 0;
  for (const json& l : result_lines("greedy")) {
    EXPECT_EQ(l["task"], "pointnav");
    successes += l["success"].get<double>() > 0;
  }
  EXPECT_GE(successes, 3);  // of 4: the set0 goals are 1-2 m away, mostly in line of sight
}

TEST(ExternalAgent, UsageErrorsWriteNothing) {
  if (!python_ready()) return;
  const fs::path examples = kClientDir / "examples";
  // --agent-cmd is for external pipelines only; external needs a command.
  const test::CliResult not_external =
      cli(eval_args("random", "u1", "--agent-cmd " + agent_cmd(examples / "random_agent.py")));
  EXPECT_EQ(not_external.rc, 2) << not_external.err;
  EXPECT_NE(not_external.err.find("--agent-cmd"), std::string::npos) << not_external.err;
  const test::CliResult no_cmd = cli(eval_args("external", "u2"));
  EXPECT_EQ(no_cmd.rc, 2) << no_cmd.err;
  EXPECT_NE(no_cmd.err.find("--agent-cmd"), std::string::npos) << no_cmd.err;
  // An agent that cannot start (exits at once) or asks for an unknown sensor: a runtime failure
  // before anything is written, naming the command.
  const test::CliResult dead = cli(eval_args("external", "u3", "--agent-cmd 'exit 7'"));
  EXPECT_EQ(dead.rc, 3) << dead.err;
  EXPECT_NE(dead.err.find("exited with status 7"), std::string::npos) << dead.err;
  const fs::path odd = work() / "odd_sensor.py";
  write_file_atomic(odd, R"(import json, sys
sys.stdin.readline()
print(json.dumps({"type": "hello", "protocol": 1, "sensors": ["lidar"]}), flush=True)
sys.stdin.read()
)");
  const test::CliResult lidar = cli(eval_args("external", "u4", "--agent-cmd " + agent_cmd(odd)));
  EXPECT_EQ(lidar.rc, 3) << lidar.err;
  EXPECT_NE(lidar.err.find("unknown sensor \"lidar\""), std::string::npos) << lidar.err;
  for (const char* run : {"u1", "u2", "u3", "u4"}) EXPECT_FALSE(fs::exists(work() / "runs" / run));
}

TEST(ExternalAgent, CrashingAgentInvalidatesOnlyItsEpisodes) {
  if (!python_ready()) return;
  const fs::path script = failing_agent("crashing", "sys.exit(3)");
  const Watched w =
      run_watched(eval_args("external", "crash", "--threads 1 --agent-cmd " + agent_cmd(script)));
  ASSERT_EQ(w.rc, 0) << read_file(work() / "bg.err");
  EXPECT_EQ(w.lasting_zombies, 0);
  expect_failures("crash", "the agent exited with status 3");
  // Resume reads the failed episodes' lines back (agent_error included) and has nothing to do.
  const std::string before = read_file(work() / "runs/crash/results.jsonl");
  const test::CliResult again =
      cli(eval_args("external", "crash", "--threads 1 --resume --agent-cmd " + agent_cmd(script)));
  ASSERT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.out.find("0 episode(s) run, 8 already done"), std::string::npos) << again.out;
  EXPECT_EQ(read_file(work() / "runs/crash/results.jsonl"), before);
}

TEST(ExternalAgent, HangingAgentTimesOutAndIsKilled) {
  if (!python_ready()) return;
  const fs::path script = failing_agent("hanging", "time.sleep(3600)");
  const fs::path preset = work() / "short-timeout.json";
  write_file_atomic(preset, R"({"agent": "external", "params": {"timeout_s": 0.5}})");
  const auto t0 = Clock::now();
  const Watched w = run_watched(
      eval_args(preset.string(), "hang", "--threads 1 --agent-cmd " + agent_cmd(script)));
  ASSERT_EQ(w.rc, 0) << read_file(work() / "bg.err");
  // Without the timeout the first episode alone would wait an hour. The bound is loose on purpose:
  // under ASan on a loaded 2-core machine the 8 timed-out episodes took 37 s.
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 600.0);
  EXPECT_EQ(w.lasting_zombies, 0);
  expect_failures("hang", "no answer within 0.5 s");
  // Every hung process was killed (none sleeps on), and the run is named by its preset file.
  EXPECT_EQ(processes_with(script.string()), 0);
  EXPECT_EQ(read_json(work() / "runs/hang/manifest.json")["pipeline_name"], "short-timeout");
}

TEST(ExternalAgent, GarbageAnswersInvalidateOnlyTheirEpisodes) {
  if (!python_ready()) return;
  const fs::path text = garbage_agent("garbage_text", "b'hello world\\n'");
  ASSERT_EQ(
      cli(eval_args("external", "garbage-text", "--threads 1 --agent-cmd " + agent_cmd(text))).rc,
      0);
  expect_failures("garbage-text", "the answer is not a JSON object: \"hello world\"");
  const fs::path action = garbage_agent("garbage_action", "b'{\"action\": \"FLY\"}\\n'");
  ASSERT_EQ(
      cli(eval_args("external", "garbage-action", "--threads 1 --agent-cmd " + agent_cmd(action)))
          .rc,
      0);
  expect_failures("garbage-action", "the answer has no valid \"action\"");
  // An exception in the Python agent's act() is reported by the client with its message.
  const fs::path raising = failing_agent("raising", "raise ValueError('no idea')");
  ASSERT_EQ(
      cli(eval_args("external", "raising", "--threads 1 --agent-cmd " + agent_cmd(raising))).rc, 0);
  expect_failures("raising", "the agent reported an error: act: ValueError: no idea");
}

TEST(ExternalAgent, KilledRunResumesToTheFullSet) {
  if (!python_ready()) return;
  // MOVE_FORWARD x9 then STOP; --sleep slows each step so that the run can be killed halfway.
  const fs::path script = write_agent("slow", R"(
class Slow(Agent):
    sensors = ("depth",)

    def __init__(self, sleep):
        self.sleep = sleep
        self.t = 0

    def reset(self):
        self.t = 0

    def act(self, observations):
        time.sleep(self.sleep)
        self.t += 1
        return "STOP" if self.t >= 10 else "MOVE_FORWARD"

run(Slow(float(sys.argv[1])))
)");
  ASSERT_EQ(
      cli(eval_args("external", "whole", "--threads 2 --agent-cmd " + agent_cmd(script, "0"))).rc,
      0);
  const fs::path results = work() / "runs/killed/results.jsonl";
  const std::string args =
      eval_args("external", "killed", "--threads 2 --agent-cmd " + agent_cmd(script, "0.05"));
  const pid_t pid = start_beyond(args);
  const auto t0 = Clock::now();
  size_t done = 0;
  while (Clock::now() - t0 < std::chrono::seconds(300)) {
    done = fs::exists(results) ? sorted_lines(results).size() : 0;
    if (done >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GE(done, 2u) << read_file(work() / "bg.err");
  const size_t before = sorted_lines(results).size();
  EXPECT_LT(before, 8u) << "the run finished before it was killed";
  const test::CliResult resumed = cli(args + " --resume");
  ASSERT_EQ(resumed.rc, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(before) + " already done"), std::string::npos)
      << resumed.out;
  // Nothing lost, nothing repeated: the same lines as the run that was never killed.
  EXPECT_EQ(sorted_lines(results), sorted_lines(work() / "runs/whole/results.jsonl"));
}
