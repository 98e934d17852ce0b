// Sweet Home 3D furniture catalogues: the properties reader, a catalogue zip written here with
// libzip (entries, licence, classes, sizes), its models read from the archive and scaled to the
// catalogue's size, bad catalogues, and Debian's own catalogues when they are installed.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/scene/furniture.hpp>
#include <beyond/scene/procgen.hpp>

#include <gtest/gtest.h>

#include <unistd.h>
#include <zip.h>
#include "../common/cli.hpp"

#include <cmath>
#include <list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace beyond;

namespace {

fs::path furniture_temp_dir(const std::string& name) {
  return test::cli_work("beyond_test_furniture_" + name);
}

// A zip archive of (name, bytes) files, written with libzip.
void write_catalogue_zip(const fs::path& path,
                         const std::vector<std::pair<std::string, std::string>>& files) {
  int err = 0;
  zip_t* z = zip_open(path.string().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(z, nullptr) << "zip_open " << err;
  std::list<std::string> keep;  // libzip reads the buffers at zip_close
  for (const auto& [name, bytes] : files) {
    keep.push_back(bytes);
    zip_source_t* src = zip_source_buffer(z, keep.back().data(), keep.back().size(), 0);
    ASSERT_NE(src, nullptr);
    ASSERT_GE(zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8), 0) << zip_strerror(z);
  }
  ASSERT_EQ(zip_close(z), 0);
}

// A tetrahedron with its corners at the origin and on the axes: x 2, y 1, z 4 (an OBJ that names
// its MTL, which is beside it in the archive).
const char* kFurnitureTetraObj =
    "mtllib tetra.mtl\n"
    "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 4\n"
    "vn 1 0 0\n"
    "usemtl wood\n"
    "f 1//1 3//1 2//1\nf 1//1 2//1 4//1\nf 1//1 4//1 3//1\nf 2//1 3//1 4//1\n";
const char* kFurnitureTetraMtl = "newmtl wood\nKd 0.6 0.4 0.2\n";

std::string furniture_properties() {
  // ISO-8859-1 text: the \xe9 byte is an e acute; \u20ac is the euro sign.
  return "# A test catalogue\n"
         "! another comment style\n"
         "id=Test#Catalogue\n"
         "name=Test catalogue\n"
         "version=1.0\n"
         "license=Creative Commons Attribution 3.0\n"
         "provider=beyond tests\n"
         "\n"
         "id#1=Test#toilet\n"
         "name#1=Toilets unit\n"
         "category#1=Bathroom\n"
         "tags#1=Test, WC ,  Lavatory\n"
         "model#1=/test/toilet/tetra.obj\n"
         "multiPartModel#1=true\n"
         "width#1=40\n"
         "depth#1=70\n"
         "height#1=80\n"
         "creator#1=Caf\xe9 \\u20ac\n"
         "\n"
         "id#2=Test#stand\n"
         "name#2 = TV stand\n"
         "model#2=test/stand/tetra.obj\n"
         "width#2=120\n"
         "depth#2=50\n"
         "height#2=60\n"
         "elevation#2=10\n"
         "modelRotation#2=0 0 1 \\\n"
         "    0 1 0 -1 0 0\n";
}

std::vector<std::pair<std::string, std::string>> furniture_files(const std::string& props) {
  return {{"PluginFurnitureCatalog.properties", props},
          {"test/toilet/tetra.obj", kFurnitureTetraObj},
          {"test/toilet/tetra.mtl", kFurnitureTetraMtl},
          {"test/stand/tetra.obj", kFurnitureTetraObj},
          {"test/stand/tetra.mtl", kFurnitureTetraMtl}};
}

bool has_vertex_near(const Scene& s, const Vec3f& want, float tol = 1e-4f) {
  for (const Vec3f& p : s.positions)
    if ((p - want).norm() < tol) return true;
  return false;
}

}  // namespace

