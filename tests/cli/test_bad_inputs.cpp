// The bad-input corpus (tests/bad_inputs/cases.json, files in tests/bad_inputs/files/, made by
// tests/bad_inputs/make_files.py): every case runs through the binary and must exit 2 with one
// line on stderr that names the file (and the field, where the case lists it), and write nothing
// under its output path.
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include <algorithm>

#include "../common/cli.hpp"

using namespace beyond;
using namespace beyond::test;

namespace {

std::string replaced(std::string s, const std::string& key, const std::string& value) {
  for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
    s.replace(at, key.size(), value);
  return s;
}

}  // namespace

TEST(BadInputs, EveryCaseExitsTwoWithOneLineNamingTheFileAndWritesNothing) {
  const fs::path src = fs::path(BEYOND_SOURCE_DIR) / "tests" / "bad_inputs";
  const json cases = read_json(src / "cases.json");
  ASSERT_GE(cases.size(), 40u);
  // A valid base the cases break one thing of: a generated house, its episodes, a finished run.
  const fs::path base = cli_work("beyond_bad_inputs_base");
  ASSERT_TRUE(make_small_episode_set(base));
  ASSERT_EQ(
      run_beyond("-q eval --episodes " + (base / "episodes/set0").string() +
                     " --pipeline random --out " + (base / "run").string() + " --scenes-dir " +
                     (base / "datasets").string() + " --cache " + (base / "cache").string(),
                 base)
          .rc,
      0);
  int i = 0;
  for (const json& c : cases) {
    const std::string name = c.at("name").get<std::string>();
    SCOPED_TRACE(name);
    const fs::path work = cli_work("beyond_bad_input_" + std::to_string(i++));
    const std::string setup = c.value("setup", "");
    if (setup == "dir") fs::create_directories(work / "dir.json.gz");
    if (setup == "badrun") {  // a garbage line between valid ones
      fs::copy(base / "run", work / "badrun", fs::copy_options::recursive);
      const std::string lines = read_file(base / "run" / "results.jsonl");
      const size_t cut = lines.find('\n', lines.find('\n') + 1) + 1;
      write_file_atomic(work / "badrun" / "results.jsonl",
                        lines.substr(0, cut) + "this is not a result line\n" + lines.substr(cut));
    }
    if (setup == "bad_sidecar") {
      fs::create_directories(work / "scene");
      fs::copy(base / "datasets/demo/house_00.glb", work / "scene/house_00.glb");
      write_file_atomic(work / "scene/house_00.semantic.json", R"({"objects": "none"})");
    }
    const fs::path out = work / "out";
    std::string args = c.at("args").get<std::string>();
    args = replaced(args, "{files}", (src / "files").string());
    args = replaced(args, "{base}", base.string());
    args = replaced(args, "{work}", work.string());
    args = replaced(args, "{out}", out.string());
    args = replaced(args, "{fixtures}", BEYOND_FIXTURES);
    const fs::path run = work / "cli";
    fs::create_directories(run);
    const CliResult r = run_beyond("-q " + args, run);
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const auto& n : c.at("names")) {
      const std::string want = n.get<std::string>();
      EXPECT_NE(r.err.find(want), std::string::npos) << "expected \"" << want << "\" in: " << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "something was written under " << out;
    EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
    fs::remove_all(work);
  }
  fs::remove_all(base);
}
