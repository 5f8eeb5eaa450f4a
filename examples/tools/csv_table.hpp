// csv_table.hpp - CsvTable, a comma-separated table with a header row, as
// written by the learning programs (monitor.csv) and the trajectory
// recorder. No paper equation.
//
// Format read: optional leading lines starting with '#' (kept verbatim as
// comments, e.g. the JSON line of a Stable-Baselines3 Monitor file), then a
// header row of unique column names, then data rows with exactly as many
// fields as the header. Fields may be double-quoted ("" inside a quoted
// field is a quote). Blank lines are skipped; CRLF line ends are accepted.
// Columns are kept as text and converted only when asked for, so extra
// columns of any content are ignored. Every error is a std::runtime_error
// "<file>:<line>: ..." (line numbers count every line of the file, from 1).
//
// Thread safety: immutable after construction.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::tools {

class CsvTable {
 public:
  /// Reads a file. Throws std::runtime_error naming the file (and line).
  [[nodiscard]] static CsvTable read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(concat(path, ": cannot open for reading"));
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
  }

  /// Parses text; @param source names it in messages.
  [[nodiscard]] static CsvTable parse(const std::string& text, const std::string& source) {
    CsvTable t;
    t.source_ = source;
    std::size_t lineNo = 0;
    std::size_t pos = 0;
    bool haveHeader = false;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      std::string_view line(text.data() + pos, end - pos);
      pos = end + 1;
      ++lineNo;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
      if (!haveHeader && line.front() == '#') {
        t.comments_.push_back({std::string(line.substr(1)), lineNo});
        continue;
      }
      std::vector<std::string> fields = split(line, source, lineNo);
      if (!haveHeader) {
        for (std::size_t i = 0; i < fields.size(); ++i) {
          if (fields[i].empty())
            throw std::runtime_error(
                concat(source, ":", lineNo, ": header column ", i + 1, " has no name"));
          for (std::size_t j = 0; j < i; ++j)
            if (fields[j] == fields[i])
              throw std::runtime_error(
                  concat(source, ":", lineNo, ": header names column '", fields[i], "' twice"));
        }
        t.header_ = std::move(fields);
        t.headerLine_ = lineNo;
        haveHeader = true;
        continue;
      }
      if (fields.size() != t.header_.size())
        throw std::runtime_error(concat(source, ":", lineNo, ": expected ", t.header_.size(),
                                        " fields as in the header, got ", fields.size()));
      t.rows_.push_back(std::move(fields));
      t.rowLines_.push_back(lineNo);
    }
    if (!haveHeader) throw std::runtime_error(concat(source, ": no header row"));
    return t;
  }

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::vector<std::string>& header() const noexcept { return header_; }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_.size(); }
  /// '#' lines before the header, without the '#', with their line numbers.
  [[nodiscard]] const std::vector<std::pair<std::string, std::size_t>>& comments() const noexcept {
    return comments_;
  }
  /// File line number of data row i (0-based).
  [[nodiscard]] std::size_t lineOf(std::size_t row) const { return rowLines_.at(row); }

  /// Index of a column, or -1.
  [[nodiscard]] long columnIndex(std::string_view name) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == name) return static_cast<long>(i);
    return -1;
  }
  [[nodiscard]] bool hasColumn(std::string_view name) const { return columnIndex(name) >= 0; }

  /// A numeric column. Throws naming the file when the column is missing and
  /// file:line when a field is not a finite number.
  [[nodiscard]] std::vector<double> numbers(std::string_view name) const {
    const long c = columnIndex(name);
    if (c < 0)
      throw std::runtime_error(concat(source_, ":", headerLine_, ": expected a column '", name,
                                      "' in the header, not found"));
    std::vector<double> out;
    out.reserve(rows_.size());
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const std::string& f = rows_[r][static_cast<std::size_t>(c)];
      out.push_back(toNumber(f, name, rowLines_[r]));
    }
    return out;
  }

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::size_t headerLine_ = 0;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> rowLines_;
  std::vector<std::pair<std::string, std::size_t>> comments_;

  [[nodiscard]] double toNumber(const std::string& f, std::string_view column,
                                std::size_t line) const {
    const char* begin = f.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    const bool whole = end != begin && *end == '\0' && f.find_first_of(" \t") == std::string::npos;
    if (!whole || !std::isfinite(v) || errno == ERANGE)
      throw std::runtime_error(concat(source_, ":", line, ": column '", column,
                                      "': expected a finite number, got '", f, "'"));
    return v;
  }

  static std::vector<std::string> split(std::string_view line, const std::string& source,
                                        std::size_t lineNo) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    bool wasQuoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          fields.back() += c;
        }
      } else if (c == ',') {
        fields.emplace_back();
        wasQuoted = false;
      } else if (c == '"' && fields.back().empty() && !wasQuoted) {
        quoted = true;
        wasQuoted = true;
      } else if (wasQuoted) {
        throw std::runtime_error(
            concat(source, ":", lineNo, ": text after a closing quote in field ", fields.size()));
      } else {
        fields.back() += c;
      }
    }
    if (quoted)
      throw std::runtime_error(concat(source, ":", lineNo, ": unterminated quoted field"));
    return fields;
  }
};

}  // namespace aegsbfn::tools
