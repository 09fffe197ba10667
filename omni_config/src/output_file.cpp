#include "omni_config/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace omni {
namespace config {

namespace {

/// What is at `path` if it is not a regular file, else nullptr (also when
/// nothing is there). lstat: a symlink is named as such, never followed.
const char* notRegular(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return nullptr;
  switch (st.st_mode & S_IFMT) {
    case S_IFREG:
      return nullptr;
    case S_IFDIR:
      return "a directory";
    case S_IFLNK:
      return "a symbolic link";
    case S_IFIFO:
      return "a FIFO";
    case S_IFSOCK:
      return "a socket";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    default:
      return "not a regular file";
  }
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (const char* what = notRegular(path_)) {
    throw WriteError("cannot write " + path_ + ": it is " + what +
                     "; only a regular file is replaced");
  }
  // O_CREAT | O_EXCL with 0666: the kernel applies the umask, as for any new
  // file (mkstemp would make it 0600, unreadable to another user's driver).
  int fd = -1;
  for (int n = 0; fd < 0 && n < 100; ++n) {
    tmp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(n);
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    const int err = errno;
    tmp_.clear();
    fail("cannot create a file", err);
  }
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
  // Checked again: something may have appeared at the path while writing.
  if (const char* what = notRegular(path_)) {
    throw WriteError("cannot write " + path_ + ": it is " + what +
                     "; only a regular file is replaced");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    fail("cannot rename " + tmp_ + " to it", errno);
  committed_ = true;
}

void checkOutputFile(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  try {
    if (path.empty()) throw WriteError("an empty file name");
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw WriteError("its directory " + parent.string() + " does not exist");
    // Creating the temporary file checks the directory is writable (and not
    // full); the file is removed at once.
    OutputFile probe(path);
  } catch (const WriteError& e) {
    const std::string what = e.what();
    const std::string own = "cannot write " + path + ": ";
    throw WriteError(option + " " + path + ": " +
                     (what.rfind(own, 0) == 0 ? what.substr(own.size()) : what));
  }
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

}  // namespace config
}  // namespace omni
