// The cbtreq command line: subcommands over the same handlers the HTTP routes use.
#pragma once

namespace cbt::server {

// Runs `cbtreq <subcommand> ...` and returns the process exit code.
int run_cli(int argc, char** argv);

}  // namespace cbt::server
