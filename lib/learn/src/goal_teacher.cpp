// The goal network's teacher agent and the rollouts of one training round (train_goal_net.hpp).
#include "teacher.hpp"

#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>
#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/eval/runner.hpp>
#include <beyond/learn/train_goal_net.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace beyond {

namespace {

struct SampleSink {
  std::mutex mutex;
  std::vector<GoalSample> train, val;
};

MapConfig teacher_map(const GoalNetConfig& c) {
  MapConfig m;
  m.size = c.map_size;
  m.resolution = c.map_resolution;
  m.channels = "fixed";
  return m;
}

/// Drives with the oracle (probability beta) or the learner's goal + the navmesh follower, and
/// records a sample every record_every steps.
class GoalTeacher : public Agent {
 public:
  GoalTeacher(const GoalNetConfig& config, const GoalNet* learner, double beta, int record_every,
              SampleSink& sink)
      : config_(config),
        learner_(learner),
        beta_(beta),
        record_every_(record_every),
        sink_(&sink),
        maps_(teacher_map(config)),
        follower_(
            ModuleRegistry<Navigator>::instance().make("oracle-follower", "teacher", "navigation")),
        recovery_(ModuleRegistry<RecoveryModule>::instance().make("none", "teacher", "recovery")) {
    goals_.temporal = true;
  }

  AgentNeeds needs() const override {
    AgentNeeds n;
    n.sensors = kSensorDepth | kSensorSemantic;
    n.privileged = true;
    return n;
  }

  void reset(const EpisodeInfo& info, uint64_t seed) override {
    info_ = info;
    labels_ = info.semantic_labels != nullptr ? *info.semantic_labels : std::vector<std::string>{};
    info_.semantic_labels = &labels_;
    maps_.reset(info_);
    follower_->reset(info_);
    recovery_->reset(info_);
    goals_.reset();
    rng_ = Rng(derive_seed(seed, "teacher"));
    key_ = seed;
    const auto& cl = config_.classes;
    class_ = static_cast<int>(std::find(cl.begin(), cl.end(), info.target_category) - cl.begin());
    last_ = Action::Stop;
    held_.reset();
  }

  Action act(const Observation& obs) override {
    if (obs.privileged == nullptr)
      throw UsageError("the goal-net teacher needs the privileged handle");
    const PrivilegedHandle& h = *obs.privileged;
    const MapPose pose{obs.gps_compass.x, obs.gps_compass.y, obs.gps_compass.z, obs.gps_compass.yaw,
                       0.0};
    maps_.update(obs.frame, pose, last_);
    const SemanticMap& map = *maps_.semantic();
    pooled_ = false;  // pooled on first use this step (the record and the learner share it)
    if (obs.step % record_every_ == 0) record(obs, h, map);
    Action a;
    if (learner_ == nullptr || rng_.uniform() < beta_) {
      a = h.best_next_action();
    } else {
      // The learner's goal as the `beyond` preset predicts it: every kPredictEvery steps.
      if (!held_ || obs.step % kPredictEvery == 0) {
        held_ = uv_cell(learner_->predict(input(map), class_, pose.yaw), map.size());
      }
      const Cell c = *held_;
      const Vec2d pred = map.geometry().center_of(c);
      goals_.goal =
          goals_.rule.update(obs.step, pred, Vec2d(pose.x, pose.z), info_.success_distance);
      const HandleNavigationOracle oracle(h);
      StepContext ctx;
      ctx.obs = &obs;
      ctx.info = &info_;
      ctx.pose = pose;
      ctx.map = &maps_;
      ctx.oracle = &oracle;
      ctx.grid_ = &grid_;
      GoalChoice choice;
      choice.target = true;
      choice.point = c;
      const auto d = follower_->navigate(ctx, choice, goals_, *recovery_);
      a = d ? d->action : Action::TurnLeft;
    }
    last_ = a;
    return a;
  }

