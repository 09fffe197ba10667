/// @file test_yaml_file.cpp
/// @brief omni_config: the one error format, and the structural checks that
///        keep a hostile or careless file from getting past load().
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "omni_config/yaml_file.hpp"

using omni::config::ConfigError;
using omni::config::Section;
namespace config = omni::config;

namespace {

/// The message of the ConfigError that `f` throws ("" if none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string parseError(const std::string& text) {
  return errorOf([&] { Section::parse(text, "f.yaml"); });
}

}  // namespace

TEST(YamlLoad, DuplicateKeyIsRefusedNamingBothLines) {
  // yaml-cpp alone keeps the first value and ignores the second.
  EXPECT_EQ(parseError("wheels:\n  radius_m: 0.05\n  radius_m: -1\n"),
            "f.yaml:3:3: key 'wheels.radius_m': given twice (first at line 2); remove one");
  EXPECT_EQ(parseError("a: 1\nb: 2\na: 3\n"),
            "f.yaml:3:1: key 'a': given twice (first at line 1); remove one");
  // The same key in two different maps is fine.
  EXPECT_EQ(parseError("a: {x: 1}\nb: {x: 2}\n"), "");
}

TEST(YamlLoad, ComplexKeyIsRefusedWithItsPosition) {
  EXPECT_EQ(parseError("? [1, 2]\n: 3\n"),
            "f.yaml:1:3: key a list in '(top level)': expected a plain name as key");
  EXPECT_EQ(parseError("w:\n  {x: 1}: 2\n"),
            "f.yaml:2:3: key a map in 'w': expected a plain name as key");
}

TEST(YamlLoad, DeepNestingIsRefusedNotCrashed) {
  const std::string deep = "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  EXPECT_NE(parseError(deep).find("f.yaml:1:"), std::string::npos);
  EXPECT_NE(parseError(deep).find("nested too deeply"), std::string::npos);
  // Under yaml-cpp's own limit but over ours.
  const std::string forty = "a: " + std::string(40, '[') + std::string(40, ']') + "\n";
  EXPECT_NE(parseError(forty).find("nested deeper than 32 levels"), std::string::npos)
      << parseError(forty);
}

TEST(YamlLoad, AliasExpansionIsBounded) {
  // "Billion laughs": nine levels of ten aliases each would be 10^9 values.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string p = "*l" + std::to_string(i - 1);
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 10; ++k) text += ", " + p;
    text += "]\n";
  }
  EXPECT_NE(parseError(text).find("more than 100000 values"), std::string::npos)
      << parseError(text);
}

TEST(YamlLoad, TopLevelMustBeAMap) {
  EXPECT_EQ(parseError("- 1\n- 2\n"),
            "f.yaml:1:1: expected a map of keys at the top level, got a list");
  EXPECT_EQ(parseError(""), "f.yaml:1:1: expected a map of keys at the top level, got nothing");
  EXPECT_EQ(parseError("a: [1, 2\n"),
            "f.yaml:2:1: YAML syntax error: end of sequence flow not found");
}

TEST(YamlLoad, DirectoryAndMissingFileNameThePath) {
  const std::string dir = testing::TempDir();
  EXPECT_EQ(errorOf([&] { Section::load(dir); }), dir + ": is a directory, expected a YAML file");
  EXPECT_EQ(errorOf([] { Section::load("/nonexistent/robot.yaml"); }),
            "/nonexistent/robot.yaml: cannot open the file: No such file or directory");
  EXPECT_EQ(errorOf([] { Section::load("/dev/null"); }),
            "/dev/null: not a regular file, expected a YAML file");
}

TEST(YamlSection, OutOfRangeValueGivesFileLineColumnKeyValueRange) {
  Section root = Section::parse("wheels:\n  radius_m: -1\n", "robot.yaml");
  Section w = root.section("wheels");
  EXPECT_EQ(errorOf([&] { w.number("radius_m", config::aboveUpTo(0.0, 1.0)); }),
            "robot.yaml:2:13: key 'wheels.radius_m' = -1: allowed (0, 1]");
}

