#pragma once
/// @file The "external" agent module: an agent in a process of its own, in any language, spoken
/// to over the process's stdin and stdout in the protocol of docs/agent-protocol.md (one JSON
/// header line per message, images as raw little-endian arrays after it).
///
/// The command runs under /bin/sh -c, in a process group of its own, with its stderr shared with
/// beyond's. The process is started lazily, by the first needs() or reset(): its hello names the
/// sensors it wants (needs() reports them, so the evaluator renders only those). Each eval worker
/// makes its own agent, hence its own process.
///
/// Failures: a process that exits, closes its pipes, does not answer within timeout_s (the
/// hello: start_timeout_s) or answers something that is not the protocol is killed (SIGKILL to
/// its process group) and reaped, and the call throws AgentFailure saying what happened; the next
/// reset() starts a fresh process. SIGPIPE is blocked in the writing thread around each write
/// (a write to a dead agent reads as EPIPE), and the child gets the default SIGPIPE disposition.
#include <beyond/agents/agent.hpp>
#include <beyond/core/params.hpp>

#include <memory>
#include <string>

namespace beyond {

/// The protocol version this build speaks (the "protocol" of both hello messages).
constexpr int kAgentProtocolVersion = 1;

/// The parameters of the "external" module (params of the `external` preset).
struct ExternalAgentConfig {
  std::string command;            ///< the agent's command line, run by /bin/sh -c
  double timeout_s = 10.0;        ///< the most an answer to reset or to a step may take (s)
  double start_timeout_s = 60.0;  ///< the most a start may take, until its hello (s)
};
/// command (text), timeout_s (0, 3600] s, start_timeout_s (0, 3600] s.
const ParamTable<ExternalAgentConfig>& external_agent_table();

class ExternalAgent : public Agent {
 public:
  explicit ExternalAgent(const ExternalAgentConfig& config);
  ~ExternalAgent() override;  ///< says "close", waits a moment for the exit, then kills
  ExternalAgent(const ExternalAgent&) = delete;
  ExternalAgent& operator=(const ExternalAgent&) = delete;

  /// Starts the process when none runs, then the episode. @throws UsageError when the command is
  /// empty; AgentFailure when the start or the reset fails.
  void reset(const EpisodeInfo& info, uint64_t seed) override;
  /// One step. @throws AgentFailure (the process is then killed).
  Action act(const Observation& obs) override;
  /// The sensors of the process's hello (started now when none has run yet); stateful, never
  /// privileged. With an empty command nothing is started and no sensor is asked for.
  /// @throws AgentFailure when the first start fails (its message names the command).
  AgentNeeds needs() const override;

  /// The name the process gave in its hello (letters, digits, '.', '_', '-'; at most 64), or "".
  const std::string& announced_name() const;
  /// Processes started so far (1 + restarts after failures).
  int starts() const;
  /// The running process's id; 0 when none runs.
  int pid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  ///< mutable through the pointer: needs() may start the process
};

}  // namespace beyond
