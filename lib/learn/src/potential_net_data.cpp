// The potential head's config, input, samples and sample files (potential_net.hpp): the parts
// that need no torch.
#include "binary_io.hpp"

#include <beyond/core/error.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace beyond {

PotentialNetConfig PotentialNetConfig::preset(const std::string& name) {
  PotentialNetConfig c;
  c.name = name;
  c.classes = default_goal_classes();
  if (name == "potential") return c;
  if (name == "tiny-potential") {
    c.map_size = 64;
    c.input_size = 16;
    c.widths = {8, 8, 8, 8};
    c.lr = 1e-2;
    return c;
  }
  throw UsageError("unknown potential-net config \"" + name +
                   "\" (expected potential or tiny-potential)");
}

void PotentialNetConfig::validate(const std::string& source) const {
  auto fail = [&](const std::string& field, const std::string& what) {
    throw InputError(source, field, what);
  };
  if (map_size < 8 || map_size > 4096) fail("map_size", "must be in [8, 4096]");
  if (!(map_resolution > 0.0 && map_resolution <= 1.0)) fail("map_resolution", "must be in (0, 1]");
  if (input_size < 8 || input_size > map_size || map_size % input_size != 0 || input_size % 8 != 0)
    fail("input_size", "must divide map_size (" + std::to_string(map_size) +
                           ") and be a multiple of 8 (three 2x2 poolings)");
  if (semantic_channels < 1 || semantic_channels > 256)
    fail("semantic_channels", "must be in [1, 256]");
  if (widths.size() != 4) fail("widths", "must hold 4 channel counts (one per level)");
  for (int w : widths)
    if (w < 1 || w > 1024) fail("widths", "each must be in [1, 1024]");
  if (!(cutoff > 0.0 && cutoff <= 100.0)) fail("cutoff", "must be in (0, 100] m");
  if (classes.empty()) fail("classes", "must name at least one goal class");
  if (!(lr > 0.0 && lr < 10.0)) fail("lr", "must be in (0, 10)");
  if (batch < 1 || batch > 4096) fail("batch", "must be in [1, 4096]");
}

json PotentialNetConfig::to_json() const {
  return json{{"name", name},
              {"map_size", map_size},
              {"map_resolution", map_resolution},
              {"input_size", input_size},
              {"semantic_channels", semantic_channels},
              {"widths", widths},
              {"cutoff", cutoff},
              {"classes", classes},
              {"optimizer", "adam"},
              {"lr", lr},
              {"batch", batch}};
}

PotentialNetConfig PotentialNetConfig::from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw InputError(source, "config", "must be an object");
  PotentialNetConfig c;
  try {
    c.name = j.at("name").get<std::string>();
    c.map_size = j.at("map_size").get<int>();
    c.map_resolution = j.at("map_resolution").get<double>();
    c.input_size = j.at("input_size").get<int>();
    c.semantic_channels = j.at("semantic_channels").get<int>();
    c.widths = j.at("widths").get<std::vector<int>>();
    c.cutoff = j.at("cutoff").get<double>();
    c.classes = j.at("classes").get<std::vector<std::string>>();
    c.lr = j.value("lr", c.lr);
    c.batch = j.value("batch", c.batch);
  } catch (const json::exception& e) {
    throw InputError(source, "config", std::string("bad potential-net config: ") + e.what());
  }
  c.validate(source + ": config");
  return c;
}

double object_potential(double d, double cutoff) {
  return std::clamp((cutoff - d) / cutoff, 0.0, 1.0);
}

void potential_input(const SemanticMap& semantic, const OccupancyMap& occupancy,
                     const PotentialNetConfig& c, MapInput& out) {
  const int n = c.map_size, s = c.input_size, f = n / s;
  if (semantic.size() != n || occupancy.size() != n)
    throw UsageError("potential-net \"" + c.name + "\" takes " + std::to_string(n) +
                     "-cell maps, the agent's have " + std::to_string(semantic.size()) + " and " +
                     std::to_string(occupancy.size()));
  const int trail = semantic.config().trail_channel;
  if (semantic.config().semantic_channels < c.semantic_channels || trail < 0)
    throw UsageError("potential-net \"" + c.name + "\" takes " +
                     std::to_string(c.semantic_channels) +
                     " class channels and the trail of the semantic map");
  out.channels = c.channels();
  out.size = s;
  out.values.assign(static_cast<size_t>(out.channels) * s * s, 0.f);
  const size_t plane = static_cast<size_t>(s) * s;
  auto pool = [&](int ch, int r0, int r1, int c0, int c1, auto&& value) {
    float* dst = out.values.data() + static_cast<size_t>(ch) * plane;
    for (int r = std::max(0, r0); r <= std::min(n - 1, r1); ++r)
      for (int col = std::max(0, c0); col <= std::min(n - 1, c1); ++col) {
        const float v = value(r, col);
        float& d = dst[static_cast<size_t>(r / f) * s + static_cast<size_t>(col / f)];
        if (v > d) d = v;
      }
  };
  if (semantic.row_min() <= semantic.row_max()) {
    for (int ch = 0; ch < c.semantic_channels; ++ch) {
      const float* src = semantic.channel(ch);
      pool(ch, semantic.row_min(), semantic.row_max(), semantic.col_min(), semantic.col_max(),
           [&](int r, int col) { return src[static_cast<size_t>(r) * n + col]; });
    }
    const float* tr = semantic.channel(trail);
    pool(c.semantic_channels + 2, semantic.row_min(), semantic.row_max(), semantic.col_min(),
         semantic.col_max(), [&](int r, int col) { return tr[static_cast<size_t>(r) * n + col]; });
  }
  if (occupancy.row_min() <= occupancy.row_max()) {
    const auto& cells = occupancy.cells();
    for (int k = 0; k < 2; ++k) {
      const uint8_t want = static_cast<uint8_t>(k == 0 ? CellState::Free : CellState::Obstacle);
      pool(c.semantic_channels + k, occupancy.row_min(), occupancy.row_max(), occupancy.col_min(),
           occupancy.col_max(), [&](int r, int col) {
             return cells[static_cast<size_t>(r) * n + col] == want ? 1.f : 0.f;
           });
    }
  }
}

