// Open plans and doors between neighbouring rooms (issue 11), applied to a plan after its door
// tree: public rooms that real houses often leave open to each other get wide openings, gaps of up
// to 1 m between facing walls are closed, and doors are added wherever two nearby points of
// different rooms are joined only by a long detour through the rest of the house. Detours are
// measured on the plan alone: straight lines inside the (convex, rectangular) rooms through the
// centres of the doors, furniture left out.
#include "procgen_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace beyond::procgen {

namespace {

struct P2 {
  float x = 0.f, z = 0.f;
};

float dist2d(const P2& a, const P2& b) {
  // sqrt of a sum of squares is exactly rounded everywhere (std::hypot is not), so that the
  // houses stay byte-identical across machines: ties between door candidates are common.
  const float dx = a.x - b.x, dz = a.z - b.z;
  return std::sqrt(dx * dx + dz * dz);
}

P2 door_centre(const PlanDoor& d) {
  return d.along_x ? P2{d.center, dm(d.line)} : P2{dm(d.line), d.center};
}

/// Probability that two public rooms sharing a wall open into each other.
double opening_probability(const std::string& a, const std::string& b) {
  static const RoomPairValue kOpenings[] = {{"kitchen", "dining room", 0.7},
                                            {"dining room", "living room", 0.7},
                                            {"living room", "living room", 0.6},
                                            {"entryway", "living room", 0.5},
                                            {"kitchen", "living room", 0.4}};
  return room_pair_value(kOpenings, a, b);
}

/// The doors' graph: for each room, the doors on its walls.
std::vector<std::vector<int>> doors_of_rooms(const Plan& plan) {
  std::vector<std::vector<int>> by_room(plan.rooms.size());
  for (size_t k = 0; k < plan.doors.size(); ++k) {
    by_room[static_cast<size_t>(plan.doors[k].a)].push_back(static_cast<int>(k));
    by_room[static_cast<size_t>(plan.doors[k].b)].push_back(static_cast<int>(k));
  }
  return by_room;
}

/// Adds a door of width w between rooms a and b centred as near `at` as the shared wall allows,
/// clear of the doors already on that wall; false when it does not fit.
bool add_door_near(const HouseSettings& s, Plan& plan, int a, int b, const Shared& sh, float at,
                   float w) {
  const float lo = dm(sh.lo) + door_jamb(s) + 0.5f * w, hi = dm(sh.hi) - door_jamb(s) - 0.5f * w;
  if (hi < lo) return false;
  float c = std::max(lo, std::min(hi, at));
  c = std::round(c * 100.f) * 0.01f;  // 1 cm, as the tree's doors
  c = std::max(lo, std::min(hi, c));
  for (const PlanDoor& d : plan.doors)
    if (d.along_x == sh.along_x && d.line == sh.line &&
        std::fabs(d.center - c) < 0.5f * (d.width + w) + 0.3f)
      return false;
  plan.doors.push_back(plan_door(a, b, sh, c, w));
  return true;
}

bool interiors_overlap(const IRect& a, const IRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.z0 < b.z1 && b.z0 < a.z1;
}

/// True when `r` (room k's new rectangle) overlaps no other room.
bool fits(const Plan& plan, size_t k, const IRect& r) {
  for (size_t m = 0; m < plan.rooms.size(); ++m)
    if (m != k && interiors_overlap(r, plan.rooms[m].r)) return false;
  return true;
}

/// Grows room i or room j across a gap of at most max_gap dm that separates two of their facing
/// walls, when the grown room overlaps no other; true when one grew.
bool close_gap(Plan& plan, size_t i, size_t j, int max_gap) {
  const IRect a = plan.rooms[i].r, b = plan.rooms[j].r;
  const int x_overlap = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const int z_overlap = std::min(a.z1, b.z1) - std::max(a.z0, b.z0);
  IRect ga = a, gb = b;
  if (x_overlap > 0 && b.z0 > a.z1 && b.z0 - a.z1 <= max_gap) {
    ga.z1 = b.z0;
    gb.z0 = a.z1;
  } else if (z_overlap > 0 && b.x0 > a.x1 && b.x0 - a.x1 <= max_gap) {
    ga.x1 = b.x0;
    gb.x0 = a.x1;
  } else {
    return false;
  }
  if (fits(plan, i, ga)) {
    plan.rooms[i].r = ga;
    return true;
  }
  if (fits(plan, j, gb)) {
    plan.rooms[j].r = gb;
    return true;
  }
  return false;
}

}  // namespace

