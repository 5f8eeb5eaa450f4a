// Tests of the classic control tasks: single steps against values worked out
// by hand from each task's defining formulas, resets from seeds, termination
// and truncation, rewards.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "classic/maze.hpp"
#include "classic/mountain_car.hpp"
#include "classic/pendulum.hpp"
#include "classic/python_math.hpp"
#include "classic/swing_up.hpp"
#include "test_types.hpp"

using aegsbfn::RandomStream;
using aegsbfn::examples::Maze;
using aegsbfn::examples::MountainCarContinuous;
using aegsbfn::examples::Pendulum;
using aegsbfn::examples::SwingUp;
using Catch::Detail::Approx;

namespace {
constexpr double pi = std::numbers::pi;
}

// ------------------------------------------------------------------ Pendulum
TEST_CASE("Pendulum: one step equals the Gymnasium formulas", "[classic][pendulum]") {
  Pendulum task;
  task.setState(1.0, 0.5);
  const auto t = task.step(Pendulum::Action(1.5));
  // By hand: thdot' = 0.5 + (15 sin 1 + 3 * 1.5) * 0.05 = 1.3561032386,
  // th' = 1 + 0.05 thdot' = 1.0678051619; cost = 1 + 0.1*0.25 + 0.001*2.25.
  CHECK(task.thetaDot() == Approx(1.3561032386).margin(1e-9));
  CHECK(task.theta() == Approx(1.0678051619).margin(1e-9));
  CHECK(t.reward == Approx(-1.02725).margin(1e-12));
  // The same step written out again from pendulum.py, to within 2 ulp: the
  // literal expression here may be folded at compile time while the task
  // computes at run time, and their last bits can differ (they do with
  // clang 14).
  const double newThDot = 0.5 + (3.0 * 10.0 / 2.0 * std::sin(1.0) + 3.0 * 1.5) * 0.05;
  const auto within2Ulp = [](double x, double ref) {
    return std::abs(x - ref) <= 2.0 * std::numeric_limits<double>::epsilon() * std::abs(ref);
  };
  CHECK(within2Ulp(task.thetaDot(), newThDot));
  CHECK(within2Ulp(task.theta(), 1.0 + newThDot * 0.05));
  CHECK(within2Ulp(t.next(0), std::cos(1.0 + newThDot * 0.05)));
  CHECK(within2Ulp(t.next(1), std::sin(1.0 + newThDot * 0.05)));
  CHECK(within2Ulp(t.next(2), newThDot));
  CHECK_FALSE(t.terminal);
  CHECK_FALSE(t.truncated);
}

// The references below are Gymnasium 0.29.1's step, evaluated by CPython on
// the same C library (Debian 12, glibc 2.36), printed with float.hex. Each
// state is chosen where another order of operations (or x * x for x ** 2)
// gives a different last bit, so the test tells Gymnasium's order apart.
TEST_CASE("pythonSquare is the C library's pow(x, 2), not x * x", "[classic]") {
  // python3 -c "print(float.hex(float.fromhex('-0x1.e6cb50a7701cp+1') ** 2))"
  const double x = -0x1.e6cb50a7701cp+1;
  volatile double vx = x;  // keep the product a run-time one as well
  CHECK(aegsbfn::examples::pythonSquare(x) == 0x1.ced44bda604fap+3);
  CHECK(vx * vx == 0x1.ced44bda604f9p+3);
  CHECK(aegsbfn::examples::pythonSquare(1.5) == 2.25);
}

