// aegsbfn-pendulum: AE-GSBFN actor-critic on Gymnasium's Pendulum-v1.
// Defaults and config keys: classic/pendulum_setup.hpp; docs/classic.md.
#include "classic/pendulum_setup.hpp"

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<aegsbfn::examples::PendulumSetup>(argc, argv);
}
