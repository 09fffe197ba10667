/// @file test_number_syntax.cpp
/// @brief One number syntax: the command line (Args::number, Args::count) and
///        the YAML reader (Section::number, Section::integer) accept exactly
///        the same spellings, with the same values; and terminal escaping.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "omni_config/args.hpp"
#include "omni_config/number_syntax.hpp"
#include "omni_config/terminal_text.hpp"
#include "omni_config/yaml_file.hpp"

namespace config = omni::config;
using omni::cli::Args;

namespace {

std::optional<double> onCommandLine(const std::string& text) {
  try {
    return Args::number("X", text);
  } catch (const omni::cli::UsageError&) {
    return std::nullopt;
  }
}

std::optional<double> inYaml(const std::string& text) {
  try {
    config::Section s = config::Section::parse("v: " + text + "\n", "f.yaml");
    return s.number("v");
  } catch (const config::ConfigError&) {
    return std::nullopt;
  }
}

std::optional<long long> wholeOnCommandLine(const std::string& text) {
  try {
    return static_cast<long long>(Args::count("N", text, 0, 1000000));
  } catch (const omni::cli::UsageError&) {
    return std::nullopt;
  }
}

std::optional<long long> wholeInYaml(const std::string& text) {
  try {
    config::Section s = config::Section::parse("v: " + text + "\n", "f.yaml");
    return s.integer("v", 0, 1000000);
  } catch (const config::ConfigError&) {
    return std::nullopt;
  }
}

}  // namespace

TEST(NumberSyntax, HandWrittenSpellings) {
  EXPECT_EQ(config::parseNumber("16"), 16.0);
  EXPECT_EQ(config::parseNumber("+1.5e1"), 15.0);
  EXPECT_EQ(config::parseNumber("-.25"), -0.25);
  EXPECT_EQ(config::parseNumber("2."), 2.0);
  EXPECT_EQ(config::parseNumber("1E-3"), 0.001);
  EXPECT_EQ(config::parseNumber("-.inf"), -HUGE_VAL);
  for (const char* bad : {"0x10", "0x1p4", "0X10", "inf",   "nan", ".nan",  "infinity", "1e",
                          "e3",   ".",     "-",    "+-1",   "--1", "1.2.3", "1_000",    "1,5",
                          " 1",   "1 ",    "16m",  "1e999", "",    "1e+",   "0b101",    "１"}) {
    EXPECT_FALSE(config::parseNumber(bad)) << "'" << bad << "' accepted";
  }
  EXPECT_EQ(config::parseInteger("+42"), 42);
  EXPECT_EQ(config::parseInteger("-42"), -42);
  EXPECT_EQ(config::parseInteger("9223372036854775807"), 9223372036854775807LL);
  for (const char* bad : {"0x10", "0o17", "1e3", "3.0", "+-1", "-", "9223372036854775808", "1 "}) {
    EXPECT_FALSE(config::parseInteger(bad)) << "'" << bad << "' accepted";
  }
}

// Every spelling is accepted by both or by neither, with the same value.
TEST(NumberSyntax, CommandLineAndYamlAgreeOnEverySpelling) {
  for (const char* t :
       {"16", "-16",   "+16",   "16.", ".5",   "-.5", "1e3",  "1E-3",   "1.5e+2",  "0010",  "0",
        "-0", "0x10",  "0x1p4", "inf", "-inf", "nan", ".nan", ".inf",   "-.inf",   "1_000", "1e",
        "e3", "1.2.3", "1e999", "--1", "+-1",  "16m", "1,5",  "1e-400", "0.1e-307"}) {
    const std::optional<double> cli = onCommandLine(t), yaml = inYaml(t);
    EXPECT_EQ(cli.has_value(), yaml.has_value()) << "'" << t << "'";
    if (cli && yaml) {
      EXPECT_EQ(*cli, *yaml) << "'" << t << "'";
    }
  }
  for (const char* t :
       {"7", "+7", "007", "-7", "0x10", "0o17", "1e3", "3.0", "7 days", "99999999"}) {
    const std::optional<long long> cli = wholeOnCommandLine(t), yaml = wholeInYaml(t);
    EXPECT_EQ(cli.has_value(), yaml.has_value()) << "'" << t << "'";
    if (cli && yaml) {
      EXPECT_EQ(*cli, *yaml) << "'" << t << "'";
    }
  }
  EXPECT_EQ(onCommandLine("0x10"), std::nullopt);  // was 16 on the command line
  EXPECT_EQ(inYaml("1.5e+2"), 150.0);
}

TEST(TerminalText, ControlCharactersAreShownNotSent) {
  EXPECT_EQ(config::escapeForTerminal("plain name, 1.5 m"), "plain name, 1.5 m");
  EXPECT_EQ(config::escapeForTerminal("a\x1b[2Jb"), "a\\x1b[2Jb");
  EXPECT_EQ(config::escapeForTerminal("x\ny\tz\r\x7f"), "x\\ny\\tz\\r\\x7f");
  EXPECT_EQ(config::escapeForTerminal("back\\slash"), "back\\\\slash");
  EXPECT_EQ(config::escapeForTerminal("\xc2\x9b"
                                      "2J"),
            "\\u009b2J");  // C1 CSI in UTF-8
  EXPECT_EQ(config::escapeForTerminal("caf\xc3\xa9 \xc2\xb0"),
            "caf\xc3\xa9 \xc2\xb0");  // UTF-8 kept
  EXPECT_EQ(config::escapeForTerminal(std::string("n\0l", 3)), "n\\x00l");
}
