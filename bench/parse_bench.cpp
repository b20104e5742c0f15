// cbtreq_parse_bench: bytes -> checked Request (api::parse_request), in bytes per second, beside
// the floor of its own JSON parser (api/json_events.hpp with a handler that keeps nothing), and
// for reference nlohmann's SAX lexer with such a handler and nlohmann's DOM. Documents: the
// paper's example, the load benchmark's 300-node tree (bench/load.sh) and a random tree of
// about 1 MiB.
//   build/bench/cbtreq_parse_bench [--benchmark_filter=REGEX] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>
#include <string>

#include <simdjson.h>
#include <nlohmann/json.hpp>

#include "api/document_writer.hpp"
#include "api/json_events.hpp"
#include "api/request.hpp"
#include "bench/generators.hpp"

namespace {

std::string paper_document() {
  std::ifstream in(CBTREQ_SOURCE_DIR "/examples/paper.json");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string random_document(std::size_t nodes, std::size_t conditions) {
  return cbt::api::to_document(cbt::bench::random_tree(1, cbt::bench::load_params(nodes, conditions))).dump();
}

const std::string& document(int which) {
  static const std::string docs[] = {paper_document(), random_document(300, 16), random_document(25'000, 64)};
  return docs[which];
}

void label(benchmark::State& state, const std::string& doc) {
  static const char* names[] = {"paper", "random 300/16", "random 25000/64"};
  state.SetLabel(std::string(names[state.range(0)]) + ", " + std::to_string(doc.size()) + " bytes");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * doc.size()));
}

void parse_request(benchmark::State& state) {
  const std::string& doc = document(static_cast<int>(state.range(0)));
  cbt::api::Limits limits;
  limits.max_body_bytes = 64 << 20;
  for (auto _ : state) {
    cbt::api::Parsed p = cbt::api::parse_request(doc, limits);
    if (!p.request) state.SkipWithError(p.problem.detail.c_str());
    benchmark::DoNotOptimize(p);
  }
  label(state, doc);
}

// What nlohmann's lexer costs with a handler that keeps nothing: the floor of any SAX reader.
struct NullHandler : nlohmann::json_sax<nlohmann::json> {
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }
};

void nlohmann_sax_floor(benchmark::State& state) {
  const std::string& doc = document(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    NullHandler h;
    benchmark::DoNotOptimize(nlohmann::json::sax_parse(doc, &h));
  }
  label(state, doc);
}

// The request reader's own parser (api/json_events.hpp) with a handler that keeps nothing.
struct NullEvents {
  void null() {}
  void boolean(bool) {}
  void number(const cbt::api::JsonNumber& n) { benchmark::DoNotOptimize(n.count); }
  void string(std::string_view s) { benchmark::DoNotOptimize(s.data()); }
  void key(std::string_view s) { benchmark::DoNotOptimize(s.data()); }
  void start_object() {}
  void end_object() {}
  void start_array() {}
  void end_array() {}
  void malformed(std::size_t, std::string) {}
};

void json_events_floor(benchmark::State& state) {
  const std::string& doc = document(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    NullEvents h;
    benchmark::DoNotOptimize(cbt::api::parse_json(doc, h));
  }
  label(state, doc);
}

// simdjson's On Demand API (Debian's libsimdjson-dev) walking every value, keys unescaped and
// strings read: the floor of a reader built on it (issue 32 asked whether it should replace
// api/json_events.hpp; bench/RESULTS.md, "Session 27"). The body sits in a padded buffer, as
// the service would have to read it.
void walk(simdjson::ondemand::value v, std::size_t& strings) {
  switch (v.type()) {
    case simdjson::ondemand::json_type::object:
      for (auto field : v.get_object()) {
        strings += field.unescaped_key().value().size();
        walk(field.value(), strings);
      }
      break;
    case simdjson::ondemand::json_type::array:
      for (auto element : v.get_array()) walk(element.value(), strings);
      break;
    case simdjson::ondemand::json_type::string: strings += v.get_string().value().size(); break;
    case simdjson::ondemand::json_type::number: strings += v.get_uint64().value() & 1; break;
    case simdjson::ondemand::json_type::boolean: strings += v.get_bool().value(); break;
    case simdjson::ondemand::json_type::null: break;
  }
}

void simdjson_ondemand_floor(benchmark::State& state) {
  const std::string& doc = document(static_cast<int>(state.range(0)));
  const simdjson::padded_string padded(doc);
  simdjson::ondemand::parser parser;
  for (auto _ : state) {
    std::size_t strings = 0;
    simdjson::ondemand::document d = parser.iterate(padded);
    walk(d.get_value().value(), strings);
    benchmark::DoNotOptimize(strings);
  }
  label(state, doc);
}

void nlohmann_dom(benchmark::State& state) {
  const std::string& doc = document(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(nlohmann::ordered_json::parse(doc));
  label(state, doc);
}

BENCHMARK(parse_request)->DenseRange(0, 2);
BENCHMARK(json_events_floor)->DenseRange(0, 2);
BENCHMARK(nlohmann_sax_floor)->DenseRange(0, 2);
BENCHMARK(simdjson_ondemand_floor)->DenseRange(0, 2);
BENCHMARK(nlohmann_dom)->DenseRange(0, 2);

}  // namespace

BENCHMARK_MAIN();
