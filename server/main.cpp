#include "server/cli.hpp"
#include "server/malloc_tuning.hpp"

int main(int argc, char** argv) {
  cbt::server::run_with_malloc_tuning(argc, argv);
  return cbt::server::run_cli(argc, argv);
}
