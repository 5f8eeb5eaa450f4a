// aegsbfn-maze: AE-GSBFN (or A-GSBFN, --growth a) actor-critic in the
// dead-end maze of maze.hpp.
// Defaults and config keys: classic/maze_setup.hpp; docs/classic.md.
#include <utility>

#include "classic/maze_setup.hpp"

int main(int argc, char** argv) {
  // A named Setup, moved in: g++ 12 warns (-Wmaybe-uninitialized, a false
  // positive on the walls vector) when the default argument builds it.
  aegsbfn::examples::MazeSetup setup;
  return aegsbfn::examples::runLearningProgram(argc, argv, std::move(setup));
}
