// The preset options: --body (navmesh, scene-stats) and --sensor / --image (render), and their
// deprecated forms (--agent; render's old --sensor depth|semantic|rgb), which still work and print
// one warning line each.
#include <beyond/core/error.hpp>
#include <beyond/core/io.hpp>

#include <gtest/gtest.h>

#include "../common/cli.hpp"

using namespace beyond;

namespace {

using test::CliResult;

const fs::path& work() {
  static const fs::path d = test::cli_work("beyond_cli_presets");
  return d;
}

CliResult run(const std::string& args) {
  return test::run_beyond(args, work());
}

/// One generated house, made once.
const std::string& scene() {
  static const std::string s = [] {
    const fs::path dir = work() / "scenes";
    const CliResult r = run("-q gen-scenes --out " + dir.string() + " --count 1 --seed 3");
    EXPECT_EQ(r.rc, 0) << r.err;
    return (dir / "house_00.glb").string();
  }();
  return s;
}

const std::string kAgentBody = "warning: --agent is deprecated; use --body\n";
const std::string kAgentSensor = "warning: --agent is deprecated; use --sensor\n";

}  // namespace

TEST(CliPresets, NavmeshBodyAndDeprecatedAgent) {
  const std::string base = "navmesh --json --scene " + scene();
  const CliResult body = run(base + " --body locobot");
  ASSERT_EQ(body.rc, 0) << body.err;
  EXPECT_EQ(body.err, "");
  const CliResult agent = run(base + " --agent locobot");
  ASSERT_EQ(agent.rc, 0) << agent.err;
  EXPECT_EQ(agent.err, kAgentBody);
  const json a = json::parse(body.out), b = json::parse(agent.out);
  EXPECT_EQ(a["agent"]["name"], "locobot");
  for (const char* key : {"agent", "settings", "polygons", "vertices", "area_m2", "islands"})
    EXPECT_EQ(a[key], b[key]) << key;
  // The default body, and the warning silenced by -q.
  EXPECT_EQ(json::parse(run(base).out)["agent"]["name"], "habitat-mp3d-2020");
  const CliResult quiet = run("-q " + base + " --agent locobot");
  EXPECT_EQ(quiet.rc, 0);
  EXPECT_EQ(quiet.err, "");
  // Both names at once, or an unknown preset: usage errors.
  const CliResult both = run(base + " --agent locobot --body locobot");
  EXPECT_EQ(both.rc, kExitBadInput);
  EXPECT_NE(both.err.find("--body"), std::string::npos) << both.err;
  const CliResult bad = run(base + " --body turtlebot");
  EXPECT_EQ(bad.rc, kExitBadInput);
  EXPECT_NE(bad.err.find("turtlebot"), std::string::npos) << bad.err;
  EXPECT_NE(run("navmesh --help").out.find("--body"), std::string::npos);
}

TEST(CliPresets, SceneStatsBodyAndDeprecatedAgent) {
  const std::string base =
      "scene-stats --json --scenes " + scene() + " --cache " + (work() / "cache").string();
  const CliResult body = run(base + " --body vribot");
  ASSERT_EQ(body.rc, 0) << body.err;
  EXPECT_EQ(body.err, "");
  const CliResult agent = run(base + " --agent vribot");
  ASSERT_EQ(agent.rc, 0) << agent.err;
  EXPECT_EQ(agent.err, kAgentBody);
  EXPECT_EQ(agent.out, body.out);
  EXPECT_EQ(json::parse(body.out)["scenes"][0]["navigation_complexity"]["agent"], "vribot");
  EXPECT_EQ(run(base + " --agent vribot --body vribot").rc, kExitBadInput);
}

TEST(CliPresets, RenderSensorImageAndDeprecatedForms) {
  const fs::path png = work() / "frame.png";
  const std::string base = "render --scene " + scene() + " --pose 2,0,3,90 --out " + png.string();
  const CliResult now = run(base + " --sensor fast --image semantic");
  ASSERT_EQ(now.rc, 0) << now.err;
  EXPECT_EQ(now.err, "");
  EXPECT_NE(now.out.find("sensor     semantic 128x128 (preset fast"), std::string::npos) << now.out;
  const std::string bytes = read_file(png);

  // The old spelling: --agent PRESET --sensor IMAGE; same output, one warning per old option.
  const CliResult old = run(base + " --agent fast --sensor semantic");
  ASSERT_EQ(old.rc, 0) << old.err;
  EXPECT_EQ(old.out, now.out);
  EXPECT_EQ(read_file(png), bytes);
  EXPECT_EQ(old.err,
            "warning: --sensor semantic is deprecated (--sensor is the sensor preset); use "
            "--image semantic\n" +
                kAgentSensor);
  const CliResult agent = run(base + " --agent fast --image semantic");
  ASSERT_EQ(agent.rc, 0) << agent.err;
  EXPECT_EQ(agent.out, now.out);
  EXPECT_EQ(agent.err, kAgentSensor);

  // Defaults: the habitat-mp3d-2020 sensor, a depth image; the old --sensor depth alone.
  const CliResult dflt = run(base);
  ASSERT_EQ(dflt.rc, 0) << dflt.err;
  EXPECT_NE(dflt.out.find("sensor     depth 640x480 (preset habitat-mp3d-2020"), std::string::npos)
      << dflt.out;
  const CliResult depth = run(base + " --sensor depth");
  ASSERT_EQ(depth.rc, 0) << depth.err;
  EXPECT_EQ(depth.out, dflt.out);
  EXPECT_NE(depth.err.find("use --image depth"), std::string::npos) << depth.err;
  EXPECT_EQ(run(base + " --sensor vribot --image rgb").rc, 0);

  // Unknown values and clashing old and new forms are usage errors.
  const CliResult sonar = run(base + " --sensor sonar");
  EXPECT_EQ(sonar.rc, kExitBadInput);
  EXPECT_NE(sonar.err.find("unknown sensor preset 'sonar'"), std::string::npos) << sonar.err;
  EXPECT_EQ(run(base + " --image sonar").rc, kExitBadInput);
  EXPECT_EQ(run(base + " --sensor semantic --image rgb").rc, kExitBadInput);
  EXPECT_EQ(run(base + " --agent fast --sensor vribot").rc, kExitBadInput);
  const std::string help = run("render --help").out;
  EXPECT_NE(help.find("--image"), std::string::npos) << help;
  EXPECT_NE(help.find("--sensor"), std::string::npos) << help;
}
