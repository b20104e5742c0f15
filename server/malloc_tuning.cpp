// Why the server tunes malloc: a request frees some thousand small blocks (the Model, the
// summaries, the answer's JSON). Past glibc's per-thread cache of 7 blocks a size, each free and
// malloc takes the lock of an arena that the connection threads share, and large requests
// consolidate the fast bins: about a sixth of the server's time under load went to malloc and
// free. A larger cache answers more requests a second at the same resident memory (docs/design.md, "Measured choices").
#include "server/malloc_tuning.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace cbt::server {

void run_with_malloc_tuning(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "serve") != 0) return;
  const char* set = std::getenv("GLIBC_TUNABLES");
  if (set && std::strstr(set, "glibc.malloc.tcache_count")) return;  // the operator's, or ours after the exec
  const std::string tunables = set && *set ? std::string(set) + ":" + kMallocTunable : kMallocTunable;
  if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  if (set) {
    ::setenv("GLIBC_TUNABLES", set, 1);  // no exec (no /proc): as it was
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
}

}  // namespace cbt::server
