// `cbtreq serve` with a larger per-thread malloc cache. Internal to the cbtreq binary.
#pragma once

namespace cbt::server {

// The GLIBC_TUNABLES entry the server runs with: glibc's per-thread cache keeps 1000 freed
// blocks of each size instead of 7.
inline constexpr const char* kMallocTunable = "glibc.malloc.tcache_count=1000";

// For `serve`, when GLIBC_TUNABLES does not set tcache_count already, executes this binary
// again with kMallocTunable added (glibc reads it only when a process starts); returns only
// when it does not (another command, an operator's own tcache_count, or exec failing).
void run_with_malloc_tuning(int argc, char** argv);

}  // namespace cbt::server
