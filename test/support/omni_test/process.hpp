// Test helper: run a command line and read what it printed, for the tests
// that drive the project's executables as a user would (exit code and text).
// The shell is the test's own; the product runs no shell.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace omni_test {

/// The whole text of a file ("" if it cannot be read).
inline std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One shell word, single-quoted.
inline std::string q(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

/// In a forked child: replaces it with `argv` (argv[0] a path, no shell);
/// exit code 127 if that fails, as a shell's.
[[noreturn]] inline void execArgv(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  _exit(127);
}

/// What a command did: its exit code (-1 if it did not exit) and its output.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};

/// Runs `command` with /bin/sh, its stdout and stderr together into a file
/// of this test process (not a pipe: a child the command leaves running in
/// the background cannot hold the test up).
inline CommandResult run(const std::string& command) {
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("omni_test_output_" + std::to_string(getpid()) + ".txt"))
                               .string();
  const int status = std::system(("( " + command + "\n) > " + q(file) + " 2>&1").c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = readAll(file);
  std::filesystem::remove(file);
  return r;
}

/// run(), with the output into `output`; returns the exit code.
inline int shell(const std::string& command, std::string& output) {
  CommandResult r = run(command);
  output = std::move(r.output);
  return r.exit_code;
}

}  // namespace omni_test
