// Sweet Home 3D furniture catalogues: the properties reader, a catalogue zip written here with
// libzip (entries, licence, classes, sizes), its models read from the archive and scaled to the
// catalogue's size, bad catalogues, and Debian's own catalogues when they are installed.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/scene/furniture.hpp>

#include <gtest/gtest.h>
#include <unistd.h>
#include <zip.h>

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
  fs::path d = fs::temp_directory_path() /
               ("beyond_test_furniture_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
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
