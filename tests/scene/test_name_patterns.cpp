#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/scene/categories.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include <unistd.h>

using namespace beyond;

namespace {

/// The real fixture of issue 12: Debian's assimp-testmodels (`make deps` installs it).
const fs::path kFzkHaus = "/usr/share/assimp/models/IFC/AC14-FZK-Haus.ifc";

std::string category_of(const std::string& node) {
  const NameMatch m = NamePatternTable::builtin().classify(node);
  return m.kind == NameKind::Object ? m.category : std::string("<") + to_string(m.kind) + ">";
}

/// n unit right triangles in the z = 0 plane, triangle i with its corner at x = 2i.
Scene unit_triangles(int n) {
  Scene s;
  for (int i = 0; i < n; ++i) {
    const auto x = static_cast<float>(2 * i);
    const auto b = static_cast<int>(s.positions.size());
    s.positions.insert(s.positions.end(), {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
    s.triangles.emplace_back(b, b + 1, b + 2);
  }
  return s;
}

}  // namespace

TEST(NodeNames, IfcNamesSplitIntoClassElementAndGuid) {
  // The GUID alphabet holds '_' and '$': the element ends 23 characters before the end.
  NodeName n = parse_node_name("IfcFurnishingElement_Buerostuhl_0_4FBVad5CdPiQPFwm0ZTR");
  EXPECT_EQ(n.ifc_class, "IfcFurnishingElement");
  EXPECT_EQ(n.element, "Buerostuhl");  // the GUID is 0_4FBVad5CdPiQPFwm0ZTR
  n = parse_node_name("IfcFurnishingElement_Waschbecken-1_2aGMqTvDr2Eg3eQpuzXNjm");
  EXPECT_EQ(n.element, "Waschbecken-1");
  n = parse_node_name("IfcFurnishingElement_Kuechenschra..._2pk5$TMeTAfP$Cf$5S2PfR");
  EXPECT_EQ(n.element, "Kuechenschra...");
  n = parse_node_name("IfcSpace_6_3W$Bbp9oH0XOExV9eOgg$n");
  EXPECT_EQ(n.ifc_class, "IfcSpace");
  EXPECT_EQ(n.element, "6");
  // Not IFC: the whole name is the element.
  n = parse_node_name("M_Bed-Standard");
  EXPECT_EQ(n.ifc_class, "");
  EXPECT_EQ(n.element, "M_Bed-Standard");
  n = parse_node_name("Iffy_chair");
  EXPECT_EQ(n.ifc_class, "");
  // A GUID starts with 0-3, and only IFC names carry one: a 22-letter word stays the element.
  n = parse_node_name("IfcFurnishingElement_Kuechenschrankoberteil");
  EXPECT_EQ(n.element, "Kuechenschrankoberteil");
  n = parse_node_name("M_Chair_0123456789abcdefghijkl");
  EXPECT_EQ(n.element, "M_Chair_0123456789abcdefghijkl");
}

TEST(NodeNames, WordsSplitAtSeparatorsAndCaseAndFoldAccents) {
  EXPECT_EQ(name_words("M_BedStandard"), (std::vector<std::string>{"m", "bed", "standard"}));
  EXPECT_EQ(name_words("Waschbecken-1"), (std::vector<std::string>{"waschbecken", "1"}));
  EXPECT_EQ(name_words("Chair01"), (std::vector<std::string>{"chair", "01"}));
  // No-break space, en dash and the ellipsis character separate words too.
  EXPECT_EQ(name_words("Sofa\xC2\xA0"
                       "Bed\xE2\x80\x93"
                       "Lamp\xE2\x80\xA6"),
            (std::vector<std::string>{"sofa", "bed", "lamp"}));
  EXPECT_EQ(name_words("K\xC3\xBC"
                       "chenschrank"),
            (std::vector<std::string>{"kuechenschrank"}));
  EXPECT_EQ(fold_name("Televis\xC3\xA3o Sof\xC3\xA1 Stra\xC3\x9F"
                      "e"),
            "televisao sofa strasse");
  EXPECT_TRUE(is_anonymous_node_name("IfcMappedItem"));
  EXPECT_TRUE(is_anonymous_node_name("....."));
  EXPECT_TRUE(is_anonymous_node_name("$RelAggregates"));
  EXPECT_TRUE(is_anonymous_node_name(""));
  EXPECT_FALSE(is_anonymous_node_name("IfcDoor_Innentuer-2_0pGAjlJMP3ifYPATVF5xAR"));
}

TEST(NamePatterns, BuiltinTableNamesFurnitureInEnglishGermanPortugueseAndFrench) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"IfcFurnishingElement_Doppelbett_3CF666a3P6svf9FiTvqQHX", "bed"},
      {"IfcFurnishingElement_WC_34CRPiY0z9Lh0Imdh7izir", "toilet"},
      {"IfcFurnishingElement_Sessel_1mwKshkEb8JAIvCZ34jqx8", "armchair"},
      {"IfcFurnishingElement_Buerotisch_3Xf76okXb0JeRzkFfHr86j", "desk"},
      {"IfcFurnishingElement_Kuechenschra..._2pk5$TMeTAfP$Cf$5S2PfR", "cabinet"},
      {"M_Sofa", "sofa"},
      {"M_Bed-Standard", "bed"},
      {"Chair01", "chair"},
      {"Cadeira_de_jantar", "chair"},
      {"Vaso_Sanitario", "toilet"},
      {"Geladeira", "refrigerator"},
      {"Fauteuil", "armchair"},
      {"KuehlSchrank", "refrigerator"},  // whole words run together
      // The match that ends latest is the head noun, and wins.
      {"Floor_Lamp", "lamp"},
      {"Wall_Cabinet", "cabinet"},
      {"Table_Lamp", "lamp"},
      {"Tischlampe", "lamp"},
      {"Fernsehschrank", "cabinet"},
      {"TV_Stand", "stand"},
      {"Toilet_Paper", "paper"},
      {"K\xC3\xBChlschrank", "refrigerator"},  // same end as schrank: the longer match
      {"Waschtisch", "sink"},
      {"Nachttisch", "nightstand"},
      {"Couchtisch", "coffee table"},
      {"Bedroom_Wall", "<structure>"},  // a word rule takes whole words only: no bed here
      {"Sofa_Tuerkis", "sofa"},         // a door is a word ending in -tuer, not any "tuer"
      {"Mantis_Chair", "chair"},        // contains does not run across a word's inside
      // The IFC class decides before any name, except the fallback classes.
      {"IfcDoor_Terrassentuer_1M$gxUrX1Fiwe3P64ww7U5", "<door>"},
      {"IfcBeam_Sparren-1_0oTQ6V1VbChulreA_hfmUa", "<structure>"},
      {"IfcSite_Gel\xC3\xA4nde_1Qvf0xqDT4HXo8jI81mHB$", "<ignore>"},
      {"IfcBuildingElementProxy_Bett_3CF666a3P6svf9FiTvqQHX", "bed"},
      {"IfcBuildingElementProxy_Kiste_3CF666a3P6svf9FiTvqQHX", "<structure>"},
      // Furniture no name rule knows is a distractor, and a name nothing matches is unmatched.
      {"IfcFurnishingElement_Gartenzwerg_2a9Ud53In8YgXXromdPV3i", "furniture"},
      {"Mesh.042", "<unmatched>"},
  };
  for (const auto& [node, category] : cases) EXPECT_EQ(category_of(node), category) << node;
}

