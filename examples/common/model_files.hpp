// examples/common/model_files.hpp - the model files (URDFs, gait templates)
// a program reads, named by config keys (task.model_file, ...): each path is
// resolved against the working directory before the run starts, so that
// config.yaml and the run identity (run_identity.hpp, which hashes the files'
// content) hold the file actually read, and a file that cannot be read is a
// usage error naming its key and its path before anything is written.
//
// Thread safety: pure functions.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

namespace aegsbfn::examples {

/// The absolute, lexically normal form of path (a relative path is taken
/// from the working directory); an empty path stays empty.
[[nodiscard]] inline std::string resolvedModelPath(const std::string& path) {
  if (path.empty()) return path;
  return std::filesystem::absolute(std::filesystem::path(path)).lexically_normal().string();
}

/// Throws std::invalid_argument "KEY = PATH: REASON" unless path names a
/// regular file that can be opened for reading.
inline void requireReadableFile(const std::string& key, const std::string& path) {
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument(key + " = " + path + ": " + why);
  };
  if (path.empty()) refuse("the path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) refuse("a folder, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) refuse(std::string("cannot read the file: ") + std::strerror(errno));
  const int c = std::fgetc(f);
  const bool failed = c == EOF && std::ferror(f) != 0;
  std::fclose(f);
  if (failed) refuse("cannot read the file");
}

/// Checks the file of config key `key` (requireReadableFile) and parses it
/// with `read(path)`, a reader that throws std::runtime_error naming the
/// file and what is wrong in it; that error becomes std::invalid_argument
/// "KEY: MESSAGE". Returns what `read` returns.
template <class Read>
decltype(auto) readModelFile(const std::string& key, const std::string& path, Read&& read) {
  requireReadableFile(key, path);
  try {
    return read(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(key + ": " + e.what());
  }
}

}  // namespace aegsbfn::examples
