// A child process started by posix_spawn, never by a bare fork: a forked copy of a
// multithreaded parent inherits every lock another thread held at that instant (a qe child
// once blocked for good in Z3's global memory lock) and the page tables of a parent of
// gigabytes. The child leads its own process group, starts with default signal dispositions and
// an empty signal mask, and keeps no descriptor of the parent but its standard input and
// output, which are pipes to the parent. Every child alive is listed, so that kill_all() can end
// them when the parent exits. Used by the qe child of the service and by cbtreq_bench.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace cbt::server {

class Subprocess {
 public:
  using Clock = std::chrono::steady_clock;

  // How a finished child ended: its wait status and the peak resident memory it reached.
  struct Exit {
    int status = 0;
    long peak_kib = 0;
    bool exited_zero() const;  // exited by itself with status 0
  };

  // Starts `executable` with `argv` (argv[0] included); throws std::runtime_error if it cannot.
  static Subprocess spawn(const std::string& executable, const std::vector<std::string>& argv);

  Subprocess(Subprocess&& other) noexcept;
  Subprocess& operator=(Subprocess&&) = delete;
  Subprocess(const Subprocess&) = delete;
  ~Subprocess();  // kills and reaps a child that was not finished

  // Writes all of `data` to the child's standard input and closes it; false if the child left.
  // The child must read its input before it writes more than a pipe holds (64 KiB), or both wait.
  bool send_and_close(std::string_view data);
  // Appends the child's standard output to `out` until it closes it (true) or `until` passes
  // (false).
  bool read_until(Clock::time_point until, std::string& out);
  // Kills the child's process group first when `kill`; reaps the child.
  Exit finish(bool kill);

  pid_t pid() const { return pid_; }

  // Kills the process group of every child alive (the parent exiting).
  static void kill_all();

 private:
  Subprocess() = default;
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
};

// The whole of `data` to `fd`, through interrupted writes; false when a write fails.
bool write_all(int fd, std::string_view data);

}  // namespace cbt::server
