#include "api/json_dom.hpp"

#include <cerrno>
#include <cstdlib>
#include <unordered_set>
#include <utility>
#include <vector>

#include "api/document_reader.hpp"
#include "api/json_events.hpp"
#include "api/json_pointer.hpp"

namespace cbt::api::detail {
namespace {

using Json = nlohmann::ordered_json;

// The events of api/json_events.hpp -> the DOM. open_ holds a frame per open container; each
// points into its parent, which grows no more while the child is open.
class Builder {
 public:
  explicit Builder(const Limits& limits) : limits_(limits) {}

  void null() { add(Json()); }
  void boolean(bool v) { add(Json(v)); }
  void number(const JsonNumber& n) { add(number_of(n)); }
  void string(std::string_view v) { add(Json(std::string(v))); }
  void start_object() { open(Json::object()); }
  void start_array() { open(Json::array()); }
  void key(std::string_view k) {
    Frame& top = open_.back();
    top.key.assign(k);
    if (!top.keys.insert(top.key).second && !out_.repeated)
      out_.repeated = ProblemError{
          pointer(), "'" + top.key + "' occurs more than once in this object (only one value would be kept)"};
  }
  void end_object() { open_.pop_back(); }
  void end_array() { open_.pop_back(); }
  [[noreturn]] void malformed(std::size_t position, std::string message) {
    throw MalformedAt{pointer(), position, std::move(message)};
  }

  DomRead finish() { return std::move(out_); }

 private:
  // A count as it is; a negative integer when it fits, any other number as a double.
  static Json number_of(const JsonNumber& n) {
    if (n.is_count) return Json(n.count);
    const std::string text(n.text);
    if (text.find_first_of(".eE") == std::string::npos) {
      errno = 0;
      const long long v = std::strtoll(text.c_str(), nullptr, 10);
      if (errno == 0) return Json(v);
    }
    return Json(std::strtod(text.c_str(), nullptr));
  }

  struct Frame {
    Json* value;
    std::string key;                       // objects: the current key
    std::unordered_set<std::string> keys;  // objects: the keys so far
  };

  // The new value's place: the root, the end of the open array, or the open object's key.
  Json* add(Json v) {
    if (open_.empty()) {
      out_.value = std::move(v);
      return &out_.value;
    }
    Frame& top = open_.back();
    if (top.value->is_array()) {
      top.value->push_back(std::move(v));
      return &top.value->back();
    }
    append_member(*top.value, top.key, std::move(v));
    return &top.value->get_ref<Json::object_t&>().back().second;
  }
  void open(Json container) {
    if (open_.size() >= max_levels(limits_)) throw too_deep(limits_, pointer());
    Json* at = add(std::move(container));
    open_.push_back({at, {}, {}});
  }
  std::string pointer() const {
    std::string out;
    for (const Frame& f : open_)
      out = f.value->is_array() ? (f.value->empty() ? out : pointer_join(out, f.value->size() - 1))
                                : pointer_join(out, f.key);
    return out;
  }

  const Limits& limits_;
  std::vector<Frame> open_;
  DomRead out_;
};

}  // namespace

void append_member(Json& object, std::string key, Json value) {
  Json::object_t& members = object.get_ref<Json::object_t&>();
  members.Container::emplace_back(std::move(key), std::move(value));
}

DomRead read_dom(std::string_view text, const Limits& limits) {
  Builder builder(limits);
  parse_json(text, builder);  // a syntax error throws, from Builder::malformed
  return builder.finish();
}

}  // namespace cbt::api::detail
