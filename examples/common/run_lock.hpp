// examples/common/run_lock.hpp - one writer per run folder: an advisory
// lock (flock(2), LOCK_EX | LOCK_NB) on the --out folder itself, held by an
// open descriptor for the life of the lock object (a learning program keeps
// it until it exits; the kernel drops it when the process dies, kill -9
// included). Nothing is written into the folder to take or report the lock:
// a second writer is refused at once, and the holder's PID is read from
// /proc/locks (the FLOCK entry on the folder's device and inode).
//
// Thread safety: one object per folder and process; not shared.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace aegsbfn::examples {

/// The folder is locked by another process.
struct RunFolderBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// PID of the process holding a flock on the file with this device and
/// inode, from /proc/locks; nullopt if none is listed.
[[nodiscard]] inline std::optional<long> flockHolder(dev_t device, ino_t inode) {
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    // "1: FLOCK  ADVISORY  WRITE 6839 fe:00:10953110 0 EOF" (blocked waiters: "1: -> FLOCK ...")
    std::istringstream in(line);
    std::string number, kind, mode, access, id;
    long pid = 0;
    in >> number >> kind;
    if (kind == "->") continue;
    in >> mode >> access >> pid >> id;
    if (kind != "FLOCK" || !in) continue;
    unsigned major = 0, minor = 0;
    unsigned long long ino = 0;
    if (std::sscanf(id.c_str(), "%x:%x:%llu", &major, &minor, &ino) != 3) continue;
    if (major == ::major(device) && minor == ::minor(device) && ino == inode) return pid;
  }
  return std::nullopt;
}

class RunFolderLock {
 public:
  /// Locks an existing folder. Throws RunFolderBusy naming the holder's PID
  /// if another process holds it, std::runtime_error if it cannot be opened.
  explicit RunFolderLock(const std::filesystem::path& folder) {
    fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0)
      throw std::runtime_error("cannot open the folder " + folder.string() + ": " +
                               std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
    const int error = errno;
    struct stat st {};
    const bool known = ::fstat(fd_, &st) == 0;
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK)
      throw std::runtime_error("cannot lock the folder " + folder.string() + ": " +
                               std::strerror(error));
    const std::optional<long> pid = known ? flockHolder(st.st_dev, st.st_ino) : std::nullopt;
    throw RunFolderBusy(folder.string() + " is in use by another run (" +
                        (pid ? "PID " + std::to_string(*pid) : std::string("PID unknown")) +
                        "); one program writes a run folder at a time");
  }
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;
  RunFolderLock(RunFolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  RunFolderLock& operator=(RunFolderLock&&) = delete;
  ~RunFolderLock() {
    if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
  }

 private:
  int fd_ = -1;
};

}  // namespace aegsbfn::examples
