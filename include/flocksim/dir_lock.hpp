// An exclusive lock on an output directory for the life of a process, so that
// two sweeps (two Slurm jobs, two shells) never write one DIR at once.
#pragma once

#include <stdexcept>
#include <string>

namespace flocksim {

/// The lock is held by another process: `holder` is what that process wrote
/// in the lock file ("pid P on host H since T"), empty if it could not be read.
class DirLockBusy : public std::runtime_error {
 public:
  DirLockBusy(const std::string& what, std::string holder) : std::runtime_error(what), holder(std::move(holder)) {}
  std::string holder;
};

/// Holds the lock file `path` with flock(2) (LOCK_EX | LOCK_NB) from construction
/// to destruction. The kernel releases it when the process ends, however it ends
/// (crash, SIGKILL, a lost node's processes), so a lock is never stale; the file
/// itself stays (its presence means nothing; removing it would race with the next
/// locker). File systems without flock (ENOLCK, ENOTSUP, ENOSYS) lock nothing:
/// supported() is false and the caller decides whether to warn.
class DirLock {
 public:
  /// Creates `path` if absent and locks it, then writes "pid P on host H since T"
  /// into it. Throws DirLockBusy when another open file description holds the
  /// lock, std::runtime_error when the file cannot be opened.
  explicit DirLock(const std::string& path);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  /// Whether the file system honoured flock(2): false means nothing is locked.
  bool supported() const { return supported_; }
  /// The error flock(2) gave when !supported(), e.g. "No locks available".
  const std::string& unsupported_reason() const { return reason_; }

 private:
  int fd_ = -1;
  bool supported_ = true;
  std::string reason_;
};

}  // namespace flocksim
