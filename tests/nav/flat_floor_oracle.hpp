#pragma once
// Test-only exact shortest paths on a flat floor, independent of GeodesicField: the floor is the
// union of a soup of triangles in the XZ plane (no connectivity is used, so an unwelded seam or a
// T-junction cannot cut it), and a shortest path is a polyline that bends only at reflex corners
// of that union (or at a point where two parts of it touch), so Dijkstra over the visibility
// graph of those corners is exact.
//
// - Corners: every triangle corner whose neighbourhood the union does not cover completely and
//   does not cover by a single convex wedge (angle <= pi): reflex corners and pinch points
//   (parts touching at one vertex). Taking more corners than needed never changes the answer.
// - Visibility: a segment is walkable when the parameter intervals in which it lies in each
//   triangle (each grown by `eps`) cover [0, 1]; so a segment may run along an edge, along a
//   chain of collinear edges or through a vertex where two triangles touch.
#include <beyond/core/math.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <utility>
#include <vector>

namespace beyond::test {

class FlatFloorOracle {
 public:
  using Tri = std::array<Vec2d, 3>;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// Distances from every corner to the nearest of a goal set (see goal_field()).
  struct GoalField {
    std::vector<Vec2d> goals;
    std::vector<double> corner_dist;  ///< kInf: no goal reachable
    std::vector<int> corner_next;     ///< next corner on the way to a goal, -1: straight to goal
    std::vector<int> corner_goal;     ///< the goal reached
  };

  /// A shortest path: its length (kInf when none) and its points, start to goal.
  struct Path {
    double length = kInf;
    std::vector<Vec2d> points;
    int goal = -1;
  };

  /// @param eps metres: each triangle is grown by this much, so gaps narrower than 2 eps (float
  ///            round-off between neighbouring triangles) do not cut the floor.
  explicit FlatFloorOracle(const std::vector<Tri>& tris, double eps = 1e-5) : eps_(eps) {
    for (Tri t : tris) {
      const double a = cross(t[1] - t[0], t[2] - t[0]);
      if (std::abs(a) < 1e-14) continue;
      if (a < 0) std::swap(t[1], t[2]);
      tris_.push_back(t);
    }
    build_grid();
    find_corners();
    stamp_.assign(tris_.size(), 0);
    graph_.resize(corners_.size());
    for (std::size_t i = 0; i < corners_.size(); ++i)
      for (std::size_t j = i + 1; j < corners_.size(); ++j)
        if (visible(corners_[i], corners_[j])) {
          const double d = (corners_[i] - corners_[j]).norm();
          graph_[i].emplace_back(static_cast<int>(j), d);
          graph_[j].emplace_back(static_cast<int>(i), d);
        }
  }

  const std::vector<Vec2d>& corners() const { return corners_; }
  std::size_t num_triangles() const { return tris_.size(); }

  /// True when p lies in the (grown) union.
  bool inside(const Vec2d& p) const { return visible(p, p); }

  /// True when the whole segment a-b lies in the (grown) union.
  bool visible(const Vec2d& a, const Vec2d& b) const {
    const Vec2d d = b - a;
    const double len = d.norm();
    intervals_.clear();
    ++tick_;
    const int x0 = cell_x(std::min(a.x(), b.x()) - eps_),
              x1 = cell_x(std::max(a.x(), b.x()) + eps_);
    for (int cx = x0; cx <= x1; ++cx) {
      // The part of the segment whose x lies in this column (grown by eps).
      const double lo_x = origin_.x() + cx * cell_ - eps_, hi_x = lo_x + cell_ + 2 * eps_;
      double t0 = 0, t1 = 1;
      if (std::abs(d.x()) > 0) {
        double ta = (lo_x - a.x()) / d.x(), tb = (hi_x - a.x()) / d.x();
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) continue;
      }
      const double za = a.y() + t0 * d.y(), zb = a.y() + t1 * d.y();
      const int z0 = cell_z(std::min(za, zb) - eps_), z1 = cell_z(std::max(za, zb) + eps_);
      for (int cz = z0; cz <= z1; ++cz)
        for (int t : cell(cx, cz)) {
          if (stamp_[static_cast<std::size_t>(t)] == tick_) continue;
          stamp_[static_cast<std::size_t>(t)] = tick_;
          clip(tris_[static_cast<std::size_t>(t)], a, d);
        }
    }
    if (intervals_.empty()) return false;
    std::sort(intervals_.begin(), intervals_.end());
    const double et = len > 0 ? eps_ / len : 0.0;
    double reach = 0.0;
    if (intervals_[0].first > et) return false;
    for (const auto& [lo, hi] : intervals_) {
      if (lo > reach + et) return false;
      reach = std::max(reach, hi);
      if (reach >= 1.0 - et) return true;
    }
    return reach >= 1.0 - et;
  }

