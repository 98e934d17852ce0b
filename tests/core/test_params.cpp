// ParamTable: one row per config field gives parsing with range checks, to_json, validate and
// describe, with one error format: `<file>: <prefix><key>: <what> (expected <range>)`.
#include <beyond/core/error.hpp>
#include <beyond/core/params.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

using namespace beyond;

namespace {

struct Cfg {
  double inflation = 0.5;
  std::optional<double> range;
  int cells = 4;
  bool enabled = true;
  std::string planner = "astar";
};

const ParamTable<Cfg>& table() {
  static const ParamTable<Cfg> t = [] {
    ParamTable<Cfg> p;
    p.number("inflation", &Cfg::inflation, 0.0, 1.0, "", "share of the radius")
        .optional_number("range", &Cfg::range, 0.0, 10.0, "m", "max range; null: unlimited", true)
        .integer("cells", &Cfg::cells, 1, 64, "cells", "window size")
        .boolean("enabled", &Cfg::enabled, "on or off")
        .choice("planner", &Cfg::planner, {"astar", "fmm"}, "global planner");
    return p;
  }();
  return t;
}

std::string error_of(const json& j, const std::string& prefix = "params.") {
  try {
    table().parse(j, "my.json", prefix);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "my.json");
    return e.what();
  }
  return "";
}

