// aegsbfn-mountaincar: AE-GSBFN actor-critic on Gymnasium's
// MountainCarContinuous-v0.
// Defaults and config keys: classic/mountaincar_setup.hpp; docs/classic.md.
#include "classic/mountaincar_setup.hpp"

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<aegsbfn::examples::MountainCarSetup>(argc, argv);
}
