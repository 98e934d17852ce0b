// The goal network's configs, its input (pooling, sparse storage, sample files) and sha256: the
// parts of goal_net.hpp that need no torch.
#include "binary_io.hpp"

#include <beyond/agents/modules.hpp>
#include <beyond/core/constants.hpp>
#include <beyond/core/error.hpp>
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace beyond {

const std::vector<std::string>& default_goal_classes() {
  static const std::vector<std::string> c = {
      "chair", "potted plant", "couch", "bed", "dining table", "toilet", "tv", "refrigerator"};
  return c;
}

GoalNetConfig GoalNetConfig::preset(const std::string& name) {
  GoalNetConfig c;
  c.name = name;
  c.classes = default_goal_classes();
  if (name == "thesis") {
    c.input_size = 512;
    c.norm = "batch";
    c.optimizer = "sgd";
    c.lr = 2.5e-3;
    c.batch = 8;
  } else if (name == "small-regression") {
    c.input_size = 128;
    c.norm = "group";
  } else if (name == "small") {
    c.input_size = 128;
    c.norm = "group";
    c.head = "heatmap";
    c.input = "semantic+occupancy";
    c.channels = 33;
  } else if (name == "tiny") {
    c.map_size = 64;
    c.input_size = 16;
    c.widths = {32, 8, 8, 8, 8, 8, 8};
    c.hidden = 32;
    c.lr = 1e-2;
    c.batch = 8;
  } else if (name == "tiny-heatmap") {
    c.map_size = 64;
    c.input_size = 16;
    c.head = "heatmap";
    c.input = "semantic+occupancy";
    c.channels = 33;
    c.unet_widths = {8, 8, 8, 8, 8};
    c.lr = 1e-2;
    c.batch = 8;
  } else {
    throw UsageError("unknown goal-net config \"" + name +
                     "\" (expected thesis, small, small-regression, tiny or tiny-heatmap)");
  }
  return c;
}

int GoalNetConfig::encoder_features() const {
  int s = input_size;
  for (int i = 0; i < 6; ++i) s = (s - 1) / 2 + 1;
  return widths.back() * s * s;
}

void GoalNetConfig::validate(const std::string& source) const {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(source, field, what);
  };
  if (map_size < 8 || map_size > 4096) fail("map_size", "must be in [8, 4096]");
  if (!(map_resolution > 0.0 && map_resolution <= 1.0)) fail("map_resolution", "must be in (0, 1]");
  if (input_size < 1 || input_size > map_size || map_size % input_size != 0)
    fail("input_size", "must divide map_size (" + std::to_string(map_size) + ")");
  if (channels < 1 || channels > 256) fail("channels", "must be in [1, 256]");
  if (input != "semantic" && input != "semantic+occupancy")
    fail("input", "must be \"semantic\" or \"semantic+occupancy\"");
  if (input == "semantic+occupancy" && channels != 33)
    fail("channels", "must be 33 for input semantic+occupancy (30 classes, free, obstacle, trail)");
  if (input == "semantic" && channels != 32)
    fail("channels", "must be 32 for input semantic (30 classes, heading, trail)");
  if (head != "regression" && head != "heatmap")
    fail("head", "must be \"regression\" or \"heatmap\"");
  if (head == "regression") {
    if (widths.size() != 7) fail("widths", "must hold 7 channel counts (6 blocks)");
    if (widths.front() != channels) fail("widths", "widths[0] must equal channels");
    for (int w : widths)
      if (w < 1 || w > 2048) fail("widths", "each must be in [1, 2048]");
  } else {
    if (input_size % 16 != 0) fail("input_size", "must be a multiple of 16 for the heatmap head");
    if (unet_widths.size() != 5) fail("unet_widths", "must hold 5 channel counts (5 levels)");
    for (int w : unet_widths)
      if (w < 1 || w > 2048) fail("unet_widths", "each must be in [1, 2048]");
    // The network reads class i's evidence from map channel i: the fixed channels' order.
    const auto& fixed = fixed_map_classes();
    if (classes.size() > fixed.size() || !std::equal(classes.begin(), classes.end(), fixed.begin()))
      fail("classes",
           "must be the first entries of the map's fixed channels (class i is map "
           "channel i: chair, potted plant, couch, ...)");
  }
  if (norm != "batch" && norm != "group") fail("norm", "must be \"batch\" or \"group\"");
  if (hidden < 1 || hidden > 8192) fail("hidden", "must be in [1, 8192]");
  if (classes.empty()) fail("classes", "must name at least one goal class");
  if (optimizer != "sgd" && optimizer != "adam") fail("optimizer", "must be \"sgd\" or \"adam\"");
  if (!(lr > 0.0 && lr < 10.0)) fail("lr", "must be in (0, 10)");
  if (batch < 1 || batch > 4096) fail("batch", "must be in [1, 4096]");
}

