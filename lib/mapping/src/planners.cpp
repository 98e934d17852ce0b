#include <beyond/mapping/planners.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

namespace beyond {

namespace {
constexpr double kSqrt2 = 1.4142135623730951;
constexpr int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
constexpr int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};

// The inflation disc of radius r (cells): rows -disc_rows(r)..disc_rows(r), row dy covering
// columns -disc_span(r, dy)..disc_span(r, dy).
int disc_rows(double r) {
  return static_cast<int>(std::floor(r + 1e-9));
}
int disc_span(double r, int dy) {
  return static_cast<int>(std::floor(std::sqrt(std::max(0.0, r * r - dy * dy)) + 1e-9));
}
}  // namespace

void inflate(const Grid<uint8_t>& blocked, double radius_cells, Grid<uint8_t>& out) {
  Inflater inflater;
  inflater.run(blocked, radius_cells, out);
}

void Inflater::run(const Grid<uint8_t>& blocked, double radius_cells, Grid<uint8_t>& out) {
  const int rows = blocked.rows, cols = blocked.cols;
  out.rows = rows;
  out.cols = cols;
  out.data.resize(blocked.data.size());
  if (!(radius_cells > 0.0)) {
    std::copy(blocked.data.begin(), blocked.data.end(), out.data.begin());
    return;
  }
  const int rad = disc_rows(radius_cells);
  // The disc as row spans: row offset dy covers columns [-span[|dy|], span[|dy|]].
  span_.assign(static_cast<size_t>(rad) + 1, 0);
  for (int dy = 0; dy <= rad; ++dy) span_[static_cast<size_t>(dy)] = disc_span(radius_cells, dy);
  // Each distinct span w gets one horizontal dilation of the whole grid (row r, column c: some
  // blocked cell in columns [c - w, c + w] of row r), from per-row prefix counts; the disc is then
  // the OR over dy of row r + dy of the dilation of span[|dy|]. Spans fall with |dy|, so the
  // distinct ones are the runs of equal values.
  const size_t n = blocked.data.size(), pw = static_cast<size_t>(cols) + 1;
  prefix_.resize(pw);
  level_.assign(static_cast<size_t>(rad) + 1, 0);
  int levels = 0;
  for (int dy = 0; dy <= rad; ++dy)
    level_[static_cast<size_t>(dy)] =
        dy > 0 && span_[static_cast<size_t>(dy)] == span_[static_cast<size_t>(dy - 1)]
            ? level_[static_cast<size_t>(dy - 1)]
            : levels++;
  dilated_.resize(static_cast<size_t>(levels) * n);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* b = blocked.data.data() + static_cast<size_t>(r) * static_cast<size_t>(cols);
    int32_t* p = prefix_.data();
    p[0] = 0;
    for (int c = 0; c < cols; ++c) p[c + 1] = p[c] + (b[c] != 0 ? 1 : 0);
    for (int dy = 0; dy <= rad; ++dy) {
      if (dy > 0 && level_[static_cast<size_t>(dy)] == level_[static_cast<size_t>(dy - 1)])
        continue;
      const int w = span_[static_cast<size_t>(dy)];
      uint8_t* h = dilated_.data() + static_cast<size_t>(level_[static_cast<size_t>(dy)]) * n +
                   static_cast<size_t>(r) * static_cast<size_t>(cols);
      const int lo = std::min(w, cols), hi = std::max(lo, cols - w - 1);
      for (int c = 0; c < lo; ++c) h[c] = p[std::min(cols, c + w + 1)] > 0;
      for (int c = lo; c < hi; ++c) h[c] = p[c + w + 1] - p[c - w] > 0;
      for (int c = hi; c < cols; ++c) h[c] = p[cols] - p[std::max(0, c - w)] > 0;
    }
  }
  for (int r = 0; r < rows; ++r) {
    uint8_t* o = out.data.data() + static_cast<size_t>(r) * static_cast<size_t>(cols);
    std::fill(o, o + cols, uint8_t{0});
    for (int dy = -rad; dy <= rad; ++dy) {
      const int rr = r + dy;
      if (rr < 0 || rr >= rows) continue;
      const uint8_t* h = dilated_.data() +
                         static_cast<size_t>(level_[static_cast<size_t>(std::abs(dy))]) * n +
                         static_cast<size_t>(rr) * static_cast<size_t>(cols);
      for (int c = 0; c < cols; ++c) o[c] |= h[c];
    }
  }
}

