#include <beyond/core/error.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/stats.hpp>

#include <gtest/gtest.h>

#include "../common/test_scenes.hpp"

using namespace beyond;

using test::add_box;

TEST(SceneStats, BoxHouseAreasVolumeAndCounts) {
  Scene s;
  s.id = "box";
  add_box(s, {0, 0, 0}, {4, 2, 5}, 0);  // shell: volume 40, surface 2*(8+10+20)=76
  add_box(s, {1, 0, 1}, {1.5f, 0.9f, 1.5f}, 1, "chair");
  add_box(s, {2, 0, 2}, {2.5f, 0.9f, 2.5f}, 2, "chair");
  add_box(s, {3, 0, 3}, {3.5f, 1.8f, 3.7f}, 3, "refrigerator");
  add_box(s, {0.2f, 0, 3}, {0.8f, 1.0f, 3.5f}, 4, "cabinet");  // a distractor
  for (auto& o : s.objects) o.room_id = 1;
  s.rooms = {{1, "kitchen", {{0, 0}, {4, 0}, {4, 5}, {0, 5}}, 0}};
  s.floors = {{0, 0.f}};
  s.recompute_object_boxes();
  ASSERT_NO_THROW(s.validate("box"));

  const SceneStats st = compute_stats(s, CategoryTable::thesis_default());
  EXPECT_EQ(st.rooms, 1);
  EXPECT_EQ(st.floors, 1);
  EXPECT_NEAR(st.floor_area_m2, 20.0, 1e-9);
  EXPECT_NEAR(st.hull_volume_m3, 40.0, 1e-6);
  const double furniture = 2 * (2 * (0.25 + 0.45 + 0.45)) + 2 * (0.35 + 1.8 * 0.7 + 1.8 * 0.5) +
                           2 * (0.3 + 1.0 * 0.5 + 1.0 * 0.6);
  EXPECT_NEAR(st.surface_area_m2, 76.0 + furniture, 1e-4);
  EXPECT_NEAR(st.ssa, st.surface_area_m2 / 40.0, 1e-9);
  EXPECT_EQ(st.objects, 4);
  EXPECT_EQ(st.goal_objects, 3);  // the cabinet is not a goal class
  EXPECT_EQ(st.goal_counts.at("chair"), 2);
  EXPECT_EQ(st.goal_counts.at("refrigerator"), 1);
  EXPECT_EQ(st.goal_counts.at("bed"), 0);
  EXPECT_EQ(st.goal_counts.size(), 8u);
}

TEST(SceneStats, FlatSceneHasNoHullVolumeAndNoNaN) {
  Scene s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}};
  s.triangle_object = {0};
  const SceneStats st = compute_stats(s, CategoryTable::thesis_default());
  EXPECT_EQ(st.hull_volume_m3, 0.0);
  EXPECT_EQ(st.ssa, 0.0);
  EXPECT_EQ(st.floor_area_m2, 0.0);  // no rooms: indoor floor only, and nothing covers it
  EXPECT_TRUE(st.storeys.empty());
}

TEST(IndoorFloor, CountsFloorUnderACeilingNotUnderWallsFurnitureOrSky) {
  // Two storeys of 10 x 8 m: slabs 0.2 m thick at y 0 and 3, a roof slab at 6; a wall 0.5 m thick
  // standing on each storey's floor along x; a bed (an object) on the ground floor; terrain-like
  // ground outside with open sky; a stair tread of 0.3 m2 at 1.5 m.
  Scene s;
  add_box(s, {0, -0.2f, 0}, {10, 0, 8});
  add_box(s, {0, 2.8f, 0}, {10, 3, 8});
  add_box(s, {0, 5.8f, 0}, {10, 6, 8});
  add_box(s, {0, 0, 0}, {10, 2.8f, 0.5f});
  add_box(s, {0, 3, 0}, {10, 5.8f, 0.5f});
  add_box(s, {2, 0, 2}, {4, 0.5f, 4}, 1, "bed");
  add_box(s, {12, -0.2f, 0}, {20, 0, 8});
  add_box(s, {5, 1.4f, 5}, {5.5f, 1.5f, 5.6f});

  const IndoorFloor f = indoor_floor(s);
  ASSERT_EQ(f.storeys.size(), 2u);
  // 10 x 7.5 m each (the wall's 10 x 0.5 m is not floor; the bed's footprint is): 75 m2, on a
  // 5 cm grid to within a row of cells.
  EXPECT_NEAR(f.storeys[0].indoor_floor_area_m2, 75.0, 0.6);
  EXPECT_NEAR(f.storeys[1].indoor_floor_area_m2, 75.0, 0.6);
  EXPECT_NEAR(f.storeys[0].y, 0.0, 0.1);
  EXPECT_NEAR(f.storeys[1].y, 3.0, 0.1);
  EXPECT_NEAR(f.area_m2, 150.0, 1.2);  // the roof top, the ground outside and the tread are not

  const SceneStats st = compute_stats(s, CategoryTable::thesis_default());
  EXPECT_EQ(st.floors, 2);
  EXPECT_NEAR(st.floor_area_m2, f.area_m2, 1e-9);
  ASSERT_EQ(st.storeys.size(), 2u);
}

