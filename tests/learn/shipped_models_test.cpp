// The committed models (models/*/model.pt.json + model.pt): each file matches its card's sha256,
// loads, and predicts inside the map (goal-net) or in [0, 1] (potential-net). `make models` makes
// them; nothing here trains.
#include <beyond/learn/goal_net.hpp>
#include <beyond/learn/potential_net.hpp>
#include <beyond/mapping/occupancy_map.hpp>
#include <beyond/mapping/semantic_map.hpp>

#include <gtest/gtest.h>

using namespace beyond;

TEST(ShippedModels, EachMatchesItsCardLoadsAndPredictsInsideTheMap) {
  const fs::path models = fs::path(BEYOND_SOURCE_DIR) / "models";
  ASSERT_TRUE(fs::is_regular_file(models / "goalnet-small" / "model.pt.json"))
      << "the shipped goal network is missing (make models)";
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(models)) {
    const fs::path card_path = entry.path() / "model.pt.json";
    if (!fs::is_regular_file(card_path)) continue;
    const json card = read_json(card_path);
    SCOPED_TRACE(entry.path().string());
    const fs::path model = entry.path() / card["model_file"].get<std::string>();
    EXPECT_LE(fs::file_size(model), 10u * 1024 * 1024);
    EXPECT_EQ(card["sha256"], sha256_file(model));
    EXPECT_GT(card["steps"].get<int>(), 0);
    EXPECT_TRUE(card.contains("validation"));
    ++checked;
    if (card["kind"] == "potential-net") {
      const PotentialNet net = PotentialNet::load(entry.path());
      const PotentialNetConfig& c = net.config();
      OccupancyConfig oc;
      oc.grid = GridGeometry{c.map_size, c.map_resolution};
      OccupancyMap occ(oc);
      for (int r = -5; r <= 5; ++r)
        for (int k = -5; k <= 5; ++k)
          occ.set(Cell{c.map_size / 2 + r, c.map_size / 2 + k}, CellState::Free);
      SemanticMapConfig mc;
      mc.grid = oc.grid;
      SemanticMap map(mc);
      MapInput in;
      potential_input(map, occ, c, in);
      std::vector<float> out;
      net.predict(in, out);
      ASSERT_EQ(out.size(), c.classes.size() * c.output_size() * c.output_size());
      for (float v : out) {
        EXPECT_GE(v, 0.f);
        EXPECT_LE(v, 1.f);
      }
      continue;
    }
    ASSERT_EQ(card["kind"], "goal-net");
    const GoalNet net = GoalNet::load(entry.path());
    const GoalNetConfig& c = net.config();
    SemanticMapConfig mc;
    mc.grid = GridGeometry{c.map_size, c.map_resolution};
    SemanticMap map(mc);
    OccupancyConfig oc;
    oc.grid = mc.grid;
    OccupancyMap occ(oc);
    occ.set(Cell{c.map_size / 2, c.map_size / 2}, CellState::Free);
    MapPose pose;
    pose.x = 1.0;
    map.mark_visited(pose);
    for (const std::string& cls : c.classes) {
      const Vec2d uv = net.predict(map, occ, net.class_index(cls), 0.0);
      EXPECT_GE(uv.x(), 0.0);
      EXPECT_LE(uv.x(), 1.0);
      EXPECT_GE(uv.y(), 0.0);
      EXPECT_LE(uv.y(), 1.0);
    }
  }
  EXPECT_GE(checked, 1);
}
