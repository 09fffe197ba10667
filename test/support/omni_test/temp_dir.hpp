// Test helper: a fresh temporary directory, removed with its files when the
// test is done (a test's outputs never collide with another test's).
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace omni_test {

/// mkdtemp() under /tmp, named `/tmp/PREFIX_XXXXXX`.
struct TempDir {
  std::string path;

  explicit TempDir(const std::string& prefix = "omni_test") {
    std::string name = "/tmp/" + prefix + "_XXXXXX";
    if (mkdtemp(name.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + name);
    path = name;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The path of `name` inside the directory.
  std::string file(const std::string& name) const { return path + "/" + name; }
};

}  // namespace omni_test
