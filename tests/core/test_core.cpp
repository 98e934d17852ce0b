#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/rng.hpp>
#include <beyond/core/text.hpp>

#include <gtest/gtest.h>

#include <set>

using namespace beyond;

namespace {
fs::path temp_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("beyond_test_core_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(Rng, SameSeedSameSequenceAndKnownValues) {
  Rng a(42), b(42), c(43);
  std::vector<uint64_t> va, vb, vc;
  for (int i = 0; i < 100; ++i) {
    va.push_back(a.next_u64());
    vb.push_back(b.next_u64());
    vc.push_back(c.next_u64());
  }
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
  // The generator is our own: these values are the same on every platform and compiler.
  uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xe220a8397b1dcdafULL);
}

TEST(Rng, UniformAndBelowStayInRangeAndCoverIt) {
  Rng r(7);
  std::set<uint64_t> seen;
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const uint64_t k = r.below(6);
    ASSERT_LT(k, 6u);
    seen.insert(k);
    const int64_t x = r.range(-2, 2);
    ASSERT_GE(x, -2);
    ASSERT_LE(x, 2);
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(Rng, NormalHasUnitMoments) {
  Rng r(11);
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sq += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.02);
}

TEST(Rng, DerivedSeedsDifferByLabel) {
  EXPECT_NE(derive_seed(1, "ep-1"), derive_seed(1, "ep-2"));
  EXPECT_NE(derive_seed(1, "ep-1"), derive_seed(2, "ep-1"));
  EXPECT_EQ(derive_seed(1, "ep-1"), derive_seed(1, "ep-1"));
}

// Run fingerprints, navmesh cache names and HM3D colours are written with it: a changed format
// would orphan every cached navmesh and make --resume refuse finished runs.
TEST(Text, HexDigitsKeepLeadingZerosAndCase) {
  EXPECT_EQ(hex_digits(0), "0000000000000000");
  EXPECT_EQ(hex_digits(0xcbf29ce484222325ULL), "cbf29ce484222325");
  EXPECT_EQ(hex_digits(~0ULL), "ffffffffffffffff");
  EXPECT_EQ(hex_digits(0x00a1b2, 6, true), "00A1B2");
  EXPECT_EQ(hex_digits(0x1234567, 6, true), "234567");  // the low 6 digits only
}

TEST(Io, GzipRoundTripAndDeterministic) {
  std::string text(100000, 'a');
  for (size_t i = 0; i < text.size(); i += 7) text[i] = static_cast<char>('a' + i % 26);
  const std::string z1 = gzip_compress(text), z2 = gzip_compress(text);
  EXPECT_EQ(z1, z2);
  EXPECT_LT(z1.size(), text.size());
  EXPECT_EQ(gzip_decompress(z1, "mem"), text);
}

TEST(Io, TruncatedGzipIsAnInputError) {
  const std::string z = gzip_compress(std::string(50000, 'x') + "tail");
  const std::string cut = z.substr(0, z.size() / 2);
  EXPECT_THROW(gzip_decompress(cut, "cut.gz"), InputError);
}

TEST(Io, JsonGzRoundTripAndAtomicWrite) {
  const fs::path d = temp_dir("json");
  json j = {{"a", 1}, {"b", {1.5, 2.5}}, {"s", "x"}};
  write_json(d / "x.json.gz", j);
  EXPECT_EQ(read_json(d / "x.json.gz"), j);
  write_json(d / "sub" / "y.json", j);
  EXPECT_EQ(read_json(d / "sub" / "y.json"), j);
  // no temporary left behind
  for (const auto& e : fs::recursive_directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Io, ErrorsNameTheFile) {
  const fs::path d = temp_dir("errors");
  try {
    read_json(d / "missing.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos);
  }
  write_file_atomic(d / "bad.json", "{\"a\": [1, 2");
  try {
    read_json(d / "bad.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

TEST(JsonField, NamesFieldPathOnErrors) {
  const json j = json::parse(R"({"ep": [{"pos": [1, null, 3]}], "n": "x"})");
  JsonField root(j, "f.json");
  try {
    root["ep"][0]["pos"].as_vec3();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "f.json");
    EXPECT_EQ(e.field(), "ep[0].pos");
  }
  EXPECT_THROW(root["missing"], InputError);
  EXPECT_THROW(root["n"].as_double(), InputError);
  EXPECT_EQ(root.get_or<int>("absent", 5), 5);
}
