#pragma once
// The files of the page served at GET / (web/), embedded in the binary at build time by
// cmake/web.cmake: the playground when it was built with Node.js, else web/fallback.html.

#include <span>
#include <string_view>

namespace cbt::server {

struct WebAsset {
  std::string_view route;  // "/", "/app.js", "/app.css"
  std::string_view type;   // its media type (UTF-8 text)
  std::string_view body;
  std::string_view gzip;  // the same bytes gzip-compressed
};

// The embedded files; "/" is always among them.
std::span<const WebAsset> web_assets();

// Whether the playground was built (false: "/" is the page saying how to build it).
bool playground_built();

}  // namespace cbt::server
