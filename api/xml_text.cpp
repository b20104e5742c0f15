#include "api/xml_text.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <functional>
#include <unordered_set>

#include "api/json_events.hpp"

namespace cbt::api::xml {

// The element children of an element, and the element after one among its siblings.
Node first_element(Node e) {
  Node c = e.first_child();
  while (c && c.type() != pugi::node_element) c = c.next_sibling();
  return c;
}
Node next_element(Node e) {
  Node c = e.next_sibling();
  while (c && c.type() != pugi::node_element) c = c.next_sibling();
  return c;
}
std::vector<Node> elements(Node e) {
  std::vector<Node> out;
  for (Node c = first_element(e); c; c = next_element(c)) out.push_back(c);
  return out;
}

// An attribute's value, or nullptr when the element has none of that name.
const char* attribute(Node e, const char* name) {
  const pugi::xml_attribute a = e.attribute(name);
  return a ? a.value() : nullptr;
}

bool models_action(Node e) {
  return std::string_view(e.name()) == "Action" &&
         (attribute(e, "pre") || attribute(e, "post") || attribute(e, "may_fail") || attribute(e, "post_fail"));
}

std::size_t tag_end(std::string_view text, std::size_t at) {
  std::size_t end = at + 1;
  for (char quote = 0; end < text.size() && (quote || text[end] != '>'); ++end)
    if (quote ? text[end] == quote : (text[end] == '"' || text[end] == '\'')) quote = quote ? 0 : text[end];
  return end;
}

namespace {

// Where the comment, CDATA section, processing instruction or declaration (`<!DOCTYPE ...>`,
// with its internal subset) that starts at `at` ends: the offset of its closing marker, or
// text.size() when it is not closed; nothing when `at` starts an element's tag instead. Such
// markup holds no tags and no character references.
std::optional<std::size_t> markup_end(std::string_view text, std::size_t at) {
  const std::string_view rest = text.substr(at);
  std::string_view end;
  if (rest.starts_with("<!--"))
    end = "-->";
  else if (rest.starts_with("<![CDATA["))
    end = "]]>";
  else if (rest.starts_with("<?"))
    end = "?>";
  else if (rest.starts_with("<!"))
    end = rest.find('[') < rest.find('>') ? "]>" : ">";
  else
    return std::nullopt;
  const std::size_t e = text.find(end, at);
  return e == std::string_view::npos ? text.size() : e;
}

// The code point of the character reference (&#N; or &#xH;) at `at`, or a value past
// U+10FFFF when it is larger.
std::uint64_t referenced_code_point(std::string_view text, std::size_t at) {
  const bool hex = text[at + 2] == 'x';
  std::uint64_t cp = 0;
  for (std::size_t i = at + (hex ? 3 : 2); i < text.size() && cp <= 0x10FFFF; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (hex && std::isxdigit(c))
      cp = cp * 16 + static_cast<std::uint64_t>(std::isdigit(c) ? c - '0' : std::tolower(c) - 'a' + 10);
    else if (!hex && std::isdigit(c))
      cp = cp * 10 + (c - '0');
    else
      break;
  }
  return cp;
}

// XML 1.0's Char: tab, newline, return, U+0020-U+D7FF, U+E000-U+FFFD, U+10000-U+10FFFF.
bool xml_char(std::uint64_t cp) {
  return cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) ||
         (cp >= 0x10000 && cp <= 0x10FFFF);
}

// The offset of the first character reference of a text that names no character XML allows:
// pugixml writes surrogates and code points past U+10FFFF as bytes that are not UTF-8, which
// no answer can hold, and &#0; as the end of the string. One pass.
std::optional<std::size_t> bad_character_reference(std::string_view text) {
  for (std::size_t at = 0; at < text.size(); ++at) {
    if (text[at] == '<') {
      if (const std::optional<std::size_t> end = markup_end(text, at)) at = *end;
      continue;
    }
    if (text[at] == '&' && at + 2 < text.size() && text[at + 1] == '#' && !xml_char(referenced_code_point(text, at)))
      return at;
  }
  return std::nullopt;
}

// The offset of the first byte of a text that is not well-formed UTF-8 (the service and the
// command line replace such bytes before; a caller of the reader may not).
std::optional<std::size_t> bad_utf8(std::string_view text) {
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  for (const char* p = begin; p < end;) {
    if (static_cast<unsigned char>(*p) < 0x80) {
      ++p;
      continue;
    }
    const char* bad = nullptr;
    const std::size_t n = json_detail::utf8_sequence(p, end, bad);
    if (n == 0) return static_cast<std::size_t>(p - begin);  // the sequence that breaks
    p += n;
  }
  return std::nullopt;
}

// What makes a text unreadable before it is parsed, and where.
struct TextProblem {
  std::size_t offset;
  std::string what;
};

std::optional<TextProblem> text_problem(std::string_view text) {
  if (const std::optional<std::size_t> bad = bad_utf8(text)) return TextProblem{*bad, "a byte that is not UTF-8"};
  if (const std::optional<std::size_t> bad = bad_character_reference(text)) {
    const std::size_t semicolon = text.find(';', *bad);
    const std::size_t length =
        semicolon == std::string_view::npos ? 16 : std::min<std::size_t>(semicolon - *bad + 1, 16);
    return TextProblem{
        *bad, "the character reference " + std::string(text.substr(*bad, length)) + " names no character XML allows"};
  }
  return std::nullopt;
}

// The first element, in document order, that holds an attribute twice, and its name: XML
// forbids it, and pugixml keeps both. Linear: a set of names per element, the tree walked
// without recursion.
std::optional<std::pair<Node, std::string>> repeated_attribute(const pugi::xml_document& doc) {
  std::unordered_set<std::string_view> names;
  for (Node n = doc.first_child(); n;) {
    if (n.type() == pugi::node_element) {
      names.clear();
      for (const pugi::xml_attribute a : n.attributes())
        if (!names.insert(a.name()).second) return std::pair<Node, std::string>{n, a.name()};
    }
    if (n.first_child()) {
      n = n.first_child();
      continue;
    }
    while (n && !n.next_sibling()) n = n.parent();
    if (n) n = n.next_sibling();
  }
  return std::nullopt;
}

// The start tag of the element still open at `upto`, in a text well-formed before it, and its
// name. One pass; comments, CDATA, processing instructions and declarations skipped.
std::optional<std::pair<std::size_t, std::string>> open_element(std::string_view text, std::size_t upto) {
  std::vector<std::size_t> open;
  for (std::size_t at = text.find('<'); at < upto && at < text.size(); at = text.find('<', at + 1)) {
    if (const std::optional<std::size_t> skipped = markup_end(text, at)) {
      at = *skipped;
    } else if (text.substr(at).starts_with("</")) {
      if (!open.empty()) open.pop_back();
    } else {
      const std::size_t end = tag_end(text, at);
      if (end >= text.size()) break;
      if (text[end - 1] != '/') open.push_back(at);
      at = end;
    }
  }
  if (open.empty()) return std::nullopt;
  const std::size_t name = open.back() + 1;
  return std::pair<std::size_t, std::string>{
      open.back(), std::string(text.substr(name, text.find_first_of(" \t\r\n/>", name) - name))};
}

// A parse error in words, at the place that explains it: for an end tag that does not match,
// the element left open (with the end tag's line and column in the words); else where pugixml
// stopped, with its description ("Start-end tags mismatch" -> "start-end tags mismatch").
struct ParseError {
  std::string what;
  std::size_t offset;
};
ParseError parse_error(std::string_view text, const pugi::xml_parse_result& r,
                       const std::function<std::pair<int, int>(std::size_t)>& at) {
  const std::size_t stopped = std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(r.offset, 0)), text.size());
  std::string what = r.description();
  if (!what.empty()) what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
  if (r.status != pugi::status_end_element_mismatch) return {what, stopped};
  const bool end_tag = stopped >= 2 && text.substr(stopped - 2, 2) == "</";
  const std::size_t tag = end_tag ? stopped - 2 : stopped;
  const auto open = open_element(text, tag);
  const std::string closing(end_tag ? text.substr(stopped, text.find_first_of(" \t\r\n>", stopped) - stopped) : "");
  if (!open) return {end_tag ? "the end tag </" + closing + "> closes no open element" : what, tag};
  if (!end_tag) return {"the text ends before the end tag of <" + open->second + ">", open->first};
  const auto [line, column] = at(tag);
  return {"the end tag </" + closing + "> at line " + std::to_string(line) + ", column " + std::to_string(column) +
              " does not close <" + open->second + ">, left open here",
          open->first};
}

}  // namespace