TEST(Properties, FollowJavaPropertiesLoad) {
  const std::string text =
      "# comment\n"
      "   ! comment too\n"
      "\n"
      "a=1\n"
      "b : two words \n"
      "c three\n"
      "  d=continued \\\n"
      "      here\n"
      "e=even\\\\\n"
      "f=not continued\n"
      "g=tab\\there\\nnew\n"
      "key\\ with\\=signs=v\n"
      "h=caf\xe9\n"
      "i=\\u20ac \\uD83D\\uDE00\r\n"
      "j=\r"
      "k=last";
  const auto kv = parse_properties(text, "t.properties");
  const std::vector<std::pair<std::string, std::string>> want = {
      {"a", "1"},
      {"b", "two words "},
      {"c", "three"},
      {"d", "continued here"},
      {"e", "even\\"},
      {"f", "not continued"},
      {"g", "tab\there\nnew"},
      {"key with=signs", "v"},
      {"h", "caf\xc3\xa9"},
      {"i", "\xe2\x82\xac \xf0\x9f\x98\x80"},
      {"j", ""},
      {"k", "last"}};
  EXPECT_EQ(kv, want);
  try {
    parse_properties("a=1\nb=\\u12G4\n", "t.properties");
    FAIL() << "a malformed \\u escape was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.properties");
    EXPECT_EQ(e.field(), "line 2");
  }
}

TEST(Furniture, ReadsACatalogueAndScalesItsModelsToTheirStatedSize) {
  const fs::path dir = furniture_temp_dir("read");
  const fs::path file = dir / "test.sh3f";
  write_catalogue_zip(file, furniture_files(furniture_properties()));
  const FurnitureCatalog cat = FurnitureCatalog::read(file);
  EXPECT_EQ(cat.id, "Test#Catalogue");
  EXPECT_EQ(cat.name, "Test catalogue");
  EXPECT_EQ(cat.license, "Creative Commons Attribution 3.0");
  EXPECT_EQ(cat.content_hash.size(), 16u);
  EXPECT_EQ(FurnitureCatalog::read(file).content_hash, cat.content_hash);
  ASSERT_EQ(cat.entries.size(), 2u);

  const FurnitureEntry& toilet = cat.entries[0];
  EXPECT_EQ(toilet.index, 1);
  EXPECT_EQ(toilet.name, "Toilets unit");
  EXPECT_EQ(toilet.catalog_category, "Bathroom");
  EXPECT_EQ(toilet.tags, (std::vector<std::string>{"Test", "WC", "Lavatory"}));
  EXPECT_EQ(toilet.creator, "Caf\xc3\xa9 \xe2\x82\xac");
  EXPECT_EQ(toilet.model, "test/toilet/tetra.obj");
  EXPECT_TRUE(toilet.multi_part);
  EXPECT_DOUBLE_EQ(toilet.width, 0.4);
  EXPECT_DOUBLE_EQ(toilet.depth, 0.7);
  EXPECT_DOUBLE_EQ(toilet.height, 0.8);
  EXPECT_EQ(toilet.kind, NameKind::Object);
  EXPECT_EQ(toilet.category, "toilet");
  EXPECT_EQ(toilet.goal, "toilet");

  const FurnitureEntry& stand = cat.entries[1];
  EXPECT_EQ(stand.name, "TV stand");
  EXPECT_EQ(stand.goal, "");  // the head noun decides: a stand, not a tv
  EXPECT_DOUBLE_EQ(stand.elevation, 0.1);
  EXPECT_EQ(stand.model_rotation, (std::array<double, 9>{0, 0, 1, 0, 1, 0, -1, 0, 0}));

  // The toilet: the tetrahedron's (2, 1, 4) box scaled to 0.4 x 0.8 x 0.7, centred on x and z,
  // its base at y = 0.
  const Scene t = cat.load_model(toilet);
  EXPECT_EQ(t.id, "Test#toilet");
  ASSERT_EQ(t.triangles.size(), 4u);
  EXPECT_TRUE(has_vertex_near(t, {-0.2f, 0.f, -0.35f}));   // the origin corner
  EXPECT_TRUE(has_vertex_near(t, {0.2f, 0.f, -0.35f}));    // (2, 0, 0)
  EXPECT_TRUE(has_vertex_near(t, {-0.2f, 0.8f, -0.35f}));  // (0, 1, 0)
  EXPECT_TRUE(has_vertex_near(t, {-0.2f, 0.f, 0.35f}));    // (0, 0, 4)
  for (int32_t o : t.triangle_object) EXPECT_EQ(o, 0);
  ASSERT_FALSE(t.normals.empty());  // the OBJ's one normal, +x: a per-axis scale keeps it
  for (const Vec3f& n : t.normals) EXPECT_NEAR((n - Vec3f(1, 0, 0)).norm(), 0.f, 1e-5f);
  // Colours from the MTL's diffuse colour (the OBJ has no texture): Kd 0.6 0.4 0.2 is a display
  // (sRGB) colour, stored as linear light.
  ASSERT_EQ(t.colors.size(), t.positions.size());
  for (const Vec3f& c : t.colors)
    EXPECT_NEAR((c - Vec3f(0.3185468f, 0.1328683f, 0.0331048f)).norm(), 0.f, 1e-6f);

  // The stand: rotated first, (x, y, z) -> (z, y, -x), so the (2, 0, 0) corner goes to (0, 0,
  // -2), the low-x, low-z corner of a (4, 1, 2) box, then scaled to 1.2 x 0.6 x 0.5.
  const Scene s = cat.load_model(stand);
  EXPECT_TRUE(has_vertex_near(s, {-0.6f, 0.f, -0.25f}));  // from (2, 0, 0)
  EXPECT_TRUE(has_vertex_near(s, {0.6f, 0.f, 0.25f}));    // from (0, 0, 4)
  EXPECT_TRUE(has_vertex_near(s, {-0.6f, 0.6f, 0.25f}));  // from (0, 1, 0)
  // +x rotated: (x, y, z) -> (z, y, -x) takes it to -z.
  ASSERT_FALSE(s.normals.empty());
  for (const Vec3f& n : s.normals) EXPECT_NEAR((n - Vec3f(0, 0, -1)).norm(), 0.f, 1e-5f);
  fs::remove_all(dir);
}