TEST(YamlSection, InfinityOnlyWhereTheRangeEndsClosedAtInfinity) {
  Section root = Section::parse("a: .inf\nb: .nan\n", "f.yaml");
  EXPECT_EQ(root.number("a", config::aboveUpTo(0.0, std::numeric_limits<double>::infinity())),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(errorOf([&] { root.number("a", config::closed(0.0, 1e9)); }),
            "f.yaml:1:4: key 'a' = .inf: allowed [0, 1e+09]");
  EXPECT_EQ(errorOf([&] { root.number("a"); }), "f.yaml:1:4: key 'a' = .inf: allowed (-inf, inf)");
  EXPECT_EQ(errorOf([&] { root.number("b"); }),
            "f.yaml:2:4: key 'b' = '.nan': expected a number in (-inf, inf)");
}

TEST(YamlSection, WrongTypesMissingAndUnknownKeys) {
  Section root =
      Section::parse("m:\n  n: ten\n  l: [1, 2]\n  i: 2.5\n  t: maybe\n  oops: 1\n", "f.yaml");
  Section m = root.section("m");
  EXPECT_EQ(errorOf([&] { m.number("n", config::closed(0, 1)); }),
            "f.yaml:2:6: key 'm.n' = 'ten': expected a number in [0, 1]");
  EXPECT_EQ(errorOf([&] { m.number("l"); }),
            "f.yaml:3:6: key 'm.l': expected a number in (-inf, inf), got a list");
  EXPECT_EQ(errorOf([&] { m.integer("i", 8, 32); }),
            "f.yaml:4:6: key 'm.i' = '2.5': allowed integers [8, 32]");
  EXPECT_EQ(errorOf([&] { m.boolean("t"); }),
            "f.yaml:5:6: key 'm.t': expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf([&] { m.number("absent"); }), "f.yaml:2:3: key 'm.absent': missing in 'm'");
  EXPECT_EQ(errorOf([&] {
              m.allowOnly({"n", "l", "i", "t"});
            }),
            "f.yaml:6:3: key 'm.oops': unknown key (expected one of: n, l, i, t)");
  EXPECT_NE(errorOf([&] { m.finish(); }).find("f.yaml:6:3: key 'm.oops': unknown key"),
            std::string::npos);
}

TEST(YamlSection, CoreValidationErrorIsPlacedAtTheSection) {
  Section root = Section::parse("limits:\n  v: 1\n", "c.yaml");
  Section lim = root.section("limits");
  const std::string msg = errorOf([&] {
    lim.validated(
        []() -> int { throw std::invalid_argument("omni: parameter 'v' = 1 is outside (2, 3)"); });
  });
  EXPECT_EQ(msg, "c.yaml:2:3: key 'limits': omni: parameter 'v' = 1 is outside (2, 3)");
}

TEST(YamlSection, FloatToIntConversionIsChecked) {
  EXPECT_EQ(config::toIntChecked("steps", 2.4), 2);
  // 1e10 does not fit an int: a plain cast is undefined behaviour (it gave a
  // negative step count and silently skipped the calibration).
  EXPECT_NE(errorOf([] { config::toIntChecked("steps", 1e10); }).find("does not fit an int"),
            std::string::npos);
  EXPECT_NE(errorOf([] { config::toIntChecked("steps", std::nan("")); }).find("does not fit"),
            std::string::npos);
}

TEST(YamlSection, TextsAreAListOfScalarsWithItsBoundsAndKeysComeInFileOrder) {
  Section root = Section::parse(
      "routes: [a.yaml, b.yaml]\nbad: [a, [b]]\nnone: []\nset: {z.k: 1, a.k: 2, m: 3}\n", "s.yaml");
  EXPECT_EQ(root.texts("routes", 1, 5), (std::vector<std::string>{"a.yaml", "b.yaml"}));
  EXPECT_EQ(errorOf([&] { root.texts("bad", 1, 5); }),
            "s.yaml:2:10: key 'bad[1]': expected a text, got a list");
  EXPECT_EQ(errorOf([&] { root.texts("none", 1, 5); }),
            "s.yaml:3:7: key 'none': a list of 0 entries; allowed 1 to 5");
  EXPECT_EQ(errorOf([&] { root.texts("routes", 3, 5); }),
            "s.yaml:1:9: key 'routes': a list of 2 entries; allowed 3 to 5");
  EXPECT_EQ(root.section("set").keys(), (std::vector<std::string>{"z.k", "a.k", "m"}));
}
