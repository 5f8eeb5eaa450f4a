// examples/classic/maze.hpp - a small continuous 2-D maze with a dead end, as
// an aegsbfn::Task: the setting in which an allocation-only learner tends to
// stay stuck and AE-GSBFN's elimination (paper eqs. 11-13) is meant to help.
//
// The world is the square [0, 10] x [0, 10] m. A point agent starts near
// (1, 5) and must reach a goal disc of radius 0.75 m around (9, 5). Between
// them stands a cup open towards the start: a back wall x = 6, y in
// [3.5, 6.5] and two arms y = 3.5 and y = 6.5, x in [4.5, 6]. The reward
//   r = -|p - goal| / 10           per step (metres / 10)
//   r = goalReward (default +1)    on the step that enters the goal (terminal)
// pulls the agent straight into the cup, whose back wall is only 3 m from the
// goal: leaving the cup means first going away from the goal (to about 5 m
// from it around an arm's end), a dead end that a value function learned
// from this reward turns into a local optimum.
//
//      y=10 +---------------------------------+
//           |                                 |
//      y=6.5|             +--------+          |
//           |  S          |        |      G   |
//      y=3.5|             +--------+ x=6      |
//           |           x=4.5                 |
//       y=0 +---------------------------------+
//          x=0                              x=10
//
// Action: velocity (vx, vy) in m/s, each component clipped to +-maxSpeed
// (1 m/s), held for dt = 0.1 s. Motion: the x component moves first, then
// the y one; a component whose move would cross or touch a wall (or leave
// the square) is dropped for that step, so the agent stops short of walls and
// slides along them. Trial limit: 400 steps (40 s), truncated.
// Start: (1, 5) + U[-0.25, 0.25]^2. Success: the goal was reached.
//
// Observation for the learner: the position (x, y) in m.
//
// Thread safety: one object per thread (it holds the simulation state).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/task.hpp"

namespace aegsbfn::examples {

class Maze {
 public:
  using State = Vector<double, 2>;   ///< (x, y) in m
  using Action = Vector<double, 2>;  ///< (vx, vy) in m/s

  /// An axis-aligned wall from (x0, y0) to (x1, y1): x0 == x1 or y0 == y1.
  struct Wall {
    double x0, y0, x1, y1;
  };

  struct Params {
    double size = 10.0;          ///< side of the square world, m
    double startX = 1.0;         ///< m
    double startY = 5.0;         ///< m
    double startNoise = 0.25;    ///< start ~ (startX, startY) + U[-this, this]^2, m
    double goalX = 9.0;          ///< m
    double goalY = 5.0;          ///< m
    double goalRadius = 0.75;    ///< m
    double goalReward = 1.0;     ///< reward of the step that enters the goal
    double distanceScale = 0.1;  ///< per-step reward is -distanceScale * |p - goal|
    double maxSpeed = 1.0;       ///< m/s per component
    double dt = 0.1;             ///< s
    int maxSteps = 400;          ///< steps per trial (truncation)
    std::vector<Wall> walls = defaultWalls();
  };

  /// The cup of the header comment.
  static std::vector<Wall> defaultWalls() {
    return {{6.0, 3.5, 6.0, 6.5}, {4.5, 3.5, 6.0, 3.5}, {4.5, 6.5, 6.0, 6.5}};
  }

