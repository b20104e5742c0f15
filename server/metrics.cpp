#include "server/metrics.hpp"

#include <cstdio>

namespace cbt::server {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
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
}

void Metrics::solve_done(double seconds) {
  std::lock_guard lock(mu_);
  solve_.observe(seconds);
}

void Metrics::render_histogram(std::string& out, const std::string& name, const std::string& labels, const Histogram& h) {
  std::string sep = labels.empty() ? "" : labels + ",";
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    out += name + "_bucket{" + sep + "le=\"" + number(kBuckets[i]) + "\"} " + std::to_string(h.counts[i]) + "\n";
  out += name + "_bucket{" + sep + "le=\"+Inf\"} " + std::to_string(h.count) + "\n";
  std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(h.sum) + "\n";
  out += name + "_count" + braces + " " + std::to_string(h.count) + "\n";
}

std::string Metrics::render(const std::optional<ResultCache::Counts>& cache) const {
  std::lock_guard lock(mu_);
  std::string out;
  out += "# HELP cbtreq_requests_total HTTP requests answered, by route and status.\n"
         "# TYPE cbtreq_requests_total counter\n";
  for (const auto& [key, n] : requests_)
    out += "cbtreq_requests_total{route=\"" + key.first + "\",status=\"" + std::to_string(key.second) + "\"} " +
           std::to_string(n) + "\n";
  out += "# HELP cbtreq_request_duration_seconds Time from request to response, by route.\n"
         "# TYPE cbtreq_request_duration_seconds histogram\n";
  for (const auto& [route, h] : latency_) render_histogram(out, "cbtreq_request_duration_seconds", "route=\"" + route + "\"", h);
  out += "# HELP cbtreq_solve_duration_seconds Time spent in solve (encoding, engine, minimizer).\n"
         "# TYPE cbtreq_solve_duration_seconds histogram\n";
  render_histogram(out, "cbtreq_solve_duration_seconds", "", solve_);
  out += "# HELP cbtreq_in_flight_requests Requests being handled now.\n# TYPE cbtreq_in_flight_requests gauge\n"
         "cbtreq_in_flight_requests " + std::to_string(in_flight_.load()) + "\n";
  out += "# HELP cbtreq_timeouts_total Solves stopped by their time budget (504).\n# TYPE cbtreq_timeouts_total counter\n"
         "cbtreq_timeouts_total " + std::to_string(timeouts_.load()) + "\n";
  out += "# HELP cbtreq_rejections_total Requests refused because every solver thread and queue slot was taken (503).\n"
         "# TYPE cbtreq_rejections_total counter\ncbtreq_rejections_total " + std::to_string(rejections_.load()) + "\n";
  if (!cache) return out;
  auto metric = [&](const char* name, const char* type, const char* help, std::uint64_t v) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " +
           std::to_string(v) + "\n";
  };
  metric("cbtreq_cache_hits_total", "counter", "Requests answered from the result cache.", cache->hits);
  metric("cbtreq_cache_misses_total", "counter", "Requests looked up in the result cache and solved.", cache->misses);
  metric("cbtreq_cache_evictions_total", "counter", "Answers dropped from the result cache to stay in its bound.",
         cache->evictions);
  metric("cbtreq_cache_entries", "gauge", "Answers in the result cache.", cache->entries);
  metric("cbtreq_cache_bytes", "gauge", "Bytes of keys and answers in the result cache.", cache->bytes);
  return out;
}

}  // namespace cbt::server