TEST_CASE("Pendulum: a step repeats pendulum.py's operations bit for bit", "[classic][pendulum]") {
  // python3: def norm(x): return ((x + math.pi) % (2 * math.pi)) - math.pi
  //   costs = norm(th) ** 2 + 0.1 * thdot**2 + 0.001 * (u**2)
  //   newthdot = thdot + (3 * g / (2 * l) * math.sin(th) + 3.0 / (m * l**2) * u) * dt
  //   newth = th + newthdot * dt
  SECTION("the cost squares thdot before scaling it") {
    Pendulum task;
    task.setState(0.75, -0x1.e6cb50a7701cp+1);
    const auto t = task.step(Pendulum::Action(1.5));
    CHECK(t.reward == -0x1.016b724f28929p+1);  // (0.1 * thdot) * thdot gives ...28p+1
    CHECK(task.thetaDot() == -0x1.888e8f9664a21p+1);
    CHECK(task.theta() == 0x1.317d167b85793p-1);
  }
  SECTION("the torque term divides by m * l**2") {
    Pendulum::Params p;
    p.g = 9.81;
    p.m = 1.7;
    p.l = 0.7;
    Pendulum task(p);
    task.setState(2.0, -0x1.e6cb50a7701cp+1);
    const auto t = task.step(Pendulum::Action(0.7));
    CHECK(task.thetaDot() == -0x1.5c5351dc3d501p+1);  // (m * l) * l gives ...502p+1
    CHECK(task.theta() == 0x1.dd2ade36c6ab3p+0);
    CHECK(t.reward == -0x1.5c98e32df8109p+2);
  }
}

TEST_CASE("Pendulum: torque and speed are clipped, the speed before integration",
          "[classic][pendulum]") {
  Pendulum task;
  task.setState(pi / 2, 7.9);
  const auto t = task.step(Pendulum::Action(10.0));
  // thdot' = 7.9 + (15 + 3*2) * 0.05 = 8.95 -> 8; th' uses the clipped 8.
  CHECK(task.thetaDot() == 8.0);
  CHECK(task.theta() == Approx(pi / 2 + 0.4).margin(1e-15));
  // cost with the clipped torque 2: (pi/2)^2 + 0.1 * 7.9^2 + 0.001 * 4.
  CHECK(t.reward == Approx(-(pi * pi / 4 + 6.241 + 0.004)).margin(1e-12));
  task.setState(0.0, -7.95);
  task.step(Pendulum::Action(-2.0));
  CHECK(task.thetaDot() == -8.0);
  CHECK(task.theta() == Approx(-0.4).margin(1e-15));
}

TEST_CASE("Pendulum: the angle in the cost is normalized like Python's modulo",
          "[classic][pendulum]") {
  CHECK(Pendulum::normalizeAngle(0.0) == Approx(0.0).margin(1e-15));
  CHECK(Pendulum::normalizeAngle(-4.0) == Approx(2.0 * pi - 4.0).margin(1e-12));
  CHECK(Pendulum::normalizeAngle(7.0) == Approx(7.0 - 2.0 * pi).margin(1e-12));
  CHECK(Pendulum::normalizeAngle(pi) == Approx(-pi).margin(1e-12));  // [-pi, pi)
  Pendulum task;
  task.setState(2.0 * pi + 0.3, 0.0);
  const auto t = task.step(Pendulum::Action(0.0));
  CHECK(t.reward == Approx(-0.09).margin(1e-12));
}

TEST_CASE("Pendulum: 200-step episodes are truncated, never terminal", "[classic][pendulum]") {
  Pendulum task;
  RandomStream rng(aegsbfn::test::testSeed(11));
  task.reset(rng);
  for (int k = 1; k <= 200; ++k) {
    const auto t = task.step(Pendulum::Action(0.3));
    CHECK_FALSE(t.terminal);
    CHECK(t.truncated == (k == 200));
  }
}

TEST_CASE("Pendulum: resets draw theta in [-pi, pi], thetadot in [-1, 1], per seed",
          "[classic][pendulum]") {
  Pendulum a, b;
  RandomStream ra(5), rb(5), rc(6);
  double minTh = 10, maxTh = -10;
  for (int k = 0; k < 2000; ++k) {
    const auto sa = a.reset(ra);
    const auto sb = b.reset(rb);
    CHECK(sa == sb);
    CHECK(a.theta() >= -pi);
    CHECK(a.theta() <= pi);
    CHECK(std::abs(a.thetaDot()) <= 1.0);
    CHECK(a.steps() == 0);
    minTh = std::min(minTh, a.theta());
    maxTh = std::max(maxTh, a.theta());
  }
  CHECK(minTh < -3.0);
  CHECK(maxTh > 3.0);
  Pendulum c;
  c.reset(rc);
  a.reset(ra);
  CHECK(c.theta() != a.theta());
}

