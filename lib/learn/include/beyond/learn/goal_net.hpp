#pragma once
/// @file BEyond's goal prediction network (the thesis, section 5.5.1-5.5.2, Table 5.1) and its
/// input. No torch type appears here: lib/learn is the only module that includes torch headers,
/// and only in its .cpp files.
///
/// Network (GoalNetConfig): the agent's semantic map (channels x map_size^2, semantic_map.hpp),
/// max-pooled to input_size^2; an encoder of six blocks [ReLU -> 1x1 conv (no bias) -> 3x3 conv
/// stride 2 (no bias) -> norm] with channels widths[0] -> ... -> widths[6], flattened; the
/// orientation through Linear(1, 8) + ReLU; the goal class through Embedding(classes + 1, 8) (the
/// last row: a class the model was not trained on); concatenated -> FC hidden -> ReLU -> FC 2 ->
/// sigmoid = the goal (u, v) = (col, row) / input_size in [0, 1]^2 of the map.
/// Configs: "thesis" (512 input, BatchNorm, as Table 5.1), "small-regression" (the same network on
/// the map max-pooled to 128, GroupNorm), "tiny" (for tests: a 64-cell map pooled to 16, narrow).
/// The 3x3 convolutions are ordinary by default, as the authors' code; separable = true makes
/// them depthwise-separable, as the thesis' text says.
///
/// Ours, head "heatmap" (configs "small", the shipped one, and "tiny-heatmap" for tests): the
/// same task and target, but the goal is a cell, not a regressed point. The input adds the
/// target class's map channel to the map (input "semantic+occupancy" also replaces the heading
/// channel by the occupancy map's free and obstacle cells, as the potential head's input); a
/// UNet (a stride-2 stem, four levels of 3x3 conv + GroupNorm + ReLU down to input_size / 16,
/// the orientation and class embeddings added to the deepest features through a Linear, four
/// decoder levels with skip connections, the last one at input_size on the input itself) gives
/// one logit per input cell; trained with cross-entropy against the target's cell (a Gaussian
/// of one cell around it), the goal is the cell of the highest logit. A regressed point is the
/// mean of the places the object may be: between two instances or inside an obstacle, the
/// thesis' own failure modes (section 6.1.3); the heatmap's mode is one of them.
///
/// Orientation input: the map is in the episode's start frame, so the thesis' "starting
/// orientation" is 0 by construction here; the input is the agent's current heading in that frame
/// (yaw / pi, in [-1, 1)).
///
/// Model directory: model.pt (the weights, torch's serialisation) + model.pt.json ("beyond-model/1":
/// kind "goal-net", the config, "sha256" of model.pt, and what the trainer adds: data, steps,
/// seed, wall time, validation figures). load() checks the sha256 and the config.
///
/// Threads: predict() runs torch on the calling thread only (intra-op threads pinned to 1 on each
/// thread that calls it), so evaluation workers do not oversubscribe the cores and results do not
/// depend on their number.
#include <beyond/core/io.hpp>
#include <beyond/core/math.hpp>
#include <beyond/mapping/grid.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace beyond {

class SemanticMap;
class OccupancyMap;

struct GoalNetConfig {
  std::string name = "small";   ///< "thesis", "small", "small-regression", "tiny", "tiny-heatmap"
  int map_size = 512;           ///< the agent's map: cells per side
  double map_resolution = 0.1;  ///< m per cell of the agent's map
  int input_size = 128;         ///< the map max-pooled to this (map_size % input_size == 0)
  int channels =
      32;  ///< input channels: 30 semantic + heading + trail, or 30 + free, obstacle, trail
  std::string input = "semantic";   ///< "semantic" (the map) or "semantic+occupancy" (see above)
  std::string head = "regression";  ///< "regression" (the thesis) or "heatmap" (ours)
  /// heatmap: the widths of the stem (input_size / 2) and of the four levels (input_size / 2 to
  /// input_size / 16); the last decoder level has 8 channels, then one logit per cell.
  std::vector<int> unet_widths = {24, 24, 48, 64, 96};
  std::vector<int> widths = {32, 64, 128, 256, 128, 64, 32};  ///< 7 entries: 6 blocks
  std::string norm = "group";        ///< "batch" (thesis) or "group" (8 groups, small batches)
  bool separable = false;            ///< depthwise-separable 3x3 convolutions
  int hidden = 512;                  ///< the head's hidden units
  std::vector<std::string> classes;  ///< goal classes; embedding row i = classes[i]
  // Training defaults of the config (the trainer's --lr etc. override them).
  std::string optimizer = "adam";  ///< "sgd" (thesis) or "adam"
  double lr = 1e-3;
  int batch = 16;

  /// A built-in config by name; throws UsageError for an unknown one.
  static GoalNetConfig preset(const std::string& name);
  /// The encoder's output features (widths[6] * side^2 after six stride-2 convolutions).
  int encoder_features() const;
  bool heatmap() const { return head == "heatmap"; }
  /// The input's heading and trail channels (-1: none), for the map symmetries.
  int heading_channel() const { return input == "semantic" ? 30 : -1; }
  int trail_channel() const { return input == "semantic" ? 31 : channels - 1; }
  /// Throws InputError(source, field, ...) for an inconsistent field.
  void validate(const std::string& source) const;
  json to_json() const;
  static GoalNetConfig from_json(const json& j, const std::string& source);
};

