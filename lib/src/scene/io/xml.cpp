// guidefield — a small XML reader (see xml.h).
#include "scene/io/xml.h"

#include <cctype>
#include <cstdint>

#include "guidefield/core/error.h"
#include "internal/json_util.h"

namespace gf::detail {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::unique_ptr<XmlElement> Document() {
    SkipMisc();
    if (!Peek('<')) Fail("expected the root element");
    auto root = Element();
    SkipMisc();
    if (i_ < s_.size()) Fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_) + ": malformed XML (" + what + ")");
  }
  bool Peek(char c) const { return i_ < s_.size() && s_[i_] == c; }
  bool Starts(const char* prefix) const { return s_.compare(i_, std::char_traits<char>::length(prefix), prefix) == 0; }
  void Advance(std::size_t n = 1) {
    for (std::size_t k = 0; k < n && i_ < s_.size(); ++k) line_ += s_[i_++] == '\n' ? 1 : 0;
  }
  void SkipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r' || s_[i_] == '\n')) Advance();
  }
  void SkipUntil(const char* end, const char* what) {
    const std::size_t at = s_.find(end, i_);
    if (at == std::string::npos) Fail(std::string("unterminated ") + what);
    Advance(at - i_ + std::char_traits<char>::length(end));
  }
  // Declarations, processing instructions, comments and blanks between elements.
  void SkipMisc() {
    for (;;) {
      SkipSpace();
      if (Starts("<?")) {
        SkipUntil("?>", "processing instruction");
      } else if (Starts("<!--")) {
        SkipUntil("-->", "comment");
      } else if (Starts("<!")) {
        SkipUntil(">", "declaration");
      } else {
        return;
      }
    }
  }
  std::string Name() {
    const std::size_t start = i_;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
      if (!ok) break;
      Advance();
    }
    if (i_ == start) Fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  // Character data up to `stop`, entities decoded.
  std::string Text(char stop) {
    std::string out;
    while (i_ < s_.size() && s_[i_] != stop) {
      if (s_[i_] == '<') Fail("'<' in an attribute value");
      if (s_[i_] != '&') {
        out += s_[i_];
        Advance();
        continue;
      }
      const std::size_t semicolon = s_.find(';', i_);
      if (semicolon == std::string::npos || semicolon - i_ > 10) Fail("an unterminated '&' reference");
      const std::string entity = s_.substr(i_ + 1, semicolon - i_ - 1);
      Advance(semicolon - i_ + 1);
      if (entity == "amp") out += '&';
      else if (entity == "lt") out += '<';
      else if (entity == "gt") out += '>';
      else if (entity == "quot") out += '"';
      else if (entity == "apos") out += '\'';
      else if (!entity.empty() && entity[0] == '#') {
        const bool hex = entity.size() > 1 && (entity[1] == 'x' || entity[1] == 'X');
        std::uint32_t code = 0;
        const std::string digits = entity.substr(hex ? 2 : 1);
        if (digits.empty()) Fail("an empty character reference");
        for (char c : digits) {
          const int v = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                        : hex && std::isxdigit(static_cast<unsigned char>(c)) ? (std::tolower(c) - 'a' + 10) : -1;
          if (v < 0 || code > 0x10FFFF) Fail("a bad character reference");
          code = code * (hex ? 16 : 10) + static_cast<std::uint32_t>(v);
        }
        out += code < 0x80 ? static_cast<char>(code) : '?';  // names and numbers only need ASCII
      } else {
        Fail("an unknown entity '&" + json_util::OneLine(entity) + ";'");
      }
    }
    return out;
  }
  std::unique_ptr<XmlElement> Element() {
    if (++depth_ > 64) Fail("elements nested deeper than 64");
    auto element = std::make_unique<XmlElement>();
    element->line = line_;
    Advance();  // '<'
    element->name = Name();
    for (;;) {
      SkipSpace();
      if (Starts("/>")) {
        Advance(2);
        --depth_;
        return element;
      }
      if (Peek('>')) {
        Advance();
        break;
      }
      const std::string key = Name();
      SkipSpace();
      if (!Peek('=')) Fail("expected '=' after attribute " + key);
      Advance();
      SkipSpace();
      if (!Peek('"') && !Peek('\'')) Fail("an attribute value must be quoted");
      const char quote = s_[i_];
      Advance();
      std::string value = Text(quote);
      if (!Peek(quote)) Fail("an unterminated attribute value");
      Advance();
      element->attributes.emplace_back(key, std::move(value));
    }
    std::string text;
    for (;;) {
      if (i_ >= s_.size()) Fail("element <" + element->name + "> is not closed");
      if (Starts("</")) {
        Advance(2);
        const std::string closing = Name();
        if (closing != element->name) Fail("</" + closing + "> closes <" + element->name + ">");
        SkipSpace();
        if (!Peek('>')) Fail("expected '>'");
        Advance();
        break;
      }
      if (Starts("<!--")) {
        SkipUntil("-->", "comment");
      } else if (Peek('<')) {
        element->children.push_back(Element());
      } else {
        std::string chunk;
        while (i_ < s_.size() && s_[i_] != '<') {
          if (s_[i_] == '&') {
            chunk += Text('<');
            break;
          }
          chunk += s_[i_];
          Advance();
        }
        text += chunk;
      }
    }
    const std::size_t a = text.find_first_not_of(" \t\r\n"), b = text.find_last_not_of(" \t\r\n");
    element->text = a == std::string::npos ? std::string() : text.substr(a, b - a + 1);
    --depth_;
    return element;
  }

  const std::string& s_;
  const std::string& path_;
  std::size_t i_ = 0;
  int line_ = 1;
  int depth_ = 0;
};

}  // namespace

const std::string* XmlElement::Attribute(const std::string& key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

const XmlElement* XmlElement::Child(const std::string& child_name) const {
  for (const auto& child : children) {
    if (child->name == child_name) return child.get();
  }
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::Children(const std::string& child_name) const {
  std::vector<const XmlElement*> found;
  for (const auto& child : children) {
    if (child->name == child_name) found.push_back(child.get());
  }
  return found;
}

std::unique_ptr<XmlElement> ParseXml(const std::string& text, const std::string& path) {
  return Parser(text, path).Document();
}

}  // namespace gf::detail
