#pragma once
// A small XML reader for the tests: checks well-formedness (matching tags, quoted
// attributes, escaped text) and returns every element with its attributes and text.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace auvplan::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;                    ///< direct text content, entities left as written
  std::vector<std::string> ancestors;  ///< names of the enclosing elements, outermost first
};

/// Throws std::runtime_error describing the first well-formedness problem.
inline std::vector<XmlElement> parse_xml(const std::string& s) {
  std::vector<XmlElement> all;
  std::vector<std::size_t> open;  // indices into `all`
  std::size_t i = 0;
  bool root_seen = false;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("XML: " + what + " at offset " + std::to_string(i));
  };
  auto check_text = [&](const std::string& t) {
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] == '<') fail("raw '<' in text");
      if (t[k] == '&') {
        const auto semi = t.find(';', k);
        if (semi == std::string::npos || semi - k > 8) fail("bare '&' in text");
      }
    }
  };
  while (i < s.size()) {
    if (s[i] != '<') {
      const auto next = s.find('<', i);
      const std::string text =
          s.substr(i, next == std::string::npos ? std::string::npos : next - i);
      check_text(text);
      if (!open.empty()) {
        all[open.back()].text += text;
      } else if (text.find_first_not_of(" \t\r\n") != std::string::npos) {
        fail("text outside the root element");
      }
      if (next == std::string::npos) break;
      i = next;
      continue;
    }
    if (s.compare(i, 5, "<?xml") == 0) {
      const auto end = s.find("?>", i);
      if (end == std::string::npos) fail("unterminated declaration");
      i = end + 2;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const auto end = s.find("-->", i);
      if (end == std::string::npos) fail("unterminated comment");
      i = end + 3;
      continue;
    }
    const auto end = s.find('>', i);
    if (end == std::string::npos) fail("unterminated tag");
    std::string tag = s.substr(i + 1, end - i - 1);
    i = end + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || all[open.back()].name != name) fail("mismatched </" + name + ">");
      open.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    XmlElement e;
    std::size_t k = 0;
    while (k < tag.size() && tag[k] != ' ' && tag[k] != '\n' && tag[k] != '\t') e.name += tag[k++];
    if (e.name.empty()) fail("empty tag name");
    while (k < tag.size()) {
      while (k < tag.size() && (tag[k] == ' ' || tag[k] == '\n' || tag[k] == '\t')) ++k;
      if (k >= tag.size()) break;
      const auto eq = tag.find('=', k);
      if (eq == std::string::npos) fail("attribute without value in <" + e.name + ">");
      const std::string key = tag.substr(k, eq - k);
      if (eq + 1 >= tag.size() || (tag[eq + 1] != '"' && tag[eq + 1] != '\''))
        fail("unquoted attribute");
      const char q = tag[eq + 1];
      const auto close = tag.find(q, eq + 2);
      if (close == std::string::npos) fail("unterminated attribute");
      const std::string value = tag.substr(eq + 2, close - eq - 2);
      check_text(value);
      if (e.attributes.count(key) != 0) fail("duplicate attribute " + key);
      e.attributes[key] = value;
      k = close + 1;
    }
    if (open.empty()) {
      if (root_seen) fail("second root element");
      root_seen = true;
    }
    for (const auto idx : open) e.ancestors.push_back(all[idx].name);
    all.push_back(std::move(e));
    if (!self_closing) open.push_back(all.size() - 1);
  }
  if (!open.empty()) throw std::runtime_error("XML: unclosed <" + all[open.back()].name + ">");
  if (!root_seen) throw std::runtime_error("XML: no root element");
  return all;
}

}  // namespace auvplan::test