  /// Multi-source Dijkstra from the goals over the corner graph. Goals outside the union are
  /// kept but never reached. A goal-corner segment is tested only while it could still improve
  /// its corner (candidates are taken in order of length, merged with the Dijkstra front).
  GoalField goal_field(const std::vector<Vec2d>& goals) const {
    GoalField f;
    f.goals = goals;
    const std::size_t n = corners_.size();
    f.corner_dist.assign(n, kInf);
    f.corner_next.assign(n, -1);
    f.corner_goal.assign(n, -1);
    struct Candidate {
      double d;
      int goal, corner;
      bool operator<(const Candidate& o) const {
        return d < o.d || (d == o.d && (goal < o.goal || (goal == o.goal && corner < o.corner)));
      }
    };
    std::vector<Candidate> cand;
    for (std::size_t g = 0; g < goals.size(); ++g) {
      if (!inside(goals[g])) continue;
      for (std::size_t c = 0; c < n; ++c)
        cand.push_back({(goals[g] - corners_[c]).norm(), static_cast<int>(g), static_cast<int>(c)});
    }
    std::sort(cand.begin(), cand.end());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    std::vector<char> settled(n, 0);
    std::size_t next = 0;
    for (;;) {
      while (!pq.empty() &&
             (settled[static_cast<std::size_t>(pq.top().second)] ||
              pq.top().first > f.corner_dist[static_cast<std::size_t>(pq.top().second)]))
        pq.pop();
      while (next < cand.size() &&
             (settled[static_cast<std::size_t>(cand[next].corner)] ||
              cand[next].d >= f.corner_dist[static_cast<std::size_t>(cand[next].corner)]))
        ++next;
      if (pq.empty() && next == cand.size()) break;
      if (next < cand.size() && (pq.empty() || cand[next].d < pq.top().first)) {
        const Candidate& k = cand[next++];
        const auto c = static_cast<std::size_t>(k.corner);
        if (visible(goals[static_cast<std::size_t>(k.goal)], corners_[c])) {
          f.corner_dist[c] = k.d;
          f.corner_goal[c] = k.goal;
          f.corner_next[c] = -1;
          pq.emplace(k.d, k.corner);
        }
        continue;
      }
      const auto [du, u] = pq.top();
      pq.pop();
      settled[static_cast<std::size_t>(u)] = 1;
      for (const auto& [v, w] : graph_[static_cast<std::size_t>(u)]) {
        const double nd = du + w;
        if (nd < f.corner_dist[static_cast<std::size_t>(v)]) {
          f.corner_dist[static_cast<std::size_t>(v)] = nd;
          f.corner_next[static_cast<std::size_t>(v)] = u;
          f.corner_goal[static_cast<std::size_t>(v)] = f.corner_goal[static_cast<std::size_t>(u)];
          pq.emplace(nd, v);
        }
      }
    }
    return f;
  }

