#include "server/metrics.hpp"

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
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (v <= kBuckets[i]) ++counts[i];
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

void Metrics::render_histogram(std::string& out, const std::string& name, const std::string& labels,
                               const Histogram& h) {
  std::string sep = labels.empty() ? "" : labels + ",";
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    out += name + "_bucket{" + sep + "le=\"" + number(kBuckets[i]) + "\"} " + std::to_string(h.counts[i]) + "\n";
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
