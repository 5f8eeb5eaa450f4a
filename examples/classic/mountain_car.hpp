// examples/classic/mountain_car.hpp - Gymnasium's MountainCarContinuous-v0,
// reproduced step for step, as an aegsbfn::Task.
//
// Dynamics (Gymnasium classic_control/continuous_mountain_car.py):
//   force    = clip(a, -1, 1)
//   v        = clip(v + (0.0015 force - 0.0025 cos(3 x)), -0.07, 0.07)
//   x        = clip(x + v, -1.2, 0.6)
//   if x == -1.2 and v < 0: v = 0                          (the left wall)
//   terminal = x >= 0.45 and v >= 0                        (the goal)
//   r        = (terminal ? 100 : 0) - pow(a, 2) 0.1        (a unclipped, as the source)
// in the source's order of operations (the parentheses of `v +=`, and
// math.pow for the square: python_math.hpp).
// start x ~ U[-0.6, -0.4], v = 0; truncated after 999 steps. The source keeps
// its state in a float32 array, so (x, v) are rounded to float after every
// step (the arithmetic of a step is done in double, as NumPy 1.x does for
// float32 scalars mixed with Python floats); Params::float32State = false
// keeps full double precision instead.
//
// Observation for the learner: (x in m, v in m/step), as Gymnasium returns it.
//
// Thread safety: one object per thread (it holds the simulation state).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/task.hpp"
#include "classic/python_math.hpp"

namespace aegsbfn::examples {

class MountainCarContinuous {
 public:
  using State = Vector<double, 2>;   ///< (position, velocity)
  using Action = Vector<double, 1>;  ///< force command, nominally in [-1, 1]

  /// Gymnasium's constants; changing them leaves MountainCarContinuous-v0.
  struct Params {
    double minAction = -1.0;
    double maxAction = 1.0;
    double minPosition = -1.2;
    double maxPosition = 0.6;
    double maxSpeed = 0.07;
    double goalPosition = 0.45;
    double goalVelocity = 0.0;
    double power = 0.0015;
    double gravity = 0.0025;  ///< the 0.0025 in -0.0025 cos(3 x)
    double goalReward = 100.0;
    double actionCost = 0.1;  ///< per-step cost coefficient of a^2
    int maxSteps = 999;
    bool float32State = true;
  };

  MountainCarContinuous() : MountainCarContinuous(Params{}) {}
  explicit MountainCarContinuous(Params params) : params_(params) {
    ProblemList problems("MountainCarContinuous::Params");
    if (!(params_.minAction < params_.maxAction))
      problems.add("minAction must be < maxAction, got ", params_.minAction, " and ",
                   params_.maxAction);
    if (!(params_.minPosition < params_.goalPosition &&
          params_.goalPosition <= params_.maxPosition))
      problems.add("need minPosition < goalPosition <= maxPosition, got ", params_.minPosition,
                   ", ", params_.goalPosition, ", ", params_.maxPosition);
    problems.requirePositive("maxSpeed", params_.maxSpeed);
    problems.requirePositive("power", params_.power);
    problems.requireFinite("gravity", params_.gravity);
    problems.requireFinite("goalReward", params_.goalReward);
    problems.requireFinite("actionCost", params_.actionCost);
    if (params_.maxSteps < 1) problems.add("maxSteps must be >= 1, got ", params_.maxSteps);
    problems.throwIfAny();
  }

  State reset(RandomStream& rng) {
    setState(rng.uniform(-0.6, -0.4), 0.0);
    return observation();
  }

  /// Sets (x, v) and restarts the step count (tests, replays).
  void setState(double position, double velocity) noexcept {
    position_ = position;
    velocity_ = velocity;
    steps_ = 0;
    reachedGoal_ = false;
  }

  Transition<State> step(const Action& action) {
    const Params& p = params_;
    const double force = std::min(std::max(action(0), p.minAction), p.maxAction);
    // continuous_mountain_car.py: velocity += force * self.power - 0.0025 * math.cos(3 * position),
    // that is v + (force * power - 0.0025 cos(3 x)).
    double v = velocity_ + (force * p.power - p.gravity * std::cos(3.0 * position_));
    if (v > p.maxSpeed) v = p.maxSpeed;
    if (v < -p.maxSpeed) v = -p.maxSpeed;
    double x = position_ + v;
    if (x > p.maxPosition) x = p.maxPosition;
    if (x < p.minPosition) x = p.minPosition;
    if (x == p.minPosition && v < 0.0) v = 0.0;
    const bool terminal = x >= p.goalPosition && v >= p.goalVelocity;
    double reward = terminal ? p.goalReward : 0.0;
    reward -= pythonSquare(action(0)) * p.actionCost;  // math.pow(action[0], 2) * 0.1
    if (p.float32State) {
      x = roundToFloat(x);
      v = roundToFloat(v);
    }
    position_ = x;
    velocity_ = v;
    ++steps_;
    reachedGoal_ = terminal;
    Transition<State> t;
    t.next = observation();
    t.reward = reward;
    t.terminal = terminal;
    t.truncated = !terminal && steps_ >= p.maxSteps;
    return t;
  }

  [[nodiscard]] State observation() const { return State(position_, velocity_); }
  [[nodiscard]] double position() const noexcept { return position_; }
  [[nodiscard]] double velocity() const noexcept { return velocity_; }
  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

  /// The last trial reached the goal.
  [[nodiscard]] bool success() const noexcept { return reachedGoal_; }
  [[nodiscard]] std::string name() const { return "MountainCarContinuous-v0"; }

 private:
  // Rounds to the nearest float. The volatile store keeps g++ 12 -O2 from
  // dropping the double -> float -> double round trip (observed: it did
  // in some translation units).
  static double roundToFloat(double x) noexcept {
    volatile float f = static_cast<float>(x);
    return static_cast<double>(f);
  }

  Params params_;
  double position_ = -0.5;
  double velocity_ = 0.0;
  int steps_ = 0;
  bool reachedGoal_ = false;
};

static_assert(Task<MountainCarContinuous>, "MountainCarContinuous must satisfy aegsbfn::Task");

}  // namespace aegsbfn::examples
