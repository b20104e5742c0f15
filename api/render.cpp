#include "api/render.hpp"

#include "api/xml_text.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <vector>

// Invariant: nodes are visited in preorder (the order of drawn_tree()), so a node's index is
// smaller than its children's and both writers see the tree the same way.
namespace cbt::api {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kHeight = 34, kRow = 74, kGap = 14, kMargin = 20, kCaptionLine = 18;

struct Look {
  std::string shape;  // control, decorator, action, condition, constant
  std::string fill, stroke;
};

// The playground's palette (web/src/app.css), so both pictures read the same.
Look look_of(const std::string& type) {
  if (type == "sequence" || type == "if_then_else") return {"control", "#dfe7ef", "#5d7185"};
  if (type == "fallback") return {"control", "#e9e2f2", "#6d5a87"};
  if (type == "parallel" || type == "parallel_all") return {"control", "#dfeeee", "#4d7d7d"};
  if (type == "inverter" || type == "force_success" || type == "force_failure" || type == "repeat" || type == "retry")
    return {"decorator", "#ece3f7", "#7a56a6"};
  if (type == "action") return {"action", "#e2f3e6", "#3f8a55"};
  if (type == "condition") return {"condition", "#fdf1d6", "#b3861e"};
  return {"constant", "#f0f0f0", "#888888"};
}

std::string label_of(const Json& n) {
  const std::string type = n["type"];
  const std::string name = n.contains("name") ? " " + n["name"].get<std::string>() : "";
  static const std::map<std::string, std::string> symbols = {{"sequence", "→"},
                                                             {"fallback", "?"},
                                                             {"parallel", "⇉"},
                                                             {"parallel_all", "⇉ all"},
                                                             {"if_then_else", "if"},
                                                             {"inverter", "¬ inverter"},
                                                             {"force_success", "force success"},
                                                             {"force_failure", "force failure"}};
  if (type == "repeat" || type == "retry") return type + " ×" + std::to_string(n["count"].get<int>()) + name;
  if (auto s = symbols.find(type); s != symbols.end()) return s->second + name;
  if (type == "action") {
    const std::string action = n["action"];
    return n.contains("name") && n["name"] != action ? n["name"].get<std::string>() + " (" + action + ")" : action;
  }
  if (type == "condition") {
    const std::string lit = n["condition"];
    return n.contains("name") ? n["name"].get<std::string>() + " (" + lit + ")" : lit;
  }
  std::string t = type;
  std::replace(t.begin(), t.end(), '_', ' ');
  return t + name;
}

// Characters, not bytes: the width of a label in the picture.
std::size_t glyphs(const std::string& s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

// Labels are cut to kMaxGlyphs characters (with an ellipsis), as on the page.
constexpr std::size_t kMaxGlyphs = 32;

std::string shown_label(const std::string& label) {
  if (glyphs(label) <= kMaxGlyphs) return label;
  std::size_t kept = 0, at = 0;
  while (at < label.size() && kept < kMaxGlyphs - 1) {
    ++at;
    while (at < label.size() && (label[at] & 0xC0) == 0x80) ++at;
    ++kept;
  }
  return label.substr(0, at) + "…";
}

double width_of(const std::string& label) { return std::max(static_cast<double>(glyphs(label)) * 7.2 + 22, 46.0); }

struct Drawn {
  const Json* node = nullptr;
  int parent = -1;
  int depth = 0;
  std::vector<int> children;
  std::string label;
  double width = 0, band = 0, x = 0;
  // the marks
  std::string status;  // success, failure (a run's)
  bool lit = false, failing = false;
  std::string badge;
};

std::vector<Drawn> flatten(const Json& tree) {
  std::vector<Drawn> out;
  std::vector<std::pair<const Json*, int>> stack{{&tree, -1}};
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    const int id = static_cast<int>(out.size());
    Drawn d;
    d.node = n;
    d.parent = parent;
    d.depth = parent < 0 ? 0 : out[static_cast<std::size_t>(parent)].depth + 1;
    d.label = shown_label(label_of(*n));
    out.push_back(std::move(d));
    if (parent >= 0) out[static_cast<std::size_t>(parent)].children.push_back(id);
    if (n->contains("children"))
      for (auto c = (*n)["children"].rbegin(); c != (*n)["children"].rend(); ++c) stack.push_back({&*c, id});
  }
  return out;
}

// Each subtree gets a band as wide as the wider of its node and its children's bands side by
// side, children centred in their parent's band; a parent is then centred over its first and
// last child, as far as its band allows. Bands of one level never overlap, so nodes do not.
void layout(std::vector<Drawn>& nodes) {
  for (std::size_t i = nodes.size(); i-- > 0;) {
    Drawn& d = nodes[i];
    d.width = width_of(d.label);
    double children = 0;
    for (int c : d.children) children += nodes[static_cast<std::size_t>(c)].band;
    if (!d.children.empty()) children += kGap * static_cast<double>(d.children.size() - 1);
    d.band = std::max(d.width, children);
  }
  std::vector<double> left(nodes.size(), kMargin);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    Drawn& d = nodes[i];
    d.x = left[i] + d.band / 2;
    double children = -kGap;
    for (int c : d.children) children += nodes[static_cast<std::size_t>(c)].band + kGap;
    double cursor = left[i] + (d.band - children) / 2;
    for (int c : d.children) {
      left[static_cast<std::size_t>(c)] = cursor;
      cursor += nodes[static_cast<std::size_t>(c)].band + kGap;
    }
  }
  for (std::size_t i = nodes.size(); i-- > 0;) {
    Drawn& d = nodes[i];
    if (d.children.empty()) continue;
    const double over =
        (nodes[static_cast<std::size_t>(d.children.front())].x + nodes[static_cast<std::size_t>(d.children.back())].x) /
        2;
    d.x = std::clamp(over, left[i] + d.width / 2, left[i] + d.band - d.width / 2);
  }
}

