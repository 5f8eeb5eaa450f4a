// examples/common/parameter_table.hpp - the named parameters of a learning
// program, read from a YAML file and written back as the resolved config.
//
// A program registers every parameter it has once, with a pointer to where
// the value lives, a one-line description and (optionally) a list of allowed
// words. Names are "key" or "section.key"; in YAML a section is a mapping:
//   agent:
//     gamma: 0.98
//     actor_shape: [1.0, 1.0, 0.25]
// load() checks the whole file before it changes anything: an unknown key, a
// value of the wrong type, a word not in the list, a number outside its
// type's range (or below the entry's atLeast()), a key given twice, a section
// given twice, a second YAML document, or a file that does not parse is an
// error naming the file, the line and the key ("cfg.yaml:3: agent.gama:
// unknown key"). setFromText() reads a command-line flag's value through the
// same checks and gives the same message after the flag's name
// ("--trials (run.trials): expected a whole number from 0 to ..., got '-1'");
// numbers are read by number_parse.hpp in both paths. Other range checks are
// left to the parameter structs of the library, which report every problem
// at once.
//
// Thread safety: not thread-safe; used from main() only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/number_parse.hpp"

namespace aegsbfn::examples {

class ParameterTable {
 public:
  using Target = std::variant<double*, int*, std::int64_t*, std::uint64_t*, bool*, std::string*,
                              std::vector<double>*>;

  struct Entry {
    std::string name;
    Target target;
    std::string help;
    std::vector<std::string> choices;  ///< allowed words for a string (empty: any)
    bool emptyAllowed = false;         ///< a list that may be empty ([] means "unset")
    std::optional<long long> minimum;  ///< smallest whole number allowed (integer entries)
  };

  /// Registers a parameter. @param name "key" or "section.key".
  void add(std::string name, Target target, std::string help,
           std::vector<std::string> choices = {}) {
    if (find(name) != nullptr) throw std::logic_error("ParameterTable: duplicate name " + name);
    entries_.push_back(
        Entry{std::move(name), target, std::move(help), std::move(choices), false, std::nullopt});
  }

  /// Registers a list parameter that may be empty (`[]`), for lists whose
  /// empty value means "derived elsewhere" (say so in help).
  void addOptionalList(std::string name, std::vector<double>* target, std::string help) {
    add(std::move(name), target, std::move(help));
    entries_.back().emptyAllowed = true;
  }

  /// Sets the smallest value of an integer entry (checked in load() and setFromText()).
  void atLeast(const std::string& name, long long minimum) {
    for (Entry& e : entries_)
      if (e.name == name) {
        e.minimum = minimum;
        return;
      }
    throw std::logic_error("ParameterTable::atLeast: no entry " + name);
  }

  /// Sets one entry from a command-line flag's text, through load()'s checks.
  /// Throws std::runtime_error "<flag> (<name>): <problem>".
  void setFromText(const std::string& name, const std::string& text, const std::string& flag) {
    const Entry* entry = find(name);
    if (entry == nullptr) throw std::logic_error("ParameterTable::setFromText: no entry " + name);
    const YAML::Node value(text);
    const std::string bad = validate(*entry, value);
    if (!bad.empty()) throw std::runtime_error(flag + " (" + name + "): " + bad);
    assign(*entry, value);
  }

  [[nodiscard]] const std::vector<Entry>& entries() const noexcept { return entries_; }

  [[nodiscard]] const Entry* find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  /// A key that is not one any more (its value has another owner): a config
  /// that sets it is refused with `why`, e.g. "the control period is agent.dt".
  void retire(const std::string& name, const std::string& why) { retired_[name] = why; }

