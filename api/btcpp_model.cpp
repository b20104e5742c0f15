#include "api/btcpp_model.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include "api/btcpp_xml.hpp"
#include "api/document_reader.hpp"
#include "api/json_dom.hpp"
#include "api/xml_text.hpp"

namespace cbt::api {
namespace {

using Json = nlohmann::ordered_json;
using xml::attribute;
using xml::first_element;
using xml::models_action;
using xml::next_element;
using XmlNode = xml::Node;  // not `Node`: a unity build puts this file beside users of cbt::Node
using xml::Source;

// Nav2's control nodes, whose kinds are exact (docs/btcpp.md, "XmlNode mapping").
constexpr std::pair<std::string_view, std::string_view> kNav2Kinds[] = {
    {"RecoveryNode", "recovery"}, {"PipelineSequence", "pipeline_sequence"}, {"RoundRobin", "round_robin"}};

constexpr std::size_t kMostIncludes = 64;  // as the reader (api/btcpp_xml.cpp)

// What the files say about one node ID the trees use.
struct NodeInfo {
  std::string category;            // Action, Condition, Control or Decorator
  bool guessed = true;             // the category comes from the compact form's children
  std::vector<XmlPlace> uses;      // in the order met
  std::vector<std::string> ports;  // the attributes the instances set, in first-seen order
};

// An entry of a <TreeNodesModel>: whether it models its ID, else the first one that does not
// (a palette's), for its category, ports and description.
struct Entry {
  bool modelled = false;
  XmlNode palette;
};

bool explicit_tag(std::string_view tag) {
  return tag == "Action" || tag == "Condition" || tag == "Control" || tag == "Decorator";
}

std::string places_text(const std::vector<XmlPlace>& uses) {
  std::string out;
  for (std::size_t i = 0; i < uses.size(); ++i) {
    if (i > 0) out += i + 1 == uses.size() ? " and " : ", ";
    out += (uses[i].file.empty() ? "" : uses[i].file + ":") + std::to_string(uses[i].line);
  }
  return out;
}

class SkeletonReader {
 public:
  SkeletonReader(const Json& doc, const Limits& limits) : doc_(doc), limits_(limits) {
    for (const char* field : {"actions", "node_kinds"})
      if (const auto f = doc_.find(field); f != doc_.end() && f->is_object())
        for (const auto& [id, value] : f->items()) entries_[id].modelled = true;
  }

  // Parses one text and takes its trees and model entries; a problem when it cannot be read.
  std::optional<Problem> load(std::string text, const std::string& origin) {
    bytes_ += text.size();
    if (bytes_ > limits_.max_body_bytes)
      return payload_too_large("the XML and the files it includes have more than " +
                               std::to_string(limits_.max_body_bytes) + " bytes (the limit)");
    Source& src = sources_.emplace_back(std::move(text), origin);
    if (std::optional<Problem> p = src.parse()) return p;
    const XmlNode root = first_element(src.doc);
    if (std::string_view(root.name()) != "root")
      return invalid_document(
          {{"/btcpp_xml", "the document element must be <root> (BehaviorTree.CPP's format)", src.place(root)}});
    for (XmlNode e = first_element(root); e; e = next_element(e)) {
      const std::string_view name = e.name();
      if (name == "BehaviorTree" && !reading_model_) tree(src, e);
      if (name == "TreeNodesModel") models(e);
      if (name == "include")
        if (std::optional<Problem> p = include(src, e)) return p;
    }
    return std::nullopt;
  }

  // The model file, read first as if the tree included it.
  std::optional<Problem> load_model(const std::string& path, std::string text) {
    included_.insert(path);
    reading_model_ = true;  // its entries count, its trees (if any) are no uses
    std::optional<Problem> p = load(std::move(text), path);
    reading_model_ = false;
    return p;
  }