std::string literal_list(const Json& lits, const char* separator, const char* none = "any state") {
  std::string out;
  for (const auto& l : lits) out += (out.empty() ? "" : separator) + l.get<std::string>();
  return out.empty() ? none : out;
}

std::string state_text(const Json& state) {
  std::string out;
  for (const auto& [k, v] : state.items())
    out += (out.empty() ? "" : " & ") + std::string(v.get<bool>() ? "" : "!") + k;
  return out.empty() ? "any state" : out;
}

// Marks the drawn nodes that an answer names by pointer (found through one index).
class Marker {
 public:
  explicit Marker(std::vector<Drawn>& nodes) : nodes_(nodes) {
    for (std::size_t i = 0; i < nodes.size(); ++i) index_[(*nodes[i].node)["pointer"].get<std::string>()] = i;
  }

  // A run's nodes with their status, numbered in tick order; with `failing`, the last leaf that
  // failed on a false literal (and the root, when the goal ends false) is marked as failing.
  void run(const Json& run, bool failing) {
    Drawn* last_failed = nullptr;
    std::string literal;
    int step = 0;
    for (const auto& t : run["trace"]) {
      Drawn* d = at(t["pointer"]);
      if (!d) continue;
      d->lit = true;
      d->status = t["status"];
      if (d->badge.empty()) d->badge = std::to_string(++step);
      if (d->status == "failure" && t.contains("false_literal")) {
        last_failed = d;
        literal = t["false_literal"];
      }
    }
    if (failing && last_failed) fail(last_failed, "✗ " + literal);
    if (failing && run.contains("false_goal")) fail(&nodes_[0], "goal ✗ " + run["false_goal"].get<std::string>());
  }

  // A plan's nodes, each numbered by its step.
  void plan(const Json& plan) {
    int step = 0;
    for (const auto& s : plan) {
      ++step;
      for (const auto& n : s["nodes"]) {
        if (Drawn* d = at(n["pointer"])) {
          d->lit = true;
          d->badge = std::to_string(step);
        }
      }
    }
  }

