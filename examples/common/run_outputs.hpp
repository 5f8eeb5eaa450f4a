// examples/common/run_outputs.hpp - the files a learning program writes into
// its --out folder besides monitor.csv (aegsbfn::io::MonitorWriter) and the
// checkpoints (aegsbfn::io): config.yaml and summary.json (each replaced
// atomically: written to a temporary file in the same folder, fsync'ed,
// renamed, folder fsync'ed, so a reader never sees half a file).
//
// Thread safety: not thread-safe; used from main() only.
#pragma once

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/monitor_writer.hpp"

namespace aegsbfn::examples {

/// Shortest text that reads back to the same double; "null" if not finite.
inline std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, res.ptr);
}

using io::jsonString;

/// Replaces path with text atomically and durably (io::writeFileAtomically);
/// std::system_error on failure, with the previous file left as it was.
inline void writeTextAtomically(const std::filesystem::path& path, std::string_view text) {
  io::writeFileAtomically(
      path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

/// A flat JSON object built field by field, in insertion order.
class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::string_view value) {
    return raw(key, jsonString(value));
  }
  JsonObject& add(std::string_view key, const char* value) { return raw(key, jsonString(value)); }
  JsonObject& add(std::string_view key, double value) { return raw(key, jsonNumber(value)); }
  JsonObject& add(std::string_view key, long long value) { return raw(key, std::to_string(value)); }
  JsonObject& add(std::string_view key, unsigned long long value) {
    return raw(key, std::to_string(value));
  }
  JsonObject& add(std::string_view key, bool value) { return raw(key, value ? "true" : "false"); }
  template <class T>
  JsonObject& add(std::string_view key, const std::optional<T>& value) {
    if (!value) return raw(key, "null");
    return add(key, *value);
  }
  JsonObject& raw(std::string_view key, std::string_view json) {
    fields_.emplace_back(std::string(key), std::string(json));
    return *this;
  }
  [[nodiscard]] std::string text() const {
    std::string out = "{\n";
    for (std::size_t i = 0; i < fields_.size(); ++i)
      out += "  " + jsonString(fields_[i].first) + ": " + fields_[i].second +
             (i + 1 < fields_.size() ? ",\n" : "\n");
    return out + "}\n";
  }

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

}  // namespace aegsbfn::examples
