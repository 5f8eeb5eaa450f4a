// examples/common/run_outputs.hpp - the files a learning program writes into
// its --out folder besides monitor.csv (aegsbfn::io::MonitorWriter) and the
// checkpoints (aegsbfn::io): config.yaml and summary.json (each replaced
// atomically: written to a temporary file in the same folder, fsync'ed,
// renamed, folder fsync'ed, so a reader never sees half a file).
//
// Thread safety: not thread-safe; used from main() only.
#pragma once

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace aegsbfn::examples {

/// Shortest text that reads back to the same double; "null" if not finite.
inline std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, res.ptr);
}

inline std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char u[8];
      std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(c));
      out += u;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// Replaces path with text atomically and durably; std::system_error on failure
/// (the temporary file is removed, an existing file is left as it was).
inline void writeTextAtomically(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::string temp = (dir / (path.filename().string() + "." + std::to_string(::getpid()) + ".tmp")).string();
  auto fail = [&](const char* what) {
    const int err = errno ? errno : EIO;
    ::unlink(temp.c_str());
    throw std::system_error(err, std::generic_category(),
                            std::string(what) + " '" + path.string() + "'");
  };
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create a temporary file for");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("cannot write");
    }
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot fsync");
  }
  if (::close(fd) != 0) fail("cannot close");
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename into");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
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
