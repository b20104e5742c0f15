// Prometheus metrics (text format 0.0.4): requests by route and status, request latency and
// solver time histograms, the solve time per cube of each answer, in-flight gauges (the solves
// by engine and path), timeouts and rejections, and the result cache's counters when it is on.
// Thread-safe.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/model/options.hpp"
#include "core/model/requirements.hpp"

#include "server/cache.hpp"

namespace cbt::server {

class Metrics {
 public:
  void request_done(const std::string& route, int status, double seconds);
  void solve_done(double seconds);
  void answered(double seconds, std::uint64_t cubes);  // a solved /requirements answer of `cubes` > 0 cubes
  void timeout() { ++timeouts_; }
  void rejection() { ++rejections_; }
  void in_flight(int delta) { in_flight_ += delta; }
  std::uint64_t requests_total() const { return requests_total_; }  // every request done so far
  int in_flight_requests() const { return in_flight_; }
  // Connections open, idle, refused and evicted, from the connection layer.
  struct Connections {
    std::uint64_t open, idle, refused, evicted;
  };
  // A solve of /requirements or /check on a solver thread now: the request's engine and the
  // path its Progress says it is on.
  struct Solving {
    Engine engine;
    Path path;
  };
  // Solves holding a solver thread, and requests waiting for one, from admission; the solves
  // by an engine among them.
  struct Solvers {
    std::uint64_t running, waiting;
    std::vector<Solving> solving;
  };
  std::string render(const std::optional<ResultCache::Counts>& cache, const Connections& connections,
                     const Solvers& solvers) const;  // cache: when one is on

 private:
  static constexpr std::array<double, 12> kBuckets = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                      0.1,   0.25,   0.5,   1,    2.5,   10};
  // Seconds per cube: the issue-37 target is 0.0002 (0.2 ms per prime).
  static constexpr std::array<double, 11> kCubeBuckets = {0.00001, 0.00003, 0.0001, 0.0002, 0.0005, 0.001,
                                                          0.003,   0.01,    0.03,   0.1,    1};
  struct Histogram {
    explicit Histogram(std::span<const double> upper = kBuckets) : bounds(upper), counts(upper.size()) {}
    std::span<const double> bounds;
    std::vector<std::uint64_t> counts;
    std::uint64_t count = 0;
    double sum = 0;
    void observe(double v);
  };
  static void render_histogram(std::string& out, const std::string& name, const std::string& labels,
                               const Histogram& h);

  mutable std::mutex mu_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  Histogram solve_;
  Histogram per_cube_{kCubeBuckets};
  std::atomic<std::uint64_t> timeouts_{0}, rejections_{0};
  std::atomic<int> in_flight_{0};
  std::atomic<std::uint64_t> requests_total_{0};
};

}  // namespace cbt::server
