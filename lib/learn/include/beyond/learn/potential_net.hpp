#pragma once
/// @file The `potential` head, after PONI (Ramakrishnan et al., CVPR 2022): a small UNet that
/// predicts, from the agent's partial map, per goal class the object potential of each map cell,
/// clamp((cutoff - d) / cutoff, 0, 1) with d the geodesic distance from the cell to the nearest
/// goal of that class (its view points, as ObjectNav's distance to goal) on the whole house. The
/// goal selector "potential" explores the frontier cell with the least estimated path length
/// through it, d_agent(cell) + cutoff * (1 - potential(cell)) (goal_selector_potential.cpp). No
/// torch type appears here (lib/learn's rule).
///
/// Input (potential_input): the agent's semantic map's class channels [0, semantic_channels)
/// max-pooled to input_size^2, then three channels of its occupancy map pooled alike: free
/// (any fine cell seen free), obstacle (any fine cell an obstacle) and the visited trail.
/// Network: level 0 one 3x3 conv (no bias) + GroupNorm + ReLU at input_size, levels 1-3 a 2x2 max
/// pool and two such convs (widths[1..3]), then two decoder levels (nearest upsampling, the skip
/// connection concatenated, one conv) back to input_size / 2, and a 1x1 conv to one sigmoid
/// channel per class: the potentials at output_size = input_size / 2 (0.8 m cells for the
/// shipped config).
/// Training target (PotentialSample): on the frontier cells of the map only, as PONI; here the
/// target class's channel of each sample (the teacher knows that class's distances only).
///
/// Model directory: model.pt + model.pt.json (kind "potential-net", the config, sha256), as goal-net.
#include <beyond/core/io.hpp>
#include <beyond/learn/goal_net.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace beyond {

class SemanticMap;
class OccupancyMap;

struct PotentialNetConfig {
  std::string name = "potential";              ///< "potential" or "tiny-potential" (tests)
  int map_size = 512;                          ///< the agent's map: cells per side
  double map_resolution = 0.1;                 ///< m per cell
  int input_size = 128;                        ///< the maps max-pooled to this
  int semantic_channels = 30;                  ///< class channels taken from the semantic map
  std::vector<int> widths = {16, 32, 48, 64};  ///< per level (input_size, /2, /4, /8)
  double cutoff = 7.5;                         ///< m: the potential is 0 beyond it
  std::vector<std::string> classes;            ///< output channel i = classes[i]
  double lr = 1e-3;                            ///< Adam
  int batch = 8;

  /// Input channels: semantic_channels + free + obstacle + trail.
  int channels() const { return semantic_channels + 3; }
  int output_size() const { return input_size / 2; }
  static PotentialNetConfig preset(const std::string& name);
  void validate(const std::string& source) const;
  json to_json() const;
  static PotentialNetConfig from_json(const json& j, const std::string& source);
};

/// clamp((cutoff - d) / cutoff, 0, 1).
double object_potential(double d, double cutoff);

/// The network input of one step (see the file comment). UsageError when the maps' sizes do not
/// fit the config.
void potential_input(const SemanticMap& semantic, const OccupancyMap& occupancy,
                     const PotentialNetConfig& config, MapInput& out);

/// One training sample: the input, the class, and the target potential on labelled output cells.
struct PotentialSample {
  uint64_t episode = 0;  ///< the episode's seed
  int step = 0;
  SparseMap map;
  int class_index = 0;
  std::vector<uint32_t> cells;  ///< output cells (row * output_size + col), ascending
  std::vector<uint8_t> target;  ///< round(potential * 255), per cell
};
/// The labels of one sample: per output cell holding frontier cells of `occupancy`, the one
/// nearest the output cell's centre, and object_potential(distance(its map point (x, z)),
/// cutoff); cells where `distance` gives nullopt (off the mesh, unreachable) are left out.
/// Appends to s.cells / s.target (ascending cells).
void label_frontier_potentials(const OccupancyMap& occupancy, const PotentialNetConfig& config,
                               const std::function<std::optional<double>(const Vec2d&)>& distance,
                               PotentialSample& s);
/// Sample `s` under symmetry `t` of the square map (as transformed(GoalSample)): the input cells
/// and the labelled output cells move alike.
PotentialSample transformed(const PotentialSample& s, int t, int output_size);

/// Sample files ("BPS1"), written atomically; read throws InputError naming the file.
void write_potential_samples(const fs::path& path, const std::vector<PotentialSample>& samples);
std::vector<PotentialSample> read_potential_samples(const fs::path& path);

class PotentialNet {
 public:
  PotentialNet(const PotentialNetConfig& config, uint64_t seed);
  ~PotentialNet();
  PotentialNet(PotentialNet&&) noexcept;
  PotentialNet& operator=(PotentialNet&&) noexcept;

  /// Reads MODEL_DIR/model.pt.json + model.pt (InputError naming the file: missing, not a
  /// potential-net card, sha256 mismatch, weights that do not fit the config).
  static PotentialNet load(const fs::path& model_dir);
  void save(const fs::path& model_dir, const json& card = json::object()) const;

  const PotentialNetConfig& config() const;
  /// Output channel of a class; -1 when the model was not trained on it.
  int class_index(const std::string& category) const;
  /// All classes' potentials for one input: out[(k * output_size + row) * output_size + col]
  /// (torch on the calling thread only).
  void predict(const MapInput& input, std::vector<float>& out) const;
  /// The ablation model: potential p everywhere, whatever the map (its head's weights zero, its
  /// bias logit(p)). The "potential" selector then explores the nearest frontier.
  static PotentialNet constant(const PotentialNetConfig& config, double p);
  std::vector<float> flat_parameters() const;
  int64_t parameter_count() const;

  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  explicit PotentialNet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct GoalNetTrainOptions;
struct GoalNetTrainResult;
/// `beyond train goal-net --config potential|tiny-potential`: the teacher explores the episodes
/// with the `frontier` pipeline (its own map, channels fixed) and records, every record_every
/// steps while the target is unseen, the input and the exact potential of the target class at
/// each frontier output cell (PrivilegedHandle::distance_from at the frontier cell nearest the
/// output cell's centre); then Adam on the masked MSE. One data round (PONI is interaction-free:
/// the driver does not depend on the learner). Validation, checkpoints, resume, the log and the
/// card as train_goal_net; val_error_m is the mean |error| of the potential times the cutoff,
/// i.e. the error of the estimated distance to the object (m) on labelled cells.
GoalNetTrainResult train_potential_net(const GoalNetTrainOptions& options);

/// Masked MSE and the mean absolute error x cutoff (m) of `net` on `samples`.
std::pair<double, double> evaluate_potential_net(PotentialNet& net,
                                                 const std::vector<PotentialSample>& samples);

}  // namespace beyond