/// The 8 goal classes of the demo episode specs (the thesis' test classes), in their order.
const std::vector<std::string>& default_goal_classes();

/// The network input of one step: the map max-pooled, channel-major (channels x size x size).
struct MapInput {
  int channels = 0, size = 0;
  std::vector<float> values;
};
/// Max-pools `map` (its written region only: the rest is zero) into `out` by the factor
/// map.size() / size. Throws UsageError when the sizes do not divide or the channels differ.
void pool_map(const SemanticMap& map, int size, MapInput& out);
/// The network input of one step for `config`: pool_map of the semantic map (input "semantic"),
/// or potential_input's channels (input "semantic+occupancy": the 30 class channels, free,
/// obstacle, trail). UsageError when the maps do not fit the config.
void goal_net_input(const GoalNetConfig& config, const SemanticMap& semantic,
                    const OccupancyMap& occupancy, MapInput& out);

/// The network's coordinates of map point (x, z): (u, v) = (col + 0.5, row + 0.5) / size with
/// (col, row) the continuous cell coordinates (cell centres at integers), clamped to [0, 1].
Vec2d map_uv(const GridGeometry& g, double x, double z);
/// The map cell a prediction (u, v) falls in (the inverse of map_uv up to the cell), clamped into
/// the map.
Cell uv_cell(const Vec2d& uv, int size);

/// A pooled map stored sparsely: the non-zero entries, quantised to 1/255 (values in [0, 1]).
struct SparseMap {
  int channels = 0, size = 0;
  std::vector<uint32_t> index;  ///< into channels * size * size, ascending
  std::vector<uint8_t> value;   ///< round(v * 255), > 0
  static SparseMap from_dense(const MapInput& in);
  /// Writes the dense values into out[0, channels * size * size) (zeroes it first).
  void to_dense(float* out) const;
};

/// One training sample: what the network sees at a step, and the teacher's label.
struct GoalSample {
  uint64_t episode = 0;  ///< the episode's seed (a stable key)
  int step = 0;
  SparseMap map;
  int class_index = 0;     ///< GoalNet::class_index of the target
  float yaw = 0.f;         ///< the input orientation (yaw / pi)
  float u = 0.f, v = 0.f;  ///< the target (col, row) / map size, in [0, 1]
};
/// Sample `s` under symmetry `t` of the square map (0 = identity; bit 0 transposes x <-> z,
/// bit 1 flips x, bit 2 flips z, in that order): the map cells, the heading channel's values
/// (channel heading_channel, on the cells where trail_channel is set), the yaw input and the
/// target move as the same house turned or mirrored would give them.
GoalSample transformed(const GoalSample& s, int t, int heading_channel = 30,
                       int trail_channel = 31);
/// A start-frame yaw (forward (-sin yaw, -cos yaw) in (x, z)) under symmetry `t`, in [-pi, pi).
double transformed_yaw(double yaw, int t);

/// Writes samples atomically (a small binary format, "BGS1"), or reads them; read throws
/// InputError naming the file for a truncated or foreign file.
void write_samples(const fs::path& path, const std::vector<GoalSample>& samples);
std::vector<GoalSample> read_samples(const fs::path& path);

class GoalNet {
 public:
  /// A new network with weights initialised from `seed` (torch's default initialisers).
  GoalNet(const GoalNetConfig& config, uint64_t seed);
  ~GoalNet();
  GoalNet(GoalNet&&) noexcept;
  GoalNet& operator=(GoalNet&&) noexcept;

  /// Reads MODEL_DIR/model.pt.json and MODEL_DIR/model.pt: InputError (naming the file) when either
  /// is missing or unreadable, the card is not a goal-net card, or model.pt's sha256 differs.
  static GoalNet load(const fs::path& model_dir);
  /// Writes MODEL_DIR/model.pt and model.pt.json (atomically; `card` is merged into the card).
  void save(const fs::path& model_dir, const json& card = json::object()) const;

  const GoalNetConfig& config() const;
  /// The embedding row of a goal class: its index in config().classes, else classes.size().
  int class_index(const std::string& category) const;
  /// The prediction (u, v) in [0, 1]^2 for one input (torch on the calling thread only).
  Vec2d predict(const MapInput& input, int class_index, double yaw) const;
  /// goal_net_input(maps) then predict.
  Vec2d predict(const SemanticMap& map, const OccupancyMap& occupancy, int class_index,
                double yaw) const;
  /// Weights and buffers as one flat vector (tests: identical training gives identical weights).
  std::vector<float> flat_parameters() const;
  int64_t parameter_count() const;

  struct Impl;
  Impl& impl() const { return *impl_; }

 private:
  explicit GoalNet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The hex sha256 of a file's bytes (OpenSSL); throws Error when it cannot be read.
std::string sha256_file(const fs::path& path);

}  // namespace beyond

namespace beyond {

/// The model directory of `name_or_path`: the path itself when it is a directory, else
/// $BEYOND_MODELS/<name>, else the source tree's models/<name>. Throws InputError(source, field)
/// naming what was tried when none exists.
fs::path resolve_model_dir(const std::string& name_or_path, const std::string& source,
                           const std::string& field);

}  // namespace beyond