  // How each top-level alternative of a failed check fails: its leaf, or its goal literal.
  void alternatives(const Json& alternatives) {
    for (const auto& a : alternatives) {
      if (a.contains("fails_at"))
        fail(at(a["fails_at"]["pointer"]), "✗ " + a["fails_at"]["false_literal"].get<std::string>());
      else if (a.contains("false_goal"))
        fail(at(a["pointer"]), "goal ✗ " + a["false_goal"].get<std::string>());
    }
  }

 private:
  Drawn* at(const Json& pointer) {
    auto it = index_.find(pointer.get<std::string>());
    return it == index_.end() ? nullptr : &nodes_[it->second];
  }
  static void fail(Drawn* d, std::string badge) {
    if (!d) return;
    d->failing = true;
    d->badge = std::move(badge);
  }

  std::vector<Drawn>& nodes_;
  std::unordered_map<std::string, std::size_t> index_;
};

// The caption's line of R (both Rs and what differs, for a comparison).
void requirements_lines(const Json& answer, std::vector<std::string>& caption) {
  if (answer.contains("requirements")) {
    caption.push_back("R = " + answer["requirements"]["formula"].get<std::string>() + "  (" +
                      answer["semantics"].get<std::string>() + " semantics)");
    return;
  }
  caption.push_back("plans: R = " + answer["plans"]["formula"].get<std::string>() +
                    "   execution: R = " + answer["execution"]["formula"].get<std::string>());
  caption.push_back("only plans: " + answer["only_plans"]["formula"].get<std::string>() +
                    "   only execution: " + answer["only_execution"]["formula"].get<std::string>());
}

// Cube k of R and its first witness, marked; the caption's line for them.
std::string mark_cube(Marker& marker, const Json& answer, std::size_t k) {
  const Json& dnf = answer["requirements"]["dnf"];
  if (k >= dnf.size())
    throw std::invalid_argument("--cube " + std::to_string(k + 1) + ": R has " + std::to_string(dnf.size()) + " cube" +
                                (dnf.size() == 1 ? "" : "s"));
  const Json& witnesses = answer["witnesses"][k];
  std::string line = "cube " + std::to_string(k + 1) + ": " + literal_list(dnf[k], " & ");
  if (witnesses.empty()) return line;
  const Json& w = witnesses[0];
  line += std::string(" — ") + (w.contains("plan") ? "plan" : "run") + " 1 of " + std::to_string(witnesses.size()) +
          ", from " + literal_list(w["states"], " & ") + ", its steps numbered";
  if (w.contains("plan"))
    marker.plan(w["plan"]);
  else
    marker.run(w, false);
  return line;
}

// The check of a state: its run or plan when it holds, where it fails otherwise; the caption's
// line for it.
std::string mark_check(Marker& marker, const Json& c) {
  const bool holds = c["holds"];
  std::string line = "state " + state_text(c["state"]) + ": " + (holds ? "holds" : "fails");
  if (c.contains("counterexample")) line += " (counterexample " + state_text(c["counterexample"]) + ")";
  if (holds && c.contains("runs") && !c["runs"].empty()) marker.run(c["runs"][0], false);
  if (holds && c.contains("plans") && !c["plans"].empty()) marker.plan(c["plans"][0]["plan"]);
  if (!holds && c.contains("run")) marker.run(c["run"], true);
  marker.alternatives(c.value("alternatives", Json::array()));
  return line;
}

// Marks the nodes and returns the caption's lines.
std::vector<std::string> mark(std::vector<Drawn>& nodes, const Json& answer, const PictureRequest& request) {
  Marker marker(nodes);
  std::vector<std::string> caption;
  if (!request.title.empty()) caption.push_back(request.title);
  requirements_lines(answer, caption);
  if (request.cube) caption.push_back(mark_cube(marker, answer, *request.cube));
  if (answer.contains("check")) caption.push_back(mark_check(marker, answer["check"]));
  return caption;
}

