#pragma once
/// @file The thesis' BEyond top-down semantic map (objectnav-spec.md section 7): a square grid
/// (default 512 x 512 cells of 0.1 m = 51.2 m, the agent's start at the centre cell; cell
/// convention in grid.hpp), 32 channels: channels [0, 30) semantic classes, channel 30 the
/// agent's heading at each visited cell, channel 31 the visited trail (binary). Size, resolution
/// and channel count are configurable.
///
/// Semantic update, per Frame (update()):
///  1. Points kept: real returns (not clipped, see projection.hpp) with depth in
///     [min_depth, max_depth] (default 0.6-5.0 m) and height within [camera - band_below,
///     camera + band_above] (default +-0.25 m of the camera height), as the thesis' public code.
///  2. Each kept point with a channel c >= 0 (from its pixel's label via LabelChannels, or given
///     per pixel) adds its confidence to its cell's channel c: sum_c(cell).
///  3. Normalisation to [0, 1]: value = min(1, sum / saturation), saturation default 4 points of
///     confidence 1. Why not "sum / max sum in this frame": that makes a cell's value depend on
///     unrelated objects in view (a big near sofa would fade a far chair), so values from different
///     frames would not be comparable, and max(previous, new) would then mix scales. A fixed
///     saturation keeps each cell's value a function of its own evidence: a single stray pixel
///     (a false detection) gives 0.25, a surface covering a cell (> 10 points at 5 m at 128x128,
///     many more nearer or at 640x480) gives 1.
///  4. map = max(map, value) on the cells touched this frame only.
/// Memory: size^2 * channels floats (32 MiB at the defaults), allocated by the constructor: build
/// one map per agent and reset() it per episode rather than constructing one per episode.
/// The cost is O(pixels): no pass over the map per frame (a fixed-capacity hash accumulates the
/// per-frame sums). reset() clears only the region written since the last reset.
///
/// Visited channels (mark_visited(), once per step): the cells on the segment from the previous
/// marked position to this one get trail = 1 and heading = (wrap(yaw) + pi) / (2 pi) in [0, 1)
/// (the latest heading wins; 0.5 = the start heading).
///
/// Layout: channel-major, data()[(c * size + row) * size + col] (the network's C x H x W input).
///
/// Example:
///   SemanticMap map;                           // 512 x 512 x 32, 0.1 m
///   std::vector<std::string> classes = {...};  // channel i = classes[i], at most 30
///   LabelChannels labels = LabelChannels::from_names(*info.semantic_labels, classes);
///   map.reset();                               // at every episode start
///   // each step, with the PointCloud of projection.hpp:
///   map.update(cloud, *obs.frame, labels);
///   map.mark_visited(pose);
///   float v = map.at(2, row, col);             // channel 2 evidence in [0, 1]
#include <beyond/mapping/grid.hpp>
#include <beyond/mapping/projection.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace beyond {

template <class T>
class ParamTable;

/// Per Frame::category label index: the map channel it feeds (-1 = none) and its confidence.
struct LabelChannels {
  std::vector<int> channel;       ///< by label index; -1 = not mapped
  std::vector<float> confidence;  ///< by label index, in [0, 1] (1 for ground truth)

  /// Label i goes to channel j when labels[i] == classes[j] (exact match), else -1; every
  /// confidence = `confidence`.
  static LabelChannels from_names(const std::vector<std::string>& labels,
                                  const std::vector<std::string>& classes, float confidence = 1.f);
  /// The channel of a label (-1 for negative or unknown labels).
  int channel_of(int32_t label) const {
    return label >= 0 && static_cast<size_t>(label) < channel.size()
               ? channel[static_cast<size_t>(label)]
               : -1;
  }
  float confidence_of(int32_t label) const {
    return label >= 0 && static_cast<size_t>(label) < confidence.size()
               ? confidence[static_cast<size_t>(label)]
               : 0.f;
  }
};

struct SemanticMapConfig {
  GridGeometry grid{512, 0.1};  ///< cells and resolution (m)
  int channels = 32;            ///< total channels, >= semantic_channels (+2 when heading/trail)
  int semantic_channels = 30;   ///< channels [0, semantic_channels) are classes
  int heading_channel = 30;     ///< -1 = none; else in [semantic_channels, channels)
  int trail_channel = 31;       ///< -1 = none; else in [semantic_channels, channels)
  double min_depth = 0.6;       ///< points kept with depth in [min_depth, max_depth] (m)
  double max_depth = 5.0;
  double band_below = 0.25;  ///< points kept with height in [cam - below, cam + above] (m)
  double band_above = 0.25;
  double saturation = 4.0;  ///< summed confidence that reads 1 (see the file comment), > 0

  /// Throws InputError(source, field, ...) for the first inconsistent field.
  void validate(const std::string& source = "semantic map") const;
};
/// The parameter table of SemanticMapConfig (core/params.hpp): ranges, units, to_json.
const ParamTable<SemanticMapConfig>& semantic_map_config_params();

class SemanticMap {
 public:
  /// Allocates the map (size^2 * channels floats); throws InputError for a bad config.
  explicit SemanticMap(SemanticMapConfig config = {});

  const SemanticMapConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return config_.grid; }
  int size() const { return config_.grid.size; }
  int channels() const { return config_.channels; }

  /// Zeroes the map and forgets the trail (start of an episode).
  void reset();

  /// Semantic update from ground-truth labels: pixel i's label is frame.category[i].
  /// @throws UsageError when the frame has no semantic image or its size differs from the cloud.
  void update(const PointCloud& cloud, const Frame& frame, const LabelChannels& labels);
  /// Semantic update from per-pixel channels and confidences (a segmentation model, noisy
  /// semantics): channel[i] (-1 = none, else < semantic_channels) and confidence[i] for pixel i,
  /// both of cloud.width * cloud.height entries.
  void update_pixels(const PointCloud& cloud, const int32_t* channel, const float* confidence);

  /// Marks the trail and heading from the previous marked pose (if any since reset) to `pose`.
  void mark_visited(const MapPose& pose);

  /// Channel c's value at a cell (0 outside the grid).
  float at(int channel, int row, int col) const;
  float at(int channel, const Cell& c) const { return at(channel, c.row, c.col); }
  /// Pointer to channel c (size * size floats, row-major).
  const float* channel(int c) const;
  /// The whole map, channel-major (channels * size * size floats).
  const std::vector<float>& data() const { return data_; }
  /// Appends to `out` (cleared first) the cells of channel c whose value is >= threshold,
  /// scanning only the region written since reset.
  void cells_at_least(int channel, float threshold, std::vector<Cell>& out) const;
  /// Bounding box of the cells written since reset (row_min > row_max when none).
  int row_min() const { return row_min_; }
  int row_max() const { return row_max_; }
  int col_min() const { return col_min_; }
  int col_max() const { return col_max_; }

 private:
  void touch(int row, int col);
  void flush_frame();
  SemanticMapConfig config_;
  std::vector<float> data_;
  int row_min_, row_max_, col_min_, col_max_;
  bool has_last_ = false;
  MapPose last_;
  // Per-frame accumulation: open addressing on key = channel * cells + cell.
  std::vector<uint32_t> keys_;
  std::vector<float> sums_;
  std::vector<uint32_t> used_;  ///< slots filled this frame
  uint32_t mask_ = 0;
};

}  // namespace beyond
