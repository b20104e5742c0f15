#include "server/metrics.hpp"

#include <algorithm>
#include <cstdio>

namespace cbt::server {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// One metric without labels: its HELP and TYPE lines and its value.
void single(std::string& out, const char* name, const char* type, const char* help, std::uint64_t value) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " +
         std::to_string(value) + "\n";
}

}  // namespace

void Metrics::Histogram::observe(double v) {
  for (std::size_t i = 0; i < bounds.size(); ++i)
    if (v <= bounds[i]) ++counts[i];
  ++count;
  sum += v;
}

void Metrics::request_done(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mu_);
  ++requests_[{route, status}];
  latency_[route].observe(seconds);
  ++requests_total_;
}

void Metrics::solve_done(double seconds) {
  std::lock_guard lock(mu_);
  solve_.observe(seconds);
}

void Metrics::answered(double seconds, std::uint64_t cubes) {
  std::lock_guard lock(mu_);
  per_cube_.observe(seconds / static_cast<double>(cubes));
}

void Metrics::render_histogram(std::string& out, const std::string& name, const std::string& labels,
                               const Histogram& h) {
  std::string sep = labels.empty() ? "" : labels + ",";
  for (std::size_t i = 0; i < h.bounds.size(); ++i)
    out += name + "_bucket{" + sep + "le=\"" + number(h.bounds[i]) + "\"} " + std::to_string(h.counts[i]) + "\n";
  out += name + "_bucket{" + sep + "le=\"+Inf\"} " + std::to_string(h.count) + "\n";
  std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(h.sum) + "\n";
  out += name + "_count" + braces + " " + std::to_string(h.count) + "\n";
}

std::string Metrics::render(const std::optional<ResultCache::Counts>& cache, const Connections& connections,
                            const Solvers& solvers) const {
  std::lock_guard lock(mu_);
  std::string out;
  out +=
      "# HELP cbtreq_requests_total HTTP requests answered, by route and status.\n"
      "# TYPE cbtreq_requests_total counter\n";
  for (const auto& [key, n] : requests_)
    out += "cbtreq_requests_total{route=\"" + key.first + "\",status=\"" + std::to_string(key.second) + "\"} " +
           std::to_string(n) + "\n";
  out +=
      "# HELP cbtreq_request_duration_seconds Time from request to response, by route.\n"
      "# TYPE cbtreq_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_)
    render_histogram(out, "cbtreq_request_duration_seconds", "route=\"" + route + "\"", h);
  out +=
      "# HELP cbtreq_solve_duration_seconds Time spent on a solver slot (solve, check, encoding, /validate's tree).\n"
      "# TYPE cbtreq_solve_duration_seconds histogram\n";
  render_histogram(out, "cbtreq_solve_duration_seconds", "", solve_);
  out +=
      "# HELP cbtreq_solve_seconds_per_cube Solve time of a solved /requirements answer over its cubes (the "
      "primes found per second, inverted).\n"
      "# TYPE cbtreq_solve_seconds_per_cube histogram\n";
  render_histogram(out, "cbtreq_solve_seconds_per_cube", "", per_cube_);
  out +=
      "# HELP cbtreq_solves_in_flight Solves of /requirements and /check on a solver thread now, by engine and "
      "the path each is on (a qe solve runs in a child process: path none).\n"
      "# TYPE cbtreq_solves_in_flight gauge\n";
  for (Engine engine : {Engine::allsat, Engine::qe})
    for (Path path : {Path::none, Path::summaries, Path::enumeration, Path::elimination, Path::runs}) {
      const auto n = std::count_if(solvers.solving.begin(), solvers.solving.end(),
                                   [&](const Solving& s) { return s.engine == engine && s.path == path; });
      out += "cbtreq_solves_in_flight{engine=\"" + std::string(to_string(engine)) + "\",path=\"" +
             std::string(to_string(path)) + "\"} " + std::to_string(n) + "\n";
    }
  single(out, "cbtreq_in_flight_requests", "gauge", "Requests being handled now.",
         static_cast<std::uint64_t>(in_flight_.load()));
  single(out, "cbtreq_solves_running", "gauge", "Solves holding a solver thread now.", solvers.running);
  single(out, "cbtreq_solves_waiting", "gauge", "Solves waiting for a solver thread now.", solvers.waiting);
  single(out, "cbtreq_timeouts_total", "counter", "Solves stopped by their time budget (504).", timeouts_.load());
  single(out, "cbtreq_rejections_total", "counter",
         "Requests refused because every solver thread and queue slot was taken (503).", rejections_.load());
  single(out, "cbtreq_connections", "gauge", "Connections being served now.", connections.open);
  single(out, "cbtreq_connections_idle", "gauge", "Of them, keep-alive connections waiting for a next request.",
         connections.idle);
  single(out, "cbtreq_connections_refused_total", "counter",
         "Connections answered 503 at once because every connection worker was busy.", connections.refused);
  single(out, "cbtreq_connections_evicted_total", "counter",
         "Idle keep-alive connections closed to make room for a new connection.", connections.evicted);
  if (!cache) return out;
  single(out, "cbtreq_cache_hits_total", "counter", "Requests answered from the result cache.", cache->hits);
  single(out, "cbtreq_cache_misses_total", "counter", "Requests looked up in the result cache and solved.",
         cache->misses);
  single(out, "cbtreq_cache_evictions_total", "counter", "Answers dropped from the result cache to stay in its bound.",
         cache->evictions);
  single(out, "cbtreq_cache_entries", "gauge", "Answers in the result cache.", cache->entries);
  single(out, "cbtreq_cache_bytes", "gauge", "Bytes of keys and answers in the result cache.", cache->bytes);
  return out;
}

}  // namespace cbt::server