  Maze() : Maze(Params{}) {}
  explicit Maze(Params params) : params_(std::move(params)) {
    ProblemList problems("Maze::Params");
    const Params& p = params_;
    problems.requirePositive("size", p.size);
    problems.requirePositive("goalRadius", p.goalRadius);
    problems.requireFinite("goalReward", p.goalReward);
    problems.requireFinite("distanceScale", p.distanceScale);
    problems.requirePositive("maxSpeed", p.maxSpeed);
    problems.requirePositive("dt", p.dt);
    if (p.maxSteps < 1) problems.add("maxSteps must be >= 1, got ", p.maxSteps);
    problems.requireNonNegative("startNoise", p.startNoise);
    auto inside = [&](double v) { return v > 0.0 && v < p.size; };
    if (!(inside(p.startX - p.startNoise) && inside(p.startX + p.startNoise) &&
          inside(p.startY - p.startNoise) && inside(p.startY + p.startNoise)))
      problems.add("the start region must lie inside the world, got (", p.startX, ", ", p.startY,
                   ") +- ", p.startNoise);
    if (!(inside(p.goalX) && inside(p.goalY)))
      problems.add("the goal centre must lie inside the world, got (", p.goalX, ", ", p.goalY, ")");
    for (std::size_t i = 0; i < p.walls.size(); ++i) {
      const Wall& w = p.walls[i];
      if (!(std::isfinite(w.x0) && std::isfinite(w.y0) && std::isfinite(w.x1) &&
            std::isfinite(w.y1)))
        problems.add("wall ", i, " has a non-finite coordinate");
      else if (!(w.x0 == w.x1 || w.y0 == w.y1))
        problems.add("wall ", i, " must be horizontal or vertical, got (", w.x0, ", ", w.y0, ")-(",
                     w.x1, ", ", w.y1, ")");
    }
    problems.throwIfAny();
  }

  State reset(RandomStream& rng) {
    const Params& p = params_;
    const double x = p.startX + rng.uniform(-p.startNoise, p.startNoise);
    const double y = p.startY + rng.uniform(-p.startNoise, p.startNoise);
    setPosition(x, y);
    return observation();
  }

  /// Places the agent (tests, replays) and restarts the step count.
  void setPosition(double x, double y) noexcept {
    x_ = x;
    y_ = y;
    steps_ = 0;
    reachedGoal_ = false;
  }

  Transition<State> step(const Action& action) {
    const Params& p = params_;
    const double vx = std::clamp(action(0), -p.maxSpeed, p.maxSpeed);
    const double vy = std::clamp(action(1), -p.maxSpeed, p.maxSpeed);
    // A NaN component never moves the agent (the clamp keeps NaN; the
    // comparisons in the move tests reject it).
    const double nx = x_ + vx * p.dt;
    if (canMoveX(x_, nx, y_)) x_ = nx;
    const double ny = y_ + vy * p.dt;
    if (canMoveY(y_, ny, x_)) y_ = ny;
    ++steps_;
    const double distance = distanceToGoal();
    reachedGoal_ = distance <= p.goalRadius;
    Transition<State> t;
    t.next = observation();
    t.terminal = reachedGoal_;
    t.reward = reachedGoal_ ? p.goalReward : -p.distanceScale * distance;
    t.truncated = !t.terminal && steps_ >= p.maxSteps;
    return t;
  }

  [[nodiscard]] double distanceToGoal() const noexcept {
    return std::hypot(x_ - params_.goalX, y_ - params_.goalY);
  }
  [[nodiscard]] State observation() const { return State(x_, y_); }
  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

  [[nodiscard]] bool success() const noexcept { return reachedGoal_; }
  [[nodiscard]] std::string name() const { return "Maze-DeadEnd"; }

 private:
  // True when a horizontal move from x to nx at height y stays strictly
  // inside the world and neither crosses nor touches a vertical wall.
  [[nodiscard]] bool canMoveX(double x, double nx, double y) const noexcept {
    if (!(nx > 0.0 && nx < params_.size)) return false;
    for (const Wall& w : params_.walls) {
      if (w.x0 != w.x1) continue;
      const double lo = std::min(w.y0, w.y1), hi = std::max(w.y0, w.y1);
      if (y < lo || y > hi) continue;
      if ((x - w.x0) * (nx - w.x0) <= 0.0) return false;
    }
    return true;
  }
  [[nodiscard]] bool canMoveY(double y, double ny, double x) const noexcept {
    if (!(ny > 0.0 && ny < params_.size)) return false;
    for (const Wall& w : params_.walls) {
      if (w.y0 != w.y1) continue;
      const double lo = std::min(w.x0, w.x1), hi = std::max(w.x0, w.x1);
      if (x < lo || x > hi) continue;
      if ((y - w.y0) * (ny - w.y0) <= 0.0) return false;
    }
    return true;
  }

  Params params_;
  double x_ = 1.0;
  double y_ = 5.0;
  int steps_ = 0;
  bool reachedGoal_ = false;
};

static_assert(Task<Maze>, "Maze must satisfy aegsbfn::Task");

}  // namespace aegsbfn::examples