int close_plan_gaps(Plan& plan, int max_gap_dm) {
  int closed = 0;
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < plan.rooms.size(); ++i)
      for (size_t j = 0; j < plan.rooms.size(); ++j)
        if (i != j && close_gap(plan, i, j, max_gap_dm)) {
          ++closed;
          again = true;
        }
  }
  return closed;
}

void open_public_rooms(Rng& rng, const HouseSettings& s, Plan& plan) {
  for (size_t i = 0; i < plan.rooms.size(); ++i)
    for (size_t j = i + 1; j < plan.rooms.size(); ++j) {
      const double p = opening_probability(plan.rooms[i].type, plan.rooms[j].type);
      Shared sh;
      if (p <= 0.0 || !shared_edge(plan.rooms[i].r, plan.rooms[j].r, &sh)) continue;
      if (!rng.bernoulli(p)) continue;
      // As wide as the wall allows, 0.3 m of wall left at each end, up to open_width.
      const float span = dm(sh.hi) - dm(sh.lo) - 2.f * (door_jamb(s) + 0.3f);
      const float w = std::min(s.open_width, std::floor(span * 10.f) * 0.1f);
      if (w < s.wide_door_width) continue;
      // The opening replaces the doors the two rooms had between them (on a copy: should it not
      // fit, the doors stay, and so does the door graph).
      const int a = static_cast<int>(i), b = static_cast<int>(j);
      Plan trial = plan;
      trial.doors.erase(std::remove_if(trial.doors.begin(), trial.doors.end(),
                                       [&](const PlanDoor& d) { return d.a == a && d.b == b; }),
                        trial.doors.end());
      if (add_door_near(s, trial, a, b, sh, 0.5f * (dm(sh.lo) + dm(sh.hi)), w))
        plan = std::move(trial);
    }
}

namespace {

struct PlanPoint {
  P2 p;
  int room = -1;
};

/// Points on a 0.6 m grid in every room, 0.4 m clear of its walls (a room too narrow for that
/// gets its centre line).
std::vector<PlanPoint> plan_points(const Plan& plan) {
  std::vector<PlanPoint> pts;
  for (size_t k = 0; k < plan.rooms.size(); ++k) {
    const IRect& r = plan.rooms[k].r;
    auto axis = [](float lo, float hi) {
      std::vector<float> v;
      lo += 0.4f;
      hi -= 0.4f;
      if (hi <= lo) return std::vector<float>{0.5f * (lo + hi)};
      const int n = static_cast<int>(std::floor((hi - lo) / 0.6f)) + 1;
      const float off = 0.5f * ((hi - lo) - 0.6f * static_cast<float>(n - 1));
      for (int i = 0; i < n; ++i) v.push_back(lo + off + 0.6f * static_cast<float>(i));
      return v;
    };
    for (float x : axis(dm(r.x0), dm(r.x1)))
      for (float z : axis(dm(r.z0), dm(r.z1))) pts.push_back({{x, z}, static_cast<int>(k)});
  }
  return pts;
}

/// Walking distances on the plan from p (in room a) to every door; infinity where the doors do not
/// lead.
std::vector<float> door_distances(const Plan& plan, const std::vector<std::vector<int>>& by_room,
                                  int a, P2 p) {
  std::vector<float> dist(plan.doors.size(), std::numeric_limits<float>::infinity());
  using Node = std::pair<float, int>;
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  for (int k : by_room[static_cast<size_t>(a)]) {
    dist[static_cast<size_t>(k)] = dist2d(p, door_centre(plan.doors[static_cast<size_t>(k)]));
    open.push({dist[static_cast<size_t>(k)], k});
  }
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > dist[static_cast<size_t>(k)]) continue;
    const PlanDoor& door = plan.doors[static_cast<size_t>(k)];
    const P2 c = door_centre(door);
    for (int room : {door.a, door.b})
      for (int e : by_room[static_cast<size_t>(room)]) {
        const float nd = d + dist2d(c, door_centre(plan.doors[static_cast<size_t>(e)]));
        if (nd < dist[static_cast<size_t>(e)]) {
          dist[static_cast<size_t>(e)] = nd;
          open.push({nd, e});
        }
      }
  }
  return dist;
}

/// The walk to q in room `to`, given door_distances from the start: through the nearest of the
/// room's doors (infinity when none is reached).
float walk_to(const Plan& plan, const std::vector<std::vector<int>>& by_room,
              const std::vector<float>& dist, int to, P2 q) {
  float walk = std::numeric_limits<float>::infinity();
  for (int k : by_room[static_cast<size_t>(to)])
    walk = std::min(walk, dist[static_cast<size_t>(k)] +
                              dist2d(door_centre(plan.doors[static_cast<size_t>(k)]), q));
  return walk;
}