void label_frontier_potentials(const OccupancyMap& occ, const PotentialNetConfig& c,
                               const std::function<std::optional<double>(const Vec2d&)>& distance,
                               PotentialSample& s) {
  thread_local std::vector<Cell> frontier;
  occ.frontier_cells(frontier);
  const int out = c.output_size();
  const int f = occ.size() / out;
  thread_local std::vector<int> best;
  thread_local std::vector<double> best_d;
  best.assign(static_cast<size_t>(out) * out, -1);
  best_d.assign(best.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < frontier.size(); ++i) {
    const Cell& q = frontier[i];
    const size_t oc = static_cast<size_t>((q.row / f) * out + q.col / f);
    const double mr = (q.row / f) * f + (f - 1) / 2.0, mc = (q.col / f) * f + (f - 1) / 2.0;
    const double d = std::hypot(q.row - mr, q.col - mc);
    if (d < best_d[oc]) {
      best_d[oc] = d;
      best[oc] = static_cast<int>(i);
    }
  }
  const GridGeometry& g = occ.geometry();
  for (size_t oc = 0; oc < best.size(); ++oc) {
    if (best[oc] < 0) continue;
    const auto d = distance(g.center_of(frontier[static_cast<size_t>(best[oc])]));
    if (!d) continue;
    s.cells.push_back(static_cast<uint32_t>(oc));
    s.target.push_back(static_cast<uint8_t>(std::lround(255.0 * object_potential(*d, c.cutoff))));
  }
}

PotentialSample transformed(const PotentialSample& s, int t, int output_size) {
  GoalSample g;
  g.map = s.map;
  PotentialSample o = s;
  o.map = transformed(g, t, -1, -1).map;
  const int n = output_size;
  std::vector<std::pair<uint32_t, uint8_t>> cells;
  for (size_t i = 0; i < s.cells.size(); ++i) {
    int row = static_cast<int>(s.cells[i]) / n, col = static_cast<int>(s.cells[i]) % n;
    if (t & 1) std::swap(row, col);
    if (t & 2) col = n - 1 - col;
    if (t & 4) row = n - 1 - row;
    cells.emplace_back(static_cast<uint32_t>(row * n + col), s.target[i]);
  }
  std::sort(cells.begin(), cells.end());
  o.cells.clear();
  o.target.clear();
  for (const auto& [k, v] : cells) {
    o.cells.push_back(k);
    o.target.push_back(v);
  }
  return o;
}

namespace {

constexpr char kPotentialMagic[4] = {'B', 'P', 'S', '1'};

}  // namespace

void write_potential_samples(const fs::path& path, const std::vector<PotentialSample>& samples) {
  std::string b(kPotentialMagic, 4);
  put<uint64_t>(b, samples.size());
  for (const PotentialSample& s : samples) {
    put<uint64_t>(b, s.episode);
    put<int32_t>(b, s.step);
    put<int32_t>(b, s.class_index);
    put<int32_t>(b, s.map.channels);
    put<int32_t>(b, s.map.size);
    put_all(b, s.map.index);
    put_all(b, s.map.value);
    put_all(b, s.cells);
    put_all(b, s.target);
  }
  write_file_atomic(path, b);
}

std::vector<PotentialSample> read_potential_samples(const fs::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() < 12 || bytes.compare(0, 4, kPotentialMagic, 4) != 0)
    throw InputError(path.string(), "", "not a potential-net sample file (expected \"BPS1\")");
  SampleReader r{bytes, 4, path};
  const uint64_t n = r.get<uint64_t>();
  std::vector<PotentialSample> out;
  for (uint64_t i = 0; i < n; ++i) {
    PotentialSample s;
    s.episode = r.get<uint64_t>();
    s.step = r.get<int32_t>();
    s.class_index = r.get<int32_t>();
    s.map.channels = r.get<int32_t>();
    s.map.size = r.get<int32_t>();
    if (s.map.channels <= 0 || s.map.channels > 4096 || s.map.size <= 0 || s.map.size > 4096)
      throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    const uint64_t cells = static_cast<uint64_t>(s.map.channels) * s.map.size * s.map.size;
    s.map.index = r.get_all<uint32_t>(cells);
    s.map.value = r.get_all<uint8_t>(cells);
    s.cells = r.get_all<uint32_t>(cells);
    s.target = r.get_all<uint8_t>(cells);
    if (s.map.index.size() != s.map.value.size() || s.cells.size() != s.target.size())
      throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    const uint64_t plane = static_cast<uint64_t>(s.map.size) * s.map.size;
    for (uint32_t idx : s.map.index)
      if (idx >= cells) throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    for (uint32_t idx : s.cells)
      if (idx >= plane) throw InputError(path.string(), "", "corrupt sample " + std::to_string(i));
    out.push_back(std::move(s));
  }
  if (r.pos != bytes.size()) throw InputError(path.string(), "", "trailing bytes");
  return out;
}

}  // namespace beyond
