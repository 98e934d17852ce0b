// Floor plans for procedural houses. A plan is a set of non-overlapping axis-aligned rectangles in
// integer decimetres (so that shared walls compare exactly) around hallway spines. Two families:
//
//  single spine                                twin spine
//  +---+------ N row (private) ------+---+     +---+--- M row ---+conn+--- M row ---+---+
//  | W |=========== hallway =========| E |     | W |======== hallway 1 ================| E |
//  +---+------ S row (public) -------+---+     +---+------------ S row ---------------+---+
//                                                    N row (private) above hallway 2, which
//                                                    the connector joins to the M row's level
//
// The W column holds the living room (the first hallway ends in it) and up to two rooms stacked
// beside it; the optional E column holds a master suite, a garage or a family room. Row rooms
// touch their hallway; suites have back rooms (en-suite bathroom, walk-in closet, pantry, laundry)
// reached through their front room. Every room gets one door to its parent (a tree rooted at the
// first hallway), plus extra doors between public rooms and from hallways into public rooms.
#include "procgen_internal.hpp"

#include <algorithm>
#include <cstdlib>

namespace beyond::procgen {

bool shared_edge(const IRect& a, const IRect& b, Shared* out) {
  if (a.x1 == b.x0 || b.x1 == a.x0) {
    Shared s;
    s.along_x = false;
    s.line = a.x1 == b.x0 ? a.x1 : a.x0;
    s.lo = std::max(a.z0, b.z0);
    s.hi = std::min(a.z1, b.z1);
    if (s.hi > s.lo) {
      if (out) *out = s;
      return true;
    }
  }
  if (a.z1 == b.z0 || b.z1 == a.z0) {
    Shared s;
    s.along_x = true;
    s.line = a.z1 == b.z0 ? a.z1 : a.z0;
    s.lo = std::max(a.x0, b.x0);
    s.hi = std::min(a.x1, b.x1);
    if (s.hi > s.lo) {
      if (out) *out = s;
      return true;
    }
  }
  return false;
}

bool public_room_type(const std::string& t) {
  return t == "living room" || t == "dining room" || t == "kitchen" || t == "entryway" ||
         t == "hallway";
}

float Plan::area_m2() const {
  long sum = 0;
  for (const auto& r : rooms) sum += r.r.area();
  return static_cast<float>(sum) * 0.01f;
}

namespace {

int clampi(int v, int lo, int hi) {
  return std::max(lo, std::min(hi, v));
}
int div_round(long a, int b) {
  return static_cast<int>((a + b / 2) / b);
}

/// Size priors per room type: width range (dm), area range (dm²), minimum depth (dm).
struct Spec {
  const char* type;
  int wmin, wmax, amin, amax, dmin;
};
const Spec kSpecs[] = {
    {"bedroom", 34, 46, 1250, 1900, 30},     {"bathroom", 20, 28, 500, 850, 21},
    {"laundry", 20, 28, 500, 850, 20},       {"closet", 15, 20, 200, 380, 16},
    {"storage", 18, 26, 350, 700, 17},       {"office", 30, 42, 1050, 1700, 28},
    {"dining room", 34, 48, 1600, 2600, 32}, {"living room", 46, 62, 2400, 3400, 40},
    {"entryway", 22, 32, 600, 1200, 22},     {"garage", 52, 66, 3200, 4400, 48},
    {"kitchen", 34, 48, 1500, 2400, 30},     {"hallway", 15, 19, 100000, 100000, 1000},
};
const Spec& spec(const std::string& type) {
  for (const auto& s : kSpecs)
    if (type == s.type) return s;
  return kSpecs[0];
}

/// A row of rooms along a zone's hallway side, drawn once and laid out for a zone depth later.
struct Recipe {
  std::string front;                              ///< room touching the hallway
  std::vector<std::pair<std::string, int>> back;  ///< back rooms: type, width (dm)
  int w = 0;                                      ///< width along the hallway, dm
  int area = 0;                                   ///< single rooms: target area, dm²
  int db = 0;                                     ///< suites: depth of the back row, dm
  bool wide = false;
  bool movable = false;  ///< may switch zone when balancing the two sides
  int stretch = 0;       ///< how much wider it may still grow, dm
  int rooms() const { return 1 + static_cast<int>(back.size()); }
  bool suite() const { return !back.empty(); }
};

Recipe single(Rng& rng, const std::string& type, bool wide = false) {
  const Spec& sp = spec(type);
  Recipe r;
  r.front = type;
  r.w = irange(rng, sp.wmin, sp.wmax);
  r.area = irange(rng, sp.amin, sp.amax);
  r.wide = wide;
  const bool big = type == "bedroom" || type == "office" || type == "dining room" ||
                   type == "living room" || type == "garage" || type == "kitchen";
  r.stretch = big ? 8 : 3;
  r.movable = type == "bedroom" || type == "bathroom" || type == "office" || type == "closet" ||
              type == "storage" || type == "laundry" || type == "entryway";
  return r;
}

Recipe bed_suite(Rng& rng, bool bath, bool closet) {
  if (!bath && !closet) return single(rng, "bedroom");
  Recipe r;
  r.front = "bedroom";
  r.stretch = 6;
  if (bath && closet) {
    const int wb = irange(rng, 20, 26), wc = irange(rng, 16, 22);
    r.db = irange(rng, 20, 22);
    if (rng.bernoulli(0.5)) {
      r.back = {{"bathroom", wb}, {"closet", wc}};
    } else {
      r.back = {{"closet", wc}, {"bathroom", wb}};
    }
    r.w = wb + wc;
  } else if (bath) {
    r.w = irange(rng, 28, 36);
    r.db = irange(rng, 18, 22);
    r.back = {{"bathroom", r.w}};
  } else {
    r.w = irange(rng, 28, 38);
    r.db = irange(rng, 16, 20);
    r.back = {{"closet", r.w}};
  }
  return r;
}

Recipe kitchen_suite(Rng& rng, bool pantry, bool laundry) {
  if (!pantry && !laundry) {
    Recipe r = single(rng, "kitchen", true);
    return r;
  }
  Recipe r;
  r.front = "kitchen";
  r.wide = true;
  r.stretch = 6;
  r.db = irange(rng, 18, 22);
  if (pantry && laundry) {
    const int wp = irange(rng, 16, 22);
    const int wl = irange(rng, 20, 26);
    r.back = {{"pantry", wp}, {"laundry", wl}};
    r.w = std::max(wp + wl, irange(rng, 38, 48));
    r.back[1].second = r.w - wp;
  } else if (laundry) {
    r.w = irange(rng, 34, 42);
    r.back = {{"laundry", r.w}};
  } else {
    r.w = irange(rng, 34, 40);
    r.db = irange(rng, 16, 18);
    r.back = {{"pantry", r.w}};
  }
  return r;
}

struct LocalRoom {
  std::string type;
  int u0, v0, u1, v1;  ///< u along the hallway, v away from it (dm)
  int parent;          ///< -1: the hallway, else index within the unit
  bool wide;
};

/// Lays a recipe out for a zone of depth D; empty when it does not fit.
std::vector<LocalRoom> layout(const Recipe& r, int D) {
  std::vector<LocalRoom> out;
  if (!r.suite()) {
    const Spec& sp = spec(r.front);
    const int d = std::min(D, std::max(sp.dmin, div_round(r.area, r.w)));
    out.push_back({r.front, 0, 0, r.w, d, -1, r.wide});
    return out;
  }
  const int df = D - r.db;
  if (df < 26) return {};
  out.push_back({r.front, 0, 0, r.w, df, -1, r.wide});
  int cu = 0;
  for (size_t k = 0; k < r.back.size(); ++k) {
    const int cw = k + 1 == r.back.size() ? r.w - cu : r.back[k].second;
    out.push_back({r.back[k].first, cu, df, cu + cw, D, 0, false});
    cu += cw;
  }
  return out;
}

struct Column {
  // Rooms stacked along z in a column of width W spanning [0, Dtot]; index 0 is the hub.
  std::vector<LocalRoom> rooms;  // u across the column (x), v along z
};

enum class ColumnKind { kLiving, kMaster, kGarage, kFamily };

/// Types of a column part of `a` dm² (u across, v0..v1 along z); penalty for a poor fit.
int part_rooms(Rng& rng, ColumnKind kind, int W, int v0, int v1, bool bottom, bool& dining_done,
               std::vector<LocalRoom>& out) {
  const int pd = v1 - v0;
  const long a = static_cast<long>(W) * pd;
  int penalty = 0;
  switch (kind) {
    case ColumnKind::kLiving: {
      std::string t;
      if (bottom && !dining_done && a >= 1000) {
        t = "dining room";
        dining_done = true;
      } else if (a <= 800) {
        t = "bathroom";
      } else if (a <= 1600) {
        t = "office";
      } else if (a <= 1800) {
        t = "bedroom";
      } else {
        t = "living room";
        if (a > 3500) penalty += static_cast<int>(a - 3500);
      }
      out.push_back({t, 0, v0, W, v1, 0, t != "bathroom" && t != "bedroom" && t != "office"});
      break;
    }
    case ColumnKind::kMaster: {
      if (a <= 850) {
        out.push_back({bottom ? "bathroom" : "closet", 0, v0, W, v1, 0, false});
      } else {
        int wb = clampi(div_round(irange(rng, 500, 700), pd), 18, W - 16);
        if (rng.bernoulli(0.5)) {
          out.push_back({"bathroom", 0, v0, wb, v1, 0, false});
          out.push_back({"closet", wb, v0, W, v1, 0, false});
        } else {
          out.push_back({"closet", 0, v0, W - wb, v1, 0, false});
          out.push_back({"bathroom", W - wb, v0, W, v1, 0, false});
        }
        if (a > 1400) penalty += static_cast<int>(a - 1400);
        if (static_cast<long>(W - wb) * pd > 750)
          penalty += static_cast<int>(static_cast<long>(W - wb) * pd - 750);
      }
      break;
    }
    case ColumnKind::kGarage: {
      const char* t = a <= 900    ? (bottom ? "laundry" : "storage")
                      : a <= 1300 ? "storage"
                                  : "office";
      out.push_back({t, 0, v0, W, v1, 0, false});
      if (a > 1600) penalty += static_cast<int>(a - 1600);
      break;
    }
    case ColumnKind::kFamily: {
      const char* t = a <= 800 ? "bathroom" : a <= 1500 ? "office" : "bedroom";
      out.push_back({t, 0, v0, W, v1, 0, false});
      if (a > 1800) penalty += static_cast<int>(a - 1800);
      break;
    }
  }
  if (a < 700) penalty += static_cast<int>(700 - a);
  return penalty;
}

/// Stacks a hub room (covering the hallway end [hz0, hz1]) and up to two parts in a column.
bool make_column(Rng& rng, ColumnKind kind, int W, int Dtot, int hz0, int hz1, int hub_area,
                 bool& dining_done, Column& col) {
  const char* hub_type = kind == ColumnKind::kLiving   ? "living room"
                         : kind == ColumnKind::kMaster ? "bedroom"
                         : kind == ColumnKind::kGarage ? "garage"
                                                       : "living room";
  // Enumerate hub depth and offset; parts are 0 or >= 28 dm deep.
  struct Cand {
    int dh, z0;
  };
  std::vector<Cand> best;
  long best_score = -1;
  for (int dh = std::max(hz1 - hz0, 30); dh <= Dtot; ++dh) {
    for (int z0 = std::max(0, hz1 - dh); z0 <= std::min(hz0, Dtot - dh); ++z0) {
      const int top = Dtot - z0 - dh;
      if ((z0 != 0 && z0 < 28) || (top != 0 && top < 28)) continue;
      long score = std::labs(static_cast<long>(W) * dh - hub_area);
      // Parts of a poor size are scored by their own rule below; prefer two moderate parts.
      for (int pd : {z0, top})
        if (pd > 0) {
          const long a = static_cast<long>(W) * pd;
          if (a > 2400) score += a - 2400;
          if (a < 800) score += 800 - a;
        }
      if (best_score < 0 || score < best_score) {
        best_score = score;
        best.clear();
      }
      if (score == best_score) best.push_back({dh, z0});
    }
  }
  if (best.empty()) return false;
  const Cand c = best[rng.below(best.size())];
  col.rooms.clear();
  col.rooms.push_back({hub_type, 0, c.z0, W, c.z0 + c.dh, -1, kind != ColumnKind::kMaster});
  int penalty = 0;
  if (c.z0 > 0) penalty += part_rooms(rng, kind, W, 0, c.z0, true, dining_done, col.rooms);
  if (c.z0 + c.dh < Dtot)
    penalty += part_rooms(rng, kind, W, c.z0 + c.dh, Dtot, false, dining_done, col.rooms);
  return penalty < 600;
}

int count_type(const std::vector<Recipe>& v, const std::string& type) {
  int n = 0;
  for (const auto& r : v) {
    if (r.front == type) ++n;
    for (const auto& b : r.back)
      if (b.first == type) ++n;
  }
  return n;
}

/// A kind of room a zone program may still take: its draw weight, how many rooms it adds, and
/// which (the cases of add_to_program()).
struct ProgramOption {
  double weight;
  int size;
  int action;
};

/// What the program may still take, given what it holds (each kind up to its cap).
std::vector<ProgramOption> program_options(int bedrooms_have, bool garage_have,
                                           const std::vector<Recipe>& S,
                                           const std::vector<Recipe>& N) {
  const int bedrooms = bedrooms_have + count_type(N, "bedroom") + count_type(S, "bedroom");
  const bool laundry = count_type(S, "laundry") + count_type(N, "laundry") > 0;
  const bool pantry = count_type(S, "pantry") > 0;
  const int baths = count_type(N, "bathroom");
  int plain_baths = 0, plain_bedrooms = 0;
  for (const auto& r : N) {
    if (r.front == "bathroom") ++plain_baths;
    if (r.front == "bedroom" && !r.suite()) ++plain_bedrooms;
  }
  std::vector<ProgramOption> opts;
  if (bedrooms < 6) {
    opts.push_back({2.0, 1, 0});
    opts.push_back({1.6, 2, 1});
    opts.push_back({1.2, 2, 2});
    opts.push_back({1.2, 3, 3});
  }
  if (plain_bedrooms > 0) opts.push_back({1.0, 1, 4});
  if (plain_baths < 3 && baths < 6) opts.push_back({1.5, 1, 5});
  if (count_type(S, "office") + count_type(N, "office") < 2) opts.push_back({1.2, 1, 6});
  if (count_type(N, "closet") < 5) opts.push_back({0.8, 1, 7});
  if (count_type(S, "storage") < 1) opts.push_back({0.5, 1, 8});
  if (!laundry) opts.push_back({1.5, 1, 9});
  if (!laundry) opts.push_back({1.5, 1, 10});
  if (!pantry) opts.push_back({1.0, 1, 11});
  if (count_type(S, "entryway") < 1) opts.push_back({0.8, 1, 12});
  if (!garage_have && count_type(S, "garage") < 1) opts.push_back({0.9, 1, 13});
  if (count_type(S, "living room") < 1) opts.push_back({0.8, 1, 14});
  return opts;
}

/// One of the options that fit in `left` rooms, drawn by weight; with every kind at its cap,
/// small rooms (office, closet, storage, bathroom) fill up.
int pick_program_action(Rng& rng, const std::vector<ProgramOption>& opts, int left) {
  std::vector<ProgramOption> fit;
  double total = 0;
  for (const auto& o : opts)
    if (o.size <= left) {
      fit.push_back(o);
      total += o.weight;
    }
  const int fallback[4] = {6, 7, 8, 5};
  if (fit.empty()) return fallback[left % 4];
  double pick = rng.uniform() * total;
  for (const auto& o : fit) {
    if (pick < o.weight) return o.action;
    pick -= o.weight;
  }
  return fit.back().action;
}

/// Adds the rooms of `action` to the program; returns how many.
int add_to_program(Rng& rng, int action, std::vector<Recipe>& S, std::vector<Recipe>& N) {
  switch (action) {
    case 0:
    case 1:
    case 2:
    case 3: {  // a bedroom, with a bathroom (bit 0) and a closet (bit 1)
      const bool bath = (action & 1) != 0, closet = (action & 2) != 0;
      N.push_back(bed_suite(rng, bath, closet));
      return 1 + static_cast<int>(bath) + static_cast<int>(closet);
    }
    case 4:
      for (auto& r : N)
        if (r.front == "bedroom" && !r.suite()) {
          r = bed_suite(rng, rng.bernoulli(0.6), true);
          if (r.back.size() == 2) r = bed_suite(rng, true, false);
          break;
        }
      return 1;
    case 5:
      N.push_back(single(rng, "bathroom"));
      return 1;
    case 6:
      (rng.bernoulli(0.5) ? S : N).push_back(single(rng, "office"));
      return 1;
    case 7:
      N.push_back(single(rng, "closet"));
      return 1;
    case 8:
      S.push_back(single(rng, "storage"));
      return 1;
    case 9:
      S.push_back(single(rng, "laundry"));
      return 1;
    case 10:
    case 11: {
      // Grow the kitchen suite by a laundry (10) or a pantry (11).
      Recipe& k = S.front();
      const bool has_pantry = count_type({k}, "pantry") > 0;
      const bool has_laundry = count_type({k}, "laundry") > 0;
      k = kitchen_suite(rng, has_pantry || action == 11, has_laundry || action == 10);
      return 1;
    }
    case 12:
      S.push_back(single(rng, "entryway", true));
      return 1;
    case 13:
      S.push_back(single(rng, "garage"));
      return 1;
    case 14:
      S.push_back(single(rng, "living room", true));
      return 1;
    default:
      return 0;
  }
}

/// Adds rooms to a zone program until it holds exactly `left` more rooms.
void fill_program(Rng& rng, int left, int bedrooms_have, bool garage_have, std::vector<Recipe>& S,
                  std::vector<Recipe>& N) {
  while (left > 0) {
    const int action =
        pick_program_action(rng, program_options(bedrooms_have, garage_have, S, N), left);
    left -= add_to_program(rng, action, S, N);
  }
}

int zone_length(const std::vector<Recipe>& v) {
  int n = 0;
  for (const auto& r : v) n += r.w;
  return n;
}

/// Moves single rooms between the zones until their lengths are close.
void balance(std::vector<Recipe>& S, std::vector<Recipe>& N) {
  for (int iter = 0; iter < 12; ++iter) {
    const int diff = zone_length(N) - zone_length(S);
    if (std::abs(diff) <= 10) return;
    std::vector<Recipe>& from = diff > 0 ? N : S;
    std::vector<Recipe>& to = diff > 0 ? S : N;
    int best = -1, best_after = std::abs(diff);
    // The kitchen (S.front()) and the first rooms never move.
    for (size_t k = from.size(); k-- > 1;) {
      if (!from[k].movable) continue;
      const int after = std::abs(std::abs(diff) - 2 * from[k].w);
      if (after < best_after) {
        best_after = after;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) return;
    to.push_back(from[static_cast<size_t>(best)]);
    from.erase(from.begin() + best);
  }
}

/// Widens rooms of the shorter zone (1 dm at a time, round robin) to close the gap.
void stretch(std::vector<Recipe>& v, int gap) {
  bool grew = true;
  while (gap > 0 && grew) {
    grew = false;
    for (auto& r : v) {
      if (gap == 0) break;
      if (r.stretch <= 0) continue;
      r.w += 1;
      if (r.suite()) r.back.back().second += 1;
      r.stretch -= 1;
      gap -= 1;
      grew = true;
    }
  }
}

/// Places a door on the boundary shared by rooms a and b; false when it is too short.
bool add_door(Rng& rng, const HouseSettings& s, const Plan& plan, int a, int b, bool wide,
              std::vector<PlanDoor>& doors) {
  Shared sh;
  if (!shared_edge(plan.rooms[static_cast<size_t>(a)].r, plan.rooms[static_cast<size_t>(b)].r, &sh))
    return false;
  const float lo = dm(sh.lo) + door_jamb(s), hi = dm(sh.hi) - door_jamb(s);
  float w = s.door_width;
  if (wide && hi - lo >= s.wide_door_width + 0.4f) w = s.wide_door_width;
  if (hi - lo < w) return false;
  const float c_lo = lo + 0.5f * w, c_hi = hi - 0.5f * w;
  float c;
  const double mode = rng.uniform();
  const float slack = std::min(0.3f, c_hi - c_lo);
  if (mode < 0.35) {
    c = frange(rng, c_lo, c_hi + 1e-6f);
  } else if (mode < 0.675) {
    c = c_lo + frange(rng, 0.f, slack + 1e-6f);
  } else {
    c = c_hi - frange(rng, 0.f, slack + 1e-6f);
  }
  c = std::max(c_lo, std::min(c_hi, c));
  // Snap to 1 cm so that the numbers written out stay short and exact.
  c = static_cast<float>(static_cast<int>(c * 100.f + (c >= 0 ? 0.5f : -0.5f))) * 0.01f;
  if (c < c_lo - 1e-4f || c > c_hi + 1e-4f) c = std::max(c_lo, std::min(c_hi, c));
  doors.push_back(plan_door(a, b, sh, c, w));
  return true;
}

double extra_door_probability(const std::string& a, const std::string& b) {
  static const RoomPairValue kExtraDoors[] = {
      {"kitchen", "dining room", 0.85},
      {"dining room", "living room", 0.7},
      {"kitchen", "living room", 0.35},
      {"living room", "living room", 0.5},
      {"entryway", "living room", 0.6},
      {"entryway", "dining room", 0.3},
      {"laundry", "garage", 0.5},
      {"kitchen", "garage", 0.3},
      {"office", "living room", 0.15},
      // Second entrances from a hallway into public rooms (loops in the door graph).
      {"hallway", "living room", 0.5},
      {"hallway", "dining room", 0.4},
      {"hallway", "kitchen", 0.3},
      {"hallway", "entryway", 0.3},
      {"hallway", "office", 0.2}};
  return room_pair_value(kExtraDoors, a, b);
}

/// The room an upper storey has in place of a ground-floor one: bedrooms, an office and a family
/// room (a living room) instead of the kitchen, dining room, entryway and garage.
std::string upper_storey_type(const std::string& type) {
  if (type == "kitchen") return "bedroom";
  if (type == "dining room" || type == "entryway") return "office";
  if (type == "pantry") return "closet";
  if (type == "garage") return "living room";
  return type;
}
/// The optional E column of a plan (a master suite, a garage or a family room, by one draw), at
/// target_rooms >= 12; master and garage say which. False when the column does not fit.
bool draw_east_column(Rng& rng, int target_rooms, int Dcol, int hz0, int hz1, bool& dining_done,
                      Column& east, bool& master, bool& garage) {
  const double e_roll = rng.uniform();
  if (target_rooms < 12 || e_roll >= 0.65) return true;
  ColumnKind kind;
  int Ee, area;
  if (e_roll < 0.35) {
    kind = ColumnKind::kMaster;
    Ee = irange(rng, 40, 50);
    area = irange(rng, 1600, 2100);
    master = true;
  } else if (e_roll < 0.5) {
    kind = ColumnKind::kGarage;
    Ee = irange(rng, 52, 64);
    area = irange(rng, 3000, 4200);
    garage = true;
  } else {
    kind = ColumnKind::kFamily;
    Ee = irange(rng, 44, 56);
    area = irange(rng, 2200, 3200);
  }
  return make_column(rng, kind, Ee, Dcol, hz0, hz1, area, dining_done, east);
}

/// Shuffles the zones behind their fixed heads (the first s_fixed recipes of S: kitchen
/// [+ dining]); with twin hallways the middle row M first takes rooms from the private row N
/// until both are about as long.
void shuffle_zones(Rng& rng, size_t s_fixed, bool twin, std::vector<Recipe>& S,
                   std::vector<Recipe>& N, std::vector<Recipe>& M) {
  for (size_t k = S.size(); k > s_fixed + 1; --k)
    std::swap(S[k - 1], S[s_fixed + rng.below(k - s_fixed)]);
  for (size_t k = N.size(); k > 1; --k) std::swap(N[k - 1], N[rng.below(k)]);
  if (!twin) return;
  while (N.size() > 1 && zone_length(M) + N.back().w <= zone_length(N) - N.back().w) {
    M.push_back(N.back());
    N.pop_back();
  }
  for (size_t k = M.size(); k > 1; --k) std::swap(M[k - 1], M[rng.below(k)]);
}

/// Appends a room to the plan; returns its index.
int plan_add_room(Plan& plan, const std::string& type, IRect r, int parent, bool wide) {
  plan.rooms.push_back({type, r, parent, wide});
  return static_cast<int>(plan.rooms.size()) - 1;
}

/// A row of rooms along a hallway (index `hall`) from x: front edge at z = zfront, growing to -z
/// (south) or +z, depth D. `connector` becomes the last hallway placed. False when a recipe does
/// not fit the depth.
bool plan_add_zone(Plan& plan, const std::vector<Recipe>& zone, int x, int zfront, bool south,
                   int D, int hall, int& connector) {
  for (const auto& rec : zone) {
    const auto rooms = layout(rec, D);
    if (rooms.empty()) return false;
    int front = -1;
    for (size_t k = 0; k < rooms.size(); ++k) {
      const LocalRoom& lr = rooms[k];
      IRect r;
      r.x0 = x + lr.u0;
      r.x1 = x + lr.u1;
      if (south) {
        r.z0 = zfront - lr.v1;
        r.z1 = zfront - lr.v0;
      } else {
        r.z0 = zfront + lr.v0;
        r.z1 = zfront + lr.v1;
      }
      const int id = plan_add_room(plan, lr.type, r, lr.parent < 0 ? hall : front, lr.wide);
      if (k == 0) front = id;
      if (lr.type == "hallway") connector = id;
    }
    x += rec.w;
  }
  return true;
}

/// Variety: mirrors and/or rotates the whole plan (three draws), then centres it on the origin.
void mirror_and_centre_plan(Rng& rng, Plan& plan) {
  IRect box = plan.rooms[0].r;
  for (const auto& pr : plan.rooms) {
    box.x0 = std::min(box.x0, pr.r.x0);
    box.z0 = std::min(box.z0, pr.r.z0);
    box.x1 = std::max(box.x1, pr.r.x1);
    box.z1 = std::max(box.z1, pr.r.z1);
  }
  const bool flip_x = rng.bernoulli(0.5), flip_z = rng.bernoulli(0.5), swap_xz = rng.bernoulli(0.5);
  const int cx = (box.x0 + box.x1) / 2, cz = (box.z0 + box.z1) / 2;
  for (auto& pr : plan.rooms) {
    IRect r{pr.r.x0 - cx, pr.r.z0 - cz, pr.r.x1 - cx, pr.r.z1 - cz};
    if (flip_x) r = {-r.x1, r.z0, -r.x0, r.z1};
    if (flip_z) r = {r.x0, -r.z1, r.x1, -r.z0};
    if (swap_xz) r = {r.z0, r.x0, r.z1, r.x1};
    pr.r = r;
  }
}

/// Doors: the tree first (each room to its parent), then extra doors between rooms that share a
/// wall, by extra_door_probability. False when a tree door does not fit.
bool add_plan_doors(Rng& rng, const HouseSettings& s, Plan& plan) {
  for (size_t i = 1; i < plan.rooms.size(); ++i) {
    const PlanRoom& pr = plan.rooms[i];
    const bool wide = pr.wide && public_room_type(plan.rooms[static_cast<size_t>(pr.parent)].type);
    if (!add_door(rng, s, plan, static_cast<int>(i), pr.parent, wide, plan.doors)) return false;
  }
  for (size_t i = 0; i < plan.rooms.size(); ++i)
    for (size_t j = i + 1; j < plan.rooms.size(); ++j) {
      const double p = extra_door_probability(plan.rooms[i].type, plan.rooms[j].type);
      if (p <= 0.0 || !shared_edge(plan.rooms[i].r, plan.rooms[j].r, nullptr)) continue;
      bool linked = false;
      for (const auto& d : plan.doors)
        if (d.a == static_cast<int>(i) && d.b == static_cast<int>(j)) linked = true;
      if (linked || !rng.bernoulli(p)) continue;
      add_door(rng, s, plan, static_cast<int>(i), static_cast<int>(j), true, plan.doors);
    }
  return true;
}
}  // namespace

bool make_plan(Rng& rng, const HouseSettings& s, int target_rooms, Plan& plan, bool upper) {
  plan = Plan{};
  // Two layout families: one hallway with rooms on both sides, or two parallel hallways (the
  // second reached through a connector hallway) with three rows of rooms.
  const bool twin = target_rooms >= 19 && rng.bernoulli(0.5);
  const int wh = irange(rng, 15, 20);  // hallway width
  const int Ds = irange(rng, 52, 66);  // S zone depth
  const int Dn = irange(rng, 52, 64);  // N zone depth
  const int Dm = twin ? irange(rng, 52, 64) : 0;
  const int wh2 = twin ? irange(rng, 15, 19) : 0;
  const int Dcol = twin ? Ds + wh + Dm : Ds + wh + Dn;  // height of the end columns
  const int hz0 = Ds, hz1 = Ds + wh;

  bool dining_done = false;
  // W column: the living room the hallway opens into, with up to two rooms beside it.
  const int Ew = irange(rng, 52, 66);
  Column west;
  if (!make_column(rng, ColumnKind::kLiving, Ew, Dcol, hz0, hz1, irange(rng, 2700, 3500),
                   dining_done, west))
    return false;
  // Optional E column.
  Column east;
  bool master = false, garage = false;
  if (!draw_east_column(rng, target_rooms, Dcol, hz0, hz1, dining_done, east, master, garage))
    return false;

  // Zone program.
  std::vector<Recipe> S, N, M;
  const bool kpantry = rng.bernoulli(0.3), klaundry = rng.bernoulli(0.35);
  S.push_back(kitchen_suite(rng, kpantry, klaundry));
  if (!dining_done) S.push_back(single(rng, "dining room", true));
  N.push_back(single(rng, "bathroom"));
  const int have_bedrooms = master ? 1 : 0;
  for (int b = have_bedrooms; b < 2; ++b) {
    // One draw per statement: the order in which a call's arguments are evaluated is unspecified
    // (GCC went right to left, clang left to right, so the houses differed between compilers).
    // This is GCC's order, so the houses GCC builds made are unchanged.
    const bool closet = rng.bernoulli(0.4);
    const bool bath = rng.bernoulli(0.5);
    N.push_back(bed_suite(rng, bath, closet));
  }
  if (twin) {
    Recipe connector = single(rng, "hallway");
    connector.stretch = 0;
    connector.movable = false;
    M.push_back(connector);
  }
  int used = (twin ? 3 : 1) + static_cast<int>(west.rooms.size() + east.rooms.size());
  for (const auto& r : S) used += r.rooms();
  for (const auto& r : N) used += r.rooms();
  if (used > target_rooms) return false;
  fill_program(rng, target_rooms - used, have_bedrooms, garage, S, N);
  shuffle_zones(rng, dining_done ? 1 : 2, twin, S, N, M);
  std::vector<Recipe>& across = twin ? M : N;  // the row sharing the first hallway with S
  balance(S, across);
  const int lenS = zone_length(S), lenA = zone_length(across);
  if (lenS < lenA)
    stretch(S, lenA - lenS);
  else
    stretch(across, lenS - lenA);
  const int L = std::max(zone_length(S), zone_length(across));

  // Assemble rooms in plan coordinates (x along the hallway, z across).
  plan_add_room(plan, "hallway", {Ew, hz0, Ew + L, hz1}, -1, false);
  auto add_column = [&](const Column& col, int x0) {
    int hub = -1;
    for (size_t k = 0; k < col.rooms.size(); ++k) {
      const LocalRoom& lr = col.rooms[k];
      const int id = plan_add_room(plan, lr.type, {x0 + lr.u0, lr.v0, x0 + lr.u1, lr.v1},
                                   k == 0 ? 0 : hub, lr.wide);
      if (k == 0) hub = id;
    }
  };
  add_column(west, 0);
  int connector = -1;
  auto add_zone = [&](const std::vector<Recipe>& zone, int x, int zfront, bool south, int D,
                      int hall) {
    return plan_add_zone(plan, zone, x, zfront, south, D, hall, connector);
  };
  if (!add_zone(S, Ew, hz0, true, Ds, 0)) return false;
  if (twin) {
    if (!add_zone(M, Ew, hz1, false, Dm, 0) || connector < 0) return false;
    const IRect& c = plan.rooms[static_cast<size_t>(connector)].r;
    const int L2 = zone_length(N);
    if (L2 < c.w()) return false;
    const int preferred = Ew + L / 2 - L2 / 2 + irange(rng, -20, 20);
    const int xa = std::max(c.x1 - L2, std::min(c.x0, preferred));
    const int h2 =
        plan_add_room(plan, "hallway", {xa, Dcol, xa + L2, Dcol + wh2}, connector, false);
    if (!add_zone(N, xa, Dcol + wh2, false, Dn, h2)) return false;
  } else if (!add_zone(N, Ew, hz1, false, Dn, 0)) {
    return false;
  }
  if (!east.rooms.empty()) add_column(east, Ew + L);
  if (static_cast<int>(plan.rooms.size()) != target_rooms) return false;

  mirror_and_centre_plan(rng, plan);

  if (upper)
    for (auto& pr : plan.rooms) pr.type = upper_storey_type(pr.type);
  if (!add_plan_doors(rng, s, plan)) return false;
  if (s.open_plan) open_public_rooms(rng, s, plan);
  if (s.max_detour > 0.f) close_plan_gaps(plan, 10);
  const float area = plan.area_m2();
  if (area < s.min_area_m2 || area > s.max_area_m2) return false;
  // Last: the detour doors cost the most, and change no area.
  if (s.max_detour > 0.f) add_detour_doors(s, plan);
  return true;
}

}  // namespace beyond::procgen
