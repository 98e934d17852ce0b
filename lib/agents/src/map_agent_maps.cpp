// The map modules "semantic-occupancy", "occupancy" and "none" (modules.hpp): depth projected
// into an occupancy map (and the semantic map), collision marking, target cells.
#include <beyond/agents/modules.hpp>
#include <beyond/agents/registry.hpp>

#include <algorithm>
#include <cmath>

namespace beyond {

MapModule::~MapModule() = default;

namespace {
template <class Table>
Table& map_rows(Table& t) {
  return t.integer("size", &MapConfig::size, 16, 4096, "cells", "cells per side of the map")
      .number("resolution", &MapConfig::resolution, 0.01, 1.0, "m", "cell side")
      .number("agent_radius", &MapConfig::agent_radius, 0.05, 1.0, "m",
              "footprint and collision marking")
      .number("agent_height", &MapConfig::agent_height, 0.2, 3.0, "m",
              "points up to this height above the floor are obstacles");
}
}  // namespace

const ParamTable<MapConfig>& map_table() {
  static const ParamTable<MapConfig> t = [] {
    ParamTable<MapConfig> table;
    map_rows(table)
        .number("band_below", &MapConfig::band_below, 0, 5, "m",
                "semantic points kept down to camera height - band_below")
        .number("band_above", &MapConfig::band_above, 0, 5, "m",
                "semantic points kept up to camera height + band_above")
        .choice("channels", &MapConfig::channels, {"scene", "fixed"},
                "label -> channel: the scene's labels in order, or one fixed class list "
                "(fixed_map_classes, for learned goal networks)");
    return table;
  }();
  return t;
}

const std::vector<std::string>& fixed_map_classes() {
  static const std::vector<std::string> names = {"chair",
                                                 "potted plant",
                                                 "couch",
                                                 "bed",
                                                 "dining table",
                                                 "toilet",
                                                 "tv",
                                                 "refrigerator",
                                                 "bathtub",
                                                 "bench",
                                                 "box",
                                                 "cabinet",
                                                 "coffee table",
                                                 "counter",
                                                 "desk",
                                                 "dresser",
                                                 "dryer",
                                                 "lamp",
                                                 "microwave",
                                                 "mirror",
                                                 "nightstand",
                                                 "picture",
                                                 "shelf",
                                                 "shower",
                                                 "sink",
                                                 "stove",
                                                 "tv stand",
                                                 "wardrobe",
                                                 "washing machine",
                                                 "workbench"};
  return names;
}

const ParamTable<MapConfig>& occupancy_map_table() {
  static const ParamTable<MapConfig> t = [] {
    ParamTable<MapConfig> table;
    map_rows(table);
    return table;
  }();
  return t;
}

namespace {
OccupancyConfig occupancy_config(const MapConfig& c) {
  OccupancyConfig o;
  o.grid = GridGeometry{c.size, c.resolution};
  o.agent_radius = c.agent_radius;
  o.agent_height = c.agent_height;
  o.collision_half_width = c.agent_radius;
  return o;
}
}  // namespace

AgentMaps::AgentMaps(const MapConfig& config)
    : config_(config), occupancy_(occupancy_config(config)) {
  if (config_.semantic) {
    SemanticMapConfig sc;
    sc.grid = GridGeometry{config_.size, config_.resolution};
    sc.band_below = config_.band_below;
    sc.band_above = config_.band_above;
    semantic_ = std::make_unique<SemanticMap>(sc);
  }
}

SensorMask AgentMaps::sensors() const {
  return config_.semantic ? (kSensorDepth | kSensorSemantic) : kSensorDepth;
}

void AgentMaps::reset(const EpisodeInfo& info) {
  forward_step_ = info.actions.forward_step_size;
  occupancy_.reset();
  if (!projector_ || projector_->spec() != info.sensor)
    projector_ = std::make_unique<DepthProjector>(info.sensor);
  has_last_ = false;
  last_pose_ = MapPose{};
  target_cells_.clear();
  label_channels_ = LabelChannels{};
  target_channels_.clear();
  if (!semantic_) return;
  semantic_->reset();
  const std::vector<std::string> none;
  const auto& labels = info.semantic_labels != nullptr ? *info.semantic_labels : none;
  const int n = static_cast<int>(labels.size());
  std::vector<char> is_target(labels.size(), 0);
  for (size_t i = 0; i < labels.size(); ++i)
    is_target[i] = info.target_labels.size() == labels.size() ? info.target_labels[i]
                                                              : labels[i] == info.target_category;
  label_channels_.channel.assign(labels.size(), -1);
  label_channels_.confidence.assign(labels.size(), 1.f);
  const int cap = semantic_->config().semantic_channels;
  if (config_.channels == "fixed") {
    // One class list for every scene (a target label feeds its goal class's channel).
    const auto& names = fixed_map_classes();
    auto index_of = [&](const std::string& name) {
      const auto it = std::find(names.begin(), names.end(), name);
      const int k = static_cast<int>(it - names.begin());
      return it == names.end() || k >= cap ? -1 : k;
    };
    for (size_t i = 0; i < labels.size(); ++i) {
      int ch = index_of(labels[i]);
      if (ch < 0 && is_target[i]) ch = index_of(info.target_category);
      label_channels_.channel[i] = ch;
    }
  } else {
    // Channels: labels in order; the target labels first when there are more labels than
    // semantic channels, so the target is always mapped.
    int next = 0;
    for (int pass = 0; pass < 2; ++pass)
      for (size_t i = 0; i < labels.size(); ++i) {
        const bool first_pass = n > cap ? is_target[i] != 0 : true;
        if ((pass == 0) != first_pass || label_channels_.channel[i] >= 0 || next >= cap) continue;
        label_channels_.channel[i] = next++;
      }
  }
  for (size_t i = 0; i < labels.size(); ++i)
    if (is_target[i] && label_channels_.channel[i] >= 0)
      target_channels_.push_back(label_channels_.channel[i]);
}

ForwardOutcome AgentMaps::update(const Frame* frame, const MapPose& pose, Action last) {
  ForwardOutcome out = ForwardOutcome::kNotForward;
  // A forward step that did not move us: something is in front.
  if (has_last_ && last == Action::MoveForward) {
    const double moved = std::hypot(pose.x - last_pose_.x, pose.z - last_pose_.z);
    out = moved < 0.2 * forward_step_ ? ForwardOutcome::kBlocked : ForwardOutcome::kMoved;
    if (out == ForwardOutcome::kBlocked) occupancy_.mark_collision(pose);
  }
  has_last_ = true;
  last_pose_ = pose;
  if (frame == nullptr || frame->depth.empty()) {
    occupancy_.mark_footprint(pose);
    return out;
  }
  projector_->project(*frame, pose, cloud_);
  if (semantic_ && !frame->category.empty()) semantic_->update(cloud_, *frame, label_channels_);
  occupancy_.update(cloud_);
  if (!semantic_) return out;
  semantic_->mark_visited(pose);
  target_cells_.clear();
  for (int ch : target_channels_) {
    semantic_->cells_at_least(ch, 0.5f, scratch_);
    target_cells_.insert(target_cells_.end(), scratch_.begin(), scratch_.end());
  }
  return out;
}

namespace {

class NoMap : public MapModule {
 public:
  explicit NoMap(const MapConfig& c) : occupancy_(OccupancyConfig{GridGeometry{c.size, 1.0}}) {}
  void reset(const EpisodeInfo&) override {}
  bool enabled() const override { return false; }
  ForwardOutcome update(const Frame*, const MapPose&, Action) override {
    return ForwardOutcome::kNotForward;
  }
  SensorMask sensors() const override { return kSensorNone; }
  OccupancyMap& occupancy() override { return occupancy_; }
  const SemanticMap* semantic() const override { return nullptr; }
  const std::vector<Cell>& target_cells() const override { return none_; }

 private:
  OccupancyMap occupancy_;
  std::vector<Cell> none_;
};

const ParamTable<MapConfig>& no_map_table() {
  static const ParamTable<MapConfig> t;
  return t;
}

MapConfig occupancy_defaults() {
  MapConfig c;
  c.semantic = false;
  return c;
}

MapConfig no_map_defaults() {
  MapConfig c;
  c.size = 16;
  return c;
}

[[maybe_unused]] const bool kSemanticOccupancy = register_module<MapModule, AgentMaps>(
    "semantic-occupancy",
    "the thesis' 32-channel top-down semantic map and an occupancy map from depth", map_table());
[[maybe_unused]] const bool kOccupancy =
    register_module<MapModule, AgentMaps>("occupancy", "an occupancy map from depth (no semantics)",
                                          occupancy_map_table(), occupancy_defaults());
[[maybe_unused]] const bool kNone = register_module<MapModule, NoMap>(
    "none", "no map: the agent only turns (for tests of the loop)", no_map_table(),
    no_map_defaults());

}  // namespace

}  // namespace beyond
