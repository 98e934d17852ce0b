// The "external" agent module: an agent process of one's own behind the protocol of
// docs/agent-protocol.md (external.hpp). POSIX only: posix_spawn, pipes, poll, waitid.
#include <beyond/agents/external.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/error.hpp>

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace beyond {

namespace {

/// A command of nothing but white space is no command: the shell would run it and exit 0.
bool blank(const std::string& command) {
  return command.find_first_not_of(" \t\r\n\v\f") == std::string::npos;
}

using Clock = std::chrono::steady_clock;

constexpr size_t kMaxAnswerBytes = 1 << 20;  ///< longest answer line accepted
constexpr double kCloseWait_s = 2.0;         ///< how long a closed agent may take to exit
constexpr double kExitStatusWait_s = 1.0;    ///< how long to wait for the status of an ended one

/// The sensors a hello may name: the images (rendered on request) and the vectors (always sent).
constexpr const char* kImageSensors[] = {"rgb", "depth", "semantic"};
constexpr const char* kVectorSensors[] = {"gps", "compass", "objectgoal",
                                          "pointgoal_with_gps_compass"};

std::string errno_text(int e) {
  return std::generic_category().message(e);
}

/// A deadline and the limit it came from (for the message).
struct Limit {
  Clock::time_point deadline;
  double seconds = 0;
};
Limit limit_of(double seconds) {
  return {Clock::now() +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)),
          seconds};
}
/// Milliseconds until the deadline for poll(), rounded up; 0 once it has passed.
int poll_ms(const Limit& l) {
  const auto left = l.deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  const long long ms = std::chrono::duration_cast<std::chrono::milliseconds>(left).count() + 1;
  return static_cast<int>(std::min<long long>(ms, 1 << 30));
}
/// The parameter that limits the exchange `where` ("start", "reset", "step N").
const char* limit_name(const std::string& where) {
  return where == "start" ? "start_timeout_s" : "timeout_s";
}
std::string seconds_text(double s) {
  return params_detail::fmt_number(s) + " s";
}

/// Blocks SIGPIPE in this thread while it lives: a write to a pipe whose reader is gone fails
/// with EPIPE instead of killing the process. A SIGPIPE raised meanwhile is consumed (unless one
/// was already pending before), and the thread's mask is restored.
class SigpipeBlock {
 public:
  SigpipeBlock() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    sigset_t pending;
    sigemptyset(&pending);
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeBlock() {
    if (!was_pending_) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_, nullptr, &zero) > 0) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeBlock(const SigpipeBlock&) = delete;
  SigpipeBlock& operator=(const SigpipeBlock&) = delete;

 private:
  sigset_t pipe_, old_;
  bool was_pending_ = false;
};

std::string signal_text(int sig) {
  switch (sig) {
    case SIGKILL:
      return "SIGKILL";
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGPIPE:
      return "SIGPIPE";
    default:
      return "signal " + std::to_string(sig);
  }
}

/// A line as an error message shows it: JSON-quoted, at most 80 characters.
std::string shown_line(const std::string& line) {
  std::string s = line.substr(0, 80);
  std::string q = json(s).dump(-1, ' ', false, json::error_handler_t::replace);
  if (line.size() > 80) q += "...";
  return q;
}

/// `s` with invalid UTF-8 (a cut answer, an agent's bytes) replaced by U+FFFD: the message goes
/// into a JSON result line.
std::string valid_utf8(const std::string& s) {
  return json::parse(json(s).dump(-1, ' ', false, json::error_handler_t::replace))
      .get<std::string>();
}

/// A JSON answer as an error message shows it: compact, at most 80 characters.
std::string shown_json(const ordered_json& j) {
  const std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  return s.size() > 80 ? s.substr(0, 80) + "..." : s;
}

