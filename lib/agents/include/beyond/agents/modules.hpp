#pragma once
/// @file The perception and localisation modules of the modular pipelines (pipelines.hpp), and the
/// per-module time accounting the benchmarks read.
///
/// Perception turns the evaluator's ground-truth Frame into what the pipeline believes it sees:
///  - semantics "gt": Frame::category as rendered; "noisy": per frame and per visible object
///    instance (a distinct Frame::object_id > 0 with a category), the instance is *missed* (its
///    pixels read -1) with probability miss_rate; otherwise it is *confused* (all its pixels get
///    one other label, uniform over the scene's other labels) with probability confusion_rate.
///    Per frame, with probability false_positive_rate, a *false positive* is painted: a rectangle
///    (10-25% of the image side each way, at a uniform place) of one uniform label over its
///    background pixels (those with no category).
///  - depth "gt": as rendered; "kinect": a Kinect-like model: each valid pixel's depth d (metres)
///    gets N(0, (sigma_coeff * d^2)^2) (the axial noise of structured light grows with d^2), the
///    result clamped to the sensor range; with probability dropout a pixel reads no return
///    (min_depth, or 0 when normalised: Habitat's reading for "nothing hit").
/// Localisation turns the evaluator's GPS+Compass (the true pose in the start frame) into the
/// pose the pipeline uses:
///  - "gt": Observation::gps_compass as it is;
///  - "odometry": the per-step motion (the change of the true pose, in the body frame of the
///    previous step) with noise, integrated from the start (0, 0, 0, 0): each body-frame component
///    of a translation t gets N(0, (sigma_per_m * |t|)^2), a rotation r gets
///    N(0, (sigma_per_rad * |r|)^2), so the error drifts like a random walk (std ~ sqrt(steps)).
/// Every draw comes from the episode seed given to reset() (one Rng per module, derived with a
/// label), so a run is reproducible.
#include <beyond/agents/agent.hpp>
#include <beyond/core/rng.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

/// Semantic noise rates (all in [0, 1]; all 0 = ground truth).
struct SemanticNoise {
  double miss_rate = 0.0;            ///< per visible instance per frame
  double false_positive_rate = 0.0;  ///< per frame
  double confusion_rate = 0.0;       ///< per detected (not missed) instance per frame
  bool enabled() const {
    return miss_rate > 0.0 || false_positive_rate > 0.0 || confusion_rate > 0.0;
  }
};

/// Kinect-like depth noise.
struct DepthNoise {
  bool enabled = false;
  double sigma_coeff = 0.0015;  ///< sigma = sigma_coeff * d^2 (m^-1; Kinect v1 ~ 1.5e-3), [0, 0.1]
  double dropout = 0.0;         ///< per pixel probability of no return, [0, 1]
};

/// Odometry noise (see the file comment).
struct OdometryNoise {
  double sigma_per_m = 0.02;    ///< std of the translation error per metre moved, [0, 1]
  double sigma_per_rad = 0.02;  ///< std of the rotation error per radian turned, [0, 1]
};

/// The perception module: returns the frame the pipeline maps (the input itself when noiseless).
class Perception {
 public:
  Perception(SemanticNoise semantic = {}, DepthNoise depth = {});
  /// Starts an episode: seeds the noise, learns the label count (labels are [0, num_labels)).
  void reset(uint64_t seed, int num_labels, const SensorSpec& sensor);
  /// The perceived frame: `in` when noiseless, else a noisy copy kept inside (valid until the
  /// next call).
  const Frame& perceive(const Frame& in);
  bool noisy() const { return semantic_.enabled() || depth_.enabled; }

 private:
  void add_semantic_noise(Frame& f);
  void add_depth_noise(Frame& f);
  SemanticNoise semantic_;
  DepthNoise depth_;
  SensorSpec sensor_;
  int num_labels_ = 0;
  Rng semantic_rng_{0};
  Rng depth_rng_{0};
  Frame noisy_;
  std::vector<int32_t> ids_;
};

/// The localisation module.
class Localisation {
 public:
  /// odometry = false: ground truth.
  explicit Localisation(bool odometry = false, OdometryNoise noise = {});
  void reset(uint64_t seed);
  /// The pose estimate for this step from the true GPS+Compass reading.
  EpisodicPose update(const EpisodicPose& truth);
  bool odometry() const { return odometry_; }

 private:
  bool odometry_;
  OdometryNoise noise_;
  Rng rng_{0};
  bool has_last_ = false;
  EpisodicPose last_truth_, estimate_;
};

/// Seconds spent per module since the last reset of the accounting (steady_clock).
struct ModuleTimes {
  double perception = 0.0;    ///< noise models
  double localisation = 0.0;  ///< pose estimate
  double mapping = 0.0;       ///< projection + map updates
  double planning = 0.0;      ///< goal selection + navigation (distance fields, paths, follower)
  long steps = 0;             ///< act() calls
  double total() const { return perception + localisation + mapping + planning; }
};

/// Adds the time of its scope to one ModuleTimes field.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};

/// An agent that accounts its time per module (the modular pipelines); benchmarks dynamic_cast
/// to it.
class TimedAgent {
 public:
  virtual ~TimedAgent();
  virtual const ModuleTimes& module_times() const = 0;
  virtual void clear_module_times() = 0;
};

}  // namespace beyond
