// aegsbfn/io/monitor_reader.hpp - reads monitor.csv back (plots, resume,
// tests), strictly: the '#'-JSON first line with t_start and env_id, the
// exact header of monitor_writer.hpp, and nine fields per row. Any deviation
// is a std::runtime_error naming the file, the line and the column.
//
// truncateMonitor() cuts a log back to the rows of trials <= N (atomically),
// which is what a resume from a checkpoint taken after trial N needs: rows
// written after that checkpoint are dropped and then re-created by the
// resumed run. A last data row without its newline (the writer was killed
// in the middle of it) is dropped too: the writer ends every row, so such a
// row is always one the resumed run writes again. readMonitor() with
// MonitorTail::DropTorn reads a file the same way without changing it.
//
// Thread safety: pure functions over files and strings.
#pragma once

#include <cctype>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/monitor_row.hpp"
#include "aegsbfn/io/monitor_writer.hpp"

namespace aegsbfn::io {

struct MonitorLog {
  double tStart = 0.0;
  std::string envId;
  std::vector<MonitorRow> rows;
  bool tornLastLine = false;  ///< a cut last data row was dropped (MonitorTail::DropTorn)
};

/// What a last line without a newline is: an error, or (after the header) a
/// row cut short that is dropped.
enum class MonitorTail { Strict, DropTorn };

namespace detail {

[[noreturn]] inline void monitorError(const std::string& source, std::size_t line,
                                      const std::string& what) {
  throw std::runtime_error(concat(source, ":", line, ": ", what));
}

/// Parses the flat JSON object of the first line (string and number values).
inline void parseMonitorJson(std::string_view s, const std::string& source, MonitorLog& log) {
  std::size_t i = 0;
  const auto ws = [&] {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  };
  const auto fail = [&](const std::string& what) {
    monitorError(source, 1, concat("column ", i + 2, ": ", what));
  };
  const auto parseString = [&]() -> std::string {
    if (i >= s.size() || s[i] != '"') fail("expected '\"'");
    ++i;
    std::string out;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (c == '\\') {
        if (i >= s.size()) fail("unterminated escape");
        const char e = s[i++];
        switch (e) {
          case '"':
          case '\\':
          case '/':
            c = e;
            break;
          case 'n':
            c = '\n';
            break;
          case 't':
            c = '\t';
            break;
          case 'r':
            c = '\r';
            break;
          case 'b':
            c = '\b';
            break;
          case 'f':
            c = '\f';
            break;
          case 'u': {
            unsigned code = 0;
            if (i + 4 > s.size() ||
                std::from_chars(s.data() + i, s.data() + i + 4, code, 16).ptr != s.data() + i + 4)
              fail("bad \\u escape");
            i += 4;
            if (code > 0x7F) fail("non-ASCII \\u escapes are not supported");
            c = char(code);
            break;
          }
          default:
            fail(concat("unknown escape \\", e));
        }
      }
      out += c;
    }
    if (i >= s.size()) fail("unterminated string");
    ++i;
    return out;
  };
  bool haveStart = false, haveEnv = false;
  ws();
  if (i >= s.size() || s[i] != '{') fail("expected '{'");
  ++i;
  ws();
  while (i < s.size() && s[i] != '}') {
    const std::string key = parseString();
    ws();
    if (i >= s.size() || s[i] != ':') fail("expected ':'");
    ++i;
    ws();
    if (i < s.size() && s[i] == '"') {
      const std::string value = parseString();
      if (key == "env_id") {
        log.envId = value;
        haveEnv = true;
      } else if (key == "t_start") {
        fail("t_start must be a number");
      }
    } else {
      double v = 0.0;
      const auto res = std::from_chars(s.data() + i, s.data() + s.size(), v);
      if (res.ec != std::errc()) fail(concat("expected a value for '", key, "'"));
      i = std::size_t(res.ptr - s.data());
      if (key == "t_start") {
        log.tStart = v;
        haveStart = true;
      } else if (key == "env_id") {
        fail("env_id must be a string");
      }
    }
    ws();
    if (i < s.size() && s[i] == ',') {
      ++i;
      ws();
    } else if (i >= s.size() || s[i] != '}') {
      fail("expected ',' or '}'");
    }
  }
  if (i >= s.size()) fail("expected '}'");
  ++i;
  ws();
  if (i != s.size()) fail("trailing characters after the JSON object");
  if (!haveStart) fail("the JSON object has no t_start");
  if (!haveEnv) fail("the JSON object has no env_id");
}

template <class T>
T parseField(std::string_view text, const std::string& source, std::size_t line, int column,
             const char* name) {
  T v{};
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size())
    monitorError(source, line,
                 concat("column ", column, " (", name, "): expected a number, got '", text, "'"));
  return v;
}

}  // namespace detail

