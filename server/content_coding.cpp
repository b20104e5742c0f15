#include "server/content_coding.hpp"

#include <algorithm>
#include <cctype>

#include <zlib.h>

namespace cbt::server {

std::optional<Coding> coding_of(std::string_view header, std::string& error) {
  std::optional<Coding> found;
  std::size_t start = 0;
  while (start <= header.size()) {
    std::size_t end = std::min(header.find(',', start), header.size());
    std::string name(header.substr(start, end - start));
    name.erase(std::remove_if(name.begin(), name.end(), [](char c) { return c == ' ' || c == '\t'; }), name.end());
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    start = end + 1;
    if (name.empty() || name == "identity") continue;
    Coding c;
    if (name == "gzip" || name == "x-gzip") {
      c = Coding::gzip;
    } else if (name == "deflate") {
      c = Coding::deflate;
    } else {
      error = "the Content-Encoding \"" + name + "\" is not decoded here (gzip, deflate and identity are)";
      return std::nullopt;
    }
    if (found) {
      error = "more than one Content-Encoding layer (one of gzip or deflate is decoded)";
      return std::nullopt;
    }
    found = c;
  }
  return found.value_or(Coding::identity);
}

struct BodyDecoder::Stream {
  z_stream z{};
  bool open = false;
};

BodyDecoder::BodyDecoder(Coding coding, std::size_t limit) : z_(std::make_unique<Stream>()), limit_(limit) {
  // 16 + 15: a gzip member; 15: a zlib stream (RFC 9110's deflate)
  z_->open = inflateInit2(&z_->z, coding == Coding::gzip ? 16 + MAX_WBITS : MAX_WBITS) == Z_OK;
  if (!z_->open) error_ = "the decoder could not start";
}

BodyDecoder::~BodyDecoder() {
  if (z_->open) inflateEnd(&z_->z);
}

BodyDecoder::State BodyDecoder::feed(std::string_view in, std::string& out) {
  if (!z_->open) return State::corrupt;
  if (ended_) {
    if (in.empty()) return State::done;
    error_ = "bytes follow the end of the compressed stream";
    return State::corrupt;
  }
  z_stream& z = z_->z;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  char buffer[16384];
  do {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    const int rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      error_ = z.msg ? z.msg : "not a valid compressed stream";
      return State::corrupt;
    }
    const std::size_t produced = sizeof buffer - z.avail_out;
    if (out.size() + produced > limit_) return State::too_large;
    out.append(buffer, produced);
    if (rc == Z_STREAM_END) {
      ended_ = true;
      if (z.avail_in > 0) {
        error_ = "bytes follow the end of the compressed stream";
        return State::corrupt;
      }
      return State::done;
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;  // needs the next piece
  } while (z.avail_in > 0 || z.avail_out == 0);
  return State::more;
}

}  // namespace cbt::server
