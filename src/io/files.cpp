#include "auvplan/io/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int err) { return err != 0 ? std::strerror(err) : "unknown reason"; }

// Closes a descriptor on every path out of a scope.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

// A pipe whose writer never writes would block a read forever: give up after this long
// without a byte (a writer that is merely slow, e.g. `curl ... | auvplan solve /dev/stdin`,
// sends its first bytes well within it).
constexpr int kIdleReadMillis = 30000;

// Follows a chain of symbolic links to the path it finally names, which need not exist yet
// (a dangling link is kept: the file it names is created). IoError on a loop.
fs::path final_target(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) throw IoError(path.string() + ": cannot read the link (" + ec.message() + ")");
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw IoError(path.string() + ": too many levels of symbolic links");
}

void write_all(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError(path + ": write failed (" + errno_text(errno) + ")");
    done += static_cast<std::size_t>(n);
  }
}

// Writes to a target that is not a regular file (/dev/null, /dev/stdout, a FIFO) in place:
// renaming a temporary over it would replace the device or pipe with a plain file.
void write_in_place(const std::string& path, const std::string& content) {
  const Fd fd(::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    throw IoError(path + ": cannot open for writing (" + errno_text(errno) + ")");
  }
  // Blocking from here: O_NONBLOCK was only so that a FIFO without a reader fails at once.
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  write_all(fd.get(), content, path);
}

mode_t current_umask() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return mask;
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO that has no writer returns at once instead of waiting.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) {
    throw IoError(path + ": cannot open for reading (" + errno_text(errno) + ")");
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw IoError(path + ": cannot read its status (" + errno_text(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) throw IoError(path + ": is a directory, expected a file");
  const auto too_large = [&] {
    return InputError(path, "",
                      fmt::format("file larger than the limit of {} MiB", max_bytes >> 20));
  };
  // A regular file's size is known: refuse it before reading a byte.
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    throw too_large();
  }
  std::string out;
  if (S_ISREG(st.st_mode)) out.reserve(static_cast<std::size_t>(st.st_size));
  std::string chunk(std::size_t{1} << 20, '\0');
  for (;;) {
    const ssize_t n = ::read(fd.get(), chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd.get(), POLLIN, 0};
      const int ready = ::poll(&p, 1, kIdleReadMillis);
      if (ready == 0) {
        throw IoError(fmt::format("{}: no data for {} s", path, kIdleReadMillis / 1000));
      }
      if (ready < 0 && errno != EINTR)
        throw IoError(path + ": read error (" + errno_text(errno) + ")");
      continue;
    }
    if (n < 0) throw IoError(path + ": read error (" + errno_text(errno) + ")");
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) throw too_large();
    out.append(chunk.data(), static_cast<std::size_t>(n));
  }
  return out;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  // A symbolic link is followed: the file it names is replaced (or created), the link stays.
  const fs::path target = final_target(fs::path(path));
  struct stat old {};
  const bool existed = ::stat(target.c_str(), &old) == 0;
  if (existed && !S_ISREG(old.st_mode)) {
    if (S_ISDIR(old.st_mode)) throw IoError(path + ": is a directory");
    write_in_place(target.string(), content);
    return;
  }
  // The temporary lives beside the target so that the rename stays on one filesystem.
  // mkstemp creates it exclusively (O_CREAT | O_EXCL, mode 0600) under an unpredictable
  // name: a link planted in the folder cannot redirect the write.
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmp = (folder / fmt::format(".{}.tmp.XXXXXX", target.filename().string())).string();
  Fd fd(::mkostemp(tmp.data(), O_CLOEXEC));
  if (fd.get() < 0) {
    throw IoError(path + ": cannot create a temporary file in " + folder.string() + " (" +
                  errno_text(errno) + ")");
  }
  try {
    // The replaced file keeps its mode (and owner, where we may set it); a new file gets
    // the mode any new file of this process would.
    const mode_t mode = existed ? (old.st_mode & 07777) : (0666 & ~current_umask());
    if (::fchmod(fd.get(), mode) != 0) {
      throw IoError(path + ": cannot set the mode (" + errno_text(errno) + ")");
    }
    if (existed && (old.st_uid != ::geteuid() || old.st_gid != ::getegid())) {
      (void)::fchown(fd.get(), old.st_uid, old.st_gid);  // allowed to root only: best effort
    }
    write_all(fd.get(), content, path);
    // On disk before the rename, so that a power cut leaves the old file or the new one.
    if (::fsync(fd.get()) != 0) throw IoError(path + ": fsync failed (" + errno_text(errno) + ")");
    if (::close(fd.release()) != 0) {
      throw IoError(path + ": close failed (" + errno_text(errno) + ")");
    }
    if (::rename(tmp.c_str(), target.c_str()) != 0) {
      throw IoError(path + ": cannot replace (" + errno_text(errno) + ")");
    }
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  // The rename itself is durable once the folder's entry is.
  const Fd dir(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() >= 0) (void)::fsync(dir.get());
}

}  // namespace auvplan
