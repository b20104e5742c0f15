#include "server/framing.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace cbt::server {
namespace {

// RFC 9110 5.6.2: tchar.
bool is_tchar(unsigned char c) { return std::isalnum(c) || (c != 0 && std::strchr("!#$%&'*+-.^_`|~", c) != nullptr); }

bool equal_ci(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
           return std::tolower(x) == std::tolower(y);
         });
}

std::string_view trimmed(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  return v;
}

}  // namespace

std::vector<std::string_view> RawHead::values(std::string_view name) const {
  std::vector<std::string_view> out;
  for (const auto& [n, v] : fields)
    if (equal_ci(n, name)) out.push_back(v);
  return out;
}

namespace {

// What is wrong with header line `line_no`, if anything; else its field is added to `out`.
std::string read_field(std::string_view line, std::size_t line_no, RawHead& out) {
  const std::string where = "header line " + std::to_string(line_no);
  if (line.front() == ' ' || line.front() == '\t')
    return where + " starts with whitespace (obsolete line folding is not accepted)";
  const std::size_t colon = line.find(':');
  if (colon == std::string_view::npos || colon == 0) return where + " is not a field (name, colon, value)";
  const std::string_view name = line.substr(0, colon);
  if (!std::all_of(name.begin(), name.end(), [](char c) { return is_tchar(static_cast<unsigned char>(c)); }))
    return where + ": the field name \"" + std::string(trimmed(name)) + "\" " +
           (name.back() == ' ' || name.back() == '\t' ? "has whitespace before its colon"
                                                      : "holds a character a name cannot");
  const std::string_view value = trimmed(line.substr(colon + 1));
  if (std::any_of(value.begin(), value.end(), [](char ch) {
        const auto c = static_cast<unsigned char>(ch);
        return (c < 0x20 && c != '\t') || c == 0x7f;
      }))
    return where + ": the value of " + std::string(name) + " holds a control character";
  out.fields.emplace_back(std::string(name), std::string(value));
  return {};
}

}  // namespace

RawHead read_head(std::string_view head) {
  RawHead out;
  std::size_t at = head.find('\n');
  if (at == std::string_view::npos) return out;  // no request line: httplib answers it
  for (std::size_t line_no = 2;; ++line_no) {
    const std::size_t start = at + 1;
    at = head.find('\n', start);
    if (at == std::string_view::npos) break;
    std::string_view line = head.substr(start, at - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) break;  // the end of the head
    out.problem = read_field(line, line_no, out);
    if (!out.problem.empty()) break;
  }
  return out;
}

bool ChunkedFraming::fail(std::string why) {
  error_ = std::move(why);
  return false;
}

bool ChunkedFraming::expect(unsigned char c, char want, State next, const char* why) {
  if (c != static_cast<unsigned char>(want)) return fail(why);
  state_ = next;
  return true;
}

bool ChunkedFraming::line_byte(unsigned char c, State next, const char* why) {
  if (c == '\r')
    state_ = next;
  else if ((c < 0x20 && c != '\t') || c == 0x7f)
    return fail(why);
  return true;
}

bool ChunkedFraming::size_byte(unsigned char c) {
  if (std::isxdigit(c)) {
    if (++digits_ > 15) return fail("a chunk size of more than 15 hex digits");
    left_ = left_ * 16 + static_cast<std::uint64_t>(std::isdigit(c) ? c - '0' : std::tolower(c) - 'a' + 10);
  } else if (digits_ > 0 && (c == ';' || c == ' ' || c == '\t')) {
    state_ = State::extension;
  } else if (digits_ > 0 && c == '\r') {
    state_ = State::size_lf;
  } else {
    return fail(digits_ == 0 ? "a chunk size must start with a hex digit" : "a chunk size must be hex digits only");
  }
  return true;
}

// A trailer field, or the empty line that ends the body.
bool ChunkedFraming::trailer_start_byte(unsigned char c) {
  if (c == '\r')
    state_ = State::last_lf;
  else if (c == ' ' || c == '\t' || c < 0x20)
    return fail("a trailer line must be a field");
  else
    state_ = State::trailer;
  return true;
}

bool ChunkedFraming::step(unsigned char c) {
  switch (state_) {
    case State::size: return size_byte(c);
    case State::extension:  // ;name[=value], not interpreted
      return line_byte(c, State::size_lf, "a control character in a chunk extension");
    case State::size_lf:
      digits_ = 0;
      return expect(c, '\n', left_ == 0 ? State::trailer_start : State::data, "a chunk size line must end with CRLF");
    case State::data: return true;  // feed() takes data in bulk
    case State::data_cr: return expect(c, '\r', State::data_lf, "chunk data must be followed by CRLF");
    case State::data_lf: return expect(c, '\n', State::size, "chunk data must be followed by CRLF");
    case State::trailer_start: return trailer_start_byte(c);
    case State::trailer: return line_byte(c, State::trailer_lf, "a control character in a trailer field");
    case State::trailer_lf: return expect(c, '\n', State::trailer_start, "a trailer line must end with CRLF");
    case State::last_lf: return expect(c, '\n', State::done, "the chunked body must end with CRLF");
    case State::done: return fail("bytes after the end of the chunked body");
  }
  return true;
}

bool ChunkedFraming::feed(std::string_view bytes) {
  if (!error_.empty()) return false;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (state_ != State::data) {
      if (!step(static_cast<unsigned char>(bytes[i]))) return false;
      continue;
    }
    const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(left_, bytes.size() - i));
    left_ -= take;
    i += take - 1;
    if (left_ == 0) state_ = State::data_cr;
  }
  return true;
}

}  // namespace cbt::server
