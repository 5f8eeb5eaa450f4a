// examples/classic/pendulum.hpp - Gymnasium's Pendulum-v1, reproduced
// step for step, as an aegsbfn::Task.
//
// Dynamics (Gymnasium classic_control/pendulum.py; theta = 0 is upright):
//   u        = clip(a, -2, 2)                                   N m
//   r        = -(normalize(theta)^2 + 0.1 thetadot^2 + 0.001 u^2)   (old state)
//   thetadot = clip(thetadot + (3 g / (2 l) sin theta + 3 / (m l^2) u) dt, -8, 8)
//   theta    = theta + thetadot dt             (the clipped velocity)
// with g = 10, m = l = 1, dt = 0.05 s; theta ~ U[-pi, pi], thetadot ~ U[-1, 1]
// at reset; never terminal, truncated after 200 steps (the TimeLimit wrapper).
// normalize(x) = ((x + pi) mod 2 pi) - pi, with Python's floored modulo.
// Each step repeats pendulum.py's operations in their order, squares
// included (python_math.hpp), so a step gives Gymnasium's doubles bit for bit
// where both use the same C library (np.sin of a scalar is the C library's
// sin unless NumPy was built with its own AVX-512 loops).
//
// Observation for the learner: (cos theta, sin theta, thetadot), as Gymnasium
// returns it. The pair (cos, sin) is continuous all the way round, so a
// Gaussian unit never straddles the jump of a wrapped angle at the bottom,
// where the swing-up policy must push one way or the other.
//
// Thread safety: one object per thread (it holds the simulation state).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/task.hpp"
#include "classic/python_math.hpp"

namespace aegsbfn::examples {

class Pendulum {
 public:
  using State = Vector<double, 3>;   ///< (cos theta, sin theta, thetadot in rad/s)
  using Action = Vector<double, 1>;  ///< torque in N m (clipped to +-maxTorque)

  /// Gymnasium's constants; changing them leaves Pendulum-v1.
  struct Params {
    double g = 10.0;                         ///< m/s^2
    double m = 1.0;                          ///< kg
    double l = 1.0;                          ///< m
    double dt = 0.05;                        ///< s per step
    double maxSpeed = 8.0;                   ///< rad/s
    double maxTorque = 2.0;                  ///< N m
    int maxSteps = 200;                      ///< steps per episode (truncation)
    double initialAngle = std::numbers::pi;  ///< theta(0) ~ U[-this, this], rad
    double initialSpeed = 1.0;               ///< thetadot(0) ~ U[-this, this], rad/s
  };

  Pendulum() : Pendulum(Params{}) {}
  explicit Pendulum(Params params) : params_(params) {
    ProblemList problems("Pendulum::Params");
    problems.requirePositive("g", params_.g);
    problems.requirePositive("m", params_.m);
    problems.requirePositive("l", params_.l);
    problems.requirePositive("dt", params_.dt);
    problems.requirePositive("maxSpeed", params_.maxSpeed);
    problems.requirePositive("maxTorque", params_.maxTorque);
    if (params_.maxSteps < 1) problems.add("maxSteps must be >= 1, got ", params_.maxSteps);
    problems.requireNonNegative("initialAngle", params_.initialAngle);
    problems.requireNonNegative("initialSpeed", params_.initialSpeed);
    problems.throwIfAny();
  }

  /// Python's ((x + pi) % (2 pi)) - pi (floored modulo: the result is in [-pi, pi)).
  static double normalizeAngle(double x) noexcept {
    constexpr double twoPi = 2.0 * std::numbers::pi;
    const double y = x + std::numbers::pi;
    double r = std::fmod(y, twoPi);
    if (r != 0.0 && (r < 0.0) != (twoPi < 0.0)) r += twoPi;
    return r - std::numbers::pi;
  }

  State reset(RandomStream& rng) {
    theta_ = rng.uniform(-params_.initialAngle, params_.initialAngle);
    thetaDot_ = rng.uniform(-params_.initialSpeed, params_.initialSpeed);
    steps_ = 0;
    return observation();
  }

  /// Sets the raw state (theta unwrapped, rad; thetadot, rad/s) and restarts the step count.
  void setState(double theta, double thetaDot) noexcept {
    theta_ = theta;
    thetaDot_ = thetaDot;
    steps_ = 0;
  }

  Transition<State> step(const Action& action) {
    const Params& p = params_;
    const double u = std::clamp(action(0), -p.maxTorque, p.maxTorque);
    const double th = normalizeAngle(theta_);
    // pendulum.py, operation by operation (Python evaluates left to right;
    // `**` is the C library's pow):
    //   costs = angle_normalize(th) ** 2 + 0.1 * thdot**2 + 0.001 * (u**2)
    //   newthdot = thdot + (3 * g / (2 * l) * np.sin(th) + 3.0 / (m * l**2) * u) * dt
    const double cost = pythonSquare(th) + 0.1 * pythonSquare(thetaDot_) + 0.001 * pythonSquare(u);
    double newThetaDot =
        thetaDot_ +
        (3.0 * p.g / (2.0 * p.l) * std::sin(theta_) + 3.0 / (p.m * pythonSquare(p.l)) * u) * p.dt;
    newThetaDot = std::clamp(newThetaDot, -p.maxSpeed, p.maxSpeed);
    theta_ = theta_ + newThetaDot * p.dt;
    thetaDot_ = newThetaDot;
    ++steps_;
    Transition<State> t;
    t.next = observation();
    t.reward = -cost;
    t.terminal = false;
    t.truncated = steps_ >= p.maxSteps;
    return t;
  }

  [[nodiscard]] State observation() const {
    return State(std::cos(theta_), std::sin(theta_), thetaDot_);
  }
  [[nodiscard]] double theta() const noexcept { return theta_; }
  [[nodiscard]] double thetaDot() const noexcept { return thetaDot_; }
  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

  /// Pendulum-v1 has no success flag of its own; a trial counts as a success
  /// here when the pendulum ends upright and nearly still
  /// (|normalize(theta)| < 0.1 rad and |thetadot| < 1 rad/s), the state
  /// a return above about -200 requires.
  [[nodiscard]] bool success() const noexcept {
    return std::abs(normalizeAngle(theta_)) < 0.1 && std::abs(thetaDot_) < 1.0;
  }
  [[nodiscard]] std::string name() const { return "Pendulum-v1"; }

 private:
  Params params_;
  double theta_ = 0.0;
  double thetaDot_ = 0.0;
  int steps_ = 0;
};

static_assert(Task<Pendulum>, "Pendulum must satisfy aegsbfn::Task");

}  // namespace aegsbfn::examples