TEST(Furniture, VertexColoursComeFromTheMaterialsTextureInTheArchive) {
  // A quad on a 2 x 2 texture (a PPM, which OpenCV decodes; rows top to bottom: red, green /
  // dark blue, white), its corners at uv (0.25 | 0.75, 0.25 | 0.75): assimp's uv origin is the
  // bottom-left, so v = 0.75 is the top row. A second material names a texture that is not in
  // the archive and keeps its diffuse colour; a third names its texture by an absolute path of
  // the author's machine, found by its file name beside the model.
  const std::string obj =
      "mtllib quad.mtl\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\n"
      "vt 0.25 0.25\nvt 0.75 0.25\nvt 0.75 0.75\nvt 0.25 0.75\n"
      "usemtl tex\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
      "usemtl gone\nf 5/1 6/1 7/1\n"
      "usemtl abs\nf 5/3 6/3 7/3\n";
  const std::string mtl =
      "newmtl tex\nKd 1 1 1\nmap_Kd textures/four.ppm\n"
      "newmtl gone\nKd 0.25 0.5 1\nmap_Kd textures/missing.png\n"
      "newmtl abs\nKd 0 0 0\nmap_Kd C:\\Users\\someone\\four.ppm\n";
  std::string ppm = "P6\n2 2\n255\n";
  ppm += std::string("\xff\x00\x00\x00\xff\x00\x00\x00\x80\xff\xff\xff", 12);
  const std::string props =
      "id=T\nname=T\nlicense=CC0\n"
      "id#1=T#q\nname#1=Chair\nmodel#1=q/quad.obj\nwidth#1=300\ndepth#1=10\nheight#1=100\n";
  const fs::path dir = furniture_temp_dir("texture");
  write_catalogue_zip(dir / "t.sh3f", {{"PluginFurnitureCatalog.properties", props},
                                       {"q/quad.obj", obj},
                                       {"q/quad.mtl", mtl},
                                       {"q/textures/four.ppm", ppm},
                                       {"q/four.ppm", ppm}});
  const FurnitureCatalog cat = FurnitureCatalog::read(dir / "t.sh3f");
  const Scene s = cat.load_model(cat.entries.at(0));
  ASSERT_EQ(s.colors.size(), s.positions.size());
  ASSERT_EQ(s.triangles.size(), 4u);
  // After centring x spans [-1.5, 1.5] (the OBJ's 0..3); sRGB 128 is linear 0.2158605.
  const Vec3f red(1, 0, 0), green(0, 1, 0), blue(0, 0, 0.2158605f), white(1, 1, 1);
  std::set<int> corners_seen;
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(s.triangles[static_cast<size_t>(t)][k]);
      const bool left = s.positions[v].x()<-1.f, top = s.positions[v].y()> 0.5f;
      const Vec3f want = top ? (left ? red : green) : (left ? blue : white);
      EXPECT_NEAR((s.colors[v] - want).norm(), 0.f, 1e-5f) << "vertex " << v;
      corners_seen.insert(2 * top + left);
    }
  EXPECT_EQ(corners_seen.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    const auto gone = static_cast<size_t>(s.triangles[2][k]);
    EXPECT_NEAR((s.colors[gone] - Vec3f(0.0508761f, 0.2140411f, 1.f)).norm(), 0.f, 1e-6f);
    const auto abs = static_cast<size_t>(s.triangles[3][k]);  // uv (0.75, 0.75): top right
    EXPECT_NEAR((s.colors[abs] - green).norm(), 0.f, 1e-6f);
  }
  fs::remove_all(dir);
}

