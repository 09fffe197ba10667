// Helpers shared by the tests of the `omni` command (test/cli): a file's
// text, one shell word, a command's exit code and output.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace omni_test {

/// The whole text of a file ("" if it cannot be read).
inline std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One shell word, single-quoted (the test's own shell; the product has none).
inline std::string q(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

/// Runs `cmd` with /bin/sh, stdout and stderr to `output`; returns the exit
/// code (-1 if it did not exit). `tag` names the temporary output file.
inline int shell(const std::string& cmd, std::string& output, const std::string& tag = "cli") {
  const std::string file = testing::TempDir() + "/omni_" + tag + "_out.txt";
  const int rc = std::system((cmd + " > " + q(file) + " 2>&1").c_str());
  output = readAll(file);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace omni_test