json GoalNetConfig::to_json() const {
  return json{{"name", name},
              {"map_size", map_size},
              {"map_resolution", map_resolution},
              {"input_size", input_size},
              {"channels", channels},
              {"input", input},
              {"head", head},
              {"widths", widths},
              {"unet_widths", unet_widths},
              {"norm", norm},
              {"separable", separable},
              {"hidden", hidden},
              {"classes", classes},
              {"optimizer", optimizer},
              {"lr", lr},
              {"batch", batch}};
}

GoalNetConfig GoalNetConfig::from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "config", "must be an object");
  GoalNetConfig c;
  try {
    c.name = j.at("name").get<std::string>();
    c.map_size = j.at("map_size").get<int>();
    c.map_resolution = j.at("map_resolution").get<double>();
    c.input_size = j.at("input_size").get<int>();
    c.channels = j.at("channels").get<int>();
    c.input = j.value("input", c.input);
    c.head = j.value("head", c.head);
    c.unet_widths = j.value("unet_widths", c.unet_widths);
    c.widths = j.at("widths").get<std::vector<int>>();
    c.norm = j.at("norm").get<std::string>();
    c.separable = j.at("separable").get<bool>();
    c.hidden = j.at("hidden").get<int>();
    c.classes = j.at("classes").get<std::vector<std::string>>();
    c.optimizer = j.value("optimizer", c.optimizer);
    c.lr = j.value("lr", c.lr);
    c.batch = j.value("batch", c.batch);
  } catch (const json::exception& e) {
    throw InputError(source, "config", std::string("bad goal-net config: ") + e.what());
  }
  c.validate(source + ": config");
  return c;
}

void pool_map(const SemanticMap& map, int size, MapInput& out) {
  const int n = map.size();
  if (size < 1 || n % size != 0)
    throw UsageError("goal-net input: a " + std::to_string(n) + "-cell map cannot be pooled to " +
                     std::to_string(size) + " cells");
  const int f = n / size;
  const int ch = map.channels();
  out.channels = ch;
  out.size = size;
  out.values.assign(static_cast<size_t>(ch) * size * size, 0.f);
  if (map.row_min() > map.row_max()) return;
  const int r0 = std::max(0, map.row_min()), r1 = std::min(n - 1, map.row_max());
  const int c0 = std::max(0, map.col_min()), c1 = std::min(n - 1, map.col_max());
  for (int c = 0; c < ch; ++c) {
    const float* src = map.channel(c);
    float* dst = out.values.data() + static_cast<size_t>(c) * size * size;
    for (int r = r0; r <= r1; ++r) {
      const float* row = src + static_cast<size_t>(r) * n;
      float* drow = dst + static_cast<size_t>(r / f) * size;
      for (int col = c0; col <= c1; ++col) {
        const float v = row[col];
        float& d = drow[col / f];
        if (v > d) d = v;
      }
    }
  }
}

void goal_net_input(const GoalNetConfig& config, const SemanticMap& semantic,
                    const OccupancyMap& occupancy, MapInput& out) {
  if (config.input == "semantic") {
    pool_map(semantic, config.input_size, out);
    return;
  }
  PotentialNetConfig p;
  p.name = config.name;
  p.map_size = config.map_size;
  p.map_resolution = config.map_resolution;
  p.input_size = config.input_size;
  p.semantic_channels = config.channels - 3;
  potential_input(semantic, occupancy, p, out);
}

Vec2d map_uv(const GridGeometry& g, double x, double z) {
  return {std::clamp((x / g.resolution + g.half() + 0.5) / g.size, 0.0, 1.0),
          std::clamp((z / g.resolution + g.half() + 0.5) / g.size, 0.0, 1.0)};
}

Cell uv_cell(const Vec2d& uv, int size) {
  return {std::clamp(static_cast<int>(std::lround(uv.y() * size - 0.5)), 0, size - 1),
          std::clamp(static_cast<int>(std::lround(uv.x() * size - 0.5)), 0, size - 1)};
}

SparseMap SparseMap::from_dense(const MapInput& in) {
  SparseMap s;
  s.channels = in.channels;
  s.size = in.size;
  for (size_t i = 0; i < in.values.size(); ++i) {
    const float v = std::clamp(in.values[i], 0.f, 1.f);
    const int q = static_cast<int>(std::lround(v * 255.f));
    if (q <= 0) continue;
    s.index.push_back(static_cast<uint32_t>(i));
    s.value.push_back(static_cast<uint8_t>(q));
  }
  return s;
}

void SparseMap::to_dense(float* out) const {
  std::fill(out, out + static_cast<size_t>(channels) * size * size, 0.f);
  for (size_t i = 0; i < index.size(); ++i) out[index[i]] = value[i] / 255.f;
}

double transformed_yaw(double yaw, int t) {
  if (t & 1) yaw = kPi / 2 - yaw;
  if (t & 2) yaw = -yaw;
  if (t & 4) yaw = kPi - yaw;
  return yaw - 2.0 * kPi * std::floor((yaw + kPi) / (2.0 * kPi));
}