// Text for SVG (XML 1.0): the markup characters as entities, and the control characters XML
// cannot hold at all, not even as references (C0 but tab, newline and return; DEL, which it may
// hold, with them), as the Unicode control picture that shows each (U+2400 + c, U+2421): the
// SVG stays well-formed and the name readable. Newlines stay: tooltips are lines.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f) {
      const unsigned picture = u == 0x7f ? 0x2421 : 0x2400 + u;  // three UTF-8 bytes: E2 90 xx
      out += static_cast<char>(0xE0 | (picture >> 12));
      out += static_cast<char>(0x80 | ((picture >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (picture & 0x3F));
    } else {
      out += c;
    }
  }
  return xml::attribute_text(out);
}

std::string dot_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string tooltip_of(const Json& n) {
  std::string t = n["pointer"].get<std::string>();
  if (n.contains("line")) t += ", line " + std::to_string(n["line"].get<int>());
  if (n.contains("pre"))
    t += "\npre: " + literal_list(n["pre"], ", ", "(none)") + "\npost: " + literal_list(n["post"], ", ", "(none)");
  return t;
}

const char* fill_of(const Drawn& d, const Look& look) {
  if (d.failing) return "#f5b7b1";
  if (d.status == "success") return "#bfe6c9";
  if (d.status == "failure") return "#f5c6c0";
  return look.fill.c_str();
}

std::string dot(const std::vector<Drawn>& nodes, const std::vector<std::string>& caption) {
  std::string label;
  for (const std::string& l : caption) label += dot_escaped(l) + "\\l";
  std::string out = "digraph cbt {\n  graph [fontname=\"Helvetica\", fontsize=12, labelloc=b, labeljust=l, label=\"" +
                    label +
                    "\"];\n  node [fontname=\"Helvetica\", fontsize=11, style=filled, height=0.45];\n  edge "
                    "[arrowhead=none, color=\"#9aa5b1\"];\n";
  static const std::map<std::string, std::string> shapes = {
      {"control", "box"}, {"decorator", "hexagon"}, {"action", "box"}, {"condition", "box"}, {"constant", "box"}};
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Drawn& d = nodes[i];
    const Look look = look_of((*d.node)["type"]);
    std::string style = "filled";
    if (look.shape == "action" || look.shape == "condition") style += ",rounded";
    if (look.shape == "constant") style += ",dashed";
    const char* stroke = d.failing ? "#c0392b" : d.lit ? "#1f6fd1" : look.stroke.c_str();
    out += "  n" + std::to_string(i) + " [label=\"" + dot_escaped(d.label) + "\", shape=" + shapes.at(look.shape) +
           ", style=\"" + style + "\", fillcolor=\"" + fill_of(d, look) + "\", color=\"" + stroke + "\"" +
           (d.lit || d.failing ? ", penwidth=3" : "") +
           (d.badge.empty() ? "" : ", xlabel=\"" + dot_escaped(d.badge) + "\"") + ", tooltip=\"" +
           dot_escaped(tooltip_of(*d.node)) + "\"];\n";
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int c : nodes[i].children) out += "  n" + std::to_string(i) + " -> n" + std::to_string(c) + ";\n";
  return out + "}\n";
}

std::string svg_outline(const Drawn& d, const Look& look) {
  const double w = d.width, x = d.x - w / 2;
  if (look.shape == "decorator") {
    const double c = 9;
    return "<path d=\"M" + number(x + c) + ",0 H" + number(x + w - c) + " L" + number(x + w) + "," +
           number(kHeight / 2) + " L" + number(x + w - c) + "," + number(kHeight) + " H" + number(x + c) + " L" +
           number(x) + "," + number(kHeight / 2) + " Z\"";
  }
  const double rx = look.shape == "condition" ? kHeight / 2 : look.shape == "action" ? 7 : 2;
  return "<rect x=\"" + number(x) + "\" y=\"0\" width=\"" + number(w) + "\" height=\"" + number(kHeight) + "\" rx=\"" +
         number(rx) + "\"";
}