TEST(NamePatterns, TheRuleThatDecidedIsReported) {
  const NameMatch m = NamePatternTable::builtin().classify("Doppelbett");
  EXPECT_EQ(m.rule, "suffix \"bett\" (builtin name patterns)");
  EXPECT_EQ(NamePatternTable::builtin().classify("Mesh.042").rule, "");
}

TEST(NamePatterns, UserRulesComeFirstAndBadRulesNameTheField) {
  const json user = json::parse(R"({"format": "beyond-name-patterns/1", "rules": [
      {"suffix": "tisch", "category": "dining table"},
      {"word": "gartenzwerg", "kind": "ignore"}]})");
  const NamePatternTable t =
      NamePatternTable::from_json(user, "mine.json").then(NamePatternTable::builtin());
  // An exact tie with a built-in rule goes to the user's; a longer built-in match is more
  // specific and still wins (Buerotisch stays a desk until the user names it).
  EXPECT_EQ(t.classify("Esstisch").category, "dining table");
  EXPECT_EQ(t.classify("Esstisch").rule, "suffix \"tisch\" (mine.json)");
  EXPECT_EQ(t.classify("Buerotisch").category, "desk");
  EXPECT_EQ(t.classify("Gartenzwerg").kind, NameKind::Ignore);
  EXPECT_EQ(t.classify("Doppelbett").category, "bed");
  const json desk = json::parse(R"({"format": "beyond-name-patterns/1", "rules": [
      {"suffix": "Buerotisch", "category": "dining table"}]})");
  EXPECT_EQ(NamePatternTable::from_json(desk, "mine.json")
                .then(NamePatternTable::builtin())
                .classify("IfcFurnishingElement_Buerotisch_3Xf76okXb0JeRzkFfHr86j")
                .category,
            "dining table");

  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"({"format": "beyond-name-patterns/2", "rules": []})", "format"},
      {R"({"format": "beyond-name-patterns/1", "rules": {}})", "rules"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x"}]})", "rules[0]"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x", "contains": "y",
          "category": "c"}]})",
       "rules[0]"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x", "kind": "wall"}]})",
       "rules[0].kind"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "", "category": "c"}]})",
       "rules[0].word"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x", "kind": "door",
          "category": "c"}]})",
       "rules[0].category"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x", "colour": "c"}]})",
       "rules[0].colour"},
      {R"({"format": "beyond-name-patterns/1", "rules": [], "extra": 1})", "extra"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "coffee table",
          "category": "c"}]})",
       "rules[0].word"},
      {R"({"format": "beyond-name-patterns/1", "rules": [{"word": "x", "category": "c",
          "fallback": true}]})",
       "rules[0].fallback"},
  };
  for (const auto& [text, field] : bad) {
    try {
      (void)NamePatternTable::from_json(json::parse(text), "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_EQ(e.field(), field) << e.what();
    }
  }
}

