// aegsbfn/io/file_system.hpp - the operating-system calls that checkpoint and
// log writing use, behind a small interface so that tests can make any of
// them fail (ENOSPC, EIO) or stop the process part-way through a save.
//
// Every call returns a value >= 0 on success or -errno on failure, so an
// injected failure needs no global state. PosixFileSystem forwards to
// open(2), write(2), read(2), fsync(2), close(2), rename(2), unlink(2).
// The interface is virtual because it is used per file, never per step.
//
// Thread safety: PosixFileSystem is stateless and may be shared.
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aegsbfn::io {

class FileSystem {
 public:
  virtual ~FileSystem() = default;
  /// Creates a new file for writing; fails with -EEXIST if it exists.
  virtual int createExclusive(const std::string& path) = 0;
  virtual int openForRead(const std::string& path) = 0;
  /// Opens a directory (for fsync of its entries).
  virtual int openDirectory(const std::string& path) = 0;
  /// Writes up to n bytes; returns the count written (may be < n).
  virtual long write(int fd, const std::uint8_t* data, std::size_t n) = 0;
  /// Reads up to n bytes; 0 at end of file.
  virtual long read(int fd, std::uint8_t* data, std::size_t n) = 0;
  virtual int fsync(int fd) = 0;
  virtual int close(int fd) = 0;
  virtual int rename(const std::string& from, const std::string& to) = 0;
  virtual int unlink(const std::string& path) = 0;
};

class PosixFileSystem final : public FileSystem {
 public:
  int createExclusive(const std::string& path) override {
    return result(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
  }
  int openForRead(const std::string& path) override {
    return result(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  }
  int openDirectory(const std::string& path) override {
    return result(::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  }
  long write(int fd, const std::uint8_t* data, std::size_t n) override {
    const ssize_t k = ::write(fd, data, n);
    return k < 0 ? -long(errno) : long(k);
  }
  long read(int fd, std::uint8_t* data, std::size_t n) override {
    const ssize_t k = ::read(fd, data, n);
    return k < 0 ? -long(errno) : long(k);
  }
  int fsync(int fd) override { return result(::fsync(fd)); }
  int close(int fd) override { return result(::close(fd)); }
  int rename(const std::string& from, const std::string& to) override {
    return result(::rename(from.c_str(), to.c_str()));
  }
  int unlink(const std::string& path) override { return result(::unlink(path.c_str())); }

 private:
  static int result(int r) noexcept { return r < 0 ? -errno : r; }
};

/// The process-wide default (stateless).
[[nodiscard]] inline FileSystem& posixFileSystem() {
  static PosixFileSystem fs;
  return fs;
}

}  // namespace aegsbfn::io
