#pragma once
// A picture of the tree for reports and code review (`cbtreq render`): Graphviz DOT, or SVG in
// the playground's look (its shapes and colours; a layered layout of its own: each subtree in
// a band of its own width, a parent centred over its children), with the requirements in a
// caption and, when asked, a cube's witness or the check of a state highlighted.

#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace cbt::api {

enum class PictureFormat { dot, svg };

struct PictureRequest {
  PictureFormat format = PictureFormat::svg;
  std::optional<std::size_t> cube;  // 0-based: the first witness of this cube of R is highlighted
  std::string title;                // the caption's first line (the file's name)
};

// The picture of `tree` (drawn_tree()) with `answer`, the /requirements document of the same
// request (with "witnesses" when a cube is asked, with "check" when it carried initial_state).
// Throws std::invalid_argument when the cube is not among R's.
std::string render_picture(const nlohmann::ordered_json& tree, const nlohmann::ordered_json& answer,
                           const PictureRequest& request);

}  // namespace cbt::api