TEST(Furniture, BadCataloguesAreInputErrorsNamingTheFileAndTheField) {
  const fs::path dir = furniture_temp_dir("bad");
  auto expect_error = [](const fs::path& f, const std::string& field_part) {
    try {
      FurnitureCatalog::read(f);
      ADD_FAILURE() << f << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(e.file().find(f.filename().string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field_part), std::string::npos) << e.what();
    }
  };
  write_file_atomic(dir / "text.sh3f", "not a zip archive\n");
  expect_error(dir / "text.sh3f", "zip");
  expect_error(dir / "missing.sh3f", "not found");
  write_catalogue_zip(dir / "empty.sh3f", {{"README", "no catalogue here"}});
  expect_error(dir / "empty.sh3f", "PluginFurnitureCatalog.properties");
  std::string props = furniture_properties();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string p = props;
    p.replace(p.find(from), from.size(), to);
    return p;
  };
  write_catalogue_zip(dir / "nomodel.sh3f", furniture_files(replaced("model#2=test/stand/tetra.obj",
                                                                     "model#2=test/gone.obj")));
  expect_error(dir / "nomodel.sh3f", "model#2");
  write_catalogue_zip(dir / "size.sh3f", furniture_files(replaced("width#1=40", "width#1=-40")));
  expect_error(dir / "size.sh3f", "width#1");
  write_catalogue_zip(dir / "rot.sh3f",
                      furniture_files(replaced("    0 1 0 -1 0 0", "    0 1 0 -1 0")));
  expect_error(dir / "rot.sh3f", "modelRotation#2");
  // A model assimp cannot read.
  auto files = furniture_files(props);
  files[1].second = "this is not an OBJ file at all\n";
  write_catalogue_zip(dir / "garbage.sh3f", files);
  const FurnitureCatalog cat = FurnitureCatalog::read(dir / "garbage.sh3f");
  EXPECT_THROW(cat.load_model(cat.entries[0]), InputError);
  fs::remove_all(dir);
}

