// Localisation "odometry": noisy per-step motion integrated from the start (modules.hpp).
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <cmath>

namespace beyond {

const ParamTable<OdometryNoise>& odometry_noise_table() {
  static const ParamTable<OdometryNoise> t =
      ParamTable<OdometryNoise>()
          .number("sigma_per_m", &OdometryNoise::sigma_per_m, 0, 1, "",
                  "std of the translation error per metre moved")
          .number("sigma_per_rad", &OdometryNoise::sigma_per_rad, 0, 1, "",
                  "std of the rotation error per radian turned");
  return t;
}

void OdometryLocaliser::reset(uint64_t seed) {
  rng_ = Rng(derive_seed(seed, "localisation.odometry"));
  has_last_ = false;
  last_truth_ = estimate_ = EpisodicPose{};
}

EpisodicPose OdometryLocaliser::update(const EpisodicPose& truth) {
  if (!has_last_) {
    has_last_ = true;
    last_truth_ = truth;
    estimate_ = truth;  // the start: (0, 0, 0, 0) for an evaluator reading
    return estimate_;
  }
  // The true motion in the previous body frame: rotate the start-frame offset by -yaw.
  const double dx = truth.x - last_truth_.x, dz = truth.z - last_truth_.z;
  const double c = std::cos(last_truth_.yaw), s = std::sin(last_truth_.yaw);
  double bx = dx * c - dz * s;
  double bz = dx * s + dz * c;
  double dyaw = wrap_angle(truth.yaw - last_truth_.yaw);
  const double t = std::hypot(bx, bz);
  if (t > 0.0) {
    bx += rng_.normal(0.0, noise_.sigma_per_m * t);
    bz += rng_.normal(0.0, noise_.sigma_per_m * t);
  }
  if (dyaw != 0.0) dyaw += rng_.normal(0.0, noise_.sigma_per_rad * std::abs(dyaw));
  // Back to the start frame with the estimated heading.
  const double ec = std::cos(estimate_.yaw), es = std::sin(estimate_.yaw);
  estimate_.x += bx * ec + bz * es;
  estimate_.z += -bx * es + bz * ec;
  estimate_.yaw = wrap_angle(estimate_.yaw + dyaw);
  estimate_.y = truth.y;
  last_truth_ = truth;
  return estimate_;
}

namespace {
[[maybe_unused]] const bool kRegisteredLocalisationOdometry =
    register_module<Localiser, OdometryLocaliser>(
        "odometry", "noisy odometry integrated from the start (drifts like a random walk)",
        odometry_noise_table());
}  // namespace

}  // namespace beyond