TEST(NamePatterns, ObjectsFromNamesGivesOneObjectPerNamedElement) {
  // Four unit triangles: two of one chair node, one wall, one of a second node with the same
  // name as the first (a separate element, so a separate object).
  Scene s = unit_triangles(4);
  const std::vector<std::string> elements = {"Chair", "Wall", "Chair"};
  const std::vector<int32_t> tri = {0, 0, 1, 2};
  const auto found = objects_from_names(s, elements, {}, tri, NamePatternTable::builtin());
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].object_id, 1);
  EXPECT_EQ(found[0].triangles, 2u);
  EXPECT_EQ(found[1].match.kind, NameKind::Structure);
  EXPECT_EQ(found[1].object_id, 0);
  EXPECT_EQ(found[2].object_id, 2);
  EXPECT_EQ(s.triangle_object, (std::vector<int32_t>{1, 1, 0, 2}));
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].category, "chair");
  EXPECT_FLOAT_EQ(s.objects[0].box.lo.x(), 0.f);
  EXPECT_FLOAT_EQ(s.objects[0].box.hi.x(), 3.f);
  EXPECT_FLOAT_EQ(s.objects[1].box.lo.x(), 6.f);
  s.validate("test");

  EXPECT_THROW(objects_from_names(s, elements, {}, {0, 0, 1}, NamePatternTable::builtin()),
               UsageError);
  EXPECT_THROW(objects_from_names(s, elements, {}, {0, 0, 1, 3}, NamePatternTable::builtin()),
               UsageError);
}

TEST(NamePatterns, PartsWithNamesOfTheirOwnBelongToTheObjectAboveThem) {
  // Chair_1 > {Object_4, Leg.001}: both parts are the one chair. A wall's unnamed-looking child
  // stays unmatched: only an Object ancestor lends its match.
  Scene s = unit_triangles(3);
  const std::vector<std::string> elements = {"Chair_1", "Object_4", "Leg.001", "Wall", "Object_9"};
  const std::vector<int32_t> parent = {-1, 0, 0, -1, 3};
  const auto found =
      objects_from_names(s, elements, parent, {1, 2, 4}, NamePatternTable::builtin());
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].from_ancestor, "Chair_1");
  EXPECT_EQ(found[0].object_id, 1);
  EXPECT_EQ(found[1].object_id, 1);
  EXPECT_EQ(found[2].match.kind, NameKind::Unmatched);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "Chair_1");
  EXPECT_EQ(s.triangle_object, (std::vector<int32_t>{1, 1, 0}));
  EXPECT_THROW(objects_from_names(s, elements, {-1, 0}, {1, 2, 4}, NamePatternTable::builtin()),
               UsageError);
}

