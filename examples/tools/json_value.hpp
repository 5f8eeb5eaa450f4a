// json_value.hpp - JsonValue, the strict JSON reader of the run files
// (summary.json, the JSON header line of monitor.csv), on nlohmann-json's
// parser; and the string quoting of the JSON the tools write. No paper
// equation.
//
// Accepted: RFC 8259 JSON only, as nlohmann-json reads it with comments off:
// no comments, no trailing commas, no NaN/Infinity, nothing after the
// top-level value. On top of that, a repeated key in an object and nesting
// deeper than 64 arrays/objects are errors (nlohmann keeps the last of two
// keys and nests without bound). Every error throws std::runtime_error
// "<source>:<line>:<column>: <what is wrong>" (the column is the character
// where the parser stopped; a repeated key names the key instead).
// Objects keep their keys in file order.
//
// Thread safety: values are immutable after parsing; parse() is reentrant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/monitor_writer.hpp"

namespace aegsbfn::tools {

class JsonValue {
 public:
  enum class Kind { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;

  /// Deepest nesting of arrays and objects accepted.
  static constexpr int maxDepth = 64;

  JsonValue() = default;

  /// Parses a whole document. @param source names the text in messages (a
  /// file path); @param line, @param column where the text starts in that
  /// file (for a JSON line embedded in another file), from 1.
  [[nodiscard]] static JsonValue parse(std::string_view text, const std::string& source,
                                       std::size_t line = 1, std::size_t column = 1) {
    using Json = nlohmann::ordered_json;
    std::vector<std::set<std::string>> keys;  // one set per open object
    const auto check = [&](int depth, Json::parse_event_t event, Json& parsed) {
      switch (event) {
        case Json::parse_event_t::object_start:
        case Json::parse_event_t::array_start:
          if (depth >= maxDepth)
            throw std::runtime_error(
                concat(source, ": nesting deeper than ", maxDepth, " arrays/objects"));
          if (event == Json::parse_event_t::object_start) keys.emplace_back();
          break;
        case Json::parse_event_t::object_end:
          keys.pop_back();
          break;
        case Json::parse_event_t::key:
          if (!keys.back().insert(parsed.get<std::string>()).second)
            throw std::runtime_error(concat(source,
                                            ": expected unique keys in an object, got a second '",
                                            parsed.get<std::string>(), "'"));
          break;
        default:
          break;
      }
      return true;
    };
    try {
      return fromJson(Json::parse(text.begin(), text.end(), check));
    } catch (const Json::parse_error& e) {
      throw std::runtime_error(positioned(e, text, source, line, column));
    }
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

  /// Quotes and escapes s as a JSON string (the library's io::jsonString, the
  /// one quoting every JSON text of the project uses).
  [[nodiscard]] static std::string quote(std::string_view s) { return io::jsonString(s); }

 private:
  std::variant<std::monostate, bool, double, std::string, Array, Object> data_;

  template <class T>
  explicit JsonValue(T v) : data_(std::move(v)) {}

  // The depth check of parse() bounds this recursion.
  static JsonValue fromJson(const nlohmann::ordered_json& j) {
    switch (j.type()) {
      case nlohmann::ordered_json::value_t::null:
        return JsonValue();
      case nlohmann::ordered_json::value_t::boolean:
        return JsonValue(j.get<bool>());
      case nlohmann::ordered_json::value_t::number_integer:
      case nlohmann::ordered_json::value_t::number_unsigned:
      case nlohmann::ordered_json::value_t::number_float:
        return JsonValue(j.get<double>());
      case nlohmann::ordered_json::value_t::string:
        return JsonValue(j.get<std::string>());
      case nlohmann::ordered_json::value_t::array: {
        Array a;
        a.reserve(j.size());
        for (const auto& e : j) a.push_back(fromJson(e));
        return JsonValue(std::move(a));
      }
      case nlohmann::ordered_json::value_t::object: {
        Object o;
        o.reserve(j.size());
        for (const auto& [k, v] : j.items()) o.emplace_back(k, fromJson(v));
        return JsonValue(std::move(o));
      }
      default:  // binary and discarded values do not come out of a text parse
        throw std::runtime_error("JsonValue: unexpected JSON value type");
    }
  }

  // "<source>:<line>:<column>: <nlohmann's reason>", the position of the
  // character the parser stopped at (nlohmann's byte count, 1-based), counted
  // from where the text starts in its file.
  static std::string positioned(const nlohmann::ordered_json::parse_error& e, std::string_view text,
                                const std::string& source, std::size_t firstLine,
                                std::size_t firstColumn) {
    const std::size_t stop = e.byte == 0 ? 0 : e.byte - 1;
    std::size_t line = firstLine, column = firstColumn;
    for (std::size_t i = 0; i < stop && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string reason = e.what();
    const std::size_t colon = reason.find(": ");  // after "... at line L, column C"
    if (colon != std::string::npos) reason.erase(0, colon + 2);
    return concat(source, ":", line, ":", column, ": ", reason);
  }
};

}  // namespace aegsbfn::tools