  // The model file: the given one with its palette entries for the missing IDs completed in
  // place and the other missing entries added at the end of its last <TreeNodesModel>, or a new
  // file. The given text is kept byte for byte but for what is inserted.
  Skeleton write(const std::optional<std::string>& model_file) const {
    Skeleton s;
    std::vector<std::string> missing;
    for (const std::string& id : order_)
      if (const auto entry = entries_.find(id); entry == entries_.end() || !entry->second.modelled)
        missing.push_back(id);
    s.added = missing.size();
    std::string kept = model_file ? complete_in_place(sources_.front(), missing) : "";
    pugi::xml_document out;
    for (const std::string& id : missing) {
      const auto entry = entries_.find(id);
      const XmlNode palette = entry == entries_.end() ? XmlNode() : entry->second.palette;
      XmlNode e = out.append_child(palette ? palette.name() : infos_.at(id).category.c_str());
      e.append_attribute("ID") = id.c_str();
      if (palette)
        for (XmlNode c = palette.first_child(); c; c = c.next_sibling()) e.append_copy(c);
      for (const auto& [name, value] : missing_attributes(e, id)) e.append_attribute(name.c_str()) = value.c_str();
      for (const std::string& port : missing_ports(e, id))
        e.append_child("input_port").append_attribute("name") = port.c_str();
      out.insert_child_before(pugi::node_comment, e).set_value(note(e, id, palette).c_str());
    }
    std::ostringstream entries;
    for (XmlNode n = out.first_child(); n; n = n.next_sibling())
      n.print(entries, "  ", pugi::format_indent, pugi::encoding_utf8, 2);
    if (!model_file) {
      s.xml = "<root BTCPP_format=\"4\">\n  <TreeNodesModel>\n" + entries.str() + "  </TreeNodesModel>\n</root>\n";
      return s;
    }
    s.xml = std::move(kept);
    if (!entries.str().empty()) append_entries(s.xml, entries.str());
    return s;
  }

  // Entries added at the end of a model file's last <TreeNodesModel>, or in a new one.
  static void append_entries(std::string& file, const std::string& entries) {
    if (const std::optional<std::size_t> end = xml::last_end_tag(file, "TreeNodesModel")) {
      const std::size_t line = file.rfind('\n', *end);
      const bool own_line = line != std::string::npos && file.find_first_not_of(" \t", line + 1) == *end;
      file.insert(own_line ? line + 1 : *end, own_line ? entries : "\n" + entries);
    } else {  // the document element is <root>: load() said so
      file.insert(xml::last_end_tag(file, "root").value_or(file.size()),
                  "  <TreeNodesModel>\n" + entries + "  </TreeNodesModel>\n");
    }
  }

 private:
  // Every element under a <BehaviorTree>, without recursion.
  void tree(const Source& src, XmlNode bt) {
    std::vector<XmlNode> stack{first_element(bt)};  // the next element to visit at each level
    while (!stack.empty()) {
      const XmlNode e = stack.back();
      if (!e) {
        stack.pop_back();
        continue;
      }
      stack.back() = next_element(e);
      std::size_t children = 0;
      for (XmlNode c = first_element(e); c; c = next_element(c)) ++children;
      use(src, e, children);
      stack.push_back(first_element(e));
    }
  }

  void use(const Source& src, XmlNode e, std::size_t children) {
    const std::string_view tag = e.name();
    if (tag == "SubTree" || tag == "SubTreePlus") return;
    const char* id = explicit_tag(tag) ? attribute(e, "ID") : e.name();
    if (!id || builtin_id(id)) return;
    auto [it, first] = infos_.try_emplace(id);
    NodeInfo& info = it->second;
    if (first) order_.push_back(id);
    if (info.category.empty() || (info.guessed && explicit_tag(tag))) {
      info.guessed = !explicit_tag(tag);
      info.category = explicit_tag(tag) ? std::string(tag)
                      : children >= 2   ? "Control"
                      : children == 1   ? "Decorator"
                                        : "Action";
    }
    info.uses.push_back(src.place(e));
    for (const pugi::xml_attribute a : e.attributes()) {
      const std::string_view name = a.name();
      if (name == "name" || name == "ID" || name.front() == '_') continue;
      if (std::find(info.ports.begin(), info.ports.end(), name) == info.ports.end()) info.ports.emplace_back(name);
    }
  }

