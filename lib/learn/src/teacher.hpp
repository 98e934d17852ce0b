#pragma once
// Internal: a teacher's rollouts through the evaluator (goal-net and potential-net trainers).
#include <beyond/agents/agent.hpp>
#include <beyond/learn/train_goal_net.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace beyond {

struct TeacherRun {
  int episodes = 0;      ///< episodes run
  double success = 0.0;  ///< success of the driven episodes
};
/// Runs the episodes of `o` (its scenes, sensor, body, threads, max_episodes) with the agents
/// `make` returns, through run_eval into `run_dir` (replaced), as a privileged pipeline.
TeacherRun run_teacher(const GoalNetTrainOptions& o, const fs::path& run_dir, uint64_t seed,
                       const std::string& source, const std::string& description,
                       const std::function<std::unique_ptr<Agent>()>& make);

}  // namespace beyond
