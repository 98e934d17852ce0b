#include <beyond/core/error.hpp>
#include <beyond/core/params.hpp>
#include <beyond/mapping/semantic_map.hpp>
#include <beyond/task/simulator.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace beyond {

namespace {
constexpr uint32_t kEmpty = std::numeric_limits<uint32_t>::max();
}

LabelChannels LabelChannels::from_names(const std::vector<std::string>& labels,
                                        const std::vector<std::string>& classes, float confidence) {
  LabelChannels lc;
  lc.channel.assign(labels.size(), -1);
  lc.confidence.assign(labels.size(), confidence);
  for (size_t i = 0; i < labels.size(); ++i)
    for (size_t j = 0; j < classes.size(); ++j)
      if (labels[i] == classes[j]) {
        lc.channel[i] = static_cast<int>(j);
        break;
      }
  return lc;
}

const ParamTable<SemanticMapConfig>& semantic_map_config_params() {
  using C = SemanticMapConfig;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const ParamTable<C> t =
      ParamTable<C>()
          .integer("channels", &C::channels, 1, 1024, "", "total channels")
          .integer("semantic_channels", &C::semantic_channels, 0, 1024, "",
                   "channels [0, semantic_channels) are classes")
          .integer("heading_channel", &C::heading_channel, -1, 1023, "", "-1 = none")
          .integer("trail_channel", &C::trail_channel, -1, 1023, "", "-1 = none")
          .number("min_depth", &C::min_depth, 0, kInf, "m", "points kept from this depth", false,
                  true)
          .number("max_depth", &C::max_depth, 0, kInf, "m", "points kept up to this depth", true,
                  true)
          .number("band_below", &C::band_below, 0, kInf, "m",
                  "points kept down to camera height - band_below", false, true)
          .number("band_above", &C::band_above, 0, kInf, "m",
                  "points kept up to camera height + band_above", false, true)
          .number("saturation", &C::saturation, 0, kInf, "", "summed confidence that reads 1", true,
                  true);
  return t;
}

void SemanticMapConfig::validate(const std::string& source) const {
  using params_detail::fail;
  using params_detail::fmt_number;
  grid.validate(source);
  semantic_map_config_params().validate(*this, source, "");
  if (semantic_channels > channels)
    fail(source, "semantic_channels", std::to_string(semantic_channels) + " exceeds channels",
         "an integer in [0, channels = " + std::to_string(channels) + "]");
  for (auto [name, c] : {std::pair<const char*, int>{"heading_channel", heading_channel},
                         std::pair<const char*, int>{"trail_channel", trail_channel}})
    if (c != -1 && (c < semantic_channels || c >= channels))
      fail(source, name, std::to_string(c) + " is out of range",
           "-1 or an integer in [semantic_channels, channels) = [" +
               std::to_string(semantic_channels) + ", " + std::to_string(channels) + ")");
  if (heading_channel != -1 && heading_channel == trail_channel)
    fail(source, "trail_channel", std::to_string(trail_channel) + " is the heading channel",
         "a channel other than heading_channel");
  if (static_cast<double>(grid.num_cells()) * channels >= 4294967295.0)
    fail(source, "channels", std::to_string(channels) + " is too many for the grid",
         "size * size * channels below 2^32");
  if (!(max_depth > min_depth))
    fail(source, "max_depth", fmt_number(max_depth) + " is not above min_depth",
         "a number > min_depth = " + fmt_number(min_depth));
}

SemanticMap::SemanticMap(SemanticMapConfig config) : config_(std::move(config)) {
  config_.validate();
  data_.assign(config_.grid.num_cells() * static_cast<size_t>(config_.channels), 0.f);
  row_min_ = col_min_ = std::numeric_limits<int>::max();
  row_max_ = col_max_ = std::numeric_limits<int>::min();
}

void SemanticMap::touch(int row, int col) {
  row_min_ = std::min(row_min_, row);
  row_max_ = std::max(row_max_, row);
  col_min_ = std::min(col_min_, col);
  col_max_ = std::max(col_max_, col);
}

void SemanticMap::reset() {
  if (row_min_ <= row_max_) {
    const size_t n = static_cast<size_t>(config_.grid.size);
    const size_t width = static_cast<size_t>(col_max_ - col_min_ + 1);
    for (int c = 0; c < config_.channels; ++c)
      for (int r = row_min_; r <= row_max_; ++r) {
        float* row = data_.data() + (static_cast<size_t>(c) * n + static_cast<size_t>(r)) * n +
                     static_cast<size_t>(col_min_);
        std::fill(row, row + width, 0.f);
      }
  }
  row_min_ = col_min_ = std::numeric_limits<int>::max();
  row_max_ = col_max_ = std::numeric_limits<int>::min();
  has_last_ = false;
}

float SemanticMap::at(int ch, int row, int col) const {
  if (ch < 0 || ch >= config_.channels || !config_.grid.inside({row, col})) return 0.f;
  const size_t n = static_cast<size_t>(config_.grid.size);
  return data_[(static_cast<size_t>(ch) * n + static_cast<size_t>(row)) * n +
               static_cast<size_t>(col)];
}

const float* SemanticMap::channel(int c) const {
  if (c < 0 || c >= config_.channels)
    throw UsageError("semantic map: no channel " + std::to_string(c));
  return data_.data() + static_cast<size_t>(c) * config_.grid.num_cells();
}

