// examples/classic/swing_up.hpp - the pendulum swing-up task of Doya
// (Neural Computation 12, 2000), as an aegsbfn::Task.
//
// Dynamics (theta = 0 upright, positive counter-clockwise):
//   m l^2 thetaddot = -mu thetadot + m g l sin(theta) + u,   |u| <= uMax
// with m = l = 1, g = 9.8, mu = 0.01, uMax = 5 N m. The torque is held over
// each control period dt = 0.02 s, integrated with classical fourth-order
// Runge-Kutta in `substeps` equal sub-steps (default 1; the RK4 error at
// dt = 0.02 s is ~1e-9 rad per step on this pendulum).
// Reward r(t) = cos(theta(t+1)) per step. A trial lasts 20 s (1000 steps),
// truncated. Start as Doya: theta ~ U[-pi, pi], thetadot = 0 (or, with
// Params::startHangingDown, theta = pi + U[-startNoise, startNoise]).
// Over-rotation (Doya's rule): when the unwrapped angle leaves [-5 pi, 5 pi]
// the trial ends as a failure (terminal) with reward overRotationReward
// (default -50: Doya's "-1 for one second" summed over 1 s / dt steps).
// Success: |theta| < pi/4 for more than 10 s in total during the trial
// (Doya's t_up > 10 s, counted over the whole trial, not in one stretch).
//
// Observation for the learner: (theta wrapped to [-pi, pi), thetadot in rad/s),
// Doya's state space.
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

namespace aegsbfn::examples {

class SwingUp {
 public:
  using State = Vector<double, 2>;   ///< (theta in [-pi, pi) rad, thetadot rad/s)
  using Action = Vector<double, 1>;  ///< torque u in N m (clipped to +-uMax)

  struct Params {
    double m = 1.0;                                ///< kg
    double l = 1.0;                                ///< m
    double g = 9.8;                                ///< m/s^2
    double mu = 0.01;                              ///< viscous friction, N m s/rad
    double uMax = 5.0;                             ///< N m
    double dt = 0.02;                              ///< control period, s
    int substeps = 1;                              ///< RK4 sub-steps per control period
    double trialSeconds = 20.0;                    ///< trial length, s
    double successSeconds = 10.0;                  ///< upright time needed for success, s
    double uprightAngle = std::numbers::pi / 4.0;  ///< |theta| below this counts as upright, rad
    double overRotationAngle = 5.0 * std::numbers::pi;  ///< |unwrapped theta| limit, rad (0: off)
    double overRotationReward = -50.0;                  ///< reward of the failing step
    bool startHangingDown = false;                      ///< false: Doya's theta ~ U[-pi, pi]
    double startNoise = 0.05;                           ///< rad, for startHangingDown
  };

  SwingUp() : SwingUp(Params{}) {}
  explicit SwingUp(Params params) : params_(params) {
    ProblemList problems("SwingUp::Params");
    problems.requirePositive("m", params_.m);
    problems.requirePositive("l", params_.l);
    problems.requireFinite("g", params_.g);
    problems.requireNonNegative("mu", params_.mu);
    problems.requirePositive("uMax", params_.uMax);
    problems.requirePositive("dt", params_.dt);
    if (params_.substeps < 1) problems.add("substeps must be >= 1, got ", params_.substeps);
    problems.requirePositive("trialSeconds", params_.trialSeconds);
    problems.requireNonNegative("successSeconds", params_.successSeconds);
    problems.requirePositive("uprightAngle", params_.uprightAngle);
    problems.requireNonNegative("overRotationAngle", params_.overRotationAngle);
    problems.requireFinite("overRotationReward", params_.overRotationReward);
    problems.requireNonNegative("startNoise", params_.startNoise);
    problems.throwIfAny();
    maxSteps_ = static_cast<int>(std::lround(params_.trialSeconds / params_.dt));
    if (maxSteps_ < 1) maxSteps_ = 1;
    successSteps_ = static_cast<int>(std::floor(params_.successSeconds / params_.dt + 1e-9));
  }

