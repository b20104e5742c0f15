// The request body's Content-Encoding (RFC 9110 8.4): which codings are decoded, and the
// decoder. cbtreq decodes gzip (and its alias x-gzip) and deflate (zlib-wrapped, as RFC 9110
// defines it), in any case and with "identity" entries ignored; any other coding, or more than
// one layer, is refused (415), never read as identity. The decoder holds what it writes to a
// byte limit, so a small compressed body cannot grow past the body limit (a "zip bomb").
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cbt::server {

enum class Coding { identity, gzip, deflate };

// The coding a Content-Encoding header value asks for; nullopt (and `error`: why) when cbtreq
// does not decode it.
std::optional<Coding> coding_of(std::string_view header, std::string& error);

// Decodes one gzip or deflate stream, in pieces, into a string held to `limit` bytes.
class BodyDecoder {
 public:
  enum class State { more, done, too_large, corrupt };
  BodyDecoder(Coding coding, std::size_t limit);
  ~BodyDecoder();
  BodyDecoder(const BodyDecoder&) = delete;
  BodyDecoder& operator=(const BodyDecoder&) = delete;

  // Decodes `in`, appending to `out`: more (the stream goes on), done (it ended; bytes after its
  // end are corrupt), too_large (`out` would pass the limit) or corrupt.
  State feed(std::string_view in, std::string& out);
  // Whether the stream ended (a body that stops before is truncated).
  bool ended() const { return ended_; }
  const std::string& error() const { return error_; }

 private:
  struct Stream;
  std::unique_ptr<Stream> z_;
  std::size_t limit_;
  bool ended_ = false;
  std::string error_;
};

}  // namespace cbt::server