std::optional<std::size_t> last_end_tag(std::string_view text, std::string_view name) {
  std::optional<std::size_t> last;
  for (std::size_t at = text.find('<'); at < text.size(); at = text.find('<', at + 1)) {
    if (const std::optional<std::size_t> skipped = markup_end(text, at)) {
      at = *skipped;
      continue;
    }
    if (text.substr(at + 1).starts_with("/") && text.substr(at + 2).starts_with(name)) {
      const std::size_t after = text.find_first_not_of(" \t\r\n", at + 2 + name.size());
      if (after < text.size() && text[after] == '>') last = at;
    }
  }
  return last;
}

std::string attribute_text(std::string_view value) {
  std::string out;
  for (const char c : value) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string comment_text(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += c;
  }
  if (!out.empty() && out.back() == '-') out += ' ';
  return out;
}

Source::Source(std::string t, std::string from) : text(std::move(t)), origin(std::move(from)), line_starts{0} {
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 1))
    line_starts.push_back(at + 1);
}

std::pair<int, int> Source::at(std::size_t offset) const {
  const auto line = std::upper_bound(line_starts.begin(), line_starts.end(), offset) - 1;
  return {static_cast<int>(line - line_starts.begin()) + 1, static_cast<int>(offset - *line) + 1};
}

XmlPlace Source::place(Node e) const {
  const std::ptrdiff_t name_at = e.offset_debug();
  if (name_at < 1) return {1, 1, e.name(), origin};
  const auto [line, column] = at(static_cast<std::size_t>(name_at - 1));
  return {line, column, e.name(), origin};
}

std::optional<Problem> Source::parse() {
  const std::string where = origin.empty() ? "" : origin + ": ";
  if (const std::optional<TextProblem> bad = text_problem(text)) {
    const auto [line, column] = at(bad->offset);
    return malformed_xml(where + bad->what, {line, column, "", origin});
  }
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    const ParseError error = parse_error(text, parsed, [&](std::size_t offset) { return at(offset); });
    const auto [line, column] = at(error.offset);
    return malformed_xml(where + error.what, {line, column, "", origin});
  }
  if (const auto twice = repeated_attribute(doc))
    return malformed_xml(where + "the attribute " + twice->second + " occurs twice in one element",
                         place(twice->first));
  const Node root = first_element(doc);
  if (const Node second = next_element(root))
    return malformed_xml(where + "a second top-level element (a document has one, <root>)", place(second));
  return std::nullopt;
}

}  // namespace cbt::api::xml