namespace {
// Shared point loop: `pixel_channel(pixel, &channel, &confidence)` gives a pixel's label.
template <class Lookup>
void accumulate(const SemanticMapConfig& cfg, const PointCloud& cloud, Lookup&& lookup,
                std::vector<uint32_t>& keys, std::vector<float>& sums, std::vector<uint32_t>& used,
                uint32_t& mask) {
  const size_t need = std::max<size_t>(1024, 2 * cloud.points.size());
  if (keys.size() < need) {
    size_t cap = 1024;
    while (cap < need) cap *= 2;
    keys.assign(cap, kEmpty);
    sums.assign(cap, 0.f);
    used.reserve(cap);
    mask = static_cast<uint32_t>(cap - 1);
  }
  const GridGeometry& g = cfg.grid;
  const uint32_t cells = static_cast<uint32_t>(g.num_cells());
  const float ymin = static_cast<float>(cloud.camera.y() - cfg.band_below);
  const float ymax = static_cast<float>(cloud.camera.y() + cfg.band_above);
  const float dmin = static_cast<float>(cfg.min_depth), dmax = static_cast<float>(cfg.max_depth);
  const float inv_res = static_cast<float>(1.0 / g.resolution);
  const int half = g.half(), size = g.size;
  for (const MapPoint& p : cloud.points) {
    if (p.flags != kPointValid || p.depth < dmin || p.depth > dmax || p.y < ymin || p.y > ymax)
      continue;
    int ch;
    float conf;
    lookup(p.pixel, ch, conf);
    if (ch < 0 || ch >= cfg.semantic_channels || !(conf > 0.f)) continue;
    const int col = floor_to_int(p.x * inv_res + 0.5f) + half;
    const int row = floor_to_int(p.z * inv_res + 0.5f) + half;
    if (row < 0 || col < 0 || row >= size || col >= size) continue;
    const uint32_t key = static_cast<uint32_t>(ch) * cells +
                         static_cast<uint32_t>(row) * static_cast<uint32_t>(size) +
                         static_cast<uint32_t>(col);
    uint32_t h = key;  // murmur3 finaliser: every key bit reaches the slot bits
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    uint32_t slot = h & mask;
    for (;;) {
      if (keys[slot] == key) {
        sums[slot] += conf;
        break;
      }
      if (keys[slot] == kEmpty) {
        keys[slot] = key;
        sums[slot] = conf;
        used.push_back(slot);
        break;
      }
      slot = (slot + 1) & mask;
    }
  }
}
}  // namespace

void SemanticMap::flush_frame() {
  const uint32_t cells = static_cast<uint32_t>(config_.grid.num_cells());
  const uint32_t size = static_cast<uint32_t>(config_.grid.size);
  const float inv_sat = static_cast<float>(1.0 / config_.saturation);
  for (uint32_t slot : used_) {
    const uint32_t key = keys_[slot];
    const float v = std::min(1.f, sums_[slot] * inv_sat);
    float& m = data_[key];
    if (v > m) m = v;
    const uint32_t cell = key % cells;
    touch(static_cast<int>(cell / size), static_cast<int>(cell % size));
    keys_[slot] = kEmpty;
  }
  used_.clear();
}

void SemanticMap::update(const PointCloud& cloud, const Frame& frame, const LabelChannels& labels) {
  if (frame.category.size() != cloud.points.size() ||
      frame.width * frame.height != cloud.width * cloud.height)
    throw UsageError("semantic map: the frame has no semantic image of the cloud's size");
  const int32_t* cat = frame.category.data();
  accumulate(
      config_, cloud,
      [&](int32_t pixel, int& ch, float& conf) {
        const int32_t label = cat[pixel];
        ch = labels.channel_of(label);
        conf = ch >= 0 ? labels.confidence_of(label) : 0.f;
      },
      keys_, sums_, used_, mask_);
  flush_frame();
}

void SemanticMap::update_pixels(const PointCloud& cloud, const int32_t* channel,
                                const float* confidence) {
  if (channel == nullptr || confidence == nullptr)
    throw UsageError("semantic map: update_pixels needs channel and confidence arrays");
  accumulate(
      config_, cloud,
      [&](int32_t pixel, int& ch, float& conf) {
        ch = channel[pixel];
        conf = confidence[pixel];
      },
      keys_, sums_, used_, mask_);
  flush_frame();
}

void SemanticMap::mark_visited(const MapPose& pose) {
  const GridGeometry& g = config_.grid;
  const size_t cells = g.num_cells();
  const float heading = static_cast<float>((wrap_angle(pose.yaw) + M_PI) / (2.0 * M_PI));
  const double x0 = has_last_ ? last_.x : pose.x, z0 = has_last_ ? last_.z : pose.z;
  const double len = std::hypot(pose.x - x0, pose.z - z0);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * g.resolution))));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const Cell c = g.cell_of(x0 + t * (pose.x - x0), z0 + t * (pose.z - z0));
    if (!g.inside(c)) continue;
    const size_t idx = g.index(c);
    if (config_.trail_channel >= 0)
      data_[static_cast<size_t>(config_.trail_channel) * cells + idx] = 1.f;
    if (config_.heading_channel >= 0)
      data_[static_cast<size_t>(config_.heading_channel) * cells + idx] = heading;
    touch(c.row, c.col);
  }
  last_ = pose;
  has_last_ = true;
}

void SemanticMap::cells_at_least(int ch, float threshold, std::vector<Cell>& out) const {
  out.clear();
  if (row_min_ > row_max_) return;
  const float* d = channel(ch);
  const size_t n = static_cast<size_t>(config_.grid.size);
  for (int r = row_min_; r <= row_max_; ++r)
    for (int c = col_min_; c <= col_max_; ++c)
      if (d[static_cast<size_t>(r) * n + static_cast<size_t>(c)] >= threshold)
        out.push_back({r, c});
}

}  // namespace beyond
