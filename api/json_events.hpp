// A JSON text (RFC 8259) -> a handler's events, in one pass with no recursion and no document
// tree: the request reader's lexer. Invariants:
//  - a string without escapes is handed over as a view into the text (no copy); one with
//    escapes is decoded into a scratch buffer. Either view is valid only during its event;
//  - strings are checked to be well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates,
//    nothing above U+10FFFF), and \u escapes to pair their surrogates;
//  - the first error ends the parse: the handler hears `malformed(position, message)` once,
//    where position is the offending byte's offset + 1 (the text's size + 1 at its end);
//  - nesting is the handler's to bound: it is called before a container opens and may throw.
//
// The handler has: null(), boolean(bool), number(const JsonNumber&), string(std::string_view),
// start_object(), key(std::string_view), end_object(), start_array(), end_array(), and
// malformed(std::size_t, std::string). A leading UTF-8 byte order mark is skipped.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace cbt::api {

// A number as written, and its value when it is an integer from 0 to 2^64 - 1.
struct JsonNumber {
  bool is_count = false;
  std::uint64_t count = 0;
  std::string_view text;
};

namespace json_detail {

// Byte classes for the string scan: 0 for a byte a string holds as it is.
enum : std::uint8_t { k_plain = 0, k_quote, k_escape, k_control, k_high };

struct ByteClasses {
  std::uint8_t of[256] = {};
  constexpr ByteClasses() {
    for (int c = 0; c < 0x20; ++c) of[c] = k_control;
    for (int c = 0x80; c < 0x100; ++c) of[c] = k_high;
    of[static_cast<int>('"')] = k_quote;
    of[static_cast<int>('\\')] = k_escape;
  }
};
inline constexpr ByteClasses kByteClasses;

// The first byte at or after p that a string does not hold as it is ('"', '\\', a control
// character, or one of a UTF-8 sequence), or end. Eight bytes at a time: in each mask below,
// the lowest flagged byte is a true one (a borrow can only flag bytes above it).
inline const char* plain_run(const char* p, const char* end) {
  static_assert(std::endian::native == std::endian::little, "the lowest byte of a load is the first");
  constexpr std::uint64_t ones = 0x0101010101010101u, highs = 0x8080808080808080u;
  for (; end - p >= 8; p += 8) {
    std::uint64_t x;
    std::memcpy(&x, p, 8);
    const std::uint64_t quote = x ^ (ones * '"'), backslash = x ^ (ones * '\\');
    const std::uint64_t special =
        ((quote - ones) & ~quote) | ((backslash - ones) & ~backslash) | ((x - ones * 0x20) & ~x) | x;
    if (const std::uint64_t hit = special & highs) return p + (__builtin_ctzll(hit) >> 3);
  }
  while (p != end && kByteClasses.of[static_cast<unsigned char>(*p)] == k_plain) ++p;
  return p;
}

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

// How an error names the byte it met: quoted as it is (the caller makes it printable).
inline std::string met(const char* p, const char* end) {
  if (p == end) return "end of input";
  return std::string("'") + *p + "'";
}

inline int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

inline void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The length of the well-formed UTF-8 sequence at p (p[0] >= 0x80), or 0 with `bad` at the
// first byte that cannot continue one.
inline std::size_t utf8_sequence(const char* p, const char* end, const char*& bad) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(p[i]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    bad = p;
    return 0;
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (p + i == end || b(i) < (i == 1 ? lo : 0x80) || b(i) > (i == 1 ? hi : 0xBF)) {
      bad = p + i;
      return 0;
    }
  }
  return n;
}