// ----------------------------------------------------- MountainCarContinuous
TEST_CASE("MountainCar: one step equals the Gymnasium formulas", "[classic][mountaincar]") {
  MountainCarContinuous task;
  task.setState(-0.5, 0.0);
  const auto t = task.step(MountainCarContinuous::Action(1.0));
  // By hand: v = 0.0015 - 0.0025 cos(-1.5) = 0.001323156996, x = -0.5 + v.
  CHECK(task.velocity() == Approx(0.001323156996).margin(1e-9));
  CHECK(task.position() == Approx(-0.498676843004).margin(1e-7));
  // Stored as float32, as the source's state array.
  CHECK(task.velocity() == double(float(task.velocity())));
  CHECK(task.position() == double(float(task.position())));
  CHECK(task.velocity() == Approx(double(float(0.0015 - 0.0025 * std::cos(-1.5)))).margin(1e-12));
  CHECK(t.reward == Approx(-0.1).margin(1e-15));
  CHECK_FALSE(t.terminal);
  CHECK_FALSE(t.truncated);
}

TEST_CASE("MountainCar: a step repeats continuous_mountain_car.py's operations bit for bit",
          "[classic][mountaincar]") {
  // python3, from continuous_mountain_car.py (without the float32 state):
  //   velocity += force * 0.0015 - 0.0025 * math.cos(3 * position)   # v + (...)
  //   position += velocity; reward -= math.pow(action[0], 2) * 0.1
  MountainCarContinuous::Params p;
  p.float32State = false;
  SECTION("v + (force * power - 0.0025 cos 3x)") {
    MountainCarContinuous task(p);
    task.setState(-0x1.2975fb0bc575cp-2, 0x1.984cb51c826b0p-7);
    const auto t = task.step(MountainCarContinuous::Action(0.37));
    CHECK(task.velocity() == 0x1.75c0ed628c170p-7);  // (v + f p) - g cos gives ...16fp-7
    CHECK(task.position() == -0x1.1dc7f3a0b1150p-2);
    CHECK(t.reward == -0x1.c0980b242070cp-7);
  }
  SECTION("the action cost is math.pow(a, 2) * 0.1") {
    MountainCarContinuous task(p);
    task.setState(-0.5, 0.0);
    const auto t = task.step(MountainCarContinuous::Action(-0x1.b7467bafbbfap+0));
    CHECK(t.reward == -0x1.2d811fd83c39ep-2);  // a * a * 0.1 gives ...39dp-2
  }
}

TEST_CASE("MountainCar: the cost uses the unclipped action, the force the clipped one",
          "[classic][mountaincar]") {
  MountainCarContinuous a, b;
  a.setState(-0.5, 0.0);
  b.setState(-0.5, 0.0);
  const auto ta = a.step(MountainCarContinuous::Action(2.0));
  const auto tb = b.step(MountainCarContinuous::Action(1.0));
  CHECK(ta.next == tb.next);
  CHECK(ta.reward == Approx(-0.4).margin(1e-15));
  CHECK(tb.reward == Approx(-0.1).margin(1e-15));
}