  void models(XmlNode models) {
    for (XmlNode e = first_element(models); e; e = next_element(e)) {
      const char* id = attribute(e, "ID");
      const std::string_view what = e.name();
      if (!id || !explicit_tag(what)) continue;
      Entry& entry = entries_[id];
      const bool models_it = models_action(e) || what == "Condition" || attribute(e, "kind");
      entry.modelled = entry.modelled || models_it;
      if (!models_it && !entry.palette) entry.palette = e;
    }
  }

  std::optional<Problem> include(const Source& src, XmlNode e) {
    const char* path = attribute(e, "path");
    if (!path || !included_.insert(path).second) return std::nullopt;
    const auto files = doc_.find("btcpp_includes");
    const Json* file = nullptr;
    if (files != doc_.end() && files->is_object())
      if (const auto named = files->find(path); named != files->end()) file = &*named;
    if (!file || !file->is_string())
      return model_check_failed(
          {{"/btcpp_xml",
            std::string("<include path=\"") + path +
                "\"> is not among the files sent (\"btcpp_includes\"; the service reads no files)",
            src.place(e)}});
    if (included_.size() > kMostIncludes)
      return model_check_failed(
          {{"/btcpp_xml", "more than " + std::to_string(kMostIncludes) + " files included", src.place(e)}});
    return load(file->get<std::string>(), path);
  }

  // An insertion into a text: `erase` bytes at `at` replaced by `text`.
  struct Insertion {
    std::size_t at, erase;
    std::string text;
  };

  // The model file's text with the first entry of each missing ID (a palette's) completed where
  // it stands, by insertions into the text. Those IDs leave `missing`.
  std::string complete_in_place(const Source& model, std::vector<std::string>& missing) const {
    std::vector<Insertion> edits;
    for (XmlNode models = first_element(first_element(model.doc)); models; models = next_element(models)) {
      if (std::string_view(models.name()) != "TreeNodesModel") continue;
      for (XmlNode e = first_element(models); e; e = next_element(e)) {
        const char* id = attribute(e, "ID");
        const auto at = id ? std::find(missing.begin(), missing.end(), id) : missing.end();
        if (at == missing.end() || !explicit_tag(e.name()) || e.offset_debug() < 1) continue;
        completion(model.text, e, *at, edits);
        missing.erase(at);
      }
    }
    std::string out = model.text;
    for (auto edit = edits.rbegin(); edit != edits.rend(); ++edit) out.replace(edit->at, edit->erase, edit->text);
    return out;
  }

  // The insertions that complete entry e of `text`: a comment before it, the attributes it
  // lacks at the end of its start tag, the ports it lacks after it.
  void completion(const std::string& text, XmlNode e, const std::string& id, std::vector<Insertion>& edits) const {
    const std::size_t open = static_cast<std::size_t>(e.offset_debug() - 1);
    const std::size_t close = xml::tag_end(text, open);
    const std::size_t line = text.rfind('\n', open);
    const std::string indent = line == std::string::npos ? "" : text.substr(line + 1, open - line - 1);
    const bool self_closing = close < text.size() && close > open && text[close - 1] == '/';
    std::string attributes, ports;
    for (const auto& [name, value] : missing_attributes(e, id))
      attributes += " " + name + "=\"" + xml::attribute_text(value) + "\"";
    for (const std::string& port : missing_ports(e, id))
      ports += "\n" + indent + "  <input_port name=\"" + port + "\"/>";
    edits.push_back({open, 0, "<!--" + note(e, id, e) + "-->\n" + indent});  // note(): a comment's text
    if (!self_closing)
      edits.push_back({close, 1, attributes + ">" + ports});
    else if (ports.empty())
      edits.push_back({close - 1, 2, attributes + "/>"});
    else
      edits.push_back({close - 1, 2, attributes + ">" + ports + "\n" + indent + "</" + e.name() + ">"});
  }

  // What an entry lacks to be a model: pre="" post="" (an action), literal (a condition), kind
  // (a control or decorator: Nav2's nodes get theirs).
  static std::vector<std::pair<std::string, std::string>> missing_attributes(XmlNode e, const std::string& id) {
    const std::string_view category = e.name();
    std::vector<std::pair<std::string, std::string>> out;
    auto want = [&](const char* name, std::string value) {
      if (!e.attribute(name)) out.emplace_back(name, std::move(value));
    };
    if (category == "Action") {
      want("pre", "");
      want("post", "");
    } else if (category == "Condition") {
      want("literal", id);
    } else {
      want("kind", nav2_kind(id));
    }
    return out;
  }