void IncrementalInflater::run(const Grid<uint8_t>& blocked, double radius_cells,
                              Grid<uint8_t>& out) {
  const int rows = blocked.rows, cols = blocked.cols;
  if (!valid_ || radius_cells != radius_ || rows != last_in_.rows || cols != last_in_.cols) {
    full_.run(blocked, radius_cells, last_out_);
    last_in_ = blocked;
    radius_ = radius_cells;
    valid_ = true;
    last_recomputed_ = blocked.data.size();
    out = last_out_;
    return;
  }
  // The box of the input cells that changed.
  int r0 = rows, r1 = -1, c0 = cols, c1 = -1;
  const size_t w = static_cast<size_t>(cols);
  for (int r = 0; r < rows; ++r) {
    const uint8_t* a = blocked.data.data() + static_cast<size_t>(r) * w;
    const uint8_t* b = last_in_.data.data() + static_cast<size_t>(r) * w;
    if (std::memcmp(a, b, w) == 0) continue;
    r0 = std::min(r0, r);
    r1 = r;
    int first = 0, last = cols - 1;
    while (a[first] == b[first]) ++first;
    while (a[last] == b[last]) --last;
    c0 = std::min(c0, first);
    c1 = std::max(c1, last);
  }
  last_recomputed_ = 0;
  if (r1 >= 0) {
    // The disc's reach, as Inflater::run draws it: its widest row and its height.
    const int rad =
        radius_cells > 0.0 ? std::max(disc_rows(radius_cells), disc_span(radius_cells, 0)) : 0;
    // V: the cells whose disc meets the changed box; S: every cell some cell of V reads.
    const int vr0 = std::max(0, r0 - rad), vr1 = std::min(rows - 1, r1 + rad);
    const int vc0 = std::max(0, c0 - rad), vc1 = std::min(cols - 1, c1 + rad);
    const int sr0 = std::max(0, r0 - 2 * rad), sr1 = std::min(rows - 1, r1 + 2 * rad);
    const int sc0 = std::max(0, c0 - 2 * rad), sc1 = std::min(cols - 1, c1 + 2 * rad);
    const int sw = sc1 - sc0 + 1;
    sub_in_.rows = sr1 - sr0 + 1;
    sub_in_.cols = sw;
    sub_in_.data.resize(static_cast<size_t>(sub_in_.rows) * static_cast<size_t>(sw));
    for (int r = sr0; r <= sr1; ++r)
      std::memcpy(sub_in_.data.data() + static_cast<size_t>(r - sr0) * static_cast<size_t>(sw),
                  blocked.data.data() + static_cast<size_t>(r) * w + static_cast<size_t>(sc0),
                  static_cast<size_t>(sw));
    full_.run(sub_in_, radius_cells, sub_out_);
    const size_t vw = static_cast<size_t>(vc1 - vc0 + 1);
    for (int r = vr0; r <= vr1; ++r)
      std::memcpy(last_out_.data.data() + static_cast<size_t>(r) * w + static_cast<size_t>(vc0),
                  sub_out_.data.data() + static_cast<size_t>(r - sr0) * static_cast<size_t>(sw) +
                      static_cast<size_t>(vc0 - sc0),
                  vw);
    for (int r = r0; r <= r1; ++r)
      std::memcpy(last_in_.data.data() + static_cast<size_t>(r) * w + static_cast<size_t>(c0),
                  blocked.data.data() + static_cast<size_t>(r) * w + static_cast<size_t>(c0),
                  static_cast<size_t>(c1 - c0 + 1));
    last_recomputed_ = sub_in_.data.size();
  }
  out = last_out_;
}

double octile_distance(const Cell& a, const Cell& b) {
  const int dr = std::abs(a.row - b.row), dc = std::abs(a.col - b.col);
  return std::max(dr, dc) + (kSqrt2 - 1.0) * std::min(dr, dc);
}

