// `cbtreq solve` and `check` on a terminal: while the solve works, one line on standard error
// saying what it is doing (engine, path, the cubes found so far, elapsed), rewritten in place
// at most 10 times a second and erased when the solve ends. Nothing is written when standard
// error is not a terminal, or before the solve has run a tenth of a second.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "core/model/requirements.hpp"

namespace cbt::server {

// Whether the progress line is shown: standard error is a terminal and --quiet was not given.
bool progress_wanted(bool quiet);

// The line for a solve on `engine` that has run `elapsed_s` seconds, as `progress` says:
// "allsat, enumeration: 1,234 primes, 2.3 s".
std::string progress_text(const std::string& engine, Path path, std::uint64_t cubes, double elapsed_s);

class ProgressLine {
 public:
  // Starts writing the line of the solve `progress` watches to `fd`, until destroyed.
  ProgressLine(const Progress& progress, std::string engine, int fd);
  ~ProgressLine();  // stops, and erases the line when one was written
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

 private:
  void run();

  const Progress& progress_;
  const std::string engine_;
  const int fd_;
  std::mutex mu_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread thread_;  // last: started once the rest is set
};

}  // namespace cbt::server