  /// Reads a YAML file; throws std::runtime_error "<file>:<line>: <key>: <problem>"
  /// listing every problem. Nothing is assigned unless the whole file is valid.
  void load(const std::string& path) {
    // One document: YAML::LoadFile reads the first, secondDocumentLine finds
    // a second in the text. (YAML::LoadAllFromFile runs away on some damaged
    // files, tests/fuzz/regression/config/loadall-runs-away.yaml.)
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw std::runtime_error(path + ": cannot open the config file");
    } catch (const YAML::ParserException& e) {
      throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
    {
      std::ifstream text(path, std::ios::binary);
      if (const int line = secondDocumentLine(text); line > 0)
        throw std::runtime_error(path + ":" + std::to_string(line) +
                                 ": a second YAML document; a config file holds one");
    }
    std::vector<std::pair<const Entry*, YAML::Node>> assignments;
    std::string problems;
    auto problem = [&](const YAML::Node& node, const std::string& key, const std::string& what) {
      if (!problems.empty()) problems += "\n";
      problems += path + ":" + std::to_string(node.Mark().line + 1) + ": " + key + ": " + what;
    };
    if (root.IsNull()) return;  // an empty file sets nothing
    if (!root.IsMap()) {
      problem(root, "(top level)", "expected a mapping of keys to values");
      throw std::runtime_error(problems);
    }
    std::map<std::string, int> seen;  // key or section -> line it was first given on
    auto firstTime = [&](const std::string& name, const YAML::Node& keyNode, const char* what) {
      const int line = keyNode.Mark().line + 1;
      const auto [it, inserted] = seen.emplace(name, line);
      if (!inserted)
        problem(keyNode, name,
                std::string(what) + " (first at line " + std::to_string(it->second) + ")");
      return inserted;
    };
    for (const auto& item : root) {
      const std::string key = item.first.Scalar();  // "" for a non-scalar key: unknown
      if (item.second.IsMap()) {
        if (!firstTime(key, item.first, "repeated section")) continue;
        for (const auto& inner : item.second) {
          const std::string name = key + "." + inner.first.Scalar();
          if (firstTime(name, inner.first, "duplicate key"))
            check(name, inner.first, inner.second, assignments, problem);
        }
      } else if (firstTime(key, item.first, "duplicate key")) {
        check(key, item.first, item.second, assignments, problem);
      }
    }
    if (!problems.empty()) throw std::runtime_error(problems);
    for (const auto& [entry, node] : assignments) assign(*entry, node);
  }

  /// The current values as YAML: each section once, as a mapping, sections in
  /// the order of their first key's registration, keys in registration order
  /// (a program may add a key to a section declared before; load() refuses a
  /// repeated section).
  [[nodiscard]] std::string toYaml() const {
    auto sectionOf = [](const std::string& name) {
      const auto dot = name.find('.');
      return dot == std::string::npos ? std::string() : name.substr(0, dot);
    };
    std::vector<std::string> sections;
    for (const Entry& e : entries_)
      if (std::find(sections.begin(), sections.end(), sectionOf(e.name)) == sections.end())
        sections.push_back(sectionOf(e.name));
    YAML::Emitter out;
    out.SetDoublePrecision(17);
    out << YAML::BeginMap;
    for (const std::string& section : sections) {
      if (!section.empty()) out << YAML::Key << section << YAML::Value << YAML::BeginMap;
      for (const Entry& e : entries_) {
        if (sectionOf(e.name) != section) continue;
        out << YAML::Key << (section.empty() ? e.name : e.name.substr(section.size() + 1))
            << YAML::Value;
        emit(out, e.target);
      }
      if (!section.empty()) out << YAML::EndMap;
    }
    out << YAML::EndMap;
    return std::string(out.c_str()) + "\n";
  }

  /// The current value of an entry as YAML flow text (17 significant digits).
  [[nodiscard]] static std::string valueText(const Entry& e) {
    YAML::Emitter value;
    value.SetDoublePrecision(17);
    value << YAML::Flow;
    emit(value, e.target);
    return value.c_str();
  }

  /// One line per parameter: name, current value, description.
  [[nodiscard]] std::string describe() const {
    std::ostringstream text;
    for (const Entry& e : entries_) {
      YAML::Emitter value;
      value.SetDoublePrecision(8);
      value << YAML::Flow;
      emit(value, e.target);
      text << "  " << e.name << " = " << value.c_str() << "\n      " << e.help;
      if (!e.choices.empty()) {
        text << " (one of:";
        for (const auto& c : e.choices) text << " " << c;
        text << ")";
      }
      text << "\n";
    }
    return text.str();
  }

 private:
  template <class Problem>
  void check(const std::string& name, const YAML::Node& keyNode, const YAML::Node& value,
             std::vector<std::pair<const Entry*, YAML::Node>>& assignments, Problem& problem) {
    const Entry* entry = find(name);
    if (entry == nullptr) {
      const auto r = retired_.find(name);
      problem(keyNode, name, r == retired_.end() ? "unknown key" : "not a key: " + r->second);
      return;
    }
    const std::string bad = validate(*entry, value);
    if (!bad.empty()) {
      problem(value, name, bad);
      return;
    }
    assignments.emplace_back(entry, value);
  }