TEST(NamePatterns, FzkHausObjectsComeFromItsOwnNames) {
  ASSERT_TRUE(fs::exists(kFzkHaus))
      << kFzkHaus << " missing: `make deps` installs assimp-testmodels";
  const Scene s = load_scene(kFzkHaus);
  std::map<std::string, int> count;
  for (const SceneObject& o : s.objects) ++count[o.category];
  // What the model holds (docs/real-buildings.md): each by its German name.
  EXPECT_EQ(count["bed"], 1);            // Doppelbett
  EXPECT_EQ(count["toilet"], 1);         // WC
  EXPECT_EQ(count["chair"], 1);          // Buerostuhl
  EXPECT_EQ(count["armchair"], 1);       // Sessel
  EXPECT_EQ(count["desk"], 1);           // Buerotisch
  EXPECT_EQ(count["cabinet"], 8);        // Kuechenschra...
  EXPECT_EQ(count["sink"], 2);           // Waschbecken-1, -2 (meshes under IfcMappedItem)
  EXPECT_EQ(count["bathtub"], 1);        // Badewanne
  EXPECT_EQ(count["shower"], 2);         // Dusche, Duschwanne
  EXPECT_EQ(count["fireplace"], 1);      // Kamin
  EXPECT_EQ(count["gym_equipment"], 2);  // Laufband, Rudermaschine
  EXPECT_EQ(s.objects.size(), 21u);
  for (const SceneObject& o : s.objects) EXPECT_FALSE(o.box.empty()) << o.name;
  // The terrain (IfcSite, 48 triangles) is an `ignore` element: left out unless asked for.
  LoadOptions keep;
  keep.drop_ignored = false;
  const Scene with_terrain = load_scene(kFzkHaus, keep);
  EXPECT_EQ(with_terrain.num_triangles(), s.num_triangles() + 48);
  EXPECT_LT(with_terrain.bounds().lo.y(), s.bounds().lo.y());  // the ground reaches y = -1
  EXPECT_EQ(with_terrain.objects.size(), s.objects.size());

  // Of the thesis' goal classes: bed, toilet and chair (the office chair and the armchair).
  const CategoryTable goals = CategoryTable::thesis_default();
  std::set<std::string> present;
  for (const SceneObject& o : s.objects)
    if (const GoalCategory* g = goals.goal_of_scene_category(o.category)) present.insert(g->name);
  EXPECT_EQ(present, (std::set<std::string>{"bed", "chair", "toilet"}));
}

TEST(NamePatterns, FzkHausDoorsAreLeftOutFilledOrKeptAndItsRoofIsNoFloor) {
  ASSERT_TRUE(fs::exists(kFzkHaus))
      << kFzkHaus << " missing: `make deps` installs assimp-testmodels";
  LoadOptions as;
  as.doors = DoorMode::AsModelled;
  std::vector<NamedElement> elements;
  as.named_elements = &elements;
  const Scene kept = load_scene(kFzkHaus, as);
  size_t doors = 0, door_triangles = 0;
  for (const NamedElement& e : elements)
    if (e.match.kind == NameKind::Door) ++doors, door_triangles += e.triangles;
  EXPECT_EQ(doors, 5u);  // the front and patio doors, three inner doors (IfcDoor)
  const Scene open = load_scene(kFzkHaus);  // DoorMode::Open, the default
  EXPECT_EQ(open.num_triangles() + door_triangles, kept.num_triangles());
  LoadOptions closed;
  closed.doors = DoorMode::Closed;
  const Scene filled = load_scene(kFzkHaus, closed);
  EXPECT_EQ(filled.num_triangles(), kept.num_triangles() + 12 * doors);  // a box per door
  EXPECT_EQ(filled.objects.size(), kept.objects.size());
  EXPECT_NO_THROW(filled.validate("filled"));
  // An IFC model draws its roof: the open sky is no floor (NavMesh leaves it out).
  EXPECT_FALSE(open.open_sky_walkable);

  EXPECT_EQ(door_mode_from_string("as-modelled"), DoorMode::AsModelled);
  EXPECT_EQ(door_mode_from_string("closed"), DoorMode::Closed);
  EXPECT_STREQ(to_string(DoorMode::Open), "open");
  try {
    door_mode_from_string("ajar");
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--doors: \"ajar\" is not one of"), std::string::npos);
  }
}

TEST(ListScenes, AFolderOfModelsWithoutSidecarsListsEachModelButSemanticMeshes) {
  ASSERT_TRUE(fs::exists(kFzkHaus))
      << kFzkHaus << " missing: `make deps` installs assimp-testmodels";
  const fs::path dir =
      fs::temp_directory_path() / ("beyond_test_models_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_symlink(kFzkHaus, dir / kFzkHaus.filename());
  Scene s = unit_triangles(2);
  s.id = "cabin";
  s.triangle_object.assign(s.num_triangles(), 0);
  save_scene(s, dir);  // cabin.glb + cabin.semantic.json
  fs::remove(dir / "cabin.semantic.json");
  fs::copy_file(dir / "cabin.glb", dir / "cabin.semantic.glb");  // an HM3D semantic mesh
  write_file_atomic(dir / "cabin_semantic.ply", "ply\n");        // an MP3D one
  write_file_atomic(dir / "notes.txt", "not a mesh\n");
  EXPECT_EQ(list_scenes(dir),
            (std::vector<fs::path>{dir / "AC14-FZK-Haus.ifc", dir / "cabin.glb"}));
  // A mesh with a sidecar makes the folder a dataset of annotated scenes: only those count.
  save_scene(s, dir / "annotated");
  fs::rename(dir / "annotated/cabin.glb", dir / "hut.glb");
  fs::rename(dir / "annotated/cabin.semantic.json", dir / "hut.semantic.json");
  EXPECT_EQ(list_scenes(dir), (std::vector<fs::path>{dir / "hut.glb"}));
  fs::remove_all(dir);
}