  /// theta wrapped into [-pi, pi).
  static double wrapAngle(double x) noexcept {
    constexpr double twoPi = 2.0 * std::numbers::pi;
    double r = std::fmod(x + std::numbers::pi, twoPi);
    if (r < 0.0) r += twoPi;
    return r - std::numbers::pi;
  }

  State reset(RandomStream& rng) {
    if (params_.startHangingDown)
      theta_ = std::numbers::pi + rng.uniform(-params_.startNoise, params_.startNoise);
    else
      theta_ = rng.uniform(-std::numbers::pi, std::numbers::pi);
    thetaDot_ = 0.0;
    steps_ = 0;
    uprightSteps_ = 0;
    return observation();
  }

  /// Sets the state (theta unwrapped, rad; thetadot, rad/s) and restarts the trial clock.
  void setState(double theta, double thetaDot) noexcept {
    theta_ = theta;
    thetaDot_ = thetaDot;
    steps_ = 0;
    uprightSteps_ = 0;
  }

  /// thetaddot for the state and torque (rad/s^2).
  [[nodiscard]] double acceleration(double theta, double thetaDot, double u) const noexcept {
    const Params& p = params_;
    return (-p.mu * thetaDot + p.m * p.g * p.l * std::sin(theta) + u) / (p.m * p.l * p.l);
  }

  Transition<State> step(const Action& action) {
    const Params& p = params_;
    const double u = std::clamp(action(0), -p.uMax, p.uMax);
    const double h = p.dt / p.substeps;
    for (int k = 0; k < p.substeps; ++k) {
      const double k1x = thetaDot_;
      const double k1v = acceleration(theta_, thetaDot_, u);
      const double k2x = thetaDot_ + 0.5 * h * k1v;
      const double k2v = acceleration(theta_ + 0.5 * h * k1x, k2x, u);
      const double k3x = thetaDot_ + 0.5 * h * k2v;
      const double k3v = acceleration(theta_ + 0.5 * h * k2x, k3x, u);
      const double k4x = thetaDot_ + h * k3v;
      const double k4v = acceleration(theta_ + h * k3x, k4x, u);
      theta_ += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      thetaDot_ += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    ++steps_;
    if (std::abs(wrapAngle(theta_)) < p.uprightAngle) ++uprightSteps_;
    Transition<State> t;
    t.next = observation();
    t.terminal = p.overRotationAngle > 0.0 && std::abs(theta_) > p.overRotationAngle;
    t.reward = t.terminal ? p.overRotationReward : std::cos(theta_);
    t.truncated = !t.terminal && steps_ >= maxSteps_;
    return t;
  }

  [[nodiscard]] State observation() const { return State(wrapAngle(theta_), thetaDot_); }
  [[nodiscard]] double theta() const noexcept { return theta_; }
  [[nodiscard]] double thetaDot() const noexcept { return thetaDot_; }
  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] int maxSteps() const noexcept { return maxSteps_; }
  /// Time spent upright (|theta| < uprightAngle) in this trial, s.
  [[nodiscard]] double uprightSeconds() const noexcept { return uprightSteps_ * params_.dt; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

  [[nodiscard]] bool success() const noexcept { return uprightSteps_ > successSteps_; }
  [[nodiscard]] std::string name() const { return "SwingUp-Doya2000"; }

 private:
  Params params_;
  int maxSteps_ = 1000;
  int successSteps_ = 500;  // upright steps that make successSeconds; success needs more
  double theta_ = std::numbers::pi;
  double thetaDot_ = 0.0;
  int steps_ = 0;
  int uprightSteps_ = 0;
};

static_assert(Task<SwingUp>, "SwingUp must satisfy aegsbfn::Task");

}  // namespace aegsbfn::examples