TEST_CASE("MountainCar: velocity clip, left wall, goal", "[classic][mountaincar]") {
  MountainCarContinuous::Params p;
  p.float32State = false;
  MountainCarContinuous task(p);
  SECTION("velocity is clipped to 0.07") {
    task.setState(-0.5, 0.0699);
    task.step(MountainCarContinuous::Action(1.0));
    CHECK(task.velocity() == 0.07);
    CHECK(task.position() == Approx(-0.43).margin(1e-15));
  }
  SECTION("the left wall stops a car moving left") {
    task.setState(-1.19, -0.06);
    const auto t = task.step(MountainCarContinuous::Action(-1.0));
    CHECK(task.position() == -1.2);
    CHECK(task.velocity() == 0.0);
    CHECK_FALSE(t.terminal);
  }
  SECTION("reaching x >= 0.45 with v >= 0 ends the trial with +100") {
    task.setState(0.44, 0.02);
    const auto t = task.step(MountainCarContinuous::Action(0.0));
    // v = 0.02 - 0.0025 cos(1.32) = 0.019379561371, x = 0.459379561371.
    CHECK(task.velocity() == Approx(0.019379561371).margin(1e-11));
    CHECK(task.position() == Approx(0.459379561371).margin(1e-11));
    CHECK(t.terminal);
    CHECK_FALSE(t.truncated);
    CHECK(t.reward == 100.0);
    CHECK(task.success());
  }
  SECTION("beyond the goal line moving left is not the goal") {
    task.setState(0.47, -0.01);
    const auto t = task.step(MountainCarContinuous::Action(-1.0));
    CHECK(task.velocity() < 0.0);
    CHECK(task.position() >= 0.45);
    CHECK_FALSE(t.terminal);
  }
  SECTION("the goal step pays 100 minus the action cost") {
    task.setState(0.44, 0.02);
    const auto t = task.step(MountainCarContinuous::Action(0.5));
    CHECK(t.reward == Approx(100.0 - 0.025).margin(1e-12));
  }
}

TEST_CASE("MountainCar: truncated after 999 steps, resets from seeds", "[classic][mountaincar]") {
  MountainCarContinuous task;
  RandomStream rng(aegsbfn::test::testSeed(3));
  const auto s0 = task.reset(rng);
  CHECK(s0(0) >= -0.6);
  CHECK(s0(0) < -0.4);
  CHECK(s0(1) == 0.0);
  for (int k = 1; k <= 999; ++k) {
    const auto t = task.step(MountainCarContinuous::Action(0.0));
    REQUIRE_FALSE(t.terminal);
    CHECK(t.truncated == (k == 999));
  }
  MountainCarContinuous a, b;
  RandomStream ra(9), rb(9);
  for (int k = 0; k < 100; ++k) CHECK(a.reset(ra) == b.reset(rb));
}

TEST_CASE("MountainCar: full force along the velocity reaches the goal but scores below 90",
          "[classic][mountaincar]") {
  // Why the greedy target (mean >= 90) needs a learned policy that pushes
  // with less than full force: the bang-bang rule a = sign(v) gets to the
  // goal from every start but pays 0.1 per step for about 100 steps.
  // Halving the force takes longer and scores higher (docs/classic.md).
  auto meanReturn = [](double force, double& meanSteps) {
    MountainCarContinuous task;
    const RandomStream root(aegsbfn::test::testSeed(5));
    double total = 0.0, steps = 0.0;
    const int starts = 200;
    for (int k = 0; k < starts; ++k) {
      RandomStream rng = root.split(std::uint64_t(k));
      auto s = task.reset(rng);
      for (;;) {
        const auto t = task.step(MountainCarContinuous::Action(s(1) >= 0.0 ? force : -force));
        total += t.reward;
        s = t.next;
        if (t.terminal || t.truncated) {
          REQUIRE(t.terminal);  // the goal, not the time limit
          break;
        }
      }
      steps += task.steps();
    }
    meanSteps = steps / starts;
    return total / starts;
  };
  double fullSteps = 0.0, halfSteps = 0.0;
  const double full = meanReturn(1.0, fullSteps);
  const double half = meanReturn(0.5, halfSteps);
  INFO("full force: mean return " << full << " in " << fullSteps << " steps; half force: " << half
                                  << " in " << halfSteps << " steps");
  CHECK(full < 90.0);
  CHECK(full > 85.0);
  CHECK(fullSteps > 100.0);
  CHECK(half > 90.0);
  CHECK(halfSteps > fullSteps);
}

