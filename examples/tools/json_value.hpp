// json_value.hpp - JsonValue, a small strict JSON reader for the run files
// (summary.json, the JSON header line of monitor.csv) and a string escaper
// for the JSON the tools write. No paper equation.
//
// The reader accepts RFC 8259 JSON only: no comments, no trailing commas, no
// NaN/Infinity, nothing after the top-level value. A syntax error throws
// std::runtime_error "<source>:<line>:<column>: <what was expected>, got ...".
// Objects keep their keys in file order; a repeated key is an error.
//
// Thread safety: values are immutable after parsing; parse() is reentrant.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::tools {

class JsonValue {
 public:
  enum class Kind { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;

  JsonValue() = default;

  /// Parses a whole document. @param source names the text in messages (a
  /// file path); @param line, @param column where the text starts in that
  /// file (for a JSON line embedded in another file), from 1.
  [[nodiscard]] static JsonValue parse(std::string_view text, const std::string& source,
                                       std::size_t line = 1, std::size_t column = 1) {
    Parser p{text, source, line, column};
    p.skipSpace();
    JsonValue v = p.value(0);
    p.skipSpace();
    if (p.pos < text.size()) p.fail("end of the document", p.peekText());
    return v;
  }

  [[nodiscard]] Kind kind() const noexcept { return static_cast<Kind>(data_.index()); }
  [[nodiscard]] bool isNull() const noexcept { return kind() == Kind::Null; }
  [[nodiscard]] bool isNumber() const noexcept { return kind() == Kind::Number; }
  [[nodiscard]] bool isString() const noexcept { return kind() == Kind::String; }
  [[nodiscard]] bool isObject() const noexcept { return kind() == Kind::Object; }

  [[nodiscard]] double number() const { return std::get<double>(data_); }
  [[nodiscard]] bool boolean() const { return std::get<bool>(data_); }
  [[nodiscard]] const std::string& string() const { return std::get<std::string>(data_); }
  [[nodiscard]] const Array& array() const { return std::get<Array>(data_); }
  [[nodiscard]] const Object& object() const { return std::get<Object>(data_); }

  /// The member named key of an object, or nullptr (also when not an object).
  [[nodiscard]] const JsonValue* find(std::string_view key) const {
    if (!isObject()) return nullptr;
    for (const auto& [k, v] : object())
      if (k == key) return &v;
    return nullptr;
  }

