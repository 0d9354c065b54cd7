// guidefield — the little XML that camera files from photogrammetry tools use
// (Metashape's cameras.xml): elements, attributes, text, comments, the five
// predefined entities and numeric character references. No DTD, no
// namespaces, no CDATA. Private to the scene layer.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gf::detail {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  // the character data directly inside, entities decoded, trimmed
  std::vector<std::unique_ptr<XmlElement>> children;
  int line = 0;      // where its start tag is, 1-based

  // The attribute's value, or nullptr.
  const std::string* Attribute(const std::string& key) const;
  // The first child with this name, or nullptr.
  const XmlElement* Child(const std::string& child_name) const;
  // Every child with this name, in order.
  std::vector<const XmlElement*> Children(const std::string& child_name) const;
};

// Parses a whole document; its root element. Throws InputError
// "<path>:<line>: <what>" for malformed XML.
std::unique_ptr<XmlElement> ParseXml(const std::string& text, const std::string& path);

}  // namespace gf::detail