  /// Line (1-based) at which a second YAML document of the file starts, or 0
  /// for a file of one document. Found in the text, because YAML::LoadFile
  /// reads the first document only (and YAML::LoadAllFromFile runs away on
  /// some damaged files). A marker is "---" or "..." at column 0 followed by
  /// a blank or the line's end; YAML forbids both inside any scalar, so a
  /// column-0 marker is always one. A "---" before any content opens the first
  /// document. The line named is the second document's first content line,
  /// or its marker when the document is empty or its content begins on the
  /// marker's line.
  static int secondDocumentLine(std::istream& in) {
    auto isMarker = [](const std::string& t, const char* m) {
      return t.compare(0, 3, m) == 0 &&
             (t.size() == 3 || t[3] == ' ' || t[3] == '\t' || t[3] == '\r');
    };
    auto isContent = [](const std::string& t) {
      const auto first = t.find_first_not_of(" \t\r");
      return first != std::string::npos && t[first] != '#' && t[first] != '%';
    };
    std::string text;
    int line = 0, marker = 0;  // marker: the line of the second document's "---"
    bool begun = false;        // the first document has begun (content or "---")
    bool ended = false;        // ... and has ended ("---" or "..." after it began)
    while (std::getline(in, text)) {
      ++line;
      const bool start = isMarker(text, "---");
      const bool stop = isMarker(text, "...");
      const bool contentOnMarker = (start || stop) && isContent(text.substr(3));
      if (ended) {  // whatever follows belongs to another document
        if (start && marker == 0) marker = line;
        if (start ? contentOnMarker : !stop && isContent(text)) return start ? marker : line;
        continue;
      }
      if (start && begun) {
        ended = true;
        marker = line;
        if (contentOnMarker) return line;
      } else if (stop) {
        ended = begun;
      } else if (start || isContent(text)) {
        begun = true;
      }
    }
    return marker;
  }

  template <class Int>
  static std::optional<Int> parseInteger(const Entry& e, const std::string& s, std::string& why) {
    Int lo = std::numeric_limits<Int>::min();
    if (e.minimum && *e.minimum > static_cast<long long>(lo)) lo = static_cast<Int>(*e.minimum);
    return parseWholeNumber<Int>(s, lo, std::numeric_limits<Int>::max(), why);
  }
  static bool parseBool(const YAML::Node& n, bool& out) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes") return out = true, true;
    if (s == "false" || s == "False" || s == "no") return out = false, true;
    return false;
  }

  // Returns "" if value suits the entry, else what was wrong.
  static std::string validate(const Entry& e, const YAML::Node& value) {
    const std::string got = value.IsScalar()     ? "'" + value.Scalar() + "'"
                            : value.IsSequence() ? std::string("a list")
                            : value.IsMap()      ? std::string("a mapping")
                                                 : std::string("nothing");
    bool b = false;
    std::string why;
    return std::visit(
        [&](auto* p) -> std::string {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            if (!value.IsScalar()) return "expected a finite number, got " + got;
            return parseRealNumber(value.Scalar(), why) ? "" : why;
          } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t> ||
                               std::is_same_v<T, std::uint64_t>) {
            if (!value.IsScalar()) return "expected a whole number, got " + got;
            return parseInteger<T>(e, value.Scalar(), why) ? "" : why;
          } else if constexpr (std::is_same_v<T, bool>) {
            return parseBool(value, b) ? "" : "expected true or false, got " + got;
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!value.IsScalar()) return "expected a word, got " + got;
            if (e.choices.empty()) return "";
            for (const auto& c : e.choices)
              if (c == value.Scalar()) return "";
            std::string list;
            for (const auto& c : e.choices) list += (list.empty() ? "" : ", ") + c;
            return "expected one of " + list + ", got " + got;
          } else {
            if (!value.IsSequence() || (value.size() == 0 && !e.emptyAllowed))
              return std::string(e.emptyAllowed ? "expected a list of numbers, got "
                                                : "expected a non-empty list of numbers, got ") +
                     got;
            for (std::size_t k = 0; k < value.size(); ++k) {
              if (!value[k].IsScalar())
                return "entry " + std::to_string(k) + ": expected a finite number";
              if (!parseRealNumber(value[k].Scalar(), why))
                return "entry " + std::to_string(k) + ": " + why;
            }
            return "";
          }
        },
        e.target);
  }

  static void assign(const Entry& e, const YAML::Node& value) {
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          bool b = false;
          std::string why;
          if constexpr (std::is_same_v<T, double>) {
            *p = *parseRealNumber(value.Scalar(), why);
          } else if constexpr (std::is_same_v<T, bool>) {
            parseBool(value, b);
            *p = b;
          } else if constexpr (std::is_same_v<T, std::string>) {
            *p = value.Scalar();
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            p->clear();
            for (std::size_t k = 0; k < value.size(); ++k)
              p->push_back(*parseRealNumber(value[k].Scalar(), why));
          } else {
            *p = *parseInteger<T>(e, value.Scalar(), why);
          }
        },
        e.target);
  }

  static void emit(YAML::Emitter& out, const Target& target) {
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, std::vector<double>>) {
            out << YAML::Flow << YAML::BeginSeq;
            for (double v : *p) out << v;
            out << YAML::EndSeq;
          } else if constexpr (std::is_same_v<T, bool>) {
            out << (*p ? "true" : "false");
          } else {
            out << *p;
          }
        },
        target);
  }

  std::vector<Entry> entries_;
  std::map<std::string, std::string> retired_;  ///< name -> why it is not a key
};

}  // namespace aegsbfn::examples