TEST(Furniture, ListsTheCataloguesOfAFolderInOrder) {
  const fs::path dir = furniture_temp_dir("list");
  EXPECT_THROW(list_furniture_catalogues(dir), InputError);  // none there
  EXPECT_THROW(list_furniture_catalogues(dir / "nope"), InputError);
  write_catalogue_zip(dir / "b.sh3f", furniture_files(furniture_properties()));
  write_catalogue_zip(dir / "a.sh3f", furniture_files(furniture_properties()));
  write_file_atomic(dir / "notes.txt", "not a catalogue");
  EXPECT_EQ(list_furniture_catalogues(dir),
            (std::vector<fs::path>{dir / "a.sh3f", dir / "b.sh3f"}));
  EXPECT_EQ(list_furniture_catalogues(dir / "b.sh3f"), std::vector<fs::path>{dir / "b.sh3f"});
  fs::remove_all(dir);
}

TEST(Furniture, DebiansCataloguesHoldEveryGoalClassAndTheirModelsLoad) {
  // Real data: Debian's sweethome3d-furniture (make deps installs it).
  const fs::path dir = default_furniture_dir();
  ASSERT_FALSE(dir.empty()) << "sweethome3d-furniture is not installed (make deps installs it)";
  std::map<std::string, int> per_class;
  size_t entries = 0;
  std::set<std::string> loaded;
  for (const fs::path& f : list_furniture_catalogues(dir)) {
    const FurnitureCatalog cat = FurnitureCatalog::read(f);
    EXPECT_FALSE(cat.license.empty()) << f;
    EXPECT_FALSE(cat.entries.empty()) << f;
    entries += cat.entries.size();
    for (const FurnitureEntry& e : cat.entries) {
      if (e.goal.empty()) continue;
      ++per_class[e.goal];
      // The first model of each goal class loads, within its stated size.
      if (loaded.count(e.goal)) continue;
      const Scene s = cat.load_model(e);
      ASSERT_GT(s.triangles.size(), 0u) << e.id;
      Vec3f lo = Vec3f::Constant(1e30f), hi = Vec3f::Constant(-1e30f);
      for (const Vec3f& p : s.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      EXPECT_NEAR(hi.x() - lo.x(), e.width, 1e-3) << e.id;
      EXPECT_NEAR(hi.y() - lo.y(), e.height, 1e-3) << e.id;
      EXPECT_NEAR(hi.z() - lo.z(), e.depth, 1e-3) << e.id;
      EXPECT_NEAR(lo.y(), 0.f, 1e-4f) << e.id;
      loaded.insert(e.goal);
    }
  }
  EXPECT_GT(entries, 500u);
  for (const char* goal :
       {"chair", "couch", "bed", "toilet", "tv", "refrigerator", "potted plant", "dining table"})
    EXPECT_GT(per_class[goal], 0) << goal << " has no model in Debian's catalogues";
}

namespace {

// A wedge in [0, 1]^3, tall at z = 0 and low at z = 1: after load_model its tall back is at -z,
// its front (the side a user faces, Sweet Home 3D's and the shapes' convention) at +z. 8
// triangles; `extra` appends a tetrahedron (4 more) to make a heavier model.
std::string wedge_obj(bool extra) {
  std::string o =
      "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\n"
      "f 1 2 3\nf 1 3 4\n"   // bottom
      "f 1 5 6\nf 1 6 2\n"   // back
      "f 4 3 6\nf 4 6 5\n"   // slope
      "f 1 4 5\nf 2 6 3\n";  // sides
  if (extra)
    o += "v 0.4 0 0.4\nv 0.6 0 0.4\nv 0.4 0.2 0.4\nv 0.4 0 0.6\nf 7 9 8\nf 7 8 10\nf 7 10 9\nf 8 9 "
         "10\n";
  return o;
}

// Chairs, couches, lamps (8 triangles each) and beds (12) as wedges.
fs::path write_wedge_catalogue(const fs::path& dir) {
  const std::string props =
      "id=Wedges\nname=Wedges\nlicense=Public domain\n"
      "id#1=W#chair\nname#1=Chair\ncreator#1=Someone\nmodel#1=w/wedge.obj\n"
      "width#1=45\ndepth#1=45\nheight#1=90\n"
      "id#2=W#couch\nname#2=Sofa\nmodel#2=w/wedge.obj\nwidth#2=200\ndepth#2=90\nheight#2=85\n"
      "id#3=W#bed\nname#3=Bed\nmodel#3=w/heavy.obj\nwidth#3=160\ndepth#3=210\nheight#3=90\n"
      "id#4=W#lamp\nname#4=Lamp\nmodel#4=w/wedge.obj\nwidth#4=30\ndepth#4=30\nheight#4=60\n";
  const fs::path f = dir / "wedges.sh3f";
  write_catalogue_zip(f, {{"PluginFurnitureCatalog.properties", props},
                          {"w/wedge.obj", wedge_obj(false)},
                          {"w/heavy.obj", wedge_obj(true)}});
  return f;
}

std::map<int, std::vector<size_t>> triangles_by_object(const Scene& s) {
  std::map<int, std::vector<size_t>> out;
  for (size_t t = 0; t < s.triangles.size(); ++t) out[s.triangle_object[t]].push_back(t);
  return out;
}

// Where an object's tall part is: the mean (x, z) of its vertices above 90 % of its height,
// relative to its box centre.
Vec2f tall_side(const Scene& s, const std::vector<size_t>& tris, const Aabb& box) {
  const float cut = box.lo.y() + 0.9f * (box.hi.y() - box.lo.y());
  std::set<int> tall;  // each vertex once, however many triangles share it
  for (size_t t : tris)
    for (int k = 0; k < 3; ++k)
      if (s.positions[static_cast<size_t>(s.triangles[t][k])].y() >= cut)
        tall.insert(s.triangles[t][k]);
  Vec2f sum = Vec2f::Zero();
  for (int v : tall)
    sum += Vec2f(s.positions[static_cast<size_t>(v)].x(), s.positions[static_cast<size_t>(v)].z());
  const auto n = tall.size();
  if (n == 0) return Vec2f::Zero();
  return sum / static_cast<float>(n) -
         Vec2f(0.5f * (box.lo.x() + box.hi.x()), 0.5f * (box.lo.z() + box.hi.z()));
}

}  // namespace

TEST(FurnishedHouse, GoalObjectsBecomeRealModelsInTheSamePlaceFacingTheSameWay) {
  const fs::path dir = furniture_temp_dir("house");
  FurnitureLibrary::Options opt;
  opt.max_triangles = 10;  // the 12-triangle bed model is left out
  const FurnitureLibrary lib = FurnitureLibrary::open({write_wedge_catalogue(dir)}, opt);
  ASSERT_EQ(lib.models_of("chair").size(), 1u);
  ASSERT_EQ(lib.models_of("couch").size(), 1u);
  ASSERT_EQ(lib.models_of("bed").size(), 1u);
  EXPECT_TRUE(lib.models_of("toilet").empty());

  const uint64_t seed = 7;
  const Scene plain = generate_house("h", seed);
  std::vector<FurnitureCredit> credits;
  const Scene real = generate_house("h", seed, {}, lib, &credits);

  // The same house: rooms, doors and objects (ids, names, categories, rooms, boxes).
  ASSERT_EQ(real.objects.size(), plain.objects.size());
  EXPECT_EQ(real.rooms.size(), plain.rooms.size());
  EXPECT_EQ(real.doors.size(), plain.doors.size());
  const auto plain_tris = triangles_by_object(plain), real_tris = triangles_by_object(real);
  EXPECT_EQ(real_tris.at(0).size(), plain_tris.at(0).size());  // structure untouched
  std::map<std::string, int> placed;
  size_t next_credit = 0;
  for (size_t i = 0; i < plain.objects.size(); ++i) {
    const SceneObject &a = plain.objects[i], &b = real.objects[i];
    ASSERT_EQ(b.id, a.id);
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.category, a.category);
    EXPECT_EQ(b.room_id, a.room_id);
    for (int k = 0; k < 3; ++k) {  // a model fills the object's box exactly
      EXPECT_NEAR(b.box.lo[k], a.box.lo[k], 2e-3f) << a.name;
      EXPECT_NEAR(b.box.hi[k], a.box.hi[k], 2e-3f) << a.name;
    }
    // Every chair and couch is a wedge; a lamp is one where the lamp wedge fits it (a floor
    // lamp is more than 0.85 in |ln stretch| from it), a distractor with a model of its kind.
    const bool credited = next_credit < credits.size() && credits[next_credit].object_id == b.id;
    if (a.category == "chair" || a.category == "couch") {
      EXPECT_TRUE(credited) << a.name;
    }
    const size_t n = real_tris.at(b.id).size();
    if (!credited) {
      EXPECT_EQ(n, plain_tris.at(a.id).size()) << a.name << " keeps its boxes";
      continue;
    }
    EXPECT_EQ(n, 8u) << a.name << " is the wedge";
    ++placed[a.category];
    const FurnitureCredit& c = credits[next_credit++];
    EXPECT_EQ(c.object, b.name);
    ASSERT_TRUE(a.category == "chair" || a.category == "couch" || a.category == "lamp") << a.name;
    EXPECT_EQ(c.model, "W#" + a.category);
    EXPECT_EQ(c.license, "Public domain");
    EXPECT_EQ(c.catalogue, "Wedges");
    if (a.category == "chair") {
      EXPECT_EQ(c.creator, "Someone");
    }
    // Turned like the boxes it replaces: the wedge's tall back is where the chair's backrest
    // (or the couch's back) was (stools, with no back, say nothing).
    const Vec2f was = tall_side(plain, plain_tris.at(a.id), a.box);
    if (was.norm() < 0.05f) continue;
    const Vec2f now = tall_side(real, real_tris.at(b.id), b.box);
    EXPECT_GT(was.normalized().dot(now.normalized()), 0.9f) << a.name;
  }
  EXPECT_EQ(next_credit, credits.size());
  EXPECT_GT(placed["chair"], 0);
  EXPECT_GT(placed["couch"], 0);
  EXPECT_GT(placed["lamp"], 0);
  // Every normal of the house is a unit vector, and a model's (made from its faces: the wedge's
  // OBJ has none) points out of it after the per-axis scale and the turn.
  ASSERT_EQ(real.normals.size(), real.positions.size());
  for (const Vec3f& n : real.normals) ASSERT_NEAR(n.norm(), 1.f, 1e-4f);
  for (const SceneObject& o : real.objects) {
    if (o.category != "chair" && o.category != "couch" && o.category != "lamp") continue;
    if (real_tris.at(o.id).size() != 8u) continue;  // a lamp that kept its boxes
    // The mean of the wedge's corners is inside it, and the wedge is convex: each face, and each
    // vertex normal (a positive sum of its faces' normals), points away from it.
    std::set<int> corners;
    for (size_t t : real_tris.at(o.id))
      for (int k = 0; k < 3; ++k) corners.insert(real.triangles[t][k]);
    Vec3f inside = Vec3f::Zero();
    for (int v : corners) inside += real.positions[static_cast<size_t>(v)];
    inside /= static_cast<float>(corners.size());
    for (size_t t : real_tris.at(o.id)) {
      const Vec3i& tri = real.triangles[t];
      const Vec3f& a = real.positions[static_cast<size_t>(tri[0])];
      const Vec3f face = (real.positions[static_cast<size_t>(tri[1])] - a)
                             .cross(real.positions[static_cast<size_t>(tri[2])] - a);
      EXPECT_GT(face.dot(a - inside), 0.f) << o.name << ": a face looks into the wedge";
    }
    for (int v : corners) {
      const auto i = static_cast<size_t>(v);
      EXPECT_GT(real.normals[i].dot(real.positions[i] - inside), 0.f) << o.name << " vertex " << v;
    }
  }
  const auto skipped = lib.skipped();
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].first, "W#bed");
  EXPECT_NE(skipped[0].second.find("12 triangles"), std::string::npos) << skipped[0].second;

  // Deterministic, and the library's hash names what the house depends on.
  const Scene again = generate_house("h", seed, {}, lib, nullptr);
  EXPECT_EQ(again.positions, real.positions);
  EXPECT_EQ(again.colors, real.colors);
  EXPECT_EQ(again.triangles, real.triangles);
  EXPECT_EQ(lib.hash(), FurnitureLibrary::open({dir / "wedges.sh3f"}, opt).hash());
  FurnitureLibrary::Options other = opt;
  other.max_triangles = 20;
  EXPECT_NE(lib.hash(), FurnitureLibrary::open({dir / "wedges.sh3f"}, other).hash());

  // With no stretch allowed no model fits any object: the house is exactly the one without.
  other = opt;
  other.max_stretch = 0.0;
  const FurnitureLibrary strict = FurnitureLibrary::open({dir / "wedges.sh3f"}, other);
  EXPECT_NE(strict.hash(), lib.hash());
  const Scene boxes = generate_house("h", seed, {}, strict, &credits);
  EXPECT_TRUE(credits.empty());
  EXPECT_EQ(boxes.positions, plain.positions);
  EXPECT_EQ(boxes.normals, plain.normals);
  EXPECT_EQ(boxes.colors, plain.colors);
  EXPECT_EQ(boxes.triangles, plain.triangles);
  EXPECT_EQ(boxes.triangle_object, plain.triangle_object);
  fs::remove_all(dir);
}

