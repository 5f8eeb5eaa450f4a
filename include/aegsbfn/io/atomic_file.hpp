// aegsbfn/io/atomic_file.hpp - durable all-or-nothing file replacement, and
// whole-file reading, through the injectable FileSystem.
//
// writeFileAtomically(path, bytes):
//   1. create "<name>.<pid>-<n>.tmp" in the same directory (O_EXCL; n counts
//      up on a clash), so rename() below never crosses a file system;
//   2. write every byte (short writes and EINTR are retried);
//   3. fsync the file, close it;
//   4. rename it over <path> (atomic on POSIX: readers see the old file or
//      the new one, never a mix);
//   5. fsync the directory, so the rename itself survives a power cut.
// The bytes go straight to write(2): there is no user-space buffer, so the
// fflush step of a stdio implementation has no counterpart here.
// Any failure before the rename unlinks the temp file and throws
// std::system_error with the errno and the step; the previous <path> is
// untouched. A failure of the directory fsync after the rename is also
// thrown (the new file is in place but its durability is not confirmed).
// A process killed mid-write leaves only a *.tmp file, which
// removeStaleTempFiles() (checkpoint_directory.hpp) deletes at startup.
//
// Thread safety: concurrent writers to the same path are safe (unique temp
// names; the last rename wins).
#pragma once

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/file_system.hpp"

namespace aegsbfn::io {

namespace detail {
[[noreturn]] inline void throwSystemError(int negErrno, const std::string& what) {
  throw std::system_error(-negErrno, std::generic_category(), what);
}
inline std::atomic<std::uint64_t> tempCounter{0};
}  // namespace detail

/// Replaces path with bytes, atomically and durably (steps above).
/// @param fs the system-call layer (tests inject failures through it).
inline void writeFileAtomically(const std::filesystem::path& path,
                                std::span<const std::uint8_t> bytes,
                                FileSystem& fs = posixFileSystem()) {
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string temp;
  int fd = -EEXIST;
  for (int attempt = 0; attempt < 1000 && fd == -EEXIST; ++attempt) {
    temp = (dir / concat(path.filename().string(), ".", ::getpid(), "-",
                         detail::tempCounter.fetch_add(1), ".tmp"))
               .string();
    fd = fs.createExclusive(temp);
  }
  if (fd < 0)
    detail::throwSystemError(fd, concat("writeFileAtomically: cannot create '", temp, "'"));

  const auto abandon = [&](int err, const char* step, bool open) {
    if (open) fs.close(fd);
    fs.unlink(temp);
    detail::throwSystemError(err, concat("writeFileAtomically: ", step, " of '", temp, "' failed (",
                                         path.string(), " is unchanged)"));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const long k = fs.write(fd, bytes.data() + done, bytes.size() - done);
    if (k == -EINTR) continue;
    if (k < 0) abandon(int(k), "write", true);
    if (k == 0) abandon(-EIO, "write (no progress)", true);
    done += std::size_t(k);
  }
  if (const int r = fs.fsync(fd); r < 0) abandon(r, "fsync", true);
  if (const int r = fs.close(fd); r < 0) abandon(r, "close", false);
  if (const int r = fs.rename(temp, path.string()); r < 0) abandon(r, "rename", false);

  const int dfd = fs.openDirectory(dir.string());
  if (dfd < 0)
    detail::throwSystemError(
        dfd, concat("writeFileAtomically: cannot open directory '", dir.string(), "' to fsync it (",
                    path.string(), " was replaced, durability unconfirmed)"));
  const int r = fs.fsync(dfd);
  fs.close(dfd);
  if (r < 0)
    detail::throwSystemError(
        r, concat("writeFileAtomically: fsync of directory '", dir.string(), "' failed (",
                  path.string(), " was replaced, durability unconfirmed)"));
}

/// Reads a whole file; std::system_error if it cannot be opened or read.
[[nodiscard]] inline std::vector<std::uint8_t> readFileBytes(const std::filesystem::path& path,
                                                             FileSystem& fs = posixFileSystem()) {
  const int fd = fs.openForRead(path.string());
  if (fd < 0) detail::throwSystemError(fd, concat("cannot open '", path.string(), "'"));
  std::vector<std::uint8_t> out;
  std::uint8_t buffer[1 << 16];
  for (;;) {
    const long k = fs.read(fd, buffer, sizeof buffer);
    if (k == -EINTR) continue;
    if (k < 0) {
      fs.close(fd);
      detail::throwSystemError(int(k), concat("cannot read '", path.string(), "'"));
    }
    if (k == 0) break;
    out.insert(out.end(), buffer, buffer + k);
  }
  fs.close(fd);
  return out;
}

}  // namespace aegsbfn::io