std::optional<std::vector<Cell>> AStar::plan(const Grid<uint8_t>& blocked, const Cell& start,
                                             const Cell& goal) {
  expanded_ = 0;
  if (!blocked.inside(start) || !blocked.inside(goal)) return std::nullopt;
  if (start == goal) {
    last_cost_ = 0.0;
    return std::vector<Cell>{start};
  }
  if (blocked[goal] != 0) return std::nullopt;
  const size_t n = blocked.data.size();
  if (g_.size() != n) {
    g_.assign(n, 0.0);
    parent_.assign(n, 0);
    stamp_.assign(n, 0);
    closed_.assign(n, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped: clear stamps
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  const int cols = blocked.cols;
  const uint32_t s = static_cast<uint32_t>(blocked.index(start));
  const uint32_t t = static_cast<uint32_t>(blocked.index(goal));
  auto free_at = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= blocked.rows || c >= cols) return false;
    const size_t i = static_cast<size_t>(r) * static_cast<size_t>(cols) + static_cast<size_t>(c);
    return blocked.data[i] == 0 || i == s;
  };
  std::vector<double>& gd = g_;
  heap_.clear();
  auto h = [&](uint32_t i) {
    return octile_distance({static_cast<int>(i) / cols, static_cast<int>(i) % cols}, goal);
  };
  stamp_[s] = epoch_;
  closed_[s] = 0;
  gd[s] = 0.0;
  parent_[s] = s;
  heap_.push_back({h(s), s});
  auto cmp = [](const std::pair<double, uint32_t>& a, const std::pair<double, uint32_t>& b) {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  };
  bool found = false;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const uint32_t cur = heap_.back().second;
    heap_.pop_back();
    if (closed_[cur]) continue;
    closed_[cur] = 1;
    ++expanded_;
    if (cur == t) {
      found = true;
      break;
    }
    const int r = static_cast<int>(cur) / cols, c = static_cast<int>(cur) % cols;
    for (int k = 0; k < 8; ++k) {
      const int nr = r + kDr[k], nc = c + kDc[k];
      if (!free_at(nr, nc)) continue;
      if (k >= 4 && (!free_at(r + kDr[k], c) || !free_at(r, c + kDc[k]))) continue;
      const uint32_t ni = static_cast<uint32_t>(nr * cols + nc);
      const double ng = gd[cur] + (k >= 4 ? kSqrt2 : 1.0);
      if (stamp_[ni] != epoch_) {
        stamp_[ni] = epoch_;
        closed_[ni] = 0;
      } else if (closed_[ni] || ng >= gd[ni]) {
        continue;
      }
      gd[ni] = ng;
      parent_[ni] = cur;
      heap_.push_back({ng + h(ni), ni});
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    }
  }
  if (!found) return std::nullopt;
  last_cost_ = gd[t];
  std::vector<Cell> path;
  for (uint32_t i = t;; i = parent_[i]) {
    path.push_back({static_cast<int>(i) / cols, static_cast<int>(i) % cols});
    if (i == s) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<std::vector<Cell>> astar(const Grid<uint8_t>& blocked, const Cell& start,
                                       const Cell& goal) {
  AStar a;
  return a.plan(blocked, start, goal);
}

void fast_marching(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals, Grid<float>& out) {
  FastMarching fm;
  fm.run(blocked, goals, out);
}

namespace {
// The heap's order: (value, index), a strict total order over the distinct entries the front
// pushes, so any exact priority queue pops them in one and the same order (the results do not
// depend on the heap); a 4-ary one does it with fewer cache misses than a binary one.
bool fm_less(const std::pair<float, uint32_t>& a, const std::pair<float, uint32_t>& b) {
  return a.first < b.first || (a.first == b.first && a.second < b.second);
}
}  // namespace

void FastMarching::push(std::pair<float, uint32_t> x) {
  size_t i = heap_.size();
  heap_.push_back(x);
  while (i > 0) {
    const size_t p = (i - 1) / 4;
    if (!fm_less(x, heap_[p])) break;
    heap_[i] = heap_[p];
    i = p;
  }
  heap_[i] = x;
}

std::pair<float, uint32_t> FastMarching::pop() {
  const auto top = heap_.front();
  const auto last = heap_.back();
  heap_.pop_back();
  const size_t size = heap_.size();
  if (size == 0) return top;
  size_t i = 0;
  for (;;) {
    const size_t c = 4 * i + 1;
    if (c >= size) break;
    size_t m = c;
    const size_t end = std::min(c + 4, size);
    for (size_t k = c + 1; k < end; ++k)
      if (fm_less(heap_[k], heap_[m])) m = k;
    if (!fm_less(heap_[m], last)) break;
    heap_[i] = heap_[m];
    i = m;
  }
  heap_[i] = last;
  return top;
}

void FastMarching::start(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals,
                         Grid<float>& out) {
  blocked_ = &blocked;
  out_ = &out;
  out.assign(blocked.rows, blocked.cols, kUnreachable);
  const size_t n = blocked.data.size();
  t_.assign(n, kUnreachable);
  known_.assign(n, 0);
  heap_.clear();
  settled_ = 0;
  for (const Cell& g : goals) {
    if (!blocked.inside(g)) continue;
    const uint32_t i = static_cast<uint32_t>(blocked.index(g));
    if (t_[i] == 0.f) continue;
    t_[i] = 0.f;
    push({0.f, i});
  }
}

float FastMarching::next_value() {
  while (!heap_.empty()) {
    const auto& top = heap_.front();
    if (!known_[top.second] && !(top.first > t_[top.second])) return top.first;
    pop();  // a stale entry
  }
  return kUnreachable;
}

int64_t FastMarching::settle_next() {
  const Grid<uint8_t>& blocked = *blocked_;
  const int rows = blocked.rows, cols = blocked.cols;
  const float inf = kUnreachable;
  const float* t = t_.data();
  const uint8_t* known = known_.data();
  auto kt = [&](uint32_t i) { return known[i] ? t[i] : inf; };
  while (!heap_.empty()) {
    const auto [tv, cur] = pop();
    if (known_[cur] || tv > t_[cur]) continue;
    known_[cur] = 1;
    ++settled_;
    out_->data[cur] = tv;
    const int r = static_cast<int>(cur) / cols, c = static_cast<int>(cur) % cols;
    for (int k = 0; k < 4; ++k) {
      const int nr = r + kDr[k], nc = c + kDc[k];
      if (nr < 0 || nc < 0 || nr >= rows || nc >= cols) continue;
      const uint32_t ni = static_cast<uint32_t>(nr * cols + nc);
      if (known_[ni] || blocked.data[ni] != 0) continue;
      const uint32_t ucol = static_cast<uint32_t>(cols);
      const float a = std::min(nr > 0 ? kt(ni - ucol) : inf, nr + 1 < rows ? kt(ni + ucol) : inf);
      const float b = std::min(nc > 0 ? kt(ni - 1) : inf, nc + 1 < cols ? kt(ni + 1) : inf);
      float nt;
      if (!(std::fabs(a - b) < 1.f))  // also when one side is unknown (inf)
        nt = std::min(a, b) + 1.f;
      else
        nt = 0.5f * (a + b + std::sqrt(2.f - (a - b) * (a - b)));
      if (nt < t_[ni]) {
        t_[ni] = nt;
        push({nt, ni});
      }
    }
    return static_cast<int64_t>(cur);
  }
  return -1;
}

void FastMarching::run(const Grid<uint8_t>& blocked, const std::vector<Cell>& goals,
                       Grid<float>& out, const Cell* stop_at) {
  start(blocked, goals, out);
  const int64_t stop = stop_at != nullptr && blocked.inside(*stop_at)
                           ? static_cast<int64_t>(blocked.index(*stop_at))
                           : -1;
  for (int64_t cur; (cur = settle_next()) >= 0;)
    if (cur == stop) break;
}

std::optional<std::vector<Cell>> descend(const Grid<float>& field, const Grid<uint8_t>& blocked,
                                         const Cell& start) {
  if (!field.inside(start) || !std::isfinite(field[start])) return std::nullopt;
  auto is_blocked = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= blocked.rows || c >= blocked.cols) return true;
    return blocked(r, c) != 0;
  };
  std::vector<Cell> path{start};
  Cell cur = start;
  const size_t limit = field.data.size() + 1;
  while (field[cur] > 0.f) {
    if (path.size() > limit) return std::nullopt;
    float best = field[cur];
    Cell next = cur;
    for (int k = 0; k < 8; ++k) {
      const Cell nb{cur.row + kDr[k], cur.col + kDc[k]};
      if (!field.inside(nb)) continue;
      if (k >= 4 &&
          (is_blocked(cur.row + kDr[k], cur.col) || is_blocked(cur.row, cur.col + kDc[k])))
        continue;
      const float v = field[nb];
      if (v < best) {
        best = v;
        next = nb;
      }
    }
    if (next == cur) return std::nullopt;
    path.push_back(next);
    cur = next;
  }
  return path;
}

