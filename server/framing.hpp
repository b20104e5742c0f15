// HTTP/1.1 message framing read as strictly as RFC 9112 writes it, beside cpp-httplib's
// parser, which is lenient where leniency lets two parsers disagree about where a request ends
// (request smuggling): it percent-decodes header values (`Content-Length: %35%31%36`), takes
// `Transfer-Encoding : chunked` with a space before the colon, and reads chunk sizes with
// strtoul (`0x204`, `+204`, `204zz`) and chunk data without its CRLF. The connection layer
// keeps the raw bytes of each request's head and watches a chunked body's bytes as httplib
// reads them; the service refuses (400, connection closed) what these say is not HTTP/1.1.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cbt::server {

// A request head as sent: the fields in order, names as written, values without the optional
// whitespace around them and never decoded.
struct RawHead {
  std::vector<std::pair<std::string, std::string>> fields;
  std::string problem;  // why the head is not RFC 9112's grammar; empty when it is
  // The values of the fields named `name` (compared without regard to case), in order.
  std::vector<std::string_view> values(std::string_view name) const;
};

// Reads the head (request line, fields, the empty line). Each field line must be a token, a
// colon with nothing before it, and a value of visible characters, spaces and tabs; a line that
// starts with whitespace (obsolete line folding) or has no colon is a problem.
RawHead read_head(std::string_view head);

// Follows a chunked body (RFC 9112 7.1) byte by byte: chunk-size = 1*HEXDIG, optional chunk
// extensions, CRLF, exactly that many bytes of data, CRLF; after the last chunk (size 0) the
// trailer fields and the empty line. Anything else stops it with the reason.
class ChunkedFraming {
 public:
  // Takes the next bytes of the body; false (and error() says why) at the first that breaks
  // the grammar.
  bool feed(std::string_view bytes);
  bool complete() const { return state_ == State::done; }
  const std::string& error() const { return error_; }

 private:
  enum class State {
    size,
    extension,
    size_lf,
    data,
    data_cr,
    data_lf,
    trailer_start,
    trailer,
    trailer_lf,
    last_lf,
    done
  };
  bool fail(std::string why);
  bool step(unsigned char c);  // one byte outside chunk data
  bool size_byte(unsigned char c);
  bool trailer_start_byte(unsigned char c);
  // A byte of a line that ends with CR (then `next`) and holds no control character but tab.
  bool line_byte(unsigned char c, State next, const char* why);
  // `want`, then `next`; anything else fails with `why`.
  bool expect(unsigned char c, char want, State next, const char* why);
  State state_ = State::size;
  std::uint64_t left_ = 0;  // data bytes still to come in this chunk
  int digits_ = 0;
  std::string error_;
};

}  // namespace cbt::server
