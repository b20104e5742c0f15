// The qe engine in a process of its own. Z3 4.8.12's qe and qe2 tactics look at their interrupt
// too rarely to keep a budget (bench/RESULTS.md, "Decisions measured along the way": qe or
// qe2), so a qe solve cannot be stopped in-process; it runs in a `cbtreq qe-child` spawned as a
// Subprocess (why spawned, never forked: server/subprocess.hpp), killed at its budget plus 1 s.
// The child dies with the thread that spawned it (PR_SET_PDEATHSIG), and every live child is
// killed when the service exits.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "api/option_table.hpp"
#include "api/request.hpp"

namespace cbt::server {

struct Reply;
using api::Overrides;

// The binary spawned as the child; by default this process's own (/proc/self/exe). Tests,
// which are another binary, point it at cbtreq.
void set_child_executable(std::string path);

// Solves `body` (with the limits and overrides the caller parsed it under) with the qe engine
// in a child process; a timeout problem (with `timeout_detail`) when the child has not answered
// within budget_ms + 1 s, an internal error when it died otherwise.
Reply solve_in_child(std::string_view body, const api::Limits& limits, const Overrides& overrides,
                     std::uint64_t budget_ms, const std::string& timeout_detail);

// `cbtreq qe-child PARENT_PID`: reads the request from standard input, writes the reply to
// standard output; exits at once when its parent is not PARENT_PID any more.
int qe_child_main(const std::string& parent_pid);

}  // namespace cbt::server
