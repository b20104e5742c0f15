#include "server/qe_child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <iterator>
#include <mutex>
#include <set>
#include <stdexcept>

#include "api/problem.hpp"
#include "server/handlers.hpp"

extern char** environ;

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;

std::mutex children_mutex;
std::set<pid_t> children;
std::string child_executable = "/proc/self/exe";

// Length-prefixed fields, the framing of both directions of the pipe.
void put(std::string& out, std::string_view field) {
  std::uint64_t n = field.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += field;
}

bool take(std::string_view& in, std::string& field) {
  std::uint64_t n = 0;
  if (in.size() < sizeof n) return false;
  std::memcpy(&n, in.data(), sizeof n);
  in.remove_prefix(sizeof n);
  if (in.size() < n) return false;
  field.assign(in.substr(0, n));
  in.remove_prefix(n);
  return true;
}

std::string limits_text(const api::Limits& l) {
  return std::to_string(l.max_body_bytes) + " " + std::to_string(l.max_nodes) + " " + std::to_string(l.max_depth) +
         " " + std::to_string(l.max_conditions) + " " + std::to_string(l.max_horizon) + " " +
         std::to_string(l.max_cubes) + " " + std::to_string(l.max_timeout_ms);
}

bool limits_from(const std::string& text, api::Limits& l) {
  unsigned long long v[7];
  if (std::sscanf(text.c_str(), "%llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                  &v[6]) != 7)
    return false;
  l = {v[0], v[1], v[2], v[3], static_cast<std::uint32_t>(v[4]), v[5], v[6]};
  return true;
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

int millis_until(Clock::time_point t) {
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1000));
}

// A spawned child: its pid (the leader of its own process group) and the parent's pipe ends.
struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;
};

Child spawn_child() {
  int to_child[2], from_child[2];
  if (::pipe2(to_child, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(from_child, O_CLOEXEC) != 0) {
    ::close(to_child[0]);
    ::close(to_child[1]);
    throw std::runtime_error("pipe failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
  posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // no client socket lives on in a child
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);  // the service blocks SIGTERM in its threads
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string parent = std::to_string(::getpid());
  char arg0[] = "cbtreq", arg1[] = "qe-child";
  char* argv[] = {arg0, arg1, parent.data(), nullptr};
  Child c;
  std::lock_guard<std::mutex> lock(children_mutex);
  int rc = ::posix_spawn(&c.pid, child_executable.c_str(), &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(to_child[0]);
  ::close(from_child[1]);
  if (rc != 0) {
    ::close(to_child[1]);
    ::close(from_child[0]);
    throw std::runtime_error(std::string("cannot start the qe process: ") + std::strerror(rc));
  }
  children.insert(c.pid);
  c.in = to_child[1];
  c.out = from_child[0];
  return c;
}

// Kills the child's process group when asked and reaps it; returns its wait status.
int end_child(const Child& c, bool kill) {
  if (c.in >= 0) ::close(c.in);
  ::close(c.out);
  if (kill) ::kill(-c.pid, SIGKILL);
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (kill) ::kill(-c.pid, SIGKILL);  // whatever it may have started in its group
  std::lock_guard<std::mutex> lock(children_mutex);
  children.erase(c.pid);
  return status;
}

}  // namespace

void set_child_executable(std::string path) { child_executable = std::move(path); }

void kill_children() {
  std::lock_guard<std::mutex> lock(children_mutex);
  for (pid_t pid : children) ::kill(-pid, SIGKILL);
}

Reply solve_in_child(std::string_view body, const api::Limits& limits, const Overrides& overrides,
                     std::uint64_t budget_ms, const std::string& timeout_detail) {
  Child c = spawn_child();
  std::string request;
  put(request, limits_text(limits));
  put(request, overrides.to_text());
  put(request, body);
  bool sent = write_all(c.in, request);
  ::close(c.in);
  c.in = -1;
  const auto end = Clock::now() + std::chrono::milliseconds(budget_ms + 1000);
  std::string data;
  bool late = !sent;
  while (sent) {
    if (Clock::now() >= end) {
      late = true;
      break;
    }
    pollfd p{c.out, POLLIN, 0};
    int r = ::poll(&p, 1, millis_until(end));
    if (r <= 0) continue;
    char buf[65536];
    ssize_t n = ::read(c.out, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
  }
  int status = end_child(c, late);
  if (late && sent) return problem_reply(api::timeout(timeout_detail));
  Reply r;
  std::string_view in = data;
  std::string code, cubes;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !take(in, r.body) || !take(in, r.content_type) ||
      !take(in, r.engine) || !take(in, r.summary) || !take(in, code) || !take(in, cubes))
    return problem_reply(api::internal_error("the qe engine's process ended abnormally"));
  r.status = std::stoi(code);
  r.cubes = std::stoll(cubes);
  return r;
}

int qe_child_main(const std::string& parent_pid) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (std::to_string(::getppid()) != parent_pid) return 1;  // the parent is gone already
  std::string input(std::istreambuf_iterator<char>(std::cin), {});
  std::string_view in = input;
  std::string limits_field, overrides, body;
  api::Limits limits;
  Overrides o;
  if (!take(in, limits_field) || !take(in, overrides) || !take(in, body) || !limits_from(limits_field, limits) ||
      !Overrides::from_text(overrides, o))
    return 1;
  Reply r;
  try {
    Prepared p = prepare_requirements(body, limits, o);
    r = p.answer ? std::move(*p.answer) : solve_here(p.request);
  } catch (const std::exception& e) {
    r = problem_reply(api::internal_error(e.what()));
  }
  std::string out;
  for (const std::string* f : {&r.body, &r.content_type, &r.engine, &r.summary}) put(out, *f);
  put(out, std::to_string(r.status));
  put(out, std::to_string(r.cubes));
  return write_all(1, out) ? 0 : 1;
}

}  // namespace cbt::server
