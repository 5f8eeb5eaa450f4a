// aegsbfn-swingup: AE-GSBFN actor-critic on Doya's (2000) pendulum swing-up.
// Defaults and config keys: classic/swingup_setup.hpp; docs/classic.md.
#include "classic/swingup_setup.hpp"

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<aegsbfn::examples::SwingUpSetup>(argc, argv);
}
