// Compiled by the finite_math_guard.* tests (CMakeLists.txt here): the guard
// in aegsbfn/core/config.hpp must stop it under -ffast-math.
#include "aegsbfn/core/config.hpp"

int main() {
  return 0;
}
