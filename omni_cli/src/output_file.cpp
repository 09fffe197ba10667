#include "omni_cli/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace omni {
namespace cli {

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  std::string pattern = path_ + ".tmp.XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) fail("cannot create a file", errno);
  tmp_ = buf.data();
  f_ = ::fdopen(fd, "wb");
  if (f_ == nullptr) {
    const int err = errno;
    ::close(fd);
    fail("cannot open the file", err);
  }
}

OutputFile::~OutputFile() {
  if (f_ != nullptr) std::fclose(f_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

void OutputFile::fail(const std::string& what, int err) {
  throw WriteError("cannot write " + path_ + ": " + what + ": " + std::strerror(err));
}

void OutputFile::write(const char* data, std::size_t n) {
  if (n == 0) return;
  if (std::fwrite(data, 1, n, f_) != n) fail("write failed", errno);
}

void OutputFile::commit() {
  if (std::fflush(f_) != 0) fail("write failed", errno);
  if (::fsync(::fileno(f_)) != 0 && errno != EINVAL) fail("sync failed", errno);
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fclose(f) != 0) fail("close failed", errno);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    fail("cannot rename " + tmp_ + " to it", errno);
  committed_ = true;
}

void checkOutputDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw WriteError("cannot write to --out " + dir + ": " + ec.message());
  if (!fs::is_directory(dir, ec))
    throw WriteError("cannot write to --out " + dir + ": not a directory");
  // A probe file: catches read-only and full file systems before the run.
  OutputFile probe((fs::path(dir) / ".omni-write-check").string());
  probe.write("ok\n");
  probe.commit();
  fs::remove(fs::path(dir) / ".omni-write-check", ec);
}

}  // namespace cli
}  // namespace omni
