#include "server/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace cbt::server {
namespace {

std::mutex children_mutex;
std::set<pid_t> children;

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

int millis_until(Subprocess::Clock::time_point t) {
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Subprocess::Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1000));
}

// The spawn attributes of every child: its own process group, no inherited signal mask (the
// service blocks SIGTERM in its threads) and default dispositions.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  SpawnSetup(int child_in, int child_out) {
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, child_in, 0);
    posix_spawn_file_actions_adddup2(&actions, child_out, 1);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // no client socket lives on in a child
    posix_spawnattr_init(&attr);
    posix_spawnattr_setpgroup(&attr, 0);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

}  // namespace

bool Subprocess::Exit::exited_zero() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

Subprocess Subprocess::spawn(const std::string& executable, const std::vector<std::string>& argv) {
  int to_child[2], from_child[2];
  if (::pipe2(to_child, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(from_child, O_CLOEXEC) != 0) {
    ::close(to_child[0]);
    ::close(to_child[1]);
    throw std::runtime_error("pipe failed");
  }
  std::vector<std::string> args = argv;
  std::vector<char*> arg_pointers;
  for (std::string& a : args) arg_pointers.push_back(a.data());
  arg_pointers.push_back(nullptr);
  Subprocess c;
  int rc = 0;
  {
    SpawnSetup setup(to_child[0], from_child[1]);
    // Spawned and listed under one lock, so that kill_all() never misses a child just started.
    std::lock_guard<std::mutex> lock(children_mutex);
    rc = ::posix_spawn(&c.pid_, executable.c_str(), &setup.actions, &setup.attr, arg_pointers.data(), environ);
    if (rc == 0) children.insert(c.pid_);
  }
  ::close(to_child[0]);
  ::close(from_child[1]);
  c.in_ = to_child[1];
  c.out_ = from_child[0];
  if (rc != 0) {
    c.pid_ = -1;
    throw std::runtime_error("cannot start " + executable + ": " + std::strerror(rc));
  }
  return c;
}

Subprocess::Subprocess(Subprocess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), in_(std::exchange(other.in_, -1)), out_(std::exchange(other.out_, -1)) {}

Subprocess::~Subprocess() {
  if (pid_ >= 0) finish(true);
  close_fd(in_);
  close_fd(out_);
}

bool Subprocess::send_and_close(std::string_view data) {
  bool sent = true;
  while (sent && !data.empty()) {
    ssize_t n = ::write(in_, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      sent = false;
    else
      data.remove_prefix(static_cast<std::size_t>(n));
  }
  close_fd(in_);
  return sent;
}

bool Subprocess::read_until(Clock::time_point until, std::string& out) {
  while (Clock::now() < until) {
    pollfd p{out_, POLLIN, 0};
    if (::poll(&p, 1, millis_until(until)) <= 0) continue;
    char buf[65536];
    ssize_t n = ::read(out_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return false;
}

Subprocess::Exit Subprocess::finish(bool kill) {
  close_fd(in_);
  close_fd(out_);
  if (kill) ::kill(-pid_, SIGKILL);
  Exit e;
  rusage usage{};
  while (::wait4(pid_, &e.status, 0, &usage) < 0 && errno == EINTR) {
  }
  e.peak_kib = usage.ru_maxrss;
  if (kill) ::kill(-pid_, SIGKILL);  // whatever it may have started in its group
  std::lock_guard<std::mutex> lock(children_mutex);
  children.erase(std::exchange(pid_, -1));
  return e;
}

void Subprocess::kill_all() {
  std::lock_guard<std::mutex> lock(children_mutex);
  for (pid_t pid : children) ::kill(-pid, SIGKILL);
}

bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace cbt::server
