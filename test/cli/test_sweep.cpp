// `omni run --jobs`, `omni sweep` and `omni merge` end to end on a small grid
// (test/cli/data/sweep: 2 short routes x 1 robot x 2 controls x 3 seeds):
// results do not depend on the thread count, shards merged are the unsharded
// report byte for byte (also through GNU parallel), merge refuses incomplete,
// doubled and foreign shards, and bad sweep files give the one error format.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "omni_test/process.hpp"
#include "omni_test/temp_dir.hpp"

namespace {

using omni_test::q;
using omni_test::readAll;
using omni_test::TempDir;

const std::string kData = std::string(OMNI_TEST_DATA_DIR) + "/sweep";
const std::string kGrid = kData + "/grid.yaml";
const std::string kOmni =
    std::string("OMNI_ROBOT_CONFIG_DIR=") + OMNI_TEST_CONFIG_DIR + " " + OMNI_CLI_EXE;

/// The command's exit code and output (stdout and stderr).
omni_test::CommandResult omni(const std::string& args) {
  return omni_test::run(kOmni + " " + args);
}

/// `text` without its wall-clock lines (the only figure that differs run to run).
std::string withoutWallTime(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line))
    if (line.find("wall_time_s") == std::string::npos) out += line + "\n";
  return out;
}

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(RunJobs, TrialsAndArtefactsAreTheSameAtOneAndTwoJobs) {
  TempDir dir;
  const std::string routes =
      q(kData + "/short_forward.yaml") + " " + q(kData + "/short_strafe.yaml");
  const auto one =
      omni("run " + routes + " --trials 3 --json --quiet --jobs 1 --out " + q(dir.file("j1")));
  const auto two =
      omni("run " + routes + " --trials 3 --json --quiet --jobs 2 --out " + q(dir.file("j2")));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_NE(one.output.find("\"trial_count\": 3"), std::string::npos) << one.output;
  EXPECT_EQ(withoutWallTime(one.output), withoutWallTime(two.output));
  for (const char* f : {"short-forward-seed1.csv", "short-forward-seed3.csv",
                        "short-strafe-seed2.csv", "short-forward.svg", "short-strafe.svg"}) {
    const std::string a = readAll(dir.file(std::string("j1/") + f));
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, readAll(dir.file(std::string("j2/") + f))) << f;
  }
  // The text report lists the artefacts in run order whatever the thread count.
  const auto t1 = omni("run " + routes + " --trials 2 --quiet --jobs 1 --out " + q(dir.file("t")));
  const auto t2 = omni("run " + routes + " --trials 2 --quiet --jobs 2 --out " + q(dir.file("t")));
  const auto wrote = [](const std::string& s) { return s.substr(s.find("  wrote ")); };
  EXPECT_EQ(wrote(t1.output), wrote(t2.output));
}

TEST(RunJobs, JobsOutOfRangeIsAUsageErrorNamingOptionValueAndRange) {
  for (const char* bad : {"0", "257", "two"}) {
    const auto r = omni("run " + q(kData + "/short_forward.yaml") + " --jobs " + bad);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--jobs"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[1, 256]"), std::string::npos) << r.output;
  }
}

TEST(Sweep, ReportAndRawRunsAreTheSameAtOneAndTwoJobs) {
  TempDir dir;
  const auto one =
      omni("sweep " + q(kGrid) + " --json --quiet --jobs 1 --out " + q(dir.file("1.json")));
  const auto two =
      omni("sweep " + q(kGrid) + " --json --quiet --jobs 2 --out " + q(dir.file("2.json")));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(one.output, two.output);
  EXPECT_EQ(readAll(dir.file("1.json")), readAll(dir.file("2.json")));
  EXPECT_NE(one.output.find("\"runs\": 12"), std::string::npos) << one.output;
  EXPECT_NE(one.output.find("\"control\": \"slow\""), std::string::npos) << one.output;
}