  // The ports an instance sets that the entry does not list.
  std::vector<std::string> missing_ports(XmlNode e, const std::string& id) const {
    std::set<std::string> listed;
    for (XmlNode c = first_element(e); c; c = next_element(c))
      if (const char* port = attribute(c, "name")) listed.insert(port);
    std::vector<std::string> out;
    for (const std::string& port : infos_.at(id).ports)
      if (!listed.count(port)) out.push_back(port);
    return out;
  }

  static std::string nav2_kind(const std::string& id) {
    const auto k =
        std::find_if(std::begin(kNav2Kinds), std::end(kNav2Kinds), [&](const auto& n) { return n.first == id; });
    return k == std::end(kNav2Kinds) ? "" : std::string(k->second);
  }

  // The comment before an entry: where the ID is used, and what to fill in.
  std::string note(XmlNode e, const std::string& id, XmlNode palette) const {
    const NodeInfo& info = infos_.at(id);
    const std::string_view category = e.name();
    std::string out = " " + id + ": used " +
                      (info.uses.size() == 1 ? std::string("once") : std::to_string(info.uses.size()) + " times") +
                      ", at line" + (info.uses.size() == 1 ? " " : "s ") + places_text(info.uses) + "; ";
    if (category == "Action")
      out += std::string("pre: the literals it needs, post: those it makes true") +
             (info.guessed && !palette ? "; a condition instead: <Condition ID=\"" + id + "\" literal=\"...\"/>" : "");
    else if (category == "Condition")
      out += "literal: what it tests";
    else if (!nav2_kind(id).empty())
      out += "Nav2's node: exact as this kind";
    else
      out += "kind: one of " + declarable_kinds() + " (a node whose result depends on time or the blackboard has none)";
    return xml::comment_text(out + " ");
  }

  const Json& doc_;
  const Limits& limits_;
  std::deque<Source> sources_;  // deque: the nodes point into the documents, which must not move
  std::size_t bytes_ = 0;
  std::set<std::string> included_;
  bool reading_model_ = false;  // the model file (and what it includes) is being read
  std::map<std::string, NodeInfo> infos_;
  std::vector<std::string> order_;  // the IDs as first used
  std::map<std::string, Entry> entries_;
};

}  // namespace

Skeleton model_skeleton(std::string_view body, const Limits& limits) {
  Skeleton out;
  detail::DomRead doc;
  try {
    doc = detail::read_dom(body, limits);
  } catch (const detail::LimitHit& hit) {
    out.problem = hit.problem;
    return out;
  } catch (const detail::MalformedAt& m) {
    out.problem = detail::malformed_problem(body, m);
    return out;
  }
  const Json& d = doc.value;
  const auto xml = d.is_object() ? d.find("btcpp_xml") : d.end();
  if (xml == d.end() || !xml->is_string()) {
    out.problem = invalid_document({{"/btcpp_xml",
                                     "the model skeleton is for BehaviorTree.CPP XML: \"btcpp_xml\" "
                                     "must hold the file's text"}});
    return out;
  }
  const std::optional<std::pair<std::string, std::string>> model = model_file(d, out.problem);
  if (out.problem) return out;
  SkeletonReader reader(d, limits);
  std::optional<std::string> model_text;
  if (model) {
    model_text = model->second;
    if (std::optional<Problem> p = reader.load_model(model->first, model->second)) {
      out.problem = std::move(p);
      return out;
    }
  }
  if (std::optional<Problem> p = reader.load(xml->get<std::string>(), "")) {
    out.problem = std::move(p);
    return out;
  }
  return reader.write(model_text);
}

}  // namespace cbt::api

