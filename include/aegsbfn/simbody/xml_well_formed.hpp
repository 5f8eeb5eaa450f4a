// aegsbfn/simbody/xml_well_formed.hpp - a strict check that text is
// well-formed XML, made before the text reaches SimTK::Xml.
//
// It implements no paper equation. Why it exists: Debian's Simbody bundles
// TinyXML built with assertions, and TinyXML trusts its input. Damaged text
// can abort the whole process (an XML declaration that runs to the end of
// the text hits assert(0), found by tests/fuzz/fuzz_urdf.cpp) or make it
// read past the end of its buffer. urdf_reader.hpp gives TinyXML only text
// this check accepts, so a damaged file fails with a message instead.
//
// Accepted: the part of XML 1.0 that robot description files use.
//  * UTF-8 text, optionally after a byte-order mark; every character an XML
//    Char (tab, LF, CR, U+0020 and up; no surrogates, U+FFFE or U+FFFF);
//  * an optional XML declaration at the very start: version "1.x", then
//    optionally encoding (a name; the bytes must be UTF-8 whatever it says)
//    and standalone ("yes" or "no"), in that order;
//  * comments and processing instructions (no '>' inside one, and no target
//    beginning with "xml", which is reserved) before, inside and after the
//    root element;
//  * exactly one root element, elements nested at most kMaxXmlDepth deep;
//    ASCII names; quoted attribute values without '<', each attribute
//    once per element; end tags "</name>" naming the open element, with
//    nothing before the '>' (TinyXML rejects "</name >");
//  * in text and attribute values, the five predefined entity references
//    (&amp; &lt; &gt; &quot; &apos;) and numeric character references;
//    CDATA sections inside elements.
// Everything else is rejected, including a DOCTYPE (URDF has none, and
// TinyXML misreads one with an internal subset).
//
// Messages: "<source>: not well-formed XML at line L, column C: <what>",
// with L and C counted from 1 (C in bytes).
//
// Thread safety: reentrant; no shared state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn {

/// The deepest element nesting checkXmlWellFormed accepts (TinyXML parses
/// nested elements recursively; a URDF needs about 4 levels).
inline constexpr std::size_t kMaxXmlDepth = 256;

namespace xml_detail {

class WellFormedScanner {
 public:
  WellFormedScanner(std::string_view text, std::string_view source) : t_(text), source_(source) {}

  void run() {
    if (t_.starts_with("\xEF\xBB\xBF")) p_ = 3;
    if (lookingAt("<?xml") && (p_ + 5 == t_.size() || isSpace(t_[p_ + 5]) || t_[p_ + 5] == '?'))
      declaration();
    misc();
    if (atEnd()) fail(p_, "there is no root element");
    if (t_[p_] != '<' || lookingAt("<!"))
      fail(p_, "expected the root element, got ", describeHere());
    elements();
    misc();
    if (!atEnd())
      fail(p_,
           "only comments, processing instructions and white space may follow the root "
           "element, got ",
           describeHere());
  }

 private:
  template <class... Parts>
  [[noreturn]] void fail(std::size_t at, Parts&&... what) const {
    std::size_t line = 1, lineStart = 0;
    for (std::size_t k = 0; k < at && k < t_.size(); ++k)
      if (t_[k] == '\n') {
        ++line;
        lineStart = k + 1;
      }
    throw std::runtime_error(concat(source_, ": not well-formed XML at line ", line, ", column ",
                                    at - lineStart + 1, ": ", std::forward<Parts>(what)...));
  }

  [[nodiscard]] bool atEnd() const noexcept { return p_ >= t_.size(); }
  [[nodiscard]] bool lookingAt(std::string_view s) const noexcept {
    return t_.substr(p_).starts_with(s);
  }
  [[nodiscard]] static bool isSpace(char c) noexcept {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
  }
  [[nodiscard]] static bool isNameStart(char c) noexcept {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
  }
  [[nodiscard]] static bool isNameChar(char c) noexcept {
    return isNameStart(c) || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == ':';
  }

