// aegsbfn/io/monitor_writer.hpp - writes monitor.csv, one row per trial, in
// the Stable-Baselines3 Monitor format, so that tools which read SB3 logs
// (stable_baselines3.common.monitor.load_results, rl-zoo plotting) read it:
//
//   #{"t_start": 1714560000.123456, "env_id": "Pendulum-v1"}
//   r,l,t,trial,success,actor_units,critic_units,allocations,eliminations
//   -1234.5,200,0.8125,1,0,12,15,27,0
//
// The first line is '#' and a JSON object (the separators json.dumps uses);
// t_start is Unix time in seconds. Numbers are written with std::to_chars,
// the shortest text that reads back to the same double; success is 0 or 1.
// Each row is flushed when written, so a crash loses at most the current
// trial and a live plot sees every finished one.
//
// Thread safety: one writer per file; not shared.
#pragma once

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/monitor_row.hpp"
#include "aegsbfn/io/number_text.hpp"

namespace aegsbfn::io {

inline constexpr std::string_view monitorHeader =
    "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations";

/// JSON string literal of s (quotes, backslash and control characters escaped).
[[nodiscard]] inline std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char u[8];
          std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(c));
          out += u;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// The first line, without the newline.
[[nodiscard]] inline std::string monitorFirstLine(double tStart, std::string_view envId) {
  return "#{\"t_start\": " + formatNumber(tStart) + ", \"env_id\": " + jsonString(envId) + "}";
}

/// One data line, without the newline.
[[nodiscard]] inline std::string formatMonitorRow(const MonitorRow& row) {
  std::string s = formatNumber(row.r);
  s += ',';
  s += formatInteger(row.l);
  s += ',';
  s += formatNumber(row.t);
  s += ',';
  s += formatInteger(row.trial);
  s += row.success ? ",1," : ",0,";
  s += formatInteger(row.actorUnits);
  s += ',';
  s += formatInteger(row.criticUnits);
  s += ',';
  s += formatInteger(row.allocations);
  s += ',';
  s += formatInteger(row.eliminations);
  return s;
}

/// Current Unix time in seconds (the t_start of a new log).
[[nodiscard]] inline double unixTimeNow() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

class MonitorWriter {
 public:
  /// Creates (or truncates) path and writes the first line and the header.
  /// @param envId the task's name (env_id), e.g. "Pendulum-v1".
  /// @param tStart Unix time in s that the t column counts from.
  MonitorWriter(const std::filesystem::path& path, std::string_view envId,
                double tStart = unixTimeNow())
      : MonitorWriter(OpenTag{}, path, "wb", tStart) {
    put(monitorFirstLine(tStart, envId));
    put(monitorHeader);
  }

  /// Continues an existing log (resume): appends after its last row. The
  /// caller restores the file to the checkpoint's trial first if needed
  /// (rewriteMonitor() in monitor_reader.hpp).
  static MonitorWriter append(const std::filesystem::path& path, double tStart) {
    return MonitorWriter(OpenTag{}, path, "ab", tStart);
  }

  MonitorWriter(const MonitorWriter&) = delete;
  MonitorWriter& operator=(const MonitorWriter&) = delete;
  MonitorWriter(MonitorWriter&& other) noexcept
      : file_(std::exchange(other.file_, nullptr)),
        path_(std::move(other.path_)),
        tStart_(other.tStart_) {}
  MonitorWriter& operator=(MonitorWriter&&) = delete;
  ~MonitorWriter() {
    if (file_) std::fclose(file_);
  }

  /// Writes one row and flushes it. std::system_error if the write fails.
  void write(const MonitorRow& row) { put(formatMonitorRow(row)); }

  /// Seconds since t_start, for the t column.
  [[nodiscard]] double elapsed() const { return unixTimeNow() - tStart_; }
  [[nodiscard]] double tStart() const noexcept { return tStart_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  struct OpenTag {};
  MonitorWriter(OpenTag, const std::filesystem::path& path, const char* mode, double tStart)
      : path_(path), tStart_(tStart) {
    file_ = std::fopen(path.c_str(), mode);
    if (!file_)
      throw std::system_error(errno, std::generic_category(),
                              concat("MonitorWriter: cannot open '", path.string(), "'"));
  }

  void put(std::string_view line) {
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
        std::fputc('\n', file_) == EOF || std::fflush(file_) != 0)
      throw std::system_error(errno ? errno : EIO, std::generic_category(),
                              concat("MonitorWriter: cannot write '", path_.string(), "'"));
  }

  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  double tStart_;
};

}  // namespace aegsbfn::io