namespace cbt::api {
namespace {

bool entry_tag(std::string_view tag) { return explicit_tag(tag) || tag == "SubTree"; }

// An entry's key among the entries: its ID, "SubTree ID" for a tree's.
std::string entry_key(XmlNode e) {
  const char* id = attribute(e, "ID");
  return (std::string_view(e.name()) == "SubTree" ? "SubTree " : "") + std::string(id ? id : "");
}

// Whether an entry models its ID (an Action with pre or post, a Condition, a kind, the main
// tree's goal, assumption or conditions), as the reader takes it.
bool models_its_id(XmlNode e) {
  const std::string_view tag = e.name();
  if (tag == "SubTree") return attribute(e, "goal") || attribute(e, "assume") || attribute(e, "conditions");
  return models_action(e) || tag == "Condition" || attribute(e, "kind");
}

// The entries of a file's <TreeNodesModel>s that model their ID.
std::vector<XmlNode> modelling_entries(const Source& file) {
  std::vector<XmlNode> out;
  for (XmlNode m = first_element(first_element(file.doc)); m; m = next_element(m))
    if (std::string_view(m.name()) == "TreeNodesModel")
      for (XmlNode e = first_element(m); e; e = next_element(e))
        if (entry_tag(e.name()) && attribute(e, "ID") && models_its_id(e)) out.push_back(e);
  return out;
}

std::string joined(const Json& literals, const char* separator = " ") {
  std::string out;
  if (literals.is_array())
    for (const Json& l : literals) out += (out.empty() ? "" : separator) + (l.is_string() ? l.get<std::string>() : "");
  return out;
}

// The entries "actions" and "node_kinds" stand for.
void json_nodes(const Json& d, pugi::xml_document& out) {
  if (const auto a = d.find("actions"); a != d.end() && a->is_object())
    for (const auto& [id, action] : a->items()) {
      XmlNode e = out.append_child("Action");
      e.append_attribute("ID") = id.c_str();
      e.append_attribute("pre") = joined(action.value("pre", Json::array())).c_str();
      e.append_attribute("post") = joined(action.value("post", Json::array())).c_str();
      if (action.value("may_fail", false) == true) e.append_attribute("may_fail") = "true";
      if (const std::string fail = joined(action.value("post_fail", Json::array())); !fail.empty())
        e.append_attribute("post_fail") = fail.c_str();
    }
  const auto k = d.find("node_kinds");
  if (k == d.end() || !k->is_object()) return;
  for (const auto& [id, kind] : k->items()) {
    const std::string name = kind.is_string() ? kind.get<std::string>() : "";
    const bool decorator = name == "pass" || name == "inverter" || name == "force_success" || name == "force_failure";
    XmlNode e = out.append_child(kind.is_object() ? "Condition" : decorator ? "Decorator" : "Control");
    e.append_attribute("ID") = id.c_str();
    if (kind.is_object())
      e.append_attribute("literal") = kind.value("condition", "").c_str();
    else
      e.append_attribute("kind") = name.c_str();
  }
}

// The main tree's entry for the JSON's "conditions", "goal" and "assume".
void json_tree(const Json& d, const std::string& main_id, pugi::xml_document& out) {
  XmlNode tree;
  for (const char* field : {"conditions", "goal", "assume"}) {
    const auto f = d.find(field);
    if (f == d.end() || !f->is_array()) continue;
    if (!tree) (tree = out.append_child("SubTree")).append_attribute("ID") = main_id.c_str();
    std::string text;
    if (std::string_view(field) == "assume")
      for (const Json& clause : *f) text += (text.empty() ? "" : "; ") + joined(clause, " | ");
    else
      text = joined(*f);
    tree.append_attribute(field) = text.c_str();
  }
}

// The main tree's ID: the one "main_tree" picks, else main_tree_to_execute, else the first.
std::string main_tree_id(const Source& tree, const Json& d) {
  if (const auto picked = d.find("main_tree"); picked != d.end() && picked->is_string()) return *picked;
  const XmlNode root = first_element(tree.doc);
  if (const char* main = attribute(root, "main_tree_to_execute")) return main;
  for (XmlNode e = first_element(root); e; e = next_element(e))
    if (std::string_view(e.name()) == "BehaviorTree" && attribute(e, "ID")) return attribute(e, "ID");
  return "";
}

// Whether two reads of one tree give the same model: conditions, actions, nodes, goal, assumption.
bool same_model(const Model& a, const Model& b) {
  auto actions = [](const Model& m) {
    std::map<std::string, std::tuple<std::set<std::string>, std::set<std::string>, bool, std::set<std::string>>> out;
    auto text = [&](const std::vector<Lit>& lits) {
      std::set<std::string> s;
      for (Lit l : lits) s.insert((l.positive ? "" : "!") + m.conditions[l.cond]);
      return s;
    };
    for (const Action& x : m.actions) out[x.name] = {text(x.pre), text(x.post), x.may_fail, text(x.post_fail)};
    return out;
  };
  auto types = [](const Model& m) {
    std::vector<NodeType> out;
    for (const Node& n : m.nodes) out.push_back(n.type);
    return out;
  };
  return std::set<std::string>(a.conditions.begin(), a.conditions.end()) ==
             std::set<std::string>(b.conditions.begin(), b.conditions.end()) &&
         actions(a) == actions(b) && types(a) == types(b) && a.goal.size() == b.goal.size() &&
         a.assume.size() == b.assume.size();
}

// The entries to write into the file: those the file does not model itself, each ID once, the
// JSON's first (they win), a tree's fields merged.
class EntryList {
 public:
  explicit EntryList(const Source& file) {
    for (XmlNode e : modelling_entries(file)) own_.insert(entry_key(e));
  }
  void add(XmlNode e) {
    const std::string key = entry_key(e);
    if (own_.count(key)) return;
    if (const auto had = written_.find(key); had != written_.end()) {
      if (key.starts_with("SubTree "))  // a tree's fields the JSON does not give
        for (const pugi::xml_attribute a : e.attributes())
          if (!had->second.attribute(a.name())) had->second.append_copy(a);
      return;
    }
    written_[key] = entries_.append_copy(e);
  }
  // The entries as text, and how many.
  std::pair<std::string, std::size_t> text() const {
    std::ostringstream out;
    std::size_t n = 0;
    for (XmlNode e = entries_.first_child(); e; e = e.next_sibling(), ++n)
      e.print(out, "  ", pugi::format_indent, pugi::encoding_utf8, 2);
    return {out.str(), n};
  }