bool line_of_sight(const Grid<uint8_t>& blocked, const Cell& a, const Cell& b) {
  auto bad = [&](int r, int c) {
    if (r < 0 || c < 0 || r >= blocked.rows || c >= blocked.cols) return true;
    if (r == a.row && c == a.col) return false;  // the start is always free
    return blocked(r, c) != 0;
  };
  if (bad(a.row, a.col) || bad(b.row, b.col)) return false;
  const double dx = b.col - a.col, dy = b.row - a.row;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Parametric t in [0, 1] along the segment from a's centre to b's centre.
  double tmx = sx != 0 ? 0.5 / std::fabs(dx) : inf, tmy = sy != 0 ? 0.5 / std::fabs(dy) : inf;
  const double tdx = sx != 0 ? 1.0 / std::fabs(dx) : inf, tdy = sy != 0 ? 1.0 / std::fabs(dy) : inf;
  int c = a.col, r = a.row;
  while (c != b.col || r != b.row) {
    if (std::fabs(tmx - tmy) < 1e-12) {  // through a corner: both side cells count
      if (bad(r, c + sx) || bad(r + sy, c)) return false;
      c += sx;
      r += sy;
      tmx += tdx;
      tmy += tdy;
    } else if (tmx < tmy) {
      c += sx;
      tmx += tdx;
    } else {
      r += sy;
      tmy += tdy;
    }
    if (bad(r, c)) return false;
  }
  return true;
}