  /// Shortest walkable path from `start` to the nearest goal of `f` (candidates, straight to a
  /// goal or to a corner and on, are tested in order of length; the first walkable one wins).
  Path path(const GoalField& f, const Vec2d& start) const {
    Path best;
    if (!inside(start)) return best;
    std::vector<std::pair<double, int>> cand;  // (length, goal g as -1 - g, or corner)
    for (std::size_t g = 0; g < f.goals.size(); ++g)
      cand.emplace_back((f.goals[g] - start).norm(), -1 - static_cast<int>(g));
    for (std::size_t c = 0; c < corners_.size(); ++c)
      if (f.corner_dist[c] < kInf)
        cand.emplace_back((corners_[c] - start).norm() + f.corner_dist[c], static_cast<int>(c));
    std::sort(cand.begin(), cand.end());
    for (const auto& [d, id] : cand) {
      const Vec2d& q = id < 0 ? f.goals[static_cast<std::size_t>(-1 - id)]
                              : corners_[static_cast<std::size_t>(id)];
      if (!visible(start, q) || (id < 0 && !inside(q))) continue;
      best.length = d;
      best.points.push_back(start);
      if (id < 0) {
        best.goal = -1 - id;
      } else {
        for (int c = id; c >= 0; c = f.corner_next[static_cast<std::size_t>(c)]) {
          best.points.push_back(corners_[static_cast<std::size_t>(c)]);
          best.goal = f.corner_goal[static_cast<std::size_t>(c)];
        }
      }
      best.points.push_back(f.goals[static_cast<std::size_t>(best.goal)]);
      return best;
    }
    return best;
  }

  /// Shortest walkable distance between two points (kInf when none).
  double distance(const Vec2d& a, const Vec2d& b) const { return path(goal_field({b}), a).length; }

 private:
  static double cross(const Vec2d& u, const Vec2d& v) { return u.x() * v.y() - u.y() * v.x(); }