  [[nodiscard]] std::string describeHere() const {
    if (atEnd()) return "the end of the text";
    const auto b = static_cast<unsigned char>(t_[p_]);
    if (b >= 0x20 && b < 0x7F) return concat("'", t_[p_], "'");
    static constexpr char kHex[] = "0123456789ABCDEF";
    return concat("byte 0x", kHex[b >> 4], kHex[b & 15]);
  }

  /// Skips white space; true if there was any.
  bool skipSpace() noexcept {
    const std::size_t from = p_;
    while (!atEnd() && isSpace(t_[p_])) ++p_;
    return p_ != from;
  }

  // The labels of readName, expect and quotedValue come in parts, joined
  // only for a message, so checking a valid file builds no string.
  template <class... What>
  std::string_view readName(const What&... what) {
    if (atEnd() || !isNameStart(t_[p_])) fail(p_, "expected ", what..., ", got ", describeHere());
    const std::size_t from = p_;
    while (!atEnd() && isNameChar(t_[p_])) ++p_;
    return t_.substr(from, p_ - from);
  }

  template <class... Where>
  void expect(char c, const Where&... where) {
    if (atEnd() || t_[p_] != c) fail(p_, "expected '", c, "' ", where..., ", got ", describeHere());
    ++p_;
  }

  [[nodiscard]] static bool isXmlChar(std::uint32_t c) noexcept {
    return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) ||
           (c >= 0xE000 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0x10FFFF);
  }