std::string text_of(const ordered_json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

/// Letters, digits, '.', '_' and '-' of `name` ('-' for anything else), at most 64 characters.
std::string sanitized_name(const std::string& name) {
  std::string out;
  for (char c : name.substr(0, 64))
    out +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '-';
  return out;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// The action of an answer: {"action": NAME or ID}, a name case-insensitive.
std::optional<Action> action_of(const ordered_json& j) {
  const auto it = j.find("action");
  if (it == j.end()) return std::nullopt;
  if (it->is_number_integer()) {
    const long long id = it->get<long long>();
    if (id < 0 || id >= kNumActions) return std::nullopt;
    return static_cast<Action>(id);
  }
  if (it->is_string()) {
    const std::string name = upper(it->get<std::string>());
    for (int a = 0; a < kNumActions; ++a)
      if (name == action_name(static_cast<Action>(a))) return static_cast<Action>(a);
  }
  return std::nullopt;
}

std::string action_list() {
  std::string out;
  for (int a = 0; a < kNumActions; ++a)
    out += std::string(a ? ", " : "") + action_name(static_cast<Action>(a));
  return out;
}

/// v with a negative zero made positive (the header reads "0.0", not "-0.0").
double plus_zero(double v) {
  return v + 0.0;
}

bool host_is_little_endian() {
  const uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// One array of a step message: its header entry and its bytes (little-endian).
struct ArrayOut {
  const char* name;
  const char* dtype;
  std::vector<int> shape;
  const void* data;
  size_t bytes;
};

/// The bytes of 4-byte values, byte-swapped into `scratch` on a big-endian host.
const void* little_endian_words(const void* data, size_t bytes, std::vector<uint8_t>& scratch) {
  if (host_is_little_endian()) return data;
  scratch.resize(bytes);
  const auto* in = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i + 3 < bytes; i += 4)
    for (size_t k = 0; k < 4; ++k) scratch[i + k] = in[i + 3 - k];
  return scratch.data();
}

}  // namespace

struct ExternalAgent::Impl {
  explicit Impl(ExternalAgentConfig c) : config(std::move(c)) {}
  ~Impl() { close_child(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ExternalAgentConfig config;
  pid_t pid = 0;
  int to_child = -1;       ///< the agent's stdin (ours: non-blocking)
  int from_child = -1;     ///< the agent's stdout (ours: non-blocking)
  std::string inbox;       ///< bytes read from the agent and not consumed yet
  bool announced = false;  ///< a hello was received (sensors and name are set)
  SensorMask sensors = kSensorNone;
  std::string name;
  int starts = 0;
  // The episode.
  bool pointnav = false;
  int64_t objectgoal = -1;
  std::vector<uint8_t> scratch_depth, scratch_semantic;

  /// Kills the agent and throws AgentFailure("<where>: <what>").
  [[noreturn]] void fail(const std::string& where, const std::string& what) {
    kill_child();
    throw AgentFailure(valid_utf8(where + ": " + what));
  }

  void spawn() {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0) fail("start", "cannot make a pipe: " + errno_text(errno));
    if (::pipe2(out, O_CLOEXEC) != 0) {
      const int e = errno;
      ::close(in[0]);
      ::close(in[1]);
      fail("start", "cannot make a pipe: " + errno_text(e));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults, mask;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    sigemptyset(&mask);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setsigmask(&attr, &mask);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(
        &attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
    std::string sh = "/bin/sh", dash_c = "-c", cmd = config.command;
    char* argv[] = {sh.data(), dash_c.data(), cmd.data(), nullptr};
    pid_t child = 0;
    const int rc = ::posix_spawn(&child, "/bin/sh", &actions, &attr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(in[0]);
    ::close(out[1]);
    if (rc != 0) {
      ::close(in[1]);
      ::close(out[0]);
      fail("start", "cannot run /bin/sh: " + errno_text(rc));
    }
    pid = child;
    to_child = in[1];
    from_child = out[0];
    ++starts;
    for (int fd : {to_child, from_child}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
#ifdef F_SETPIPE_SZ
    // Fewer wake-ups for 640x480 frames; the system's limit may refuse it (then 64 KiB).
    (void)::fcntl(to_child, F_SETPIPE_SZ, 1 << 20);
#endif
  }

  /// Waits up to `seconds` for the agent to end, without reaping it (its process group id stays
  /// reserved until kill_child); its status when it ended.
  std::optional<siginfo_t> wait_end(double seconds) const {
    const Limit limit = limit_of(seconds);
    auto pause = std::chrono::microseconds(200);
    for (;;) {
      siginfo_t info;
      std::memset(&info, 0, sizeof info);
      if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == pid)
        return info;
      if (Clock::now() >= limit.deadline) return std::nullopt;
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::microseconds(20000));
    }
  }

  /// What happened to an agent whose pipe ended.
  std::string ended_text() const {
    const std::optional<siginfo_t> info = wait_end(kExitStatusWait_s);
    if (!info) return "the agent closed its output";
    if (info->si_code == CLD_EXITED)
      return "the agent exited with status " + std::to_string(info->si_status);
    return "the agent was killed by " + signal_text(info->si_status);
  }

  void close_fds() {
    for (int* fd : {&to_child, &from_child})
      if (*fd >= 0) {
        ::close(*fd);
        *fd = -1;
      }
    inbox.clear();
  }

  /// SIGKILL to the agent's process group, and reaps it.
  void kill_child() {
    close_fds();
    if (pid <= 0) return;
    ::kill(-pid, SIGKILL);
    ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = 0;
  }

  /// Says "close", closes its stdin, gives it kCloseWait_s to exit, then kills and reaps it.
  void close_child() {
    if (pid > 0 && to_child >= 0) {
      SigpipeBlock guard;
      const std::string bye = "{\"type\":\"close\"}\n";
      (void)!::write(to_child, bye.data(), bye.size());
      ::close(to_child);
      to_child = -1;
      (void)wait_end(kCloseWait_s);
    }
    kill_child();
  }

  void write_all(const char* p, size_t n, const Limit& limit, const std::string& where) {
    SigpipeBlock guard;
    while (n > 0) {
      const ssize_t w = ::write(to_child, p, n);
      if (w > 0) {
        p += w;
        n -= static_cast<size_t>(w);
        continue;
      }
      const int e = w < 0 ? errno : EAGAIN;
      if (e == EINTR) continue;
      if (e == EPIPE) fail(where, ended_text());
      if (e != EAGAIN && e != EWOULDBLOCK)
        fail(where, "cannot write to the agent: " + errno_text(e));
      pollfd pf{to_child, POLLOUT, 0};
      const int r = ::poll(&pf, 1, poll_ms(limit));
      if (r == 0 && Clock::now() >= limit.deadline)
        fail(where, "the agent read no input for " + seconds_text(limit.seconds) +
                        " (killed; the limit is " + limit_name(where) + ")");
    }
  }

  /// One message: its header line and the arrays after it.
  void send(const std::string& header, const std::vector<ArrayOut>& arrays, const Limit& limit,
            const std::string& where) {
    write_all(header.data(), header.size(), limit, where);
    for (const ArrayOut& a : arrays)
      write_all(static_cast<const char*>(a.data), a.bytes, limit, where);
  }

  std::string read_line(const Limit& limit, const std::string& where) {
    for (;;) {
      const size_t nl = inbox.find('\n');
      if (nl != std::string::npos) {
        std::string line = inbox.substr(0, nl);
        inbox.erase(0, nl + 1);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return line;
      }
      if (inbox.size() > kMaxAnswerBytes)
        fail(where, "an answer line longer than 1 MiB: " + shown_line(inbox));
      char buf[4096];
      const ssize_t r = ::read(from_child, buf, sizeof buf);
      if (r > 0) {
        inbox.append(buf, static_cast<size_t>(r));
        continue;
      }
      if (r == 0) fail(where, ended_text() + (inbox.empty() ? "" : " after " + shown_line(inbox)));
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK)
        fail(where, "cannot read from the agent: " + errno_text(errno));
      pollfd pf{from_child, POLLIN, 0};
      const int p = ::poll(&pf, 1, poll_ms(limit));
      if (p == 0 && Clock::now() >= limit.deadline)
        fail(where, "no answer within " + seconds_text(limit.seconds) + " (killed; the limit is " +
                        limit_name(where) + ")");
    }
  }

  /// The next answer: a JSON object; {"type": "error"} is a failure with its message.
  ordered_json receive(const Limit& limit, const std::string& where) {
    const std::string line = read_line(limit, where);
    ordered_json j = ordered_json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      fail(where, "the answer is not a JSON object: " + shown_line(line));
    if (text_of(j, "type") == "error") {
      const std::string message = text_of(j, "message");
      const std::string& said = message.empty() ? line : message;
      fail(where, "the agent reported an error: " +
                      (said.size() > 300 ? said.substr(0, 300) + "..." : said));
    }
    return j;
  }

  /// Fails when the agent wrote anything it was not asked for, or has ended.
  void check_quiet(const std::string& where) {
    if (!inbox.empty()) fail(where, "the agent wrote more than one answer: " + shown_line(inbox));
    char buf[256];
    const ssize_t r = ::read(from_child, buf, sizeof buf);
    if (r > 0)
      fail(where, "the agent wrote more than one answer: " +
                      shown_line(std::string(buf, static_cast<size_t>(r))));
    if (r == 0) fail(where, ended_text());
  }

  /// Spawns the agent and exchanges the hellos.
  void start() {
    kill_child();
    spawn();
    const Limit limit = limit_of(config.start_timeout_s);
    ordered_json images = ordered_json::array(), vectors = ordered_json::array(),
                 actions = ordered_json::array();
    for (const char* s : kImageSensors) images.push_back(s);
    for (const char* s : kVectorSensors) vectors.push_back(s);
    for (int a = 0; a < kNumActions; ++a) actions.push_back(action_name(static_cast<Action>(a)));
    const ordered_json hello{{"type", "hello"},
                             {"protocol", kAgentProtocolVersion},
                             {"sensors", images},
                             {"vectors", vectors},
                             {"actions", actions}};
    send(hello.dump() + "\n", {}, limit, "start");
    const ordered_json j = receive(limit, "start");
    if (text_of(j, "type") != "hello")
      fail("start", "expected the agent's hello, got " + shown_json(j));
    const auto proto = j.find("protocol");
    if (proto == j.end() || !proto->is_number_integer() ||
        proto->get<long long>() != kAgentProtocolVersion)
      fail("start", "the hello's \"protocol\" is not " + std::to_string(kAgentProtocolVersion) +
                        ": " + shown_json(j));
    const auto list = j.find("sensors");
    if (list == j.end() || !list->is_array())
      fail("start", "the hello has no \"sensors\" list: " + shown_json(j));
    SensorMask mask = kSensorNone;
    for (const auto& s : *list) {
      const std::string n = s.is_string() ? s.get<std::string>() : s.dump();
      if (n == "rgb")
        mask = mask | kSensorRgb;
      else if (n == "depth")
        mask = mask | kSensorDepth;
      else if (n == "semantic")
        mask = mask | kSensorSemantic;
      else if (std::none_of(std::begin(kVectorSensors), std::end(kVectorSensors),
                            [&](const char* v) { return n == v; }))
        fail("start", "unknown sensor \"" + n +
                          "\" in the hello (expected rgb, depth, semantic, gps, compass, "
                          "objectgoal, pointgoal_with_gps_compass)");
    }
    if (announced && mask != sensors)
      fail("start", "the restarted agent asks for other sensors than its first start did");
    sensors = mask;
    name = sanitized_name(text_of(j, "name"));
    announced = true;
  }

  /// The step message's header and arrays for `obs`.
  std::string step_header(const Observation& obs, std::vector<ArrayOut>& arrays) {
    const EpisodicPose& p = obs.gps_compass;
    ordered_json h;
    h["type"] = "step";
    h["step"] = obs.step;
    // Habitat's EpisodicGPS (2-D: [-z, x] in the start frame) and EpisodicCompass ([heading]).
    h["gps"] = ordered_json::array({plus_zero(-p.z), plus_zero(p.x)});
    h["compass"] = ordered_json::array({plus_zero(p.yaw)});
    if (!pointnav) h["objectgoal"] = ordered_json::array({objectgoal});
    if (obs.point_goal) {
      // Habitat's PointGoalWithGPSCompass (2-D polar): the goal in the agent's frame, [rho, phi]
      // with phi > 0 to the left.
      const double dx = obs.point_goal->x() - p.x, dz = obs.point_goal->z() - p.z;
      const double c = std::cos(p.yaw), s = std::sin(p.yaw);
      const double x = c * dx - s * dz, z = s * dx + c * dz;
      h["pointgoal_with_gps_compass"] = ordered_json::array({std::hypot(x, z), -std::atan2(x, -z)});
    }
    arrays.clear();
    const Frame* f = obs.frame;
    if (f != nullptr) {
      const int hgt = f->height, wid = f->width;
      const size_t n = f->num_pixels();
      if ((sensors & kSensorRgb) && f->rgb.size() == n * 3)
        arrays.push_back({"rgb", "u1", {hgt, wid, 3}, f->rgb.data(), f->rgb.size()});
      if ((sensors & kSensorDepth) && f->depth.size() == n)
        arrays.push_back({"depth",
                          "<f4",
                          {hgt, wid, 1},
                          little_endian_words(f->depth.data(), n * 4, scratch_depth),
                          n * 4});
      if ((sensors & kSensorSemantic) && f->category.size() == n)
        arrays.push_back({"semantic",
                          "<i4",
                          {hgt, wid},
                          little_endian_words(f->category.data(), n * 4, scratch_semantic),
                          n * 4});
    }
    ordered_json list = ordered_json::array();
    for (const ArrayOut& a : arrays)
      list.push_back(
          {{"name", a.name}, {"dtype", a.dtype}, {"shape", a.shape}, {"nbytes", a.bytes}});
    h["arrays"] = std::move(list);
    return h.dump() + "\n";
  }
};

const ParamTable<ExternalAgentConfig>& external_agent_table() {
  static const ParamTable<ExternalAgentConfig> t =
      ParamTable<ExternalAgentConfig>()
          .text("command", &ExternalAgentConfig::command,
                "the agent's command line, run by /bin/sh -c (beyond eval --agent-cmd sets it)")
          .number("timeout_s", &ExternalAgentConfig::timeout_s, 0, 3600, "s",
                  "the most the answer to a reset or a step may take", true)
          .number("start_timeout_s", &ExternalAgentConfig::start_timeout_s, 0, 3600, "s",
                  "the most a start may take, until the agent's hello", true);
  return t;
}

ExternalAgent::ExternalAgent(const ExternalAgentConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}

ExternalAgent::~ExternalAgent() = default;

void ExternalAgent::reset(const EpisodeInfo& info, uint64_t seed) {
  Impl& m = *impl_;
  if (blank(m.config.command))
    throw UsageError("external agent: no command (pass --agent-cmd CMD or set params.command)");
  if (m.pid == 0) m.start();
  m.pointnav = info.task == "pointnav";
  m.objectgoal = info.target_category_id;
  json labels = json::array(), targets = json::array();
  if (info.semantic_labels != nullptr)
    for (const std::string& l : *info.semantic_labels) labels.push_back(l);
  for (size_t i = 0; i < info.target_labels.size(); ++i)
    if (info.target_labels[i]) targets.push_back(i);
  ordered_json j;
  j["type"] = "reset";
  j["seed"] = seed;
  j["task"] = info.task;
  j["object_category"] = info.target_category;
  j["objectgoal"] = info.target_category_id;
  j["success_distance"] = info.success_distance;
  j["sensor"] = to_json(info.sensor);
  j["actions"] = to_json(info.actions);
  j["semantic_labels"] = labels;
  j["target_labels"] = targets;
  const Limit limit = limit_of(m.config.timeout_s);
  m.check_quiet("reset");
  m.send(j.dump() + "\n", {}, limit, "reset");
  const ordered_json a = m.receive(limit, "reset");
  if (text_of(a, "type") != "ready")
    m.fail("reset", "expected {\"type\": \"ready\"}, got " + shown_json(a));
}

Action ExternalAgent::act(const Observation& obs) {
  Impl& m = *impl_;
  const std::string where = "step " + std::to_string(obs.step);
  if (m.pid == 0) throw AgentFailure(where + ": no agent process runs");
  std::vector<ArrayOut> arrays;
  const std::string header = m.step_header(obs, arrays);
  const Limit limit = limit_of(m.config.timeout_s);
  m.check_quiet(where);
  m.send(header, arrays, limit, where);
  const ordered_json a = m.receive(limit, where);
  const std::optional<Action> action = action_of(a);
  if (!action)
    m.fail(where, "the answer has no valid \"action\" (a name: " + action_list() + "; or an id 0-" +
                      std::to_string(kNumActions - 1) + "): " + shown_json(a));
  return *action;
}

AgentNeeds ExternalAgent::needs() const {
  Impl& m = *impl_;
  if (blank(m.config.command)) return {kSensorNone, false, true};
  if (!m.announced) {
    try {
      m.start();
    } catch (const AgentFailure& e) {
      throw AgentFailure("external agent \"" + m.config.command + "\": " + e.what());
    }
  }
  return {m.sensors, false, true};
}

const std::string& ExternalAgent::announced_name() const {
  return impl_->name;
}

int ExternalAgent::starts() const {
  return impl_->starts;
}

int ExternalAgent::pid() const {
  return static_cast<int>(impl_->pid);
}

namespace {

[[maybe_unused]] const bool kRegisteredAgentExternal = register_module<Agent, ExternalAgent>(
    "external",
    "an agent process of one's own, in any language, over its stdin/stdout "
    "(docs/agent-protocol.md)",
    external_agent_table());

}  // namespace

}  // namespace beyond
