// lt3b_consumer CASE_FILE: a case file read through the installed lt3b (toml++ behind the static
// library), its mu and the Jacobi constant of its target state, every digit, for
// tests/consumer_test.sh to compare with its own reading of the file.

#include <cstdio>
#include <exception>

#include "cr3bp/case_toml.h"
#include "cr3bp/dynamics.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lt3b_consumer CASE_FILE\n");
    return 2;
  }
  try {
    const lt3b::cr3bp::Case c = lt3b::cr3bp::LoadCase(argv[1]);
    std::printf("mu %.17g\njacobi %.17g\n", c.mu, lt3b::cr3bp::JacobiConstant(c.target, c.mu));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lt3b_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
