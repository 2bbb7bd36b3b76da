// localpass/app/files.cc
#include "files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "nusselt/robust/error.h"

namespace nusselt::app {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Bad(const std::string& path, const std::string& why) {
  throw Error(ErrorCode::kBadFile, path + ": " + why);
}

std::string Reason(int err) { return std::strerror(err); }

// 'text' (built by appending: GCC 12 -O3 warns falsely, -Wrestrict, on "'" + std::string).
std::string Quoted(const std::string& text) {
  std::string r(1, '\'');
  r += text;
  r += '\'';
  return r;
}

// The nearest existing ancestor of `p` that is not a folder, or "" when there is none (the
// reason ENOTDIR is given for a path).
std::string FileOnTheWay(const fs::path& p) {
  for (fs::path a = p.parent_path(); !a.empty() && a != a.root_path(); a = a.parent_path()) {
    struct stat st {};
    if (::stat(a.c_str(), &st) == 0) return S_ISDIR(st.st_mode) ? "" : a.string();
  }
  return "";
}

// A file descriptor closed at scope exit.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

void CheckReadableFile(const std::string& path, std::string_view what) {
  if (path.empty()) {
    throw Error(ErrorCode::kBadFile, "the file name is empty (expected " + std::string(what) + ")");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) {
      const fs::path parent = fs::path(path).parent_path();
      std::error_code ec;
      if (!parent.empty() && !fs::exists(parent, ec)) {
        Bad(path, "no such file (no such folder " + Quoted(parent.string()) + ")");
      }
      Bad(path, "no such file");
    }
    if (err == ENOTDIR) {
      Bad(path, "no such file (" + Quoted(FileOnTheWay(path)) + " is a file, not a folder)");
    }
    Bad(path, "cannot open (" + Reason(err) + ")");
  }
  if (S_ISDIR(st.st_mode)) Bad(path, "is a folder, not " + std::string(what));
  // open(2) rather than access(2): it answers for this process as it will read the file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) Bad(path, "cannot open (" + Reason(errno) + ")");
  ::close(fd);
}

std::string ReadWholeFile(const std::string& path, std::string_view what) {
  CheckReadableFile(path, what);
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) Bad(path, "cannot open (" + Reason(errno) + ")");
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      Bad(path, "read error (" + Reason(errno) + ")");
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

void CheckOutputDir(const std::string& dir) {
  const std::string d = dir.empty() ? "." : dir;
  struct stat st {};
  if (::stat(d.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOTDIR) {
      Bad(d, "cannot create the folder (" + Quoted(FileOnTheWay(d)) + " is a file, not a folder)");
    }
    if (err != ENOENT) Bad(d, "cannot create the folder (" + Reason(err) + ")");
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec) {
      const std::string on_the_way = FileOnTheWay(d);
      if (!on_the_way.empty()) {
        Bad(d, "cannot create the folder (" + Quoted(on_the_way) + " is a file, not a folder)");
      }
      Bad(d, "cannot create the folder (" + ec.message() + ")");
    }
    if (::stat(d.c_str(), &st) != 0) Bad(d, "cannot create the folder (" + Reason(errno) + ")");
  }
  if (!S_ISDIR(st.st_mode)) Bad(d, "is a file, not a folder");
  if (::access(d.c_str(), W_OK | X_OK) != 0) {
    Bad(d, "cannot write into the folder (" + Reason(errno) + ")");
  }
}

void CheckOutputFile(const std::string& path) {
  if (path.empty() || !fs::path(path).has_filename()) {
    Bad(path, "names no file (it ends in a folder)");
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) Bad(path, "is a folder, not replaced");
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
      Bad(path, "is not a regular file, not replaced");
    }
  }
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temp)>& write) {
  CheckOutputFile(path);
  const fs::path p(path);
  // A name no other writer uses: this process's id and a counter, created exclusively.
  static std::atomic<unsigned> counter{0};
  std::string temp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    std::string name(1, '.');
    name += p.filename().string();
    name += ".nusselt-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
    temp = (p.parent_path() / name).string();
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt == 100))
      Bad(path, "cannot write (" + Reason(errno) + ")");
  }
  ::close(fd);
  try {
    write(temp);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    Bad(path, "cannot write (" + Reason(err) + ")");
  }
}

}  // namespace nusselt::app