TEST(Categories, ThesisTableMapsNamesBothWays) {
  const CategoryTable t = CategoryTable::thesis_default();
  ASSERT_EQ(t.goals().size(), 8u);
  EXPECT_EQ(t.find("tv_monitor")->name, "tv");
  EXPECT_EQ(t.find("couch")->mp3d, "sofa");
  EXPECT_EQ(t.find("sofa")->name, "couch");
  EXPECT_EQ(t.find("refrigerator")->mp3d, "cabinet");
  EXPECT_EQ(t.find("potted plant")->mp3d, "plant");
  EXPECT_EQ(t.find("dining table")->mp3d, "table");
  EXPECT_EQ(t.goal_of_scene_category("cabinet"), nullptr);
  EXPECT_EQ(t.find("unicorn"), nullptr);
}

TEST(Categories, JsonFileExtendsAndRoundTrips) {
  const fs::path p =
      fs::temp_directory_path() / ("beyond_cats_" + std::to_string(::getpid()) + ".json");
  CategoryTable t = CategoryTable::thesis_default();
  t.add({"sink", "sink", 8, {"sink", "washbasin"}});
  write_json(p, t.to_json());
  const CategoryTable r = CategoryTable::from_json_file(p);
  ASSERT_EQ(r.goals().size(), 9u);
  EXPECT_EQ(r.goal_of_scene_category("washbasin")->name, "sink");
  EXPECT_EQ(r.to_json(), t.to_json());
  write_json(p, json{{"categories", {{{"mp3d", "x"}}}}});
  EXPECT_THROW(CategoryTable::from_json_file(p), InputError);
  fs::remove(p);
}

TEST(IndoorFloor, FzkHausStoreysAgainstTheModelsOwnRoomAreas) {
  // The KIT FZK-Haus (Debian's assimp-testmodels). Its IfcSpace floor areas, read through assimp
  // (docs/real-buildings.md): ground floor 101.39 m2 in six rooms, attic 107.16 m2 in one.
  const fs::path house = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";
  ASSERT_TRUE(fs::exists(house)) << house << " missing: `make deps` installs assimp-testmodels";
  const Scene s = load_scene(house);  // the terrain (IfcSite) is left out: an `ignore` element
  const SceneStats st = compute_stats(s, CategoryTable::thesis_default());
  ASSERT_EQ(st.storeys.size(), 2u);
  EXPECT_EQ(st.floors, 2);
  EXPECT_NEAR(st.storeys[0].y, 0.0, 0.1);
  EXPECT_NEAR(st.storeys[1].y, 2.7, 0.1);
  // The ground floor's rooms are bounded by their walls: within 10 % of them.
  EXPECT_NEAR(st.storeys[0].indoor_floor_area_m2, 101.39, 10.1);
  // The attic's one IfcSpace reaches under its four outer walls (21 m2 of slab lie under them),
  // so the floor not under a wall is less than the model's figure, and more than the slab top
  // (112.8 m2) less twice those walls.
  EXPECT_LT(st.storeys[1].indoor_floor_area_m2, 107.16);
  EXPECT_GT(st.storeys[1].indoor_floor_area_m2, 112.8 - 2 * 21.3);
  EXPECT_NEAR(st.floor_area_m2,
              st.storeys[0].indoor_floor_area_m2 + st.storeys[1].indoor_floor_area_m2, 1e-9);

  // The model's own storeys (its IfcBuildingStorey nodes) name them: each one's floor is the top
  // of its slab (Bodenplatte; Slab-033, the attic floor, 2.50 to 2.70 m), not its pitched roofs.
  ASSERT_EQ(s.floors.size(), 2u);
  EXPECT_EQ(s.floors[0].name, "0.Erdgeschoss");
  EXPECT_EQ(s.floors[1].name, "1.Dachgeschoss");
  EXPECT_NEAR(s.floors[0].y, st.storeys[0].y, 0.05);
  EXPECT_NEAR(s.floors[1].y, 2.70, 0.01);
  EXPECT_EQ(st.storeys[0].name, "0.Erdgeschoss");
  EXPECT_EQ(st.storeys[1].name, "1.Dachgeschoss");
  EXPECT_EQ(to_json(st)["storeys"][1]["name"], "1.Dachgeschoss");
}