  /// Quotes and escapes s as a JSON string.
  [[nodiscard]] static std::string quote(std::string_view s) {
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
            static constexpr char hex[] = "0123456789abcdef";
            out += "\\u00";
            out += hex[(c >> 4) & 0xf];
            out += hex[c & 0xf];
          } else {
            out += c;
          }
      }
    }
    return out + "\"";
  }

 private:
  std::variant<std::monostate, bool, double, std::string, Array, Object> data_;

  template <class T>
  explicit JsonValue(T v) : data_(std::move(v)) {}

  struct Parser {
    std::string_view text;
    const std::string& source;
    std::size_t firstLine = 1;
    std::size_t firstColumn = 1;
    std::size_t pos = 0;
    static constexpr int maxDepth = 64;

    [[noreturn]] void fail(std::string_view expected, std::string_view got) const {
      std::size_t line = firstLine, column = firstColumn;
      for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
        if (text[i] == '\n') {
          ++line;
          column = 1;
        } else {
          ++column;
        }
      }
      throw std::runtime_error(
          concat(source, ":", line, ":", column, ": expected ", expected, ", got ", got));
    }
    [[nodiscard]] std::string peekText() const {
      if (pos >= text.size()) return "end of input";
      const std::string_view s = text.substr(pos, 12);
      return concat("'", s.substr(0, s.find_first_of("\r\n")), "'");
    }
    void skipSpace() {
      while (pos < text.size() &&
             (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n' || text[pos] == '\r'))
        ++pos;
    }
    void expectWord(std::string_view w) {
      if (text.substr(pos, w.size()) != w) fail(concat("'", w, "'"), peekText());
      pos += w.size();
    }

    JsonValue value(int depth) {
      if (depth > maxDepth) fail("at most 64 nested arrays/objects", "deeper nesting");
      if (pos >= text.size()) fail("a value", "end of input");
      switch (text[pos]) {
        case '{':
          return object(depth);
        case '[':
          return array(depth);
        case '"':
          return JsonValue(string());
        case 't':
          expectWord("true");
          return JsonValue(true);
        case 'f':
          expectWord("false");
          return JsonValue(false);
        case 'n':
          expectWord("null");
          return JsonValue();
        default:
          return JsonValue(number());
      }
    }

    JsonValue object(int depth) {
      ++pos;  // '{'
      Object members;
      skipSpace();
      if (pos < text.size() && text[pos] == '}') {
        ++pos;
        return JsonValue(std::move(members));
      }
      for (;;) {
        skipSpace();
        if (pos >= text.size() || text[pos] != '"') fail("a quoted key", peekText());
        const std::size_t keyPos = pos;
        std::string key = string();
        for (const auto& m : members)
          if (m.first == key) {
            pos = keyPos;
            fail("unique keys", concat("a second '", key, "'"));
          }
        skipSpace();
        if (pos >= text.size() || text[pos] != ':') fail("':'", peekText());
        ++pos;
        skipSpace();
        JsonValue v = value(depth + 1);
        members.emplace_back(std::move(key), std::move(v));
        skipSpace();
        if (pos < text.size() && text[pos] == ',') {
          ++pos;
          continue;
        }
        if (pos < text.size() && text[pos] == '}') {
          ++pos;
          return JsonValue(std::move(members));
        }
        fail("',' or '}'", peekText());
      }
    }

    JsonValue array(int depth) {
      ++pos;  // '['
      Array items;
      skipSpace();
      if (pos < text.size() && text[pos] == ']') {
        ++pos;
        return JsonValue(std::move(items));
      }
      for (;;) {
        skipSpace();
        items.push_back(value(depth + 1));
        skipSpace();
        if (pos < text.size() && text[pos] == ',') {
          ++pos;
          continue;
        }
        if (pos < text.size() && text[pos] == ']') {
          ++pos;
          return JsonValue(std::move(items));
        }
        fail("',' or ']'", peekText());
      }
    }

    unsigned hex4() {
      unsigned v = 0;
      for (int i = 0; i < 4; ++i, ++pos) {
        if (pos >= text.size()) fail("4 hex digits after \\u", "end of input");
        const char c = text[pos];
        v <<= 4;
        if (c >= '0' && c <= '9')
          v |= unsigned(c - '0');
        else if (c >= 'a' && c <= 'f')
          v |= unsigned(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
          v |= unsigned(c - 'A' + 10);
        else
          fail("4 hex digits after \\u", peekText());
      }
      return v;
    }

    static void appendUtf8(std::string& out, unsigned cp) {
      if (cp < 0x80) {
        out += char(cp);
      } else if (cp < 0x800) {
        out += char(0xC0 | (cp >> 6));
        out += char(0x80 | (cp & 0x3F));
      } else if (cp < 0x10000) {
        out += char(0xE0 | (cp >> 12));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
      } else {
        out += char(0xF0 | (cp >> 18));
        out += char(0x80 | ((cp >> 12) & 0x3F));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
      }
    }

    std::string string() {
      ++pos;  // opening quote
      std::string out;
      for (;;) {
        if (pos >= text.size()) fail("a closing '\"'", "end of input");
        const char c = text[pos];
        if (c == '"') {
          ++pos;
          return out;
        }
        if (static_cast<unsigned char>(c) < 0x20) fail("no control character in a string", "one");
        if (c != '\\') {
          out += c;
          ++pos;
          continue;
        }
        ++pos;
        if (pos >= text.size()) fail("an escape", "end of input");
        const char e = text[pos++];
        switch (e) {
          case '"':
            out += '"';
            break;
          case '\\':
            out += '\\';
            break;
          case '/':
            out += '/';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          case 'n':
            out += '\n';
            break;
          case 'r':
            out += '\r';
            break;
          case 't':
            out += '\t';
            break;
          case 'u': {
            unsigned cp = hex4();
            if (cp >= 0xD800 && cp < 0xDC00) {
              if (text.substr(pos, 2) != "\\u") fail("a low surrogate", peekText());
              pos += 2;
              const unsigned lo = hex4();
              if (lo < 0xDC00 || lo >= 0xE000) fail("a low surrogate", "another code");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            }
            appendUtf8(out, cp);
            break;
          }
          default:
            --pos;
            fail("one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\u", peekText());
        }
      }
    }

    double number() {
      const std::size_t start = pos;
      auto digits = [&] {
        const std::size_t d = pos;
        while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') ++pos;
        return pos - d;
      };
      if (pos < text.size() && text[pos] == '-') ++pos;
      if (pos < text.size() && text[pos] == '0') {
        ++pos;
      } else if (digits() == 0) {
        pos = start;
        fail("a value", peekText());
      }
      if (pos < text.size() && text[pos] == '.') {
        ++pos;
        if (digits() == 0) fail("a digit after '.'", peekText());
      }
      if (pos < text.size() && (text[pos] == 'e' || text[pos] == 'E')) {
        ++pos;
        if (pos < text.size() && (text[pos] == '+' || text[pos] == '-')) ++pos;
        if (digits() == 0) fail("a digit in the exponent", peekText());
      }
      const std::string s(text.substr(start, pos - start));
      return std::strtod(s.c_str(), nullptr);
    }
  };
};

}  // namespace aegsbfn::tools
