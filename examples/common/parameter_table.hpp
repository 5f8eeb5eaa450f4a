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
// value of the wrong type, a word not in the list, or a file that does not
// parse is an error naming the file, the line and the key
// ("cfg.yaml:3: agent.gama: unknown key"). Range checks are left to the
// parameter structs of the library, which report every problem at once.
//
// Thread safety: not thread-safe; used from main() only.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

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
  };

  /// Registers a parameter. @param name "key" or "section.key".
  void add(std::string name, Target target, std::string help,
           std::vector<std::string> choices = {}) {
    if (find(name) != nullptr) throw std::logic_error("ParameterTable: duplicate name " + name);
    entries_.push_back(Entry{std::move(name), target, std::move(help), std::move(choices)});
  }

  /// Registers a list parameter that may be empty (`[]`), for lists whose
  /// empty value means "derived elsewhere" (say so in help).
  void addOptionalList(std::string name, std::vector<double>* target, std::string help) {
    add(std::move(name), target, std::move(help));
    entries_.back().emptyAllowed = true;
  }

  [[nodiscard]] const std::vector<Entry>& entries() const noexcept { return entries_; }

  [[nodiscard]] const Entry* find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  /// Reads a YAML file; throws std::runtime_error "<file>:<line>: <key>: <problem>"
  /// listing every problem. Nothing is assigned unless the whole file is valid.
  void load(const std::string& path) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw std::runtime_error(path + ": cannot open the config file");
    } catch (const YAML::ParserException& e) {
      throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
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
    for (const auto& item : root) {
      const std::string key = item.first.Scalar();  // "" for a non-scalar key: unknown
      if (item.second.IsMap()) {
        for (const auto& inner : item.second) {
          const std::string name = key + "." + inner.first.Scalar();
          check(name, inner.first, inner.second, assignments, problem);
        }
      } else {
        check(key, item.first, item.second, assignments, problem);
      }
    }
    if (!problems.empty()) throw std::runtime_error(problems);
    for (const auto& [entry, node] : assignments) assign(*entry, node);
  }

  /// The current values as YAML, sections as mappings, in registration order.
  [[nodiscard]] std::string toYaml() const {
    YAML::Emitter out;
    out.SetDoublePrecision(17);
    out << YAML::BeginMap;
    std::string section;
    for (const Entry& e : entries_) {
      const auto dot = e.name.find('.');
      const std::string s = dot == std::string::npos ? "" : e.name.substr(0, dot);
      const std::string key = dot == std::string::npos ? e.name : e.name.substr(dot + 1);
      if (s != section) {
        if (!section.empty()) out << YAML::EndMap;
        if (!s.empty()) out << YAML::Key << s << YAML::Value << YAML::BeginMap;
        section = s;
      }
      out << YAML::Key << key << YAML::Value;
      emit(out, e.target);
    }
    if (!section.empty()) out << YAML::EndMap;
    out << YAML::EndMap;
    return std::string(out.c_str()) + "\n";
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
      problem(keyNode, name, "unknown key");
      return;
    }
    const std::string bad = validate(*entry, value);
    if (!bad.empty()) {
      problem(value, name, bad);
      return;
    }
    assignments.emplace_back(entry, value);
  }

  static bool parseDouble(const YAML::Node& n, double& out) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s == ".inf" || s == "-.inf" || s == ".nan" || s == ".NaN") return false;
    try {
      std::size_t used = 0;
      out = std::stod(s, &used);
      return used == s.size() && std::isfinite(out);
    } catch (const std::exception&) {
      return false;
    }
  }
  static bool parseInteger(const YAML::Node& n, long long& out, bool allowNegative) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s.empty() || (!allowNegative && s[0] == '-')) return false;
    try {
      std::size_t used = 0;
      out = std::stoll(s, &used, 10);
      return used == s.size();
    } catch (const std::exception&) {
      return false;
    }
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
    const std::string got = value.IsScalar() ? "'" + value.Scalar() + "'"
                            : value.IsSequence() ? std::string("a list")
                            : value.IsMap()      ? std::string("a mapping")
                                                 : std::string("nothing");
    double d = 0;
    long long i = 0;
    bool b = false;
    return std::visit(
        [&](auto* p) -> std::string {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            return parseDouble(value, d) ? "" : "expected a finite number, got " + got;
          } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>) {
            return parseInteger(value, i, true) ? "" : "expected an integer, got " + got;
          } else if constexpr (std::is_same_v<T, std::uint64_t>) {
            return parseInteger(value, i, false) ? ""
                                                 : "expected a non-negative integer, got " + got;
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
            for (std::size_t k = 0; k < value.size(); ++k)
              if (!parseDouble(value[k], d))
                return "entry " + std::to_string(k) + ": expected a finite number";
            return "";
          }
        },
        e.target);
  }

  static void assign(const Entry& e, const YAML::Node& value) {
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          double d = 0;
          long long i = 0;
          bool b = false;
          if constexpr (std::is_same_v<T, double>) {
            parseDouble(value, d);
            *p = d;
          } else if constexpr (std::is_same_v<T, bool>) {
            parseBool(value, b);
            *p = b;
          } else if constexpr (std::is_same_v<T, std::string>) {
            *p = value.Scalar();
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            p->clear();
            for (std::size_t k = 0; k < value.size(); ++k) {
              parseDouble(value[k], d);
              p->push_back(d);
            }
          } else {
            parseInteger(value, i, true);
            *p = static_cast<T>(i);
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
};

}  // namespace aegsbfn::examples
