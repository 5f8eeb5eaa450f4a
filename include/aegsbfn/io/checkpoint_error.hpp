// aegsbfn/io/checkpoint_error.hpp - the exception thrown when a checkpoint
// cannot be written or read: a malformed, corrupt or incompatible file, or a
// model that must not be saved (a non-finite parameter).
//
// The message names the source (file), the field and the byte offset, e.g.
//   "run/ckpt-000010.aegc: field 'actor.unit[3].weights[1]' at byte 412:
//    expected a finite value, got nan"
// and the parts are available separately for programs and tests.
// Failures of the operating system (write, fsync, rename) are reported as
// std::system_error instead, carrying the errno value.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::io {

class CheckpointError : public std::runtime_error {
 public:
  /// Offset value meaning "no byte offset" (e.g. a refused save).
  static constexpr std::int64_t noOffset = -1;

  /// @param source file name or other origin of the bytes ("" if none).
  /// @param field dotted name of the offending field.
  /// @param offset byte offset in the file, or noOffset.
  /// @param problem what was expected and what came.
  CheckpointError(std::string source, std::string field, std::int64_t offset, std::string problem)
      : std::runtime_error(format(source, field, offset, problem)),
        source_(std::move(source)),
        field_(std::move(field)),
        offset_(offset),
        problem_(std::move(problem)) {}

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] std::int64_t offset() const noexcept { return offset_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  static std::string format(const std::string& source, const std::string& field,
                            std::int64_t offset, const std::string& problem) {
    std::string out = source.empty() ? std::string("checkpoint") : source;
    out += ": field '" + field + "'";
    if (offset != noOffset) out += concat(" at byte ", offset);
    return out + ": " + problem;
  }

  std::string source_;
  std::string field_;
  std::int64_t offset_;
  std::string problem_;
};

}  // namespace aegsbfn::io
