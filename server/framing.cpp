#include "server/framing.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

namespace cbt::server {
namespace {

// RFC 9110 5.6.2: tchar.
bool is_tchar(unsigned char c) {
  return std::isalnum(c) || (c != 0 && std::strchr("!#$%&'*+-.^_`|~", c) != nullptr);
}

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
    const std::string where = "header line " + std::to_string(line_no);
    if (line.front() == ' ' || line.front() == '\t') {
      out.problem = where + " starts with whitespace (obsolete line folding is not accepted)";
      return out;
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0) {
      out.problem = where + " is not a field (name, colon, value)";
      return out;
    }
    const std::string_view name = line.substr(0, colon);
    if (!std::all_of(name.begin(), name.end(), [](char c) { return is_tchar(static_cast<unsigned char>(c)); })) {
      out.problem = where + ": the field name \"" + std::string(trimmed(name)) + "\" " +
                    (name.back() == ' ' || name.back() == '\t' ? "has whitespace before its colon"
                                                               : "holds a character a name cannot");
      return out;
    }
    const std::string_view value = trimmed(line.substr(colon + 1));
    for (unsigned char c : value)
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        out.problem = where + ": the value of " + std::string(name) + " holds a control character";
        return out;
      }
    out.fields.emplace_back(std::string(name), std::string(value));
  }
  return out;
}

bool ChunkedFraming::fail(std::string why) {
  error_ = std::move(why);
  return false;
}

bool ChunkedFraming::feed(std::string_view bytes) {
  if (!error_.empty()) return false;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    switch (state_) {
      case State::size:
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
        break;
      case State::extension:  // ;name[=value], not interpreted; no control characters
        if (c == '\r') state_ = State::size_lf;
        else if ((c < 0x20 && c != '\t') || c == 0x7f) return fail("a control character in a chunk extension");
        break;
      case State::size_lf:
        if (c != '\n') return fail("a chunk size line must end with CRLF");
        state_ = left_ == 0 ? State::trailer_start : State::data;
        digits_ = 0;
        break;
      case State::data: {
        const std::size_t take = static_cast<std::size_t>(std::min<std::uint64_t>(left_, bytes.size() - i));
        left_ -= take;
        i += take - 1;
        if (left_ == 0) state_ = State::data_cr;
        break;
      }
      case State::data_cr:
        if (c != '\r') return fail("chunk data must be followed by CRLF");
        state_ = State::data_lf;
        break;
      case State::data_lf:
        if (c != '\n') return fail("chunk data must be followed by CRLF");
        state_ = State::size;
        break;
      case State::trailer_start:  // a trailer field, or the empty line that ends the body
        if (c == '\r') state_ = State::last_lf;
        else if (c == ' ' || c == '\t' || c < 0x20) return fail("a trailer line must be a field");
        else state_ = State::trailer;
        break;
      case State::trailer:
        if (c == '\r') state_ = State::trailer_lf;
        else if ((c < 0x20 && c != '\t') || c == 0x7f) return fail("a control character in a trailer field");
        break;
      case State::trailer_lf:
        if (c != '\n') return fail("a trailer line must end with CRLF");
        state_ = State::trailer_start;
        break;
      case State::last_lf:
        if (c != '\n') return fail("the chunked body must end with CRLF");
        state_ = State::done;
        break;
      case State::done: return fail("bytes after the end of the chunked body");
    }
  }
  return true;
}

}  // namespace cbt::server