 private:
  void record(const Observation& obs, const PrivilegedHandle& h, const SemanticMap& map) {
    const auto target = h.nearest_goal_point();
    if (!target) return;
    const Vec3d local = to_start_frame(h.start(), *target);
    GoalSample s;
    s.episode = key_;
    s.step = obs.step;
    s.class_index = class_;
    s.yaw = static_cast<float>(obs.gps_compass.yaw / kPi);
    const Vec2d uv = map_uv(map.geometry(), local.x(), local.z());
    s.u = static_cast<float>(uv.x());
    s.v = static_cast<float>(uv.y());
    s.map = SparseMap::from_dense(input(map));
    std::lock_guard<std::mutex> lock(sink_->mutex);
    (key_ % 10 == 0 ? sink_->val : sink_->train).push_back(std::move(s));
  }

  /// This step's maps pooled to the network's input.
  const MapInput& input(const SemanticMap& map) {
    if (!pooled_) goal_net_input(config_, map, maps_.occupancy(), input_);
    pooled_ = true;
    return input_;
  }

  GoalNetConfig config_;
  const GoalNet* learner_;
  double beta_;
  int record_every_;
  SampleSink* sink_;
  AgentMaps maps_;
  std::unique_ptr<Navigator> follower_;
  std::unique_ptr<RecoveryModule> recovery_;
  PlanningGrid grid_;
  GoalState goals_;
  EpisodeInfo info_;
  std::vector<std::string> labels_;
  Rng rng_{0};
  uint64_t key_ = 0;
  int class_ = 0;
  Action last_ = Action::Stop;
  MapInput input_;
  bool pooled_ = false;
  std::optional<Cell> held_;
  static constexpr int kPredictEvery = 4;  ///< as the `beyond` preset's goal selector "every"
};

bool sample_order(const GoalSample& a, const GoalSample& b) {
  return a.episode != b.episode ? a.episode < b.episode : a.step < b.step;
}

}  // namespace

TeacherRun run_teacher(const GoalNetTrainOptions& o, const fs::path& run_dir, uint64_t seed,
                       const std::string& source, const std::string& description,
                       const std::function<std::unique_ptr<Agent>()>& make) {
  EvalOptions eo;
  eo.episodes = o.episodes;
  eo.scenes_dir = o.scenes_dir;
  eo.out_dir = run_dir;
  eo.pipeline.agent = "oracle";
  eo.pipeline.privileged = true;
  eo.pipeline.source = source;
  eo.pipeline.description = description;
  eo.sensor = o.sensor;
  eo.agent = o.agent;
  eo.cache_dir = o.cache_dir;
  eo.threads = o.threads;
  eo.max_episodes = o.max_episodes;
  eo.seed = seed;
  eo.progress = o.progress;
  eo.tool_version = o.tool_version;
  eo.agent_factory = [&](const PipelinePreset&) { return make(); };
  fs::remove_all(run_dir);
  const EvalSummary summary = run_eval(eo);
  TeacherRun out;
  out.episodes = summary.ran;
  for (const SummaryRow& r : summary.rows)
    if (r.bin == "all" && r.category == "all") out.success = r.success;
  return out;
}

RoundSamples roll_goal_samples(const GoalNetTrainOptions& o, const GoalNetConfig& config,
                               const GoalNet* learner, double beta, const fs::path& run_dir,
                               uint64_t seed) {
  SampleSink sink;
  const TeacherRun run = run_teacher(
      o, run_dir, seed, "goal-net-teacher", "goal-net teacher, beta " + std::to_string(beta),
      [&]() -> std::unique_ptr<Agent> {
        return std::make_unique<GoalTeacher>(config, learner, beta, o.record_every, sink);
      });
  RoundSamples out;
  out.train = std::move(sink.train);
  out.val = std::move(sink.val);
  std::sort(out.train.begin(), out.train.end(), sample_order);
  std::sort(out.val.begin(), out.val.end(), sample_order);
  out.episodes = run.episodes;
  out.success = run.success;
  return out;
}

}  // namespace beyond