std::string validate_error(const Cfg& c) {
  try {
    table().validate(c, "cfg", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ParamTable, ParsesPartialObjectsOverDefaults) {
  const Cfg d = table().parse(json::object(), "my.json", "");
  EXPECT_EQ(d.inflation, 0.5);
  EXPECT_FALSE(d.range.has_value());
  EXPECT_EQ(d.cells, 4);
  EXPECT_TRUE(d.enabled);
  EXPECT_EQ(d.planner, "astar");

  const Cfg c = table().parse(
      json{{"inflation", 1}, {"range", 2.5}, {"cells", 64}, {"enabled", false}, {"planner", "fmm"}},
      "my.json", "");
  EXPECT_EQ(c.inflation, 1.0);
  EXPECT_EQ(*c.range, 2.5);
  EXPECT_EQ(c.cells, 64);
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.planner, "fmm");

  // Null unsets an optional number; an integral float is an integer; `defaults` is the base.
  Cfg base;
  base.range = 3.0;
  base.cells = 9;
  const Cfg r = table().parse(json{{"range", nullptr}, {"inflation", 0}}, "my.json", "", base);
  EXPECT_FALSE(r.range.has_value());
  EXPECT_EQ(r.cells, 9);
  EXPECT_EQ(r.inflation, 0.0);
  EXPECT_EQ(table().parse(json::parse(R"({"cells": 8.0})"), "my.json", "").cells, 8);
}

TEST(ParamTable, EveryErrorNamesFileKeyAndExpectedRange) {
  EXPECT_EQ(error_of({{"inflation", 1.5}}),
            "my.json: params.inflation: 1.5 is out of range (expected a number in [0, 1])");
  EXPECT_EQ(error_of({{"inflation", -1}}),
            "my.json: params.inflation: -1 is out of range (expected a number in [0, 1])");
  EXPECT_EQ(error_of({{"inflation", "0.5"}}),
            "my.json: params.inflation: \"0.5\" is not a number (expected a number in [0, 1])");
  EXPECT_EQ(error_of({{"inflation", nullptr}}),
            "my.json: params.inflation: null is not a number (expected a number in [0, 1])");
  EXPECT_EQ(error_of({{"range", 0}}),
            "my.json: params.range: 0 is out of range (expected a number in (0, 10])");
  EXPECT_EQ(error_of({{"range", 10.5}}),
            "my.json: params.range: 10.5 is out of range (expected a number in (0, 10])");
  EXPECT_EQ(error_of({{"cells", 2.5}}),
            "my.json: params.cells: 2.5 is not an integer (expected an integer in [1, 64])");
  EXPECT_EQ(error_of({{"cells", true}}),
            "my.json: params.cells: true is not an integer (expected an integer in [1, 64])");
  EXPECT_EQ(error_of({{"cells", 0}}),
            "my.json: params.cells: 0 is out of range (expected an integer in [1, 64])");
  EXPECT_EQ(error_of({{"cells", 65.0}}),
            "my.json: params.cells: 65 is out of range (expected an integer in [1, 64])");
  EXPECT_EQ(error_of({{"cells", std::numeric_limits<unsigned long long>::max()}}),
            "my.json: params.cells: 18446744073709551615 is out of range (expected an integer in "
            "[1, 64])");
  EXPECT_EQ(error_of({{"enabled", 1}}),
            "my.json: params.enabled: 1 is not a boolean (expected true or false)");
  EXPECT_EQ(error_of({{"planner", 3}}),
            "my.json: params.planner: 3 is not a string (expected one of: astar, fmm)");
  EXPECT_EQ(error_of({{"planner", "dijkstra"}}),
            "my.json: params.planner: \"dijkstra\" is not a known value (expected one of: astar, "
            "fmm)");
  EXPECT_EQ(error_of({{"inflaton", 0.5}}),
            "my.json: params.inflaton: unknown parameter (expected one of: inflation, range, "
            "cells, enabled, planner)");
  EXPECT_EQ(error_of(json::array({1, 2})),
            "my.json: params: [1,2] is not an object (expected an object with keys one of: "
            "inflation, range, cells, enabled, planner)");
  EXPECT_EQ(error_of(3, ""),
            "my.json: 3 is not an object (expected an object with keys one of: inflation, range, "
            "cells, enabled, planner)");
  // Long values are cut in the message.
  EXPECT_EQ(error_of({{"planner", std::string(60, 'x')}}),
            "my.json: params.planner: \"" + std::string(36, 'x') +
                "... is not a known value (expected one of: astar, fmm)");
}

TEST(ParamTable, ValidateChecksValuesSetInCode) {
  EXPECT_EQ(validate_error(Cfg{}), "");
  Cfg c;
  c.inflation = 2;
  EXPECT_EQ(validate_error(c), "cfg: inflation: 2 is out of range (expected a number in [0, 1])");
  c.inflation = std::nan("");
  EXPECT_EQ(validate_error(c), "cfg: inflation: nan is out of range (expected a number in [0, 1])");
  c = Cfg{};
  c.range = 0.0;
  EXPECT_EQ(validate_error(c), "cfg: range: 0 is out of range (expected a number in (0, 10])");
  c = Cfg{};
  c.cells = 100;
  EXPECT_EQ(validate_error(c), "cfg: cells: 100 is out of range (expected an integer in [1, 64])");
  c = Cfg{};
  c.planner = "bfs";
  EXPECT_EQ(validate_error(c),
            "cfg: planner: \"bfs\" is not a known value (expected one of: astar, fmm)");
}

TEST(ParamTable, ToJsonInTableOrderAndRoundTrip) {
  EXPECT_EQ(table().to_json(Cfg{}).dump(),
            R"({"inflation":0.5,"range":null,"cells":4,"enabled":true,"planner":"astar"})");
  Cfg c;
  c.inflation = 0.1 + 0.2;
  c.range = 7.0;
  c.cells = 12;
  c.enabled = false;
  c.planner = "fmm";
  const ordered_json j = table().to_json(c);
  EXPECT_EQ(j.dump(), R"({"inflation":0.30000000000000004,"range":7.0,"cells":12,"enabled":false,)"
                      R"("planner":"fmm"})");
  const Cfg back = table().parse(json::parse(j.dump()), "rt", "");
  EXPECT_EQ(table().to_json(back), j);
}

TEST(ParamTable, DescribeListsEveryRow) {
  Cfg d;
  d.cells = 7;
  const std::vector<ParamInfo> rows = table().describe(d);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].key, "inflation");
  EXPECT_EQ(rows[0].type, "number");
  EXPECT_EQ(rows[0].range, "[0, 1]");
  EXPECT_EQ(rows[0].unit, "");
  EXPECT_EQ(rows[0].doc, "share of the radius");
  EXPECT_EQ(rows[0].default_value, json(0.5));
  EXPECT_EQ(rows[1].type, "number or null");
  EXPECT_EQ(rows[1].range, "(0, 10] or null");
  EXPECT_EQ(rows[1].unit, "m");
  EXPECT_TRUE(rows[1].default_value.is_null());
  EXPECT_EQ(rows[2].type, "integer");
  EXPECT_EQ(rows[2].range, "[1, 64]");
  EXPECT_EQ(rows[2].default_value, json(7));
  EXPECT_EQ(rows[3].type, "bool");
  EXPECT_EQ(rows[3].range, "true or false");
  EXPECT_EQ(rows[4].type, "string");
  EXPECT_EQ(rows[4].range, "one of: astar, fmm");
  EXPECT_EQ(rows[4].default_value, json("astar"));
  // The unit is left out of the JSON when there is none.
  EXPECT_EQ(to_json(rows[0]).dump(),
            R"({"default":0.5,"doc":"share of the radius","key":"inflation","range":"[0, 1]",)"
            R"("type":"number"})");
  EXPECT_EQ(to_json(rows[1])["unit"], "m");

  EXPECT_TRUE(table().has("cells"));
  EXPECT_FALSE(table().has("cell"));
  EXPECT_FALSE(table().empty());
  EXPECT_EQ(table().keys_text(), "one of: inflation, range, cells, enabled, planner");
  const ParamTable<Cfg> none;
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.keys_text(), "no parameters");
}

TEST(ParamTable, NumbersPrintShortestAndWithoutNeedlessExponents) {
  using params_detail::fmt_number;
  EXPECT_EQ(fmt_number(1.0), "1");
  EXPECT_EQ(fmt_number(0.25), "0.25");
  EXPECT_EQ(fmt_number(1e-4), "0.0001");
  EXPECT_EQ(fmt_number(1e-6), "1e-06");
  EXPECT_EQ(fmt_number(20.0), "20");
  EXPECT_EQ(fmt_number(1000.0), "1000");
  EXPECT_EQ(fmt_number(1500.0), "1500");
  EXPECT_EQ(fmt_number(-90.0), "-90");
  EXPECT_EQ(fmt_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(fmt_number(1e20), "1e+20");
  EXPECT_EQ(fmt_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(fmt_number(std::nan("")), "nan");
  EXPECT_EQ(params_detail::interval(0, 1, true, false), "(0, 1]");
  EXPECT_EQ(params_detail::interval(0, std::numeric_limits<double>::infinity(), false, true),
            "[0, inf)");
  EXPECT_EQ(params_detail::one_of({"a", "b"}), "one of: a, b");
}
