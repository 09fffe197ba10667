// The `omni` command's conventions, end to end: one help format (options and
// exit codes from one table), --version, every error printed once as
// "omni COMMAND: MESSAGE", --out refusing anything but a regular file before
// the robot moves, new files 0666 & ~umask, control characters of input files
// escaped on the terminal, and one number syntax on the command line.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "omni_test/process.hpp"

namespace fs = std::filesystem;
using omni_test::q;

namespace {

const std::string kConfig = OMNI_TEST_CONFIG_DIR;
const char* const kCommands[] = {"run",  "ik",           "fk",    "motor-test",
                                 "tune", "mcu-emulator", "probe", "calibrate"};

/// `omni ARGS` (with bash, `prefix` first); its exit code, output in `out`.
int omni(const std::string& args, std::string& out, const std::string& prefix = "") {
  return omni_test::shell("/bin/bash -c " + q(prefix + "OMNI_ROBOT_CONFIG_DIR=" + q(kConfig) + " " +
                                              q(OMNI_CLI_EXE) + " " + args),
                          out);
}

std::string freshDir(const std::string& tag) {
  std::string d = testing::TempDir() + "/omni_cli_style_" + tag;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// The exit codes a help text lists ("  N    meaning" lines after "exit codes:").
std::vector<int> listedCodes(const std::string& help) {
  std::vector<int> codes;
  const auto at = help.find("exit codes:\n");
  if (at == std::string::npos) return codes;
  const std::regex line("^  ([0-9]+) +[a-z]");
  std::istringstream in(help.substr(at));
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) codes.push_back(std::stoi(m[1]));
  }
  return codes;
}

}  // namespace

TEST(Help, EveryCommandHasOptionsExitCodesAndVersionInOneFormat) {
  std::string top;
  ASSERT_EQ(omni("--help", top), 0) << top;
  const std::vector<int> all = listedCodes(top);
  EXPECT_EQ(all, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 130, 143})) << top;
  for (const char* cmd : kCommands) {
    std::string help;
    ASSERT_EQ(omni(std::string(cmd) + " --help", help), 0) << cmd << ": " << help;
    EXPECT_EQ(help.rfind(std::string("usage: omni ") + cmd, 0), 0U) << help;
    EXPECT_NE(help.find("\n\noptions:\n  -"), std::string::npos) << cmd << ": " << help;
    const std::vector<int> codes = listedCodes(help);
    EXPECT_FALSE(codes.empty()) << cmd << ": " << help;
    for (const int c : codes) {
      EXPECT_NE(std::find(all.begin(), all.end(), c), all.end())
          << cmd << " lists exit code " << c << ", omni --help does not";
    }
    EXPECT_NE(help.find("\nversion: "), std::string::npos) << cmd << ": " << help;
  }
  // The codes the commands return are the ones their help lists.
  std::string probe;
  omni("probe --help", probe);
  EXPECT_EQ(listedCodes(probe), (std::vector<int>{0, 2, 4, 5, 6, 7})) << probe;
  std::string run;
  omni("run --help", run);
  EXPECT_EQ(listedCodes(run), (std::vector<int>{0, 1, 2, 3, 130, 143})) << run;
}

TEST(Version, IsPackageXmlsVersionAndTheSameEverywhere) {
  const std::string xml = omni_test::readAll(OMNI_TEST_PACKAGE_XML);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, std::regex("<version>([^<]+)</version>")));
  const std::string version = m[1];
  std::string out;
  ASSERT_EQ(omni("--version", out), 0) << out;
  EXPECT_TRUE(std::regex_match(
      out, std::regex("omni " + std::regex_replace(version, std::regex("\\."), "\\.") +
                      " \\(git [A-Za-z0-9._+-]+\\)\n")))
      << out;
  const std::string full = out.substr(5, out.size() - 6);  // "VERSION (git ...)"
  std::string cmd_version;
  EXPECT_EQ(omni("run --version", cmd_version), 0);
  EXPECT_EQ(cmd_version, out);
  EXPECT_EQ(omni("mcu-emulator --version", cmd_version), 0);
  EXPECT_EQ(cmd_version, out);
  std::string json;
  omni("run " + q(kConfig + "/waypoints/drive_forward.yaml") + " --noise ideal --json --quiet",
       json);
  EXPECT_NE(json.find("\"version\": \"" + full + "\""), std::string::npos) << json;
  std::string text;
  omni("run " + q(kConfig + "/waypoints/drive_forward.yaml") + " --noise ideal --quiet", text);
  EXPECT_EQ(text.rfind("omni " + full + "\n", 0), 0U) << text;
}

// Each command with a bad option: exit 2 and the command's prefix once, no
// other "omni...:" prefix (lower layers' prefixes are not repeated).
TEST(Errors, EveryCommandPrintsItsPrefixOnce) {
  for (const char* cmd : kCommands) {
    std::string out;
    EXPECT_EQ(omni(std::string(cmd) + " --no-such-option", out), 2) << cmd << ": " << out;
    const std::string prefix = std::string("omni ") + cmd + ": ";
    EXPECT_EQ(out.rfind(prefix, 0), 0U) << out;
    EXPECT_EQ(count(out, "omni"), 1U) << out;
    EXPECT_NE(out.find("--no-such-option"), std::string::npos) << out;
  }
  // A lower layer's own "omni: " (omni_core's validation) is not repeated.
  std::string out;
  EXPECT_EQ(omni("calibrate --out " + q(freshDir("prefix") + "/c.yaml") + " --side 0.1", out), 2)
      << out;
  EXPECT_EQ(out.rfind("omni calibrate: --side: parameter 'side_m' = 0.1", 0), 0U) << out;
  EXPECT_EQ(count(out, "omni:"), 0U) << out;
  EXPECT_EQ(count(out, "omni calibrate:"), 1U) << out;
}