  int cell_x(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_)), 0, nx_ - 1);
  }
  int cell_z(double z) const {
    return std::clamp(static_cast<int>(std::floor((z - origin_.y()) / cell_)), 0, nz_ - 1);
  }
  const std::vector<int>& cell(int cx, int cz) const {
    return grid_[static_cast<std::size_t>(cz) * static_cast<std::size_t>(nx_) +
                 static_cast<std::size_t>(cx)];
  }

  void build_grid() {
    Vec2d lo(kInf, kInf), hi(-kInf, -kInf);
    for (const Tri& t : tris_)
      for (const Vec2d& p : t) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    if (tris_.empty()) lo = hi = Vec2d::Zero();
    origin_ = lo - Vec2d(1, 1);
    nx_ = static_cast<int>((hi.x() - origin_.x()) / cell_) + 2;
    nz_ = static_cast<int>((hi.y() - origin_.y()) / cell_) + 2;
    grid_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_), {});
    for (std::size_t i = 0; i < tris_.size(); ++i) {
      const Tri& t = tris_[i];
      const double x0 = std::min({t[0].x(), t[1].x(), t[2].x()}) - eps_;
      const double x1 = std::max({t[0].x(), t[1].x(), t[2].x()}) + eps_;
      const double z0 = std::min({t[0].y(), t[1].y(), t[2].y()}) - eps_;
      const double z1 = std::max({t[0].y(), t[1].y(), t[2].y()}) + eps_;
      for (int cz = cell_z(z0); cz <= cell_z(z1); ++cz)
        for (int cx = cell_x(x0); cx <= cell_x(x1); ++cx)
          grid_[static_cast<std::size_t>(cz) * static_cast<std::size_t>(nx_) +
                static_cast<std::size_t>(cx)]
              .push_back(static_cast<int>(i));
    }
  }

  // Appends the part of a + t d, t in [0, 1], inside triangle t grown by eps.
  void clip(const Tri& t, const Vec2d& a, const Vec2d& d) const {
    double lo = 0, hi = 1;
    for (int k = 0; k < 3; ++k) {
      const Vec2d& p = t[static_cast<std::size_t>(k)];
      const Vec2d e = t[static_cast<std::size_t>((k + 1) % 3)] - p;
      const double el = e.norm();
      // Signed distance of a + s d to the edge's line, positive inside: f0 + s df.
      const double f0 = cross(e, a - p) / el + eps_;
      const double df = cross(e, d) / el;
      if (df == 0) {
        if (f0 < 0) return;
        continue;
      }
      const double s = -f0 / df;
      if (df > 0)
        lo = std::max(lo, s);
      else
        hi = std::min(hi, s);
      if (lo > hi) return;
    }
    intervals_.emplace_back(lo, hi);
  }

  // Angular coverage of the union around each triangle corner (see the file comment).
  void find_corners() {
    std::vector<Vec2d> pts;
    for (const Tri& t : tris_)
      for (const Vec2d& p : t) pts.push_back(p);
    std::sort(pts.begin(), pts.end(), [](const Vec2d& u, const Vec2d& v) {
      return u.x() < v.x() || (u.x() == v.x() && u.y() < v.y());
    });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    constexpr double kTwoPi = 2 * M_PI;
    constexpr double kGap = 1e-7;  // radians: a smaller gap between wedges is round-off
    for (const Vec2d& v : pts) {
      std::vector<std::pair<double, double>> arcs;  // [from, to] CCW, from in [0, 2pi)
      bool full = false;
      auto angle = [](const Vec2d& u) {
        double a = std::atan2(u.y(), u.x());
        return a < 0 ? a + kTwoPi : a;
      };
      auto add_arc = [&](double from, double to) {
        double span = to - from;
        if (span < 0) span += kTwoPi;
        arcs.emplace_back(from, span);
      };
      for (int t : cell(cell_x(v.x()), cell_z(v.y()))) {
        const Tri& tri = tris_[static_cast<std::size_t>(t)];
        int at = -1;
        for (int k = 0; k < 3; ++k)
          if ((tri[static_cast<std::size_t>(k)] - v).norm() <= eps_) at = k;
        if (at >= 0) {
          const Vec2d& p = tri[static_cast<std::size_t>(at)];
          add_arc(angle(tri[static_cast<std::size_t>((at + 1) % 3)] - p),
                  angle(tri[static_cast<std::size_t>((at + 2) % 3)] - p));
          continue;
        }
        // On an edge (a T-junction) or inside?
        int on_edge = -1;
        bool in = true;
        for (int k = 0; k < 3; ++k) {
          const Vec2d& p = tri[static_cast<std::size_t>(k)];
          const Vec2d e = tri[static_cast<std::size_t>((k + 1) % 3)] - p;
          const double dist = cross(e, v - p) / e.norm();
          if (dist < -eps_) in = false;
          if (std::abs(dist) <= eps_) on_edge = k;
        }
        if (!in) continue;
        if (on_edge < 0) {
          full = true;
          break;
        }
        const Vec2d& p = tri[static_cast<std::size_t>(on_edge)];
        const Vec2d e = tri[static_cast<std::size_t>((on_edge + 1) % 3)] - p;
        add_arc(angle(e), angle(-e));
      }
      if (full || arcs.empty()) continue;
      // Covered angles as disjoint intervals of [0, 2pi]: the arcs, their parts past 2pi wrapped
      // to the start, merged.
      std::vector<std::pair<double, double>> cover;
      for (const auto& [from, span] : arcs) {
        cover.emplace_back(from, std::min(from + span, kTwoPi));
        if (from + span > kTwoPi) cover.emplace_back(0.0, from + span - kTwoPi);
      }
      std::sort(cover.begin(), cover.end());
      std::vector<std::pair<double, double>> merged;
      for (const auto& [from, to] : cover) {
        if (!merged.empty() && from <= merged.back().second + kGap)
          merged.back().second = std::max(merged.back().second, to);
        else
          merged.emplace_back(from, to);
      }
      std::vector<double> spans;
      for (const auto& [from, to] : merged) spans.push_back(to - from);
      if (merged.size() > 1 && merged.front().first <= kGap &&
          merged.back().second >= kTwoPi - kGap) {  // one arc across angle 0
        spans.front() += spans.back();
        spans.pop_back();
      }
      if (spans.size() == 1 && spans[0] >= kTwoPi - kGap) continue;  // an interior vertex
      if (spans.size() == 1 && spans[0] <= M_PI + 1e-9) continue;    // a convex corner
      corners_.push_back(v);
    }
  }

  double eps_;
  std::vector<Tri> tris_;
  double cell_ = 0.5;
  Vec2d origin_ = Vec2d::Zero();
  int nx_ = 1, nz_ = 1;
  std::vector<std::vector<int>> grid_;
  std::vector<Vec2d> corners_;
  std::vector<std::vector<std::pair<int, double>>> graph_;
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t tick_ = 0;
  mutable std::vector<std::pair<double, double>> intervals_;
};

}  // namespace beyond::test
