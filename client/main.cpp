// pendular: the thin CLI. All the work is in run_cli, so tests can call it.
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return pendular::client::run_cli(args, std::cout, std::cerr);
}