 private:
  std::set<std::string> own_;
  std::map<std::string, XmlNode> written_;
  pugi::xml_document entries_;
};

}  // namespace

std::optional<Skeleton> model_written_in(std::string_view body, const Limits& limits) {
  Skeleton out;
  const Parsed before = parse_request(body, limits);
  if (!before.request) {
    out.problem = before.problem;
    return out;
  }
  const Json d = detail::read_dom(body, limits).value;  // parse_request() read it
  if (!d.is_object() || !d.contains("btcpp_xml")) return std::nullopt;
  const std::optional<std::pair<std::string, std::string>> model = model_file(d, out.problem);
  if (out.problem) return out;
  Source tree(d["btcpp_xml"].get<std::string>(), "");
  (void)tree.parse();  // parse_request() read it
  EntryList entries(tree);
  pugi::xml_document given;
  json_nodes(d, given);
  json_tree(d, main_tree_id(tree, d), given);
  for (XmlNode e = given.first_child(); e; e = e.next_sibling()) entries.add(e);
  if (model) {
    Source file(model->second, model->first);
    (void)file.parse();
    for (XmlNode e : modelling_entries(file)) entries.add(e);
  }
  const auto [text, added] = entries.text();
  out.xml = tree.text;
  out.added = added;
  if (added > 0) SkeletonReader::append_entries(out.xml, text);
  // The file read alone (its includes beside it) is the same model, or the export says why not.
  Json alone = {{"btcpp_xml", out.xml}};
  for (const char* field : {"btcpp_includes", "main_tree", "options"})
    if (const auto f = d.find(field); f != d.end()) alone[field] = *f;
  const Parsed after = parse_request(alone.dump(), limits);
  if (!after.request || !same_model(before.request->model, after.request->model))
    out.problem =
        model_check_failed({{"/btcpp_xml",
                             "the file with the model written into it reads otherwise than the file with its model "
                             "beside it (an entry of the file itself says otherwise than the model file or the JSON "
                             "fields, which win): edit that entry, or export the document without XML"}});
  return out;
}

}  // namespace cbt::api
