#include "server/cli.hpp"

int main(int argc, char** argv) { return cbt::server::run_cli(argc, argv); }