  /// Checks the UTF-8 encoded character at p_ and steps over it.
  void character() {
    const auto b0 = static_cast<unsigned char>(t_[p_]);
    if (b0 < 0x80) {
      if (!isXmlChar(b0)) fail(p_, describeHere(), " (a control character) is not allowed in XML");
      ++p_;
      return;
    }
    std::size_t length = 0;
    std::uint32_t c = 0;
    if (b0 >= 0xC2 && b0 <= 0xDF) {
      length = 2;
      c = b0 & 0x1Fu;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      length = 3;
      c = b0 & 0x0Fu;
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      length = 4;
      c = b0 & 0x07u;
    } else {
      fail(p_, describeHere(), " does not start a UTF-8 character");
    }
    if (t_.size() - p_ < length) fail(p_, "the text ends inside a UTF-8 character");
    for (std::size_t k = 1; k < length; ++k) {
      const auto b = static_cast<unsigned char>(t_[p_ + k]);
      if ((b & 0xC0u) != 0x80u) fail(p_ + k, "a UTF-8 character is cut short");
      c = (c << 6) | (b & 0x3Fu);
    }
    static constexpr std::uint32_t kShortest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (c < kShortest[length] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF))
      fail(p_, "invalid UTF-8 (an overlong form, a surrogate or beyond U+10FFFF)");
    if (!isXmlChar(c)) fail(p_, "U+FFFE and U+FFFF are not allowed in XML");
    p_ += length;
  }

  /// An entity or character reference at p_ ('&').
  void reference() {
    const std::size_t at = p_++;
    if (!atEnd() && t_[p_] == '#') {
      ++p_;
      const bool hex = !atEnd() && t_[p_] == 'x';
      if (hex) ++p_;
      std::uint32_t value = 0;
      std::size_t digits = 0;
      for (; !atEnd(); ++p_, ++digits) {
        const char d = t_[p_];
        std::uint32_t v = 0;
        if (d >= '0' && d <= '9')
          v = std::uint32_t(d - '0');
        else if (hex && d >= 'a' && d <= 'f')
          v = std::uint32_t(d - 'a' + 10);
        else if (hex && d >= 'A' && d <= 'F')
          v = std::uint32_t(d - 'A' + 10);
        else
          break;
        value = value > 0x10FFFF ? value : value * (hex ? 16 : 10) + v;
      }
      if (digits == 0 || atEnd() || t_[p_] != ';')
        fail(at, "a character reference must be &#digits; or &#xhexdigits;");
      if (!isXmlChar(value)) fail(at, "the character reference names no XML character");
      ++p_;
      return;
    }
    const std::string_view name = readName("an entity name after '&'");
    if (atEnd() || t_[p_] != ';') fail(at, "the entity reference &", name, " has no ';'");
    if (name != "amp" && name != "lt" && name != "gt" && name != "quot" && name != "apos")
      fail(at, "unknown entity &", name, "; (only &amp; &lt; &gt; &quot; &apos; are defined)");
    ++p_;
  }

  /// A quoted value at p_; what names it in messages.
  template <class... What>
  std::string_view quotedValue(const What&... what) {
    if (atEnd() || (t_[p_] != '"' && t_[p_] != '\''))
      fail(p_, "expected the quoted value of ", what..., ", got ", describeHere());
    const std::size_t open = p_++;
    const char quote = t_[open];
    while (true) {
      if (atEnd()) fail(open, "the value of ", what..., " is not closed by ", quote);
      if (t_[p_] == quote) break;
      if (t_[p_] == '<') fail(p_, "'<' inside the value of ", what...);
      if (t_[p_] == '&')
        reference();
      else
        character();
    }
    ++p_;
    return t_.substr(open + 1, p_ - open - 2);
  }

  /// Characters up to the terminator (not included in the check), which
  /// p_ then follows; opened names what is being closed.
  void until(std::string_view terminator, std::size_t start, std::string_view opened) {
    while (!lookingAt(terminator)) {
      if (atEnd()) fail(start, opened, " is not closed by '", terminator, "'");
      character();
    }
    p_ += terminator.size();
  }

  void declaration() {
    const std::size_t at = p_;
    p_ += 5;
    bool spaced = skipSpace();
    int seen = 0;  // 1: version, 2: encoding, 3: standalone
    while (!lookingAt("?>")) {
      if (atEnd()) fail(at, "the XML declaration is not closed by '?>'");
      if (!spaced)
        fail(p_, "expected white space or '?>' in the XML declaration, got ", describeHere());
      const std::size_t nameAt = p_;
      const std::string_view name = readName("version, encoding or standalone");
      skipSpace();
      expect('=', "after '", name, "' in the XML declaration");
      skipSpace();
      const std::string_view value = quotedValue("'", name, "' in the XML declaration");
      if (name == "version" && seen == 0) {
        bool ok = value.size() > 2 && value.starts_with("1.");
        for (std::size_t k = 2; k < value.size(); ++k)
          ok = ok && value[k] >= '0' && value[k] <= '9';
        if (!ok) fail(nameAt, "version must be \"1.\" and digits, got \"", value, "\"");
        seen = 1;
      } else if (name == "encoding" && seen == 1) {
        bool ok = !value.empty() &&
                  ((value[0] >= 'A' && value[0] <= 'Z') || (value[0] >= 'a' && value[0] <= 'z'));
        for (char c : value) ok = ok && (isNameChar(c) && c != ':');
        if (!ok) fail(nameAt, "\"", value, "\" is not an encoding name");
        seen = 2;
      } else if (name == "standalone" && (seen == 1 || seen == 2)) {
        if (value != "yes" && value != "no")
          fail(nameAt, "standalone must be \"yes\" or \"no\", got \"", value, "\"");
        seen = 3;
      } else {
        fail(nameAt, "'", name,
             "' is out of place in the XML declaration (version, then optionally encoding, "
             "then optionally standalone)");
      }
      spaced = skipSpace();
    }
    if (seen == 0) fail(at, "the XML declaration has no version");
    p_ += 2;
  }

  void processingInstruction() {
    const std::size_t at = p_;
    p_ += 2;
    const std::string_view target = readName("a processing instruction's target after '<?'");
    if (target.size() >= 3 && (target[0] | 0x20) == 'x' && (target[1] | 0x20) == 'm' &&
        (target[2] | 0x20) == 'l')
      fail(at, "'<?", target, "': targets beginning with \"xml\" are reserved",
           target.size() == 3 ? " (an XML declaration must come first in the text)" : "");
    if (!lookingAt("?>") && !skipSpace())
      fail(p_, "expected white space or '?>' after '<?", target, "', got ", describeHere());
    while (!lookingAt("?>")) {
      if (atEnd()) fail(at, "the processing instruction <?", target, " is not closed by '?>'");
      if (t_[p_] == '>')
        fail(p_, "a '>' inside the processing instruction <?", target, " is not supported");
      character();
    }
    p_ += 2;
  }

  /// A comment at p_ ("<!--").
  void comment() {
    const std::size_t at = p_;
    p_ += 4;
    until("-->", at, "the comment");
  }

  /// Comments, processing instructions and white space.
  void misc() {
    while (true) {
      skipSpace();
      if (lookingAt("<!--")) {
        comment();
      } else if (lookingAt("<?")) {
        processingInstruction();
      } else if (lookingAt("<!DOCTYPE")) {
        fail(p_, "a DOCTYPE is not supported");
      } else {
        return;
      }
    }
  }

  /// The root element and everything inside it, from its '<' on.
  void elements() {
    std::vector<std::pair<std::string_view, std::size_t>> open;  // name, offset of its '<'
    startTag(open);
    while (!open.empty()) {
      if (atEnd()) fail(open.back().second, "<", open.back().first, "> is never closed");
      const std::size_t at = p_;
      if (t_[p_] == '&') {
        reference();
      } else if (t_[p_] != '<') {
        character();
      } else if (lookingAt("</")) {
        p_ += 2;
        const std::string_view name = readName("an element name after '</'");
        if (name != open.back().first) fail(at, "</", name, "> closes <", open.back().first, ">");
        if (atEnd() || t_[p_] != '>')
          fail(p_, "expected '>' right after </", name, ", got ", describeHere(),
               " (no white space either)");
        ++p_;
        open.pop_back();
      } else if (lookingAt("<!--")) {
        comment();
      } else if (lookingAt("<![CDATA[")) {
        p_ += 9;
        until("]]>", at, "the CDATA section");
      } else if (lookingAt("<?")) {
        processingInstruction();
      } else if (lookingAt("<!")) {
        fail(at, "unsupported markup '<!' (only comments and CDATA sections)");
      } else {
        if (open.size() >= kMaxXmlDepth)
          fail(at, "elements are nested deeper than ", kMaxXmlDepth, " levels");
        startTag(open);
      }
    }
  }

  /// A start tag or empty-element tag at p_ ('<'); an open element is pushed.
  void startTag(std::vector<std::pair<std::string_view, std::size_t>>& open) {
    const std::size_t at = p_++;
    const std::string_view name = readName("an element name right after '<'");
    std::vector<std::string_view> attributes;
    while (true) {
      const bool spaced = skipSpace();
      if (atEnd()) fail(at, "the start tag <", name, " is not closed");
      if (lookingAt("/>")) {
        p_ += 2;
        return;
      }
      if (t_[p_] == '>') {
        ++p_;
        open.emplace_back(name, at);
        return;
      }
      if (!spaced)
        fail(p_, "expected white space, '>' or '/>' in the start tag <", name, ", got ",
             describeHere());
      const std::size_t attributeAt = p_;
      const std::string_view attribute = readName("an attribute name in <", name, ">");
      for (std::string_view a : attributes)
        if (a == attribute) fail(attributeAt, "<", name, "> has attribute '", attribute, "' twice");
      attributes.push_back(attribute);
      skipSpace();
      expect('=', "after attribute '", attribute, "' of <", name, ">");
      skipSpace();
      (void)quotedValue("attribute '", attribute, "' of <", name, ">");
    }
  }

  std::string_view t_;
  std::string_view source_;
  std::size_t p_ = 0;
};

}  // namespace xml_detail

/// Checks that text is well-formed XML of the subset described at the top
/// of this file.
/// @param text       the document
/// @param sourceName the name used in error messages (a file path, or e.g. "<string>")
/// @throws std::runtime_error "<sourceName>: not well-formed XML at line L, column C: ..."
///         at the first problem
inline void checkXmlWellFormed(std::string_view text, std::string_view sourceName) {
  xml_detail::WellFormedScanner(text, sourceName).run();
}

}  // namespace aegsbfn