// A run of the sweep is `omni run` of that route with the cell's files: the
// override written into a control file by hand gives the same figure, and
// the override does change it (so this test can fail).
TEST(Sweep, ARunIsOmniRunWithTheCellsControlOverridesApplied) {
  TempDir dir;
  const auto sweep = omni("sweep " + q(kGrid) + " --quiet --out " + q(dir.file("all.json")));
  ASSERT_EQ(sweep.exit_code, 0) << sweep.output;
  const std::string raw = readAll(dir.file("all.json"));
  // Run 3 is cell 1 (short-forward, r0, slow), seed 1.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      raw, m, std::regex("\"run\": 3, \"seed\": 1, .*\"max_cross_track_error_m\": ([0-9.e-]+),")));
  const std::string swept = m[1];
  std::string control = readAll(std::string(OMNI_TEST_CONFIG_DIR) + "/control.yaml");
  control =
      std::regex_replace(control, std::regex("max_speed_m_s: 0\\.3 "), "max_speed_m_s: 0.15 ");
  control = std::regex_replace(control, std::regex("max_vx_m_s: 0\\.8 "), "max_vx_m_s: 0.4 ");
  writeFile(dir.file("slow.yaml"), control);
  const std::string run = "run " + q(kData + "/short_forward.yaml") + " --seed 1 --json --plant " +
                          q(std::string(OMNI_TEST_CONFIG_DIR) + "/robot.yaml");
  const auto slow = omni(run + " --control " + q(dir.file("slow.yaml")));
  const auto normal = omni(run);
  EXPECT_NE(slow.output.find("\"max_cross_track_error_m\": " + swept + ","), std::string::npos)
      << swept << "\n"
      << slow.output;
  EXPECT_EQ(normal.output.find("\"max_cross_track_error_m\": " + swept + ","), std::string::npos);
}

TEST(Sweep, ThreeShardsMergedAreTheUnshardedReportByteForByte) {
  TempDir dir;
  for (const char* k : {"1", "2", "3"}) {
    const auto r = omni("sweep " + q(kGrid) + " --quiet --jobs 1 --shard " + k + "/3 --out " +
                        q(dir.file(std::string("s") + k + ".json")));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const std::string shards =
      q(dir.file("s3.json")) + " " + q(dir.file("s1.json")) + " " + q(dir.file("s2.json"));
  for (const char* form : {" --json", ""}) {
    const auto whole = omni("sweep " + q(kGrid) + " --quiet" + form);
    const auto merged = omni("merge " + shards + form);
    ASSERT_EQ(merged.exit_code, 0) << merged.output;
    EXPECT_EQ(whole.output, merged.output);
  }
  const auto csv_whole =
      omni("sweep " + q(kGrid) + " --quiet --json --csv " + q(dir.file("w.csv")));
  const auto csv_merged = omni("merge " + shards + " --json --csv " + q(dir.file("m.csv")));
  EXPECT_FALSE(readAll(dir.file("w.csv")).empty());
  EXPECT_EQ(readAll(dir.file("w.csv")), readAll(dir.file("m.csv")));
}

TEST(Sweep, MergeRefusesAMissingADoubledAndAForeignShard) {
  TempDir dir;
  for (const char* k : {"1", "2", "3"}) {
    ASSERT_EQ(omni("sweep " + q(kGrid) + " --quiet --shard " + k + "/3 --out " +
                   q(dir.file(std::string("s") + k + ".json")))
                  .exit_code,
              0);
  }
  const auto missing = omni("merge " + q(dir.file("s1.json")) + " " + q(dir.file("s3.json")));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  // Shard 2/3 holds runs 1, 4, 7, 10; run 1 is short-forward r0 default, seed 2.
  EXPECT_NE(missing.output.find("4 of 12 runs"), std::string::npos) << missing.output;
  EXPECT_NE(missing.output.find("run 1 (short-forward r0 default realistic, seed 2)"),
            std::string::npos)
      << missing.output;
  EXPECT_NE(missing.output.find("s3.json"), std::string::npos) << missing.output;

  const auto doubled = omni("merge " + q(dir.file("s1.json")) + " " + q(dir.file("s2.json")) + " " +
                            q(dir.file("s3.json")) + " " + q(dir.file("s2.json")));
  EXPECT_EQ(doubled.exit_code, 2) << doubled.output;
  EXPECT_NE(
      doubled.output.find("is in both " + dir.file("s2.json") + " and " + dir.file("s2.json")),
      std::string::npos)
      << doubled.output;

  // Another grid: the same sweep with other seeds, written elsewhere with absolute paths.
  std::string other = readAll(kGrid);
  other = std::regex_replace(other, std::regex("first: 1"), "first: 4");
  const std::string other_file = dir.file("other.yaml");
  other = std::regex_replace(other, std::regex("short_"), kData + "/short_");
  other = std::regex_replace(other, std::regex("\\.\\./\\.\\./\\.\\./\\.\\./config"),
                             std::string(OMNI_TEST_CONFIG_DIR));
  writeFile(other_file, other);
  ASSERT_EQ(omni("sweep " + q(other_file) + " --quiet --shard 3/3 --out " + q(dir.file("o3.json")))
                .exit_code,
            0);
  const auto foreign = omni("merge " + q(dir.file("s1.json")) + " " + q(dir.file("s2.json")) + " " +
                            q(dir.file("o3.json")));
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find(dir.file("o3.json") + " is of another sweep"), std::string::npos)
      << foreign.output;
}

