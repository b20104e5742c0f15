#include "server/handlers.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>

#include "api/response.hpp"

namespace cbt::server {
namespace {

Reply problem_reply(const api::Problem& p) {
  return {p.status, "application/problem+json", api::to_body(p), {}, -1, p.title + ": " + p.detail, {}};
}

void put(std::string& out, const std::string& field) {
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

}  // namespace

// Z3 4.8.12's qe and qe2 tactics look at their interrupt so rarely that a 3 s budget ended
// after 18 s (bench/RESULTS.md). So a qe solve runs in a forked child, which is killed when
// the budget plus a grace of 1 s is spent; the reply travels back through a pipe. A child that
// dies any other way is an internal error.
Reply run_in_child(const std::function<Reply()>& work, std::uint64_t budget_ms, const std::string& timeout_detail) {
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error("pipe failed");
  pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]);
    ::close(fd[1]);
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    // The child keeps only the pipe and the standard streams: no listening socket, no client.
    for (int other = 3; other < 4096; ++other)
      if (other != fd[1]) ::close(other);
    Reply r;
    try {
      r = work();
    } catch (const std::exception& e) {
      r = problem_reply(api::internal_error(e.what()));
    }
    std::string out;
    for (const std::string* f : {&r.body, &r.content_type, &r.engine, &r.summary}) put(out, *f);
    put(out, std::to_string(r.status));
    put(out, std::to_string(r.cubes));
    for (std::size_t done = 0; done < out.size();) {
      ssize_t n = ::write(fd[1], out.data() + done, out.size() - done);
      if (n <= 0) ::_exit(1);
      done += static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fd[1]);
  auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(budget_ms + 1000);
  std::string data;
  bool killed = false;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      ::kill(pid, SIGKILL);
      killed = true;
      break;
    }
    pollfd p{fd[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000))) <= 0) continue;
    char buf[65536];
    ssize_t n = ::read(fd[0], buf, sizeof buf);
    if (n <= 0) break;
    data.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (killed) return problem_reply(api::timeout(timeout_detail));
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

namespace {

// In-process solves reuse their thread's Z3 context; a forked child makes its own.
Reply solve_reply(const api::Request& req, bool reuse_context) {
  thread_local Workspace workspace;
  Result res = reuse_context ? solve(req.model, req.options, workspace) : solve(req.model, req.options);
  if (res.status != Status::solved) {
    Reply r = problem_reply(api::problem_for(res));
    r.engine = to_string(req.options.engine);
    return r;
  }
  return {200, "application/json", api::render_requirements(req, res).dump(2) + "\n",
          std::string(to_string(req.options.engine)),
          static_cast<std::int64_t>(res.requirements.dnf.size()), {}, {}};
}

}  // namespace

Reply handle_requirements(std::string_view body, const api::Limits& limits, const Overrides& o,
                          ResultCache* cache) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  api::Request& req = *parsed.request;
  if (o.engine) req.options.engine = *o.engine;
  if (o.timeout_ms) req.options.timeout_ms = std::min(*o.timeout_ms, limits.max_timeout_ms);
  std::string key;
  if (cache) {
    key = api::canonical_form(req);
    if (auto kept = cache->find(key))
      return {200, "application/json", std::move(kept->body), std::string(to_string(req.options.engine)),
              kept->cubes, {}, "hit"};
  }
  Reply r;
  if (req.options.engine != Engine::qe) {
    r = solve_reply(req, true);
  } else {
    r = run_in_child([&] { return solve_reply(req, false); }, req.options.timeout_ms,
                     "no answer within the time budget of " + std::to_string(req.options.timeout_ms) + " ms");
    if (r.engine.empty()) r.engine = "qe";
  }
  if (cache) {
    r.cache = "miss";
    if (r.status == 200) cache->insert(key, {r.body, r.cubes});
  }
  return r;
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_encode(std::string_view body, const api::Limits& limits) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  SmtlibResult smt = encode_smtlib(parsed.request->model);
  if (!smt.ok) return problem_reply(api::result_too_large("cannot encode: " + smt.message));
  return {200, "text/plain; charset=utf-8", std::move(smt.script), {}, -1, {}, {}};
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

Reply handle_validate(std::string_view body, const api::Limits& limits) try {
  api::Parsed parsed = api::parse_request(body, limits);
  if (!parsed.request) return problem_reply(parsed.problem);
  const Model& m = parsed.request->model;
  nlohmann::ordered_json out;
  out["valid"] = true;
  out["conditions"] = m.conditions;
  out["actions"] = nlohmann::ordered_json::array();
  for (const Action& a : m.actions) out["actions"].push_back(a.name);
  out["horizon"] = node_lengths(m)[0];
  out["nodes"] = m.nodes.size();
  return {200, "application/json", out.dump(2) + "\n", {}, -1, {}, {}};
} catch (const std::exception& e) {
  return problem_reply(api::internal_error(e.what()));
}

int exit_code(const Reply& r) {
  if (r.status < 300) return 0;
  if (r.status == 504) return 3;
  if (r.status >= 500) return 1;
  return 2;
}

}  // namespace cbt::server