/// Parses monitor.csv text. @param source the file name for messages.
[[nodiscard]] inline MonitorLog parseMonitor(std::string_view text, const std::string& source,
                                             MonitorTail tail = MonitorTail::Strict) {
  MonitorLog log;
  std::size_t pos = 0, lineNo = 0;
  const auto nextLine = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos && tail == MonitorTail::DropTorn && lineNo >= 2) {
      log.tornLastLine = true;  // a data row cut short: dropped
      pos = text.size();
      return false;
    }
    if (end == std::string_view::npos) {
      // The writer ends every line; a last line without '\n' was cut short.
      detail::monitorError(source, lineNo + 1, "incomplete last line (no newline)");
    }
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++lineNo;
    return true;
  };
  std::string_view line;
  if (!nextLine(line)) detail::monitorError(source, 1, "empty file");
  if (line.empty() || line[0] != '#')
    detail::monitorError(source, 1, "expected '#' and a JSON object with t_start and env_id");
  detail::parseMonitorJson(line.substr(1), source, log);
  if (!nextLine(line)) detail::monitorError(source, 2, "missing header");
  if (line != monitorHeader)
    detail::monitorError(source, 2,
                         concat("expected header '", monitorHeader, "', got '", line, "'"));
  while (nextLine(line)) {
    std::string_view fields[9];
    int n = 0;
    std::size_t start = 0;
    for (std::size_t k = 0; k <= line.size(); ++k) {
      if (k == line.size() || line[k] == ',') {
        if (n == 9) detail::monitorError(source, lineNo, "more than 9 fields");
        fields[n++] = line.substr(start, k - start);
        start = k + 1;
      }
    }
    if (n != 9) detail::monitorError(source, lineNo, concat("expected 9 fields, got ", n));
    MonitorRow row;
    row.r = detail::parseField<double>(fields[0], source, lineNo, 1, "r");
    row.l = detail::parseField<std::int64_t>(fields[1], source, lineNo, 2, "l");
    row.t = detail::parseField<double>(fields[2], source, lineNo, 3, "t");
    row.trial = detail::parseField<std::uint64_t>(fields[3], source, lineNo, 4, "trial");
    const int success = detail::parseField<int>(fields[4], source, lineNo, 5, "success");
    if (success != 0 && success != 1)
      detail::monitorError(source, lineNo,
                           concat("column 5 (success): expected 0 or 1, got ", success));
    row.success = success == 1;
    row.actorUnits = detail::parseField<std::int64_t>(fields[5], source, lineNo, 6, "actor_units");
    row.criticUnits =
        detail::parseField<std::int64_t>(fields[6], source, lineNo, 7, "critic_units");
    row.allocations =
        detail::parseField<std::uint64_t>(fields[7], source, lineNo, 8, "allocations");
    row.eliminations =
        detail::parseField<std::uint64_t>(fields[8], source, lineNo, 9, "eliminations");
    log.rows.push_back(row);
  }
  return log;
}

/// Reads and parses a monitor.csv file.
[[nodiscard]] inline MonitorLog readMonitor(const std::filesystem::path& path,
                                            MonitorTail tail = MonitorTail::Strict) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(concat("readMonitor: cannot open '", path.string(), "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return parseMonitor(text.str(), path.string(), tail);
}

/// The text of a whole log (first line, header, rows).
[[nodiscard]] inline std::string formatMonitor(const MonitorLog& log) {
  std::string out = monitorFirstLine(log.tStart, log.envId) + "\n";
  out += monitorHeader;
  out += '\n';
  for (const auto& row : log.rows) out += formatMonitorRow(row) + "\n";
  return out;
}

/// Keeps the rows of trials <= keepTrials (atomic rewrite) and drops a last
/// row cut short; returns the log kept.
inline MonitorLog truncateMonitor(const std::filesystem::path& path, std::uint64_t keepTrials,
                                  FileSystem& fs = posixFileSystem()) {
  MonitorLog log = readMonitor(path, MonitorTail::DropTorn);
  std::erase_if(log.rows, [&](const MonitorRow& r) { return r.trial > keepTrials; });
  const std::string text = formatMonitor(log);
  writeFileAtomically(
      path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), fs);
  return log;
}

}  // namespace aegsbfn::io
