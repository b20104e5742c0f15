#include "server/qe_child.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <iterator>

#include "api/problem.hpp"
#include "server/handlers.hpp"
#include "server/subprocess.hpp"

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;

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
         std::to_string(l.max_cubes) + " " + std::to_string(l.max_timeout_ms) + " " + std::to_string(l.max_witnesses) +
         " " + std::to_string(l.max_reply_bytes);
}

bool limits_from(const std::string& text, api::Limits& l) {
  unsigned long long v[9];
  if (std::sscanf(text.c_str(), "%llu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
                  &v[5], &v[6], &v[7], &v[8]) != 9)
    return false;
  l = {v[0], v[1], v[2], v[3], static_cast<std::uint32_t>(v[4]), v[5], v[6], v[7], v[8]};
  return true;
}

}  // namespace

void set_child_executable(std::string path) { child_executable = std::move(path); }

Reply solve_in_child(std::string_view body, const api::Limits& limits, const Overrides& overrides,
                     std::uint64_t budget_ms, const std::string& timeout_detail) {
  Subprocess child = Subprocess::spawn(child_executable, {"cbtreq", "qe-child", std::to_string(::getpid())});
  std::string request;
  put(request, limits_text(limits));
  put(request, overrides.to_text());
  put(request, body);
  std::string data;
  const bool sent = child.send_and_close(request);
  const bool answered = sent && child.read_until(Clock::now() + std::chrono::milliseconds(budget_ms + 1000), data);
  const Subprocess::Exit exit = child.finish(!answered);
  if (sent && !answered) return problem_reply(api::timeout(timeout_detail));
  Reply r;
  std::string_view in = data;
  std::string code, cubes;
  if (!exit.exited_zero() || !take(in, r.body) || !take(in, r.content_type) || !take(in, r.engine) ||
      !take(in, r.summary) || !take(in, code) || !take(in, cubes))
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
    r = p.answer ? std::move(*p.answer) : solve_here(p.request, p.max_reply_bytes);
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