Cell next_waypoint(const std::vector<Cell>& path, const Grid<uint8_t>& blocked, double max_cells) {
  if (path.empty()) return Cell{};
  if (path.size() == 1) return path[0];
  size_t best = 1;
  for (size_t i = 1; i < path.size(); ++i) {
    const double d = std::hypot(path[i].row - path[0].row, path[i].col - path[0].col);
    if (max_cells > 0.0 && d > max_cells) break;
    if (!line_of_sight(blocked, path[0], path[i])) break;
    best = i;
  }
  return path[best];
}

std::vector<Cell> simplify_path(const std::vector<Cell>& path, const Grid<uint8_t>& blocked) {
  std::vector<Cell> out;
  if (path.empty()) return out;
  out.push_back(path[0]);
  size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    size_t best = anchor + 1;
    for (size_t i = anchor + 2; i < path.size(); ++i)
      if (line_of_sight(blocked, path[anchor], path[i])) best = i;
    out.push_back(path[best]);
    anchor = best;
  }
  return out;
}

std::optional<Cell> nearest_free(const Grid<uint8_t>& blocked, const Cell& c, int max_radius) {
  std::optional<Cell> best;
  long best_d = -1;
  for (int dr = -max_radius; dr <= max_radius; ++dr)
    for (int dc = -max_radius; dc <= max_radius; ++dc) {
      const long d = static_cast<long>(dr) * dr + static_cast<long>(dc) * dc;
      if (d > static_cast<long>(max_radius) * max_radius) continue;
      const Cell x{c.row + dr, c.col + dc};
      if (!blocked.inside(x) || blocked[x] != 0) continue;
      if (best_d < 0 || d < best_d) {  // row-major scan: the first of equal distances stays
        best_d = d;
        best = x;
      }
    }
  return best;
}

double heading_error(const MapPose& pose, double x, double z) {
  const double dx = x - pose.x, dz = z - pose.z;
  if (dx == 0.0 && dz == 0.0) return 0.0;
  return wrap_angle(std::atan2(-dx, -dz) - pose.yaw);
}

Action step_toward(const MapPose& pose, double x, double z, double turn_angle_deg) {
  const double err = heading_error(pose, x, z);
  const double half = 0.5 * turn_angle_deg * M_PI / 180.0;
  if (err > half) return Action::TurnLeft;
  if (err < -half) return Action::TurnRight;
  return Action::MoveForward;
}

}  // namespace beyond