TEST(Sweep, ShardsRunThroughGnuParallelMergeToTheUnshardedReport) {
  if (omni_test::run("command -v parallel").exit_code != 0)
    GTEST_SKIP() << "GNU parallel is not installed";
  TempDir dir;
  const auto par = omni_test::run("OMNI_ROBOT_CONFIG_DIR=" + q(OMNI_TEST_CONFIG_DIR) +
                                  " parallel --will-cite --halt now,fail=1 " + q(OMNI_CLI_EXE) +
                                  " sweep " + q(kGrid) + " --quiet --jobs 1 --shard {}/3 --out " +
                                  q(dir.path) + "/shard{}.json ::: 1 2 3");
  ASSERT_EQ(par.exit_code, 0) << par.output;
  const auto merged = omni("merge " + q(dir.path) + "/shard*.json --json");
  const auto whole = omni("sweep " + q(kGrid) + " --quiet --json");
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(whole.output, merged.output);
}

TEST(Sweep, BadSweepFilesGiveTheOneErrorFormat) {
  TempDir dir;
  const struct {
    const char* text;
    const char* message;  // regex after "FILE:"
  } cases[] = {
      {"routes: [R]\nrute: 1\n", "2:1: key 'rute': unknown key"},
      {"routes: []\n", "1:9: key 'routes': a list of 0 entries; allowed 1 to 1000"},
      {"routes: [R]\ncontrols:\n  - {name: x, set: {limits.max_vxx: 0.1}}\n",
       "3:[0-9]+: key 'controls\\[0\\]\\.set\\.limits\\.max_vxx': no key 'limits\\.max_vxx'"},
      {"routes: [R]\ncontrols:\n  - {name: x, set: {limits.max_vx_m_s: -3}}\n",
       "3:[0-9]+: key 'controls\\[0\\]\\.set\\.limits\\.max_vx_m_s' = -3: allowed \\["},
      {"routes: [R]\nseeds: {first: 1, count: 0}\n", "2:[0-9]+: key 'seeds\\.count' = 0: allowed"},
      {"routes: [R]\nrobots:\n  - {name: r0, plant: nope.yaml}\n",
       "3:[0-9]+: key 'robots\\[0\\]\\.plant': cannot read the file"},
  };
  for (const auto& c : cases) {
    const std::string file = dir.file("bad.yaml");
    writeFile(file, std::regex_replace(std::string(c.text), std::regex("R"),
                                       kData + "/short_forward.yaml"));
    const auto r = omni("sweep " + q(file) + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << c.text << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("omni sweep: " + file + ":" + c.message)))
        << c.text << "\n"
        << r.output;
  }
  const auto shard = omni("sweep " + q(kGrid) + " --shard 4/3 --json");
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.output.find("--shard: expected K/N with 1 <= K <= N"), std::string::npos)
      << shard.output;
}
