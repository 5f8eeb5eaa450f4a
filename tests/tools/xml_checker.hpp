// xml_checker.hpp - a tiny strict XML 1.0 well-formedness checker for the
// SVG the plot tool writes, returning the element tree so that tests can
// look for series. Supports: one optional <?xml ...?> declaration, comments,
// elements with quoted attributes (unique names), self-closing tags, text
// with the five predefined entities and numeric character references. It
// rejects everything else (DOCTYPE, CDATA, processing instructions
// elsewhere, unmatched or misnested tags, '<' or a bare '&' in text or
// attribute values, text outside the root element). Throws
// std::runtime_error "line L: ..." on the first problem.
#pragma once

#include <cctype>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aegsbfn::test {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  ///< concatenated character data directly inside

  [[nodiscard]] const std::string* attribute(std::string_view n) const {
    for (const auto& [k, v] : attributes)
      if (k == n) return &v;
    return nullptr;
  }
  /// Every descendant (and self) with this element name, in document order.
  void collect(std::string_view n, std::vector<const XmlElement*>& out) const {
    if (name == n) out.push_back(this);
    for (const auto& c : children) c->collect(n, out);
  }
  [[nodiscard]] std::vector<const XmlElement*> all(std::string_view n) const {
    std::vector<const XmlElement*> out;
    collect(n, out);
    return out;
  }
};

class XmlChecker {
 public:
  [[nodiscard]] static std::unique_ptr<XmlElement> parse(std::string_view text) {
    XmlChecker x(text);
    return x.document();
  }

 private:
  std::string_view s_;
  std::size_t p_ = 0;

  explicit XmlChecker(std::string_view s) : s_(s) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::size_t line = 1;
    for (std::size_t i = 0; i < p_ && i < s_.size(); ++i) line += s_[i] == '\n';
    throw std::runtime_error("line " + std::to_string(line) + ": " + what);
  }
  [[nodiscard]] bool at(std::string_view w) const { return s_.substr(p_, w.size()) == w; }
  void space() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  static bool nameStart(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':';
  }
  static bool nameChar(char c) {
    return nameStart(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
  }
  std::string name() {
    if (p_ >= s_.size() || !nameStart(s_[p_])) fail("expected a name");
    const std::size_t b = p_;
    while (p_ < s_.size() && nameChar(s_[p_])) ++p_;
    return std::string(s_.substr(b, p_ - b));
  }
  void comment() {
    p_ += 4;
    const std::size_t e = s_.find("--", p_);
    if (e == std::string_view::npos || s_.substr(e, 3) != "-->") fail("bad comment");
    p_ = e + 3;
  }
  void misc() {
    for (;;) {
      space();
      if (at("<!--"))
        comment();
      else
        return;
    }
  }
  std::string reference() {
    const std::size_t e = s_.find(';', p_);
    if (e == std::string_view::npos || e - p_ > 10) fail("bare '&'");
    const std::string_view r = s_.substr(p_ + 1, e - p_ - 1);
    p_ = e + 1;
    if (r == "amp") return "&";
    if (r == "lt") return "<";
    if (r == "gt") return ">";
    if (r == "quot") return "\"";
    if (r == "apos") return "'";
    if (r.size() > 1 && r[0] == '#') {
      const bool hex = r[1] == 'x';
      const std::string_view d = r.substr(hex ? 2 : 1);
      if (d.empty()) fail("empty character reference");
      for (const char c : d)
        if (!(hex ? std::isxdigit(static_cast<unsigned char>(c))
                  : std::isdigit(static_cast<unsigned char>(c))))
          fail("bad character reference");
      return "?";
    }
    fail("unknown entity &" + std::string(r) + ";");
  }
  std::unique_ptr<XmlElement> document() {
    if (at("<?xml")) {
      const std::size_t e = s_.find("?>", p_);
      if (e == std::string_view::npos) fail("unterminated XML declaration");
      p_ = e + 2;
    }
    misc();
    if (!at("<")) fail("expected the root element");
    auto root = element();
    misc();
    if (p_ != s_.size()) fail("content after the root element");
    return root;
  }
  std::unique_ptr<XmlElement> element() {
    ++p_;  // '<'
    auto e = std::make_unique<XmlElement>();
    e->name = name();
    for (;;) {
      const std::size_t before = p_;
      space();
      if (at("/>")) {
        p_ += 2;
        return e;
      }
      if (at(">")) {
        ++p_;
        break;
      }
      if (p_ == before) fail("expected whitespace before an attribute");
      std::string k = name();
      if (e->attribute(k)) fail("attribute '" + k + "' repeated");
      space();
      if (!at("=")) fail("expected '=' after attribute '" + k + "'");
      ++p_;
      space();
      if (p_ >= s_.size() || (s_[p_] != '"' && s_[p_] != '\'')) fail("expected a quoted value");
      const char q = s_[p_++];
      std::string v;
      while (p_ < s_.size() && s_[p_] != q) {
        if (s_[p_] == '<') fail("'<' in an attribute value");
        if (s_[p_] == '&') {
          v += reference();
        } else {
          v += s_[p_++];
        }
      }
      if (p_ >= s_.size()) fail("unterminated attribute value");
      ++p_;
      e->attributes.emplace_back(std::move(k), std::move(v));
    }
    for (;;) {
      if (p_ >= s_.size()) fail("element <" + e->name + "> not closed");
      if (at("</")) {
        p_ += 2;
        const std::string n = name();
        if (n != e->name) fail("</" + n + "> closes <" + e->name + ">");
        space();
        if (!at(">")) fail("expected '>'");
        ++p_;
        return e;
      }
      if (at("<!--")) {
        comment();
      } else if (at("<")) {
        if (at("<!") || at("<?")) fail("unsupported markup");
        e->children.push_back(element());
      } else if (s_[p_] == '&') {
        e->text += reference();
      } else {
        e->text += s_[p_++];
      }
    }
  }
};

}  // namespace aegsbfn::test
