/// @file output_file.hpp
/// @brief Files the `omni` command and the emulator write: written to a temporary file beside
///        the target and renamed over it only when every write, flush and close
///        succeeded, so a full or read-only disk never leaves a cut file under
///        the final name. Every failure is a WriteError naming the path and the
///        reason (main() exits 1). Only a regular file (or nothing) at the path
///        is replaced: a device, FIFO, socket, symlink or directory is refused.
///        A new file has mode 0666 & ~umask, as with any open(O_CREAT).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace omni {
namespace config {

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  /// Creates `path`.tmp.PID.N beside `path`. Throws WriteError (also when
  /// something other than a regular file is at `path`).
  explicit OutputFile(std::string path);
  ~OutputFile();  ///< removes the temporary file unless commit() succeeded
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(const char* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  /// Flushes, syncs, closes and renames to the final path. Throws WriteError.
  void commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_;
  std::string tmp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

/// The one check of an output file option (`option` FILE, e.g. "--out"), at
/// option-parse time, before anything moves: its directory exists and takes a
/// new file, and nothing but a regular file is at the path. Throws WriteError
/// "--out FILE: REASON".
void checkOutputFile(const std::string& option, const std::string& path);

/// Creates `dir` (and parents) and checks a file can be created in it, before
/// any run starts. Throws WriteError naming `dir` and the reason.
void checkOutputDirectory(const std::string& dir);

}  // namespace config
}  // namespace omni