TEST(FurnishedHouse, DebiansModelsFurnishEveryGoalClass) {
  const fs::path dir = default_furniture_dir();
  ASSERT_FALSE(dir.empty()) << "sweethome3d-furniture is not installed (make deps installs it)";
  const FurnitureLibrary lib = FurnitureLibrary::open({dir}, {});
  std::vector<FurnitureCredit> credits;
  const Scene plain = generate_house("h", 3);
  const Scene real = generate_house("h", 3, {}, lib, &credits);
  const auto plain_tris = triangles_by_object(plain), real_tris = triangles_by_object(real);
  std::set<int> credited;
  std::map<std::string, int> credited_category;
  for (const FurnitureCredit& c : credits) {
    credited.insert(c.object_id);
    ++credited_category[real.object(c.object_id)->category];
    EXPECT_FALSE(c.license.empty()) << c.model;
    EXPECT_LE(real_tris.at(c.object_id).size(), lib.options().max_triangles) << c.model;
  }
  int goal_objects = 0, facing = 0, facing_ok = 0;
  for (const SceneObject& o : real.objects) {
    const std::set<std::string> goals = {"chair", "couch",        "bed",          "toilet",
                                         "tv",    "refrigerator", "potted plant", "dining table"};
    if (!goals.count(o.category)) continue;
    ++goal_objects;
    EXPECT_TRUE(credited.count(o.id)) << o.name << " is still boxes";
    if (o.category != "chair" && o.category != "couch") continue;
    const SceneObject& p = *plain.object(o.id);
    const Vec2f was = tall_side(plain, plain_tris.at(o.id), p.box);
    if (was.norm() < 0.05f) continue;
    ++facing;
    facing_ok +=
        was.normalized().dot(tall_side(real, real_tris.at(o.id), o.box).normalized()) > 0.f;
  }
  EXPECT_GT(goal_objects, 10);
  // Distractors with models of their kind are real too; pictures and mirrors never are.
  EXPECT_GT(static_cast<int>(credits.size()), goal_objects);
  EXPECT_GT(credited_category["lamp"] + credited_category["sink"] + credited_category["cabinet"],
            0);
  EXPECT_EQ(credited_category["picture"] + credited_category["mirror"], 0);
  // Most of these OBJs have no normals of their own: the house has a unit normal everywhere.
  ASSERT_EQ(real.normals.size(), real.positions.size());
  for (const Vec3f& n : real.normals) ASSERT_NEAR(n.norm(), 1.f, 1e-4f);
  // Sweet Home 3D models face +z as the shapes do: seats have their backs where the boxes had.
  EXPECT_GT(facing, 5);
  EXPECT_EQ(facing_ok, facing);
}