struct WorstPair {
  float ratio = 1.f;
  PlanPoint from, to;
};

/// The worst walk / distance over pairs of grid points in different rooms 1-5 m apart, leaving
/// out the room pairs in `skip` (a * rooms + b).
WorstPair worst_pair(const Plan& plan, const std::vector<PlanPoint>& pts,
                     const std::vector<char>& skip) {
  const auto by_room = doors_of_rooms(plan);
  const size_t n_rooms = plan.rooms.size();
  WorstPair w;
  for (const PlanPoint& a : pts) {
    std::vector<float> dist;
    for (const PlanPoint& b : pts) {
      if (b.room == a.room ||
          skip[static_cast<size_t>(a.room) * n_rooms + static_cast<size_t>(b.room)])
        continue;
      const float e = dist2d(a.p, b.p);
      if (e < 1.f || e > 5.f) continue;
      if (dist.empty()) dist = door_distances(plan, by_room, a.room, a.p);
      const float r = walk_to(plan, by_room, dist, b.room, b.p) / e;
      if (r > w.ratio) w = {r, a, b};
    }
  }
  return w;
}

/// The room holding point p (-1 in none: a wall or outside).
int room_at(const Plan& plan, P2 p) {
  for (size_t k = 0; k < plan.rooms.size(); ++k) {
    const IRect& r = plan.rooms[k].r;
    if (p.x > dm(r.x0) && p.x < dm(r.x1) && p.z > dm(r.z0) && p.z < dm(r.z1))
      return static_cast<int>(k);
  }
  return -1;
}

}  // namespace

int add_detour_doors(const HouseSettings& s, Plan& plan) {
  const std::vector<PlanPoint> pts = plan_points(plan);
  const size_t n_rooms = plan.rooms.size();
  std::vector<char> skip(n_rooms * n_rooms, 0);
  int added = 0;
  for (int guard = 0; guard < 400; ++guard) {
    const WorstPair w = worst_pair(plan, pts, skip);
    if (w.ratio <= s.max_detour) break;
    // Candidate doors: on each wall the straight line between the two points crosses, where it
    // crosses; the one that shortens this pair's walk most is added.
    struct Crossing {
      int a, b;  ///< consecutive rooms along the line
      Shared sh;
      float at;  ///< where along their wall, metres
    };
    std::vector<Crossing> crossings;
    int last = w.from.room;
    for (int k = 1; k <= 200; ++k) {
      const float t = static_cast<float>(k) / 200.f;
      const P2 q{w.from.p.x + t * (w.to.p.x - w.from.p.x),
                 w.from.p.z + t * (w.to.p.z - w.from.p.z)};
      const int r = room_at(plan, q);
      if (r < 0 || r == last) continue;
      Shared sh;
      if (last >= 0 && shared_edge(plan.rooms[static_cast<size_t>(last)].r,
                                   plan.rooms[static_cast<size_t>(r)].r, &sh)) {
        crossings.push_back({last, r, sh, sh.along_x ? q.x : q.z});
      }
      last = r;
    }
    float best_walk = w.ratio * dist2d(w.from.p, w.to.p);
    Plan best;
    bool found = false;
    for (const Crossing& c : crossings) {
      const bool wide = public_room_type(plan.rooms[static_cast<size_t>(c.a)].type) &&
                        public_room_type(plan.rooms[static_cast<size_t>(c.b)].type) &&
                        dm(c.sh.hi) - dm(c.sh.lo) >= s.wide_door_width + 0.6f;
      Plan trial = plan;
      if (!add_door_near(s, trial, c.a, c.b, c.sh, c.at, wide ? s.wide_door_width : s.door_width))
        continue;
      const auto by_room = doors_of_rooms(trial);
      const std::vector<float> dist = door_distances(trial, by_room, w.from.room, w.from.p);
      const float walk = walk_to(trial, by_room, dist, w.to.room, w.to.p);
      if (walk < best_walk - 1e-3f) {
        best_walk = walk;
        best = std::move(trial);
        found = true;
      }
    }
    if (found) {
      plan = std::move(best);
      ++added;
    } else {
      // No door helps this pair of rooms: neither way round is tried again.
      skip[static_cast<size_t>(w.from.room) * n_rooms + static_cast<size_t>(w.to.room)] = 1;
      skip[static_cast<size_t>(w.to.room) * n_rooms + static_cast<size_t>(w.from.room)] = 1;
    }
  }
  return added;
}

}  // namespace beyond::procgen
