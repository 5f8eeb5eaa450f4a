// aegsbfn/io/checkpoint_directory.hpp - a folder of rolling checkpoints:
// "<prefix>-<trial, 10 digits>.aegc" files, of which the newest K (default 5)
// are kept, plus "<prefix>-best.aegc", written atomically (atomic_file.hpp).
//
// On construction the folder is created if needed and stale "*.tmp" files
// (left by a writer that was killed mid-save) are removed; only one process
// should write checkpoints into a folder at a time.
// findLatestValidCheckpoint() returns the newest file that *validates*
// (magic, version, lengths, CRCs, and an optional caller check such as a
// full decode), skipping damaged ones, never merely the newest file.
// File names only order the candidates; the format is never guessed from
// the extension.
//
// Thread safety: one CheckpointDirectory per folder and thread.
#pragma once

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/io/file_system.hpp"

namespace aegsbfn::io {

/// Deletes every regular file whose name ends in ".tmp" in dir.
/// @return the number of files removed.
inline std::size_t removeStaleTempFiles(const std::filesystem::path& dir,
                                        FileSystem& fs = posixFileSystem()) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && name.size() > 4 && name.ends_with(".tmp") &&
        fs.unlink(entry.path().string()) == 0)
      ++removed;
  }
  return removed;
}

/// Checks that bytes form a readable checkpoint (throws CheckpointError otherwise).
using CheckpointValidator = std::function<void(std::span<const std::uint8_t>, const std::string&)>;

/// The default validator: container-level checks (decodeCheckpoint).
inline void validateCheckpointContainer(std::span<const std::uint8_t> bytes,
                                        const std::string& source) {
  (void)decodeCheckpoint(bytes, source);
}

/// (trial, path) of the files "<prefix>-<digits>.aegc" in dir, by trial.
[[nodiscard]] inline std::vector<std::pair<std::uint64_t, std::filesystem::path>>
listNumberedCheckpoints(const std::filesystem::path& dir, const std::string& prefix) {
  std::vector<std::pair<std::uint64_t, std::filesystem::path>> out;
  std::error_code ec;
  const std::string head = prefix + "-";
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(head) || !name.ends_with(".aegc")) continue;
    const std::string digits = name.substr(head.size(), name.size() - head.size() - 5);
    if (digits.empty() || digits.size() > 19 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    out.emplace_back(std::stoull(digits), entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct CheckpointDirectoryParams {
  std::size_t keepLast = 5;           ///< K >= 2 numbered checkpoints kept
  std::string prefix = "checkpoint";  ///< file-name prefix, no '/'
};

class CheckpointDirectory {
 public:
  using Params = CheckpointDirectoryParams;

  /// @param dir the folder (created if missing).
  explicit CheckpointDirectory(std::filesystem::path dir, Params params = {},
                               FileSystem& fs = posixFileSystem())
      : dir_(std::move(dir)), params_(std::move(params)), fs_(&fs) {
    ProblemList problems("CheckpointDirectory::Params");
    if (params_.keepLast < 2) problems.add("keepLast must be >= 2, got ", params_.keepLast);
    if (params_.prefix.empty() || params_.prefix.find('/') != std::string::npos)
      problems.add("prefix must be non-empty without '/', got '", params_.prefix, "'");
    problems.throwIfAny();
    std::filesystem::create_directories(dir_);
    removedAtStart_ = removeStaleTempFiles(dir_, *fs_);
  }

  /// File name of the checkpoint taken after `trial` trials.
  [[nodiscard]] std::filesystem::path pathFor(std::uint64_t trial) const {
    std::string digits = concat(trial);
    if (digits.size() < 10) digits.insert(0, 10 - digits.size(), '0');
    return dir_ / (params_.prefix + "-" + digits + ".aegc");
  }
  [[nodiscard]] std::filesystem::path bestPath() const {
    return dir_ / (params_.prefix + "-best.aegc");
  }

  /// Writes a numbered checkpoint, then deletes all but the newest keepLast.
  /// If the write fails, nothing is deleted.
  std::filesystem::path save(std::uint64_t trial, std::span<const std::uint8_t> bytes) {
    const auto path = pathFor(trial);
    writeFileAtomically(path, bytes, *fs_);
    auto all = numbered();
    while (all.size() > params_.keepLast) {
      fs_->unlink(all.front().second.string());
      all.erase(all.begin());
    }
    return path;
  }

  /// Replaces the "best" checkpoint.
  std::filesystem::path saveBest(std::span<const std::uint8_t> bytes) {
    writeFileAtomically(bestPath(), bytes, *fs_);
    return bestPath();
  }

  /// Numbered checkpoints, oldest first.
  [[nodiscard]] std::vector<std::filesystem::path> list() const {
    std::vector<std::filesystem::path> out;
    for (auto& [trial, path] : numbered()) out.push_back(path);
    return out;
  }

  [[nodiscard]] std::size_t tempFilesRemovedAtStart() const noexcept { return removedAtStart_; }
  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return dir_; }

  /// (trial, path) of the numbered checkpoints, by trial.
  [[nodiscard]] std::vector<std::pair<std::uint64_t, std::filesystem::path>> numbered() const {
    return listNumberedCheckpoints(dir_, params_.prefix);
  }

 private:
  std::filesystem::path dir_;
  Params params_;
  FileSystem* fs_;
  std::size_t removedAtStart_ = 0;
};

/// The newest numbered checkpoint in dir that passes validate, or nullopt.
/// @param why if given, receives one line per rejected file with its error.
inline std::optional<std::filesystem::path> findLatestValidCheckpoint(
    const std::filesystem::path& dir,
    const CheckpointValidator& validate = validateCheckpointContainer,
    std::vector<std::string>* why = nullptr, const std::string& prefix = "checkpoint") {
  if (!std::filesystem::is_directory(dir)) return std::nullopt;
  const auto candidates = listNumberedCheckpoints(dir, prefix);
  for (auto it = candidates.rbegin(); it != candidates.rend(); ++it) {
    try {
      const auto bytes = readFileBytes(it->second);
      validate(bytes, it->second.string());
      return it->second;
    } catch (const std::exception& e) {
      if (why) why->push_back(e.what());
    }
  }
  return std::nullopt;
}

}  // namespace aegsbfn::io