// ------------------------------------------------------------------- SwingUp
TEST_CASE("SwingUp: one RK4 step of Doya's pendulum", "[classic][swingup]") {
  SwingUp task;
  task.setState(2.0, -1.0);
  const auto t = task.step(SwingUp::Action(3.0));
  // f(th, w) = (w, -0.01 w + 9.8 sin th + 3), classical RK4 over h = 0.02.
  auto acc = [](double th, double w) { return -0.01 * w + 9.8 * std::sin(th) + 3.0; };
  const double h = 0.02, th = 2.0, w = -1.0;
  const double a1 = acc(th, w);
  const double x2 = w + h / 2 * a1, a2 = acc(th + h / 2 * w, x2);
  const double x3 = w + h / 2 * a2, a3 = acc(th + h / 2 * x2, x3);
  const double x4 = w + h * a3, a4 = acc(th + h * x3, x4);
  const double thNext = th + h / 6 * (w + 2 * x2 + 2 * x3 + x4);
  const double wNext = w + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  CHECK(task.theta() == Approx(thNext).epsilon(1e-14));
  CHECK(task.thetaDot() == Approx(wNext).epsilon(1e-14));
  // Taylor check by hand: thetaddot(0) = 0.01 + 9.8 sin 2 + 3 = 11.921095...
  CHECK(task.thetaDot() == Approx(-1.0 + 0.02 * 11.9211).margin(2e-3));
  CHECK(t.reward == Approx(std::cos(thNext)).epsilon(1e-14));
  CHECK(t.next(0) == Approx(thNext).epsilon(1e-14));
  CHECK_FALSE(t.terminal);
}

TEST_CASE("SwingUp: torque is clipped to 5, energy is kept without friction",
          "[classic][swingup]") {
  SwingUp a, b;
  a.setState(pi, 0.0);
  b.setState(pi, 0.0);
  CHECK(a.step(SwingUp::Action(50.0)).next == b.step(SwingUp::Action(5.0)).next);
  SwingUp::Params p;
  p.mu = 0.0;
  p.overRotationAngle = 0.0;
  SwingUp free(p);
  free.setState(pi - 0.5, 0.0);
  auto energy = [&] {
    return 0.5 * free.thetaDot() * free.thetaDot() + 9.8 * std::cos(free.theta());
  };
  const double e0 = energy();
  for (int k = 0; k < 1000; ++k) free.step(SwingUp::Action(0.0));
  CHECK(energy() == Approx(e0).margin(1e-5));
}

TEST_CASE("SwingUp: 20 s trials, success after more than 10 s upright, over-rotation fails",
          "[classic][swingup]") {
  SwingUp task;
  CHECK(task.maxSteps() == 1000);
  task.setState(0.0, 0.0);  // the upright equilibrium stays put with u = 0
  for (int k = 1; k <= 1000; ++k) {
    const auto t = task.step(SwingUp::Action(0.0));
    REQUIRE(t.reward == 1.0);
    REQUIRE(t.truncated == (k == 1000));
    if (k == 500) CHECK_FALSE(task.success());  // exactly 10 s is not "more than"
    if (k == 501) CHECK(task.success());
  }
  task.setState(5.0 * pi - 0.01, 10.0);
  const auto t = task.step(SwingUp::Action(0.0));
  CHECK(t.terminal);
  CHECK(t.reward == -50.0);
  CHECK(SwingUp::wrapAngle(3.0 * pi / 2) == Approx(-pi / 2).margin(1e-12));
  CHECK(SwingUp::wrapAngle(-pi) == Approx(-pi).margin(1e-12));
}

TEST_CASE("SwingUp: resets as Doya or hanging down", "[classic][swingup]") {
  SwingUp doya;
  RandomStream rng(aegsbfn::test::testSeed(21));
  for (int k = 0; k < 500; ++k) {
    const auto s = doya.reset(rng);
    CHECK(std::abs(s(0)) <= pi);
    CHECK(s(1) == 0.0);
  }
  SwingUp::Params p;
  p.startHangingDown = true;
  SwingUp down(p);
  for (int k = 0; k < 500; ++k) {
    down.reset(rng);
    CHECK(std::abs(down.theta() - pi) <= 0.05);
  }
  CHECK_THROWS_WITH(SwingUp(SwingUp::Params{.uMax = -1.0}),
                    Catch::Contains("uMax must be finite and > 0, got -1"));
}