GoalSample transformed(const GoalSample& s, int t, int heading_channel, int trail_channel) {
  GoalSample o = s;
  const int n = s.map.size;
  const uint32_t plane = static_cast<uint32_t>(n) * static_cast<uint32_t>(n);
  auto move = [&](int& row, int& col) {
    if (t & 1) std::swap(row, col);
    if (t & 2) col = n - 1 - col;
    if (t & 4) row = n - 1 - row;
  };
  // Cells of the trail, to know which heading cells hold a heading.
  std::vector<uint8_t> visited;
  if (trail_channel >= 0 && trail_channel < s.map.channels) {
    visited.assign(plane, 0);
    for (size_t i = 0; i < s.map.index.size(); ++i)
      if (s.map.index[i] / plane == static_cast<uint32_t>(trail_channel))
        visited[s.map.index[i] % plane] = 1;
  }
  std::vector<std::pair<uint32_t, uint8_t>> cells;
  cells.reserve(s.map.index.size());
  for (size_t i = 0; i < s.map.index.size(); ++i) {
    const uint32_t ch = s.map.index[i] / plane, cell = s.map.index[i] % plane;
    int row = static_cast<int>(cell / static_cast<uint32_t>(n));
    int col = static_cast<int>(cell % static_cast<uint32_t>(n));
    uint8_t value = s.map.value[i];
    if (static_cast<int>(ch) == heading_channel && !visited.empty() && visited[cell]) {
      const double yaw = value / 255.0 * 2.0 * kPi - kPi;
      const double h = (transformed_yaw(yaw, t) + kPi) / (2.0 * kPi);
      value = static_cast<uint8_t>(std::clamp<long>(std::lround(h * 255.0), 1, 255));
    }
    move(row, col);
    cells.emplace_back(ch * plane + static_cast<uint32_t>(row * n + col), value);
  }
  std::sort(cells.begin(), cells.end());
  o.map.index.clear();
  o.map.value.clear();
  for (const auto& [k, v] : cells) {
    o.map.index.push_back(k);
    o.map.value.push_back(v);
  }
  o.yaw = static_cast<float>(transformed_yaw(s.yaw * kPi, t) / kPi);
  if (t & 1) std::swap(o.u, o.v);
  if (t & 2) o.u = 1.f - o.u;
  if (t & 4) o.v = 1.f - o.v;
  return o;
}

namespace {

constexpr char kMagic[4] = {'B', 'G', 'S', '1'};

}  // namespace

void write_samples(const fs::path& path, const std::vector<GoalSample>& samples) {
  std::string b(kMagic, 4);
  put<uint64_t>(b, samples.size());
  for (const GoalSample& s : samples) {
    put<uint64_t>(b, s.episode);
    put<int32_t>(b, s.step);
    put<int32_t>(b, s.class_index);
    put<float>(b, s.yaw);
    put<float>(b, s.u);
    put<float>(b, s.v);
    put<int32_t>(b, s.map.channels);
    put<int32_t>(b, s.map.size);
    put<uint32_t>(b, static_cast<uint32_t>(s.map.index.size()));
    b.append(reinterpret_cast<const char*>(s.map.index.data()), s.map.index.size() * 4);
    b.append(reinterpret_cast<const char*>(s.map.value.data()), s.map.value.size());
  }
  write_file_atomic(path, b);
}

std::vector<GoalSample> read_samples(const fs::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() < 12 || bytes.compare(0, 4, kMagic, 4) != 0)
    throw InputError(path.string(), "", "not a goal-net sample file (expected \"BGS1\")");
  SampleReader r{bytes, 4, path};
  const uint64_t n = r.get<uint64_t>();
  std::vector<GoalSample> out;
  for (uint64_t i = 0; i < n; ++i) {
    GoalSample s;
    s.episode = r.get<uint64_t>();
    s.step = r.get<int32_t>();
    s.class_index = r.get<int32_t>();
    s.yaw = r.get<float>();
    s.u = r.get<float>();
    s.v = r.get<float>();
    s.map.channels = r.get<int32_t>();
    s.map.size = r.get<int32_t>();
    const uint32_t k = r.get<uint32_t>();
    const uint64_t cells = static_cast<uint64_t>(s.map.channels) * s.map.size * s.map.size;
    if (s.map.channels <= 0 || s.map.size <= 0 || k > cells || r.pos + k * 5ull > bytes.size())
      throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    s.map.index.resize(k);
    s.map.value.resize(k);
    std::memcpy(s.map.index.data(), bytes.data() + r.pos, k * 4ull);
    r.pos += k * 4ull;
    std::memcpy(s.map.value.data(), bytes.data() + r.pos, k);
    r.pos += k;
    for (uint32_t idx : s.map.index)
      if (idx >= cells) throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    out.push_back(std::move(s));
  }
  if (r.pos != bytes.size()) throw InputError(path.string(), "", "trailing bytes");
  return out;
}

std::string sha256_file(const fs::path& path) {
  const std::string bytes = read_file(path);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw Error(path.string() + ": sha256 failed");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[md[i] >> 4];
    out += hex[md[i] & 15];
  }
  return out;
}

}  // namespace beyond