// Each refused at once, before anything is driven (the message comes from
// the option check, the path is left as it was), exit 1.
TEST(OutFile, AnythingButARegularFileOrAWritableDirectoryIsRefusedBeforeDriving) {
  const std::string dir = freshDir("out");
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string link = dir + "/link";
  fs::create_symlink(dir + "/target.yaml", link);
  const struct {
    std::string path;
    std::string reason;
  } cases[] = {
      {"/dev/null", "it is a character device"},
      {fifo, "it is a FIFO"},
      {link, "it is a symbolic link"},
      {dir, "it is a directory"},
      {dir + "/missing/c.yaml", "its directory " + dir + "/missing does not exist"},
  };
  for (const auto& c : cases) {
    std::string out;
    EXPECT_EQ(omni("calibrate --out " + q(c.path), out), 1) << c.path << ": " << out;
    EXPECT_EQ(out,
              "omni calibrate: --out " + c.path + ": " + c.reason +
                  (c.reason.rfind("it is", 0) == 0 ? "; only a regular file is replaced" : "") +
                  "\n");
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_FALSE(fs::exists(dir + "/target.yaml"));
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "fifo" || name == "link") << "left behind: " << name;
  }
}

// omni run --out DIR: a FIFO or a symlink where an artefact goes is refused
// before the first run.
TEST(OutFile, RunRefusesANonRegularArtefactPathBeforeRunning) {
  const std::string dir = freshDir("runout");
  const std::string route = dir + "/route.yaml";
  std::ofstream(route) << "name: r\nunits: cm\nwaypoints:\n  - {x: 10, y: 0}\n";
  fs::create_directories(dir + "/o");
  ASSERT_EQ(::mkfifo((dir + "/o/r.csv").c_str(), 0644), 0);
  fs::create_symlink("/dev/null", dir + "/o/r.svg");
  std::string out;
  EXPECT_EQ(omni("run " + q(route) + " --noise ideal --out " + q(dir + "/o"), out), 1) << out;
  EXPECT_EQ(out,
            "omni run: --out " + dir + "/o/r.csv: it is a FIFO; only a regular file is replaced\n");
  fs::remove(dir + "/o/r.csv");
  EXPECT_EQ(omni("run " + q(route) + " --noise ideal --out " + q(dir + "/o"), out), 1) << out;
  EXPECT_EQ(out, "omni run: --out " + dir +
                     "/o/r.svg: it is a symbolic link; only a regular file is replaced\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/o/r.svg"));
}

// A new file has the mode any open(O_CREAT, 0666) would give: 0666 & ~umask.
TEST(OutFile, NewFilesHaveMode0666MaskedByTheUmask) {
  for (const auto& [umask, mode] : {std::pair<const char*, fs::perms>{"022", fs::perms(0644)},
                                    std::pair<const char*, fs::perms>{"027", fs::perms(0640)}}) {
    const std::string dir = freshDir(std::string("mode") + umask);
    std::string out;
    ASSERT_EQ(omni("run " + q(kConfig + "/waypoints/drive_forward.yaml") +
                       " --noise ideal --quiet --out " + q(dir),
                   out, std::string("umask ") + umask + "; "),
              0)
        << out;
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(fs::status(e.path()).permissions() & fs::perms::all, mode)
          << e.path() << " under umask " << umask;
      ++files;
    }
    EXPECT_EQ(files, 2) << out;  // the CSV and the plot
  }
}

TEST(Terminal, ARouteNameCannotClearTheScreen) {
  const std::string dir = freshDir("escape");
  const std::string route = dir + "/r.yaml";
  std::ofstream(route) << "name: \"evil\\e[2J\\e]0;title\\a\"\nunits: cm\n"
                          "waypoints:\n  - {x: 10, y: 0}\n";
  std::string out;
  ASSERT_EQ(omni("run " + q(route) + " --noise ideal --quiet", out), 0) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  EXPECT_EQ(out.find('\a'), std::string::npos) << out;
  EXPECT_NE(out.find("evil\\x1b[2J\\x1b]0;title\\x07"), std::string::npos) << out;
  // An error message quoting a file's text is escaped too.
  std::ofstream(route) << "units: \"c\\e[2Jm\"\nwaypoints:\n  - {x: 10, y: 0}\n";
  EXPECT_EQ(omni("run " + q(route), out), 2) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  EXPECT_NE(out.find("c\\x1b[2Jm"), std::string::npos) << out;
}

TEST(Numbers, TheCommandLineRefusesHexInfNanAndTrailingText) {
  for (const char* bad : {"0x10", "0x1p4", "inf", "nan", ".inf", "1e999", "16m", "1,5"}) {
    std::string out;
    EXPECT_EQ(omni(std::string("ik ") + q(bad) + " 0 0", out), 2) << bad << ": " << out;
    EXPECT_EQ(out.rfind("omni ik: VX: expected a", 0), 0U) << bad << ": " << out;
    EXPECT_NE(out.find(bad), std::string::npos) << out;
  }
  std::string out;
  EXPECT_EQ(omni("ik 16e-1 +0 -.5 --json", out), 0) << out;
}
