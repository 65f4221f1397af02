// flock(2) rather than a lock file's existence or fcntl(2) byte-range locks:
// the kernel drops a flock when the last descriptor of its open file
// description closes, i.e. when the process dies however it dies, so there is
// no stale lock to clean up; and unlike fcntl locks, it is not dropped when the
// process closes some other descriptor of the same file, nor shared between
// the threads of one process. O_CLOEXEC keeps it from leaking into programs
// the holder might exec (mpirun's helpers, a plot script).
#include "flocksim/dir_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace flocksim {

namespace {

std::string read_holder(int fd) {
  std::string text(256, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

std::string describe_self() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char when[32] = {};
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return fmt::format("pid {} on host {} since {}", ::getpid(), host, when);
}

}  // namespace

DirLock::DirLock(const std::string& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open the lock file {}: {}", path, std::strerror(errno)));
  int rc = 0;
  do rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      std::string holder = read_holder(fd_);
      ::close(fd_);
      fd_ = -1;
      throw DirLockBusy(fmt::format("{} is held by {}", path, holder.empty() ? "another process" : holder),
                        std::move(holder));
    }
    if (err == ENOLCK || err == ENOTSUP || err == ENOSYS || err == EINVAL) {
      supported_ = false;
      reason_ = std::strerror(err);
      return;
    }
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(fmt::format("cannot lock {}: {}", path, std::strerror(err)));
  }
  // Only for the message of whoever is refused next; the lock is the flock.
  const std::string me = describe_self() + "\n";
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // A holder that cannot say who it is still holds the lock.
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace flocksim