std::string svg(const std::vector<Drawn>& nodes, const std::vector<std::string>& caption) {
  int depth = 0;
  for (const Drawn& d : nodes) depth = std::max(depth, d.depth);
  std::size_t longest = 0;
  for (const std::string& l : caption) longest = std::max(longest, glyphs(l));
  const double width = std::max({nodes[0].band + 2 * kMargin, static_cast<double>(longest) * 7.4 + 2 * kMargin, 420.0});
  const double tree_height = kMargin + depth * kRow + kHeight + 20;
  const double height = tree_height + kCaptionLine * static_cast<double>(caption.size()) + kMargin;
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(width) + "\" height=\"" +
                    number(height) + "\" viewBox=\"0 0 " + number(width) + " " + number(height) +
                    "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  out +=
      "<rect width=\"100%\" height=\"100%\" fill=\"#fafbfc\"/>\n<g fill=\"none\" stroke=\"#9aa5b1\" "
      "stroke-width=\"1.3\">\n";
  auto y_of = [](const Drawn& d) { return kMargin + d.depth * kRow; };
  for (const Drawn& d : nodes)
    for (int ci : d.children) {
      const Drawn& c = nodes[static_cast<std::size_t>(ci)];
      const double y0 = y_of(d) + kHeight, ym = (y0 + y_of(c)) / 2;
      out += "<path d=\"M" + number(d.x) + "," + number(y0) + " V" + number(ym) + " H" + number(c.x) + " V" +
             number(y_of(c)) + "\"/>\n";
    }
  out += "</g>\n";
  for (const Drawn& d : nodes) {
    const Look look = look_of((*d.node)["type"]);
    const char* stroke = d.failing ? "#c0392b" : d.lit ? "#1f6fd1" : look.stroke.c_str();
    // data-box: the node's left edge and width, for tools that read the picture (and its tests)
    out += "<g transform=\"translate(0," + number(y_of(d)) + ")\" data-pointer=\"" + xml_escaped((*d.node)["pointer"]) +
           "\" data-box=\"" + number(d.x - d.width / 2) + " " + number(d.width) + "\">";
    out += "<title>" + xml_escaped(tooltip_of(*d.node)) + "</title>";
    out += svg_outline(d, look) + " fill=\"" + fill_of(d, look) + "\" stroke=\"" + stroke + "\" stroke-width=\"" +
           (d.lit || d.failing ? "3" : "1.4") + "\"" + (look.shape == "constant" ? " stroke-dasharray=\"4 3\"" : "") +
           "/>";
    out += "<text x=\"" + number(d.x) + "\" y=\"" + number(kHeight / 2 + 4) +
           "\" text-anchor=\"middle\" font-size=\"12\">" + xml_escaped(d.label) + "</text>";
    if (!d.badge.empty())
      out += "<text x=\"" + number(d.x) +
             "\" y=\"-5\" text-anchor=\"middle\" font-size=\"11\" font-weight=\"bold\" fill=\"" +
             (d.failing ? "#a93226" : "#1f6fd1") + "\">" + xml_escaped(d.badge) + "</text>";
    out += "</g>\n";
  }
  double y = tree_height + kCaptionLine;
  for (std::size_t i = 0; i < caption.size(); ++i, y += kCaptionLine)
    out += "<text x=\"" + number(kMargin) + "\" y=\"" + number(y) + "\" font-size=\"13\"" +
           (i == 0 ? " font-weight=\"bold\"" : "") + ">" + xml_escaped(caption[i]) + "</text>\n";
  return out + "</svg>\n";
}

}  // namespace

std::string render_picture(const Json& tree, const Json& answer, const PictureRequest& request) {
  std::vector<Drawn> nodes = flatten(tree);
  const std::vector<std::string> caption = mark(nodes, answer, request);
  if (request.format == PictureFormat::dot) return dot(nodes, caption);
  layout(nodes);
  return svg(nodes, caption);
}

}  // namespace cbt::api
