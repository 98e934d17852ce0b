#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/text.hpp>
#include <beyond/scene/categories.hpp>

#include <algorithm>

namespace beyond {

CategoryTable CategoryTable::thesis_default() {
  CategoryTable t;
  // Task ids follow the order of the thesis' class list.
  t.add({"chair", "chair", 0, {"chair", "armchair", "office chair", "dining chair"}});
  t.add({"potted plant", "plant", 1, {"potted plant", "plant"}});
  t.add({"couch", "sofa", 2, {"couch", "sofa"}});
  t.add({"bed", "bed", 3, {"bed"}});
  t.add({"dining table", "table", 4, {"dining table", "table"}});
  t.add({"toilet", "toilet", 5, {"toilet"}});
  t.add({"tv", "tv_monitor", 6, {"tv", "tv_monitor", "television"}});
  t.add({"refrigerator", "cabinet", 7, {"refrigerator", "fridge"}});
  return t;
}

void CategoryTable::add(GoalCategory g) {
  if (std::find(g.aliases.begin(), g.aliases.end(), g.name) == g.aliases.end())
    g.aliases.push_back(g.name);
  goals_.push_back(std::move(g));
}

CategoryTable CategoryTable::from_json_file(const fs::path& path) {
  const json j = read_json(path);
  JsonField root(j, path.string());
  const JsonField cats = root["categories"];
  if (!cats.value().is_array()) cats.fail("expected an array");
  CategoryTable t;
  for (size_t i = 0; i < cats.size(); ++i) {
    const JsonField c = cats[i];
    GoalCategory g;
    g.name = c["name"].as_string();
    g.mp3d = c.get_or<std::string>("mp3d", g.name);
    g.task_id = static_cast<int>(c.get_or<int64_t>("task_id", static_cast<int64_t>(i)));
    if (c.has("aliases")) {
      const JsonField a = c["aliases"];
      for (size_t k = 0; k < a.size(); ++k) g.aliases.push_back(a[k].as_string());
    }
    if (t.find(g.name)) c["name"].fail("duplicate category '" + g.name + "'");
    t.add(std::move(g));
  }
  return t;
}

json CategoryTable::to_json() const {
  json cats = json::array();
  for (const auto& g : goals_)
    cats.push_back(
        {{"name", g.name}, {"mp3d", g.mp3d}, {"task_id", g.task_id}, {"aliases", g.aliases}});
  return {{"categories", cats}};
}

const GoalCategory* CategoryTable::find(const std::string& any_name) const {
  const std::string n = lower_ascii(any_name);
  for (const auto& g : goals_)
    if (lower_ascii(g.name) == n) return &g;
  for (const auto& g : goals_)
    if (lower_ascii(g.mp3d) == n) return &g;
  return goal_of_scene_category(any_name);
}

const GoalCategory* CategoryTable::goal_of_scene_category(const std::string& scene_category) const {
  const std::string n = lower_ascii(scene_category);
  for (const auto& g : goals_)
    for (const auto& a : g.aliases)
      if (lower_ascii(a) == n) return &g;
  return nullptr;
}

}  // namespace beyond