// ---------------------------------------------------------------------- Maze
TEST_CASE("Maze: free motion, walls block and the agent slides", "[classic][maze]") {
  Maze maze;
  maze.setPosition(2.0, 2.0);
  auto t = maze.step(Maze::Action(0.5, -2.0));  // vy clipped to -1
  CHECK(t.next(0) == Approx(2.05).margin(1e-15));
  CHECK(t.next(1) == Approx(1.9).margin(1e-15));
  CHECK(t.reward == Approx(-0.1 * std::hypot(9.0 - 2.05, 5.0 - 1.9)).margin(1e-15));
  SECTION("the back wall of the cup stops x, y still moves") {
    maze.setPosition(5.95, 5.0);
    t = maze.step(Maze::Action(1.0, 1.0));
    CHECK(t.next(0) == 5.95);
    CHECK(t.next(1) == Approx(5.1).margin(1e-15));
  }
  SECTION("the upper arm stops y inside the cup, not beside it") {
    maze.setPosition(5.0, 6.45);
    t = maze.step(Maze::Action(0.0, 1.0));
    CHECK(t.next(1) == 6.45);
    maze.setPosition(4.4, 6.45);
    t = maze.step(Maze::Action(0.0, 1.0));
    CHECK(t.next(1) == Approx(6.55).margin(1e-15));
  }
  SECTION("from outside the cup the back wall blocks from the right too") {
    maze.setPosition(6.05, 4.0);
    t = maze.step(Maze::Action(-1.0, 0.0));
    CHECK(t.next(0) == 6.05);
  }
  SECTION("the world boundary blocks") {
    maze.setPosition(0.05, 9.95);
    t = maze.step(Maze::Action(-1.0, 1.0));
    CHECK(t.next == Maze::State(0.05, 9.95));
  }
  SECTION("a non-finite action does not move the agent") {
    maze.setPosition(3.0, 3.0);
    t = maze.step(Maze::Action(std::nan(""), 0.0));
    CHECK(t.next == Maze::State(3.0, 3.0));
  }
}

TEST_CASE("Maze: the goal is terminal with its reward, 400-step limit", "[classic][maze]") {
  Maze maze;
  maze.setPosition(8.3, 5.0);
  const auto t = maze.step(Maze::Action(1.0, 0.0));
  CHECK(t.terminal);
  CHECK(t.reward == 1.0);
  CHECK(maze.success());
  RandomStream rng(aegsbfn::test::testSeed(4));
  const auto s0 = maze.reset(rng);
  CHECK(std::abs(s0(0) - 1.0) <= 0.25);
  CHECK(std::abs(s0(1) - 5.0) <= 0.25);
  CHECK_FALSE(maze.success());
  for (int k = 1; k <= 400; ++k) {
    const auto tk = maze.step(Maze::Action(1.0, 0.0));  // straight into the cup
    REQUIRE_FALSE(tk.terminal);
    CHECK(tk.truncated == (k == 400));
  }
  // Driving straight at the goal ends against the back wall, 3 m from it.
  CHECK(maze.observation()(0) < 6.0);
  CHECK(maze.observation()(0) > 5.8);
  CHECK(maze.distanceToGoal() == Approx(3.0).margin(0.3));
}

TEST_CASE("Maze: bad parameters are reported together", "[classic][maze]") {
  Maze::Params p;
  p.walls.push_back({1.0, 1.0, 2.0, 2.0});
  p.goalRadius = 0.0;
  CHECK_THROWS_WITH(Maze(p), Catch::Contains("goalRadius must be finite and > 0") &&
                                 Catch::Contains("wall 3 must be horizontal or vertical"));
}