template <class Handler>
class Parser {
 public:
  Parser(std::string_view text, Handler& handler)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()), handler_(handler) {}

  bool run() {
    if (end_ - p_ >= 3 && static_cast<unsigned char>(p_[0]) == 0xEF && static_cast<unsigned char>(p_[1]) == 0xBB &&
        static_cast<unsigned char>(p_[2]) == 0xBF)
      p_ += 3;
    for (;;) {
      if (!value()) return false;
      if (opened_) {  // a container with members: its first value is next
        opened_ = false;
        continue;
      }
      // after a value: close what it completes, then find where the next value begins
      for (;;) {
        skip_space();
        if (open_.empty()) {
          if (p_ == end_) return true;
          return fail(p_, "unexpected " + met(p_, end_) + " after the document; expected end of input");
        }
        const bool object = open_.back();
        if (p_ != end_ && *p_ == ',') {
          ++p_;
          if (object && !member_key()) return false;
          break;
        }
        if (p_ != end_ && *p_ == (object ? '}' : ']')) {
          ++p_;
          open_.pop_back();
          object ? handler_.end_object() : handler_.end_array();
          continue;
        }
        return fail(p_, "unexpected " + met(p_, end_) + (object ? "; expected ',' or '}'" : "; expected ',' or ']'"));
      }
    }
  }

 private:
  [[gnu::noinline, gnu::cold]] bool fail(const char* at, std::string message) {
    if (at != end_ && *at == '\0') message = "a NUL byte; a JSON text has none";
    handler_.malformed(static_cast<std::size_t>(at - begin_) + 1, std::move(message));
    return false;
  }

  void skip_space() {
    while (p_ != end_ && static_cast<unsigned char>(*p_) <= ' ' && is_space(*p_)) ++p_;
  }

  // One value; a container with members is only opened (an object's first key read), and
  // run() goes on with its first value: the nesting lives in open_, not on the call stack.
  bool value() {
    skip_space();
    if (p_ == end_) return fail(p_, "unexpected end of input; expected a value");
    switch (*p_) {
      case '{':
      case '[': return open_container(*p_ == '{');
      case '"': {
        std::string_view s;
        if (!string(s)) return false;
        handler_.string(s);
        return true;
      }
      case 't': return literal("true") && (handler_.boolean(true), true);
      case 'f': return literal("false") && (handler_.boolean(false), true);
      case 'n': return literal("null") && (handler_.null(), true);
      default:
        if (*p_ == '-' || is_digit(*p_)) return number();
        return fail(p_, "unexpected " + met(p_, end_) + "; expected a value");
    }
  }

  bool open_container(bool object) {
    object ? handler_.start_object() : handler_.start_array();
    ++p_;
    skip_space();
    if (p_ != end_ && *p_ == (object ? '}' : ']')) {
      ++p_;
      object ? handler_.end_object() : handler_.end_array();
      return true;
    }
    open_.push_back(object);
    opened_ = true;
    return !object || member_key(false);
  }

  // A member's key and its ':'; after a ',', or (after_comma = false) after the '{'.
  bool member_key(bool after_comma = true) {
    skip_space();
    if (p_ == end_ || *p_ != '"')
      return fail(p_, "unexpected " + met(p_, end_) +
                          (after_comma ? "; expected a key (a string in double quotes)"
                                       : "; expected a key (a string in double quotes) or '}'"));
    std::string_view key;
    if (!string(key)) return false;
    handler_.key(key);
    skip_space();
    if (p_ == end_ || *p_ != ':') return fail(p_, "unexpected " + met(p_, end_) + "; expected ':'");
    ++p_;
    return true;
  }

  bool literal(std::string_view word) {
    for (char c : word) {
      if (p_ == end_ || *p_ != c) return fail(p_, "invalid literal; expected true, false or null");
      ++p_;
    }
    return true;
  }

  bool number() {
    const char* start = p_;
    const bool negative = *p_ == '-';
    if (negative) ++p_;
    if (p_ == end_ || !is_digit(*p_)) return fail(p_, "invalid number; expected a digit after '-'");
    std::uint64_t count = 0;
    bool fits = true;
    if (*p_ == '0') {
      ++p_;
    } else {
      for (; p_ != end_ && is_digit(*p_); ++p_) {
        const auto d = static_cast<std::uint64_t>(*p_ - '0');
        if (count > (UINT64_MAX - d) / 10) fits = false;
        count = count * 10 + d;
      }
    }
    bool integer = true;
    if (p_ != end_ && *p_ == '.') {
      integer = false;
      ++p_;
      if (p_ == end_ || !is_digit(*p_)) return fail(p_, "invalid number; expected a digit after '.'");
      while (p_ != end_ && is_digit(*p_)) ++p_;
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      integer = false;
      ++p_;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (p_ == end_ || !is_digit(*p_)) return fail(p_, "invalid number; expected a digit in the exponent");
      while (p_ != end_ && is_digit(*p_)) ++p_;
    }
    JsonNumber n;
    n.text = std::string_view(start, static_cast<std::size_t>(p_ - start));
    n.is_count = integer && !negative && fits;
    n.count = n.is_count ? count : 0;
    // a value a double cannot hold is refused, as every JSON library that reads into doubles does
    if (!integer || !fits) {
      const std::string copy(n.text);
      if (std::isinf(std::strtod(copy.c_str(), nullptr))) return fail(start, "number overflow parsing '" + copy + "'");
    }
    handler_.number(n);
    return true;
  }

  // A string at p_ (its opening quote); `out` views the text or the scratch buffer. What is
  // not plain text is left to functions out of line, so that this one inlines where it is read.
  bool string(std::string_view& out) {
    const char* start = ++p_;
    for (;;) {
      p_ = plain_run(p_, end_);
      if (p_ == end_) return fail(p_, "unexpected end of input in a string; expected '\"'");
      switch (kByteClasses.of[static_cast<unsigned char>(*p_)]) {
        case k_quote:
          out = std::string_view(start, static_cast<std::size_t>(p_ - start));
          ++p_;
          return true;
        case k_high:
          if (!utf8()) return false;
          continue;
        case k_control: return control(p_);
        default: scratch_.assign(start, p_); return escaped(out);
      }
    }
  }

  // The rest of a string that has an escape at p_, decoded into scratch_.
  [[gnu::noinline]] bool escaped(std::string_view& out) {
    for (;;) {
      const char* run = p_;
      p_ = plain_run(p_, end_);
      scratch_.append(run, p_);
      if (p_ == end_) return fail(p_, "unexpected end of input in a string; expected '\"'");
      switch (kByteClasses.of[static_cast<unsigned char>(*p_)]) {
        case k_quote:
          ++p_;
          out = scratch_;
          return true;
        case k_high: {
          const char* from = p_;
          if (!utf8()) return false;
          scratch_.append(from, p_);
          continue;
        }
        case k_control: return control(p_);
        default:
          if (!escape()) return false;
      }
    }
  }

  [[gnu::noinline, gnu::cold]] bool control(const char* at) {
    static const char* hex = "0123456789ABCDEF";
    const auto c = static_cast<unsigned char>(*at);
    return fail(at,
                std::string("invalid string: control character U+00") + hex[c >> 4] + hex[c & 15] + " must be escaped");
  }

  [[gnu::noinline]] bool utf8() {
    const char* bad = nullptr;
    const std::size_t n = utf8_sequence(p_, end_, bad);
    if (n == 0) return fail(bad, "invalid string: ill-formed UTF-8 byte");
    p_ += n;
    return true;
  }

  // One escape at p_ (its backslash), appended to scratch_.
  bool escape() {
    const char* at = p_++;
    if (p_ == end_) return fail(p_, "unexpected end of input in a string; expected '\"'");
    const char c = *p_++;
    switch (c) {
      case '"': scratch_ += '"'; return true;
      case '\\': scratch_ += '\\'; return true;
      case '/': scratch_ += '/'; return true;
      case 'b': scratch_ += '\b'; return true;
      case 'f': scratch_ += '\f'; return true;
      case 'n': scratch_ += '\n'; return true;
      case 'r': scratch_ += '\r'; return true;
      case 't': scratch_ += '\t'; return true;
      case 'u': break;
      default:
        return fail(p_ - 1, std::string("invalid string: '\\") + c +
                                "' is no escape; JSON has \\\" \\\\ \\/ \\b \\f \\n \\r \\t and \\uXXXX");
    }
    std::uint32_t cp = 0;
    if (!hex4(cp)) return false;
    if (cp >= 0xDC00 && cp <= 0xDFFF) return fail(at, "invalid string: a low surrogate \\u" + hex_text(cp) + " alone");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      std::uint32_t low = 0;
      if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u' || (p_ += 2, !hex4(low)) || low < 0xDC00 || low > 0xDFFF)
        return fail(at, "invalid string: the high surrogate \\u" + hex_text(cp) +
                            " must be followed by a low one (\\uDC00 to \\uDFFF)");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(scratch_, cp);
    return true;
  }

  bool hex4(std::uint32_t& cp) {
    for (int i = 0; i < 4; ++i, ++p_) {
      const int v = p_ == end_ ? -1 : hex_value(*p_);
      if (v < 0) return fail(p_, "invalid string: \\u must be followed by four hex digits");
      cp = cp << 4 | static_cast<std::uint32_t>(v);
    }
    return true;
  }

  static std::string hex_text(std::uint32_t cp) {
    static const char* hex = "0123456789ABCDEF";
    return {hex[cp >> 12 & 15], hex[cp >> 8 & 15], hex[cp >> 4 & 15], hex[cp & 15]};
  }

  const char* begin_;
  const char* p_;
  const char* end_;
  Handler& handler_;
  std::vector<char> open_;  // the open containers, innermost last: true for an object
  bool opened_ = false;     // value() opened a container that has members
  std::string scratch_;
};

}  // namespace json_detail

// Reads `text` into `handler`'s events; false after a syntax error (reported to the handler).
template <class Handler>
bool parse_json(std::string_view text, Handler& handler) {
  return json_detail::Parser<Handler>(text, handler).run();
}

}  // namespace cbt::api
