// aegsbfn-demo: a basis network that grows while it learns a function online.
//
// A point wanders through the square [-pi, pi]^2; at each step the network
// predicts f(s) = sin(s0) cos(s1), and the prediction error plays the role
// of the TD signal h(t): A-GSBFN allocation (eq. 10) adds a unit wherever the
// error is large and no unit covers the point, and the weights follow the
// LMS rule w_i += rate * error * b_i(s). It prints the unit count and the
// RMS error on a test grid as learning proceeds, and writes them to
// OUT/learning_curve.csv.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <string_view>

#include "aegsbfn/aegsbfn.hpp"

namespace {

using Net = aegsbfn::GaussianSoftmaxNetwork<2, 1>;

double target(const Net::StateVector& s) {
  return std::sin(s(0)) * std::cos(s(1));
}

double rmsOnGrid(const Net& net, Net::Workspace& ws) {
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 25; ++j) {
      const Net::StateVector s(-std::numbers::pi + 2 * std::numbers::pi * i / 24.0,
                               -std::numbers::pi + 2 * std::numbers::pi * j / 24.0);
      net.evaluate(s, ws);
      const double e = ws.output()(0) - target(s);
      sum += e * e;
      ++n;
    }
  return std::sqrt(sum / n);
}

void usage() {
  std::cout << "usage: aegsbfn-demo [--out DIR] [--steps N] [--seed N]\n"
               "  --out DIR    folder for learning_curve.csv (default runs/demo)\n"
               "  --steps N    online learning steps (default 200000)\n"
               "  --seed N     random seed of the wandering point (default 1)\n";
}

}  // namespace

int main(int argc, char** argv) try {
  std::filesystem::path out = "runs/demo";
  long steps = 200000;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      usage();
      return 0;
    } else if (arg == "--out") {
      out = value();
    } else if (arg == "--steps") {
      steps = std::stol(value());
    } else if (arg == "--seed") {
      seed = std::stoull(value());
    } else {
      usage();
      throw std::invalid_argument("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (steps <= 0) throw std::invalid_argument("--steps must be positive");

  Net net(Net::Shape::diagonal(Eigen::Vector2d(2.0, 2.0)));
  aegsbfn::AGsbfnGrowth growth(
      aegsbfn::AGsbfnGrowth::Params{aegsbfn::AllocationCriterion{0.05, 0.4}});
  Net::Workspace ws = net.makeWorkspace();
  Net::Workspace probe = net.makeWorkspace();
  aegsbfn::RandomStream rng(seed);

  std::filesystem::create_directories(out);
  std::ofstream csv(out / "learning_curve.csv");
  csv << "step,units,rms_error\n";
  Net::StateVector s(0.0, 0.0);
  constexpr double rate = 0.5;
  for (long k = 1; k <= steps; ++k) {
    for (int d = 0; d < 2; ++d)
      s(d) = std::clamp(s(d) + 0.05 * rng.normal(), -std::numbers::pi, std::numbers::pi);
    net.evaluate(s, ws);
    const double error = target(s) - ws.output()(0);
    net.weightMatrix().col(0) += rate * error * ws.basis();
    growth.afterStep(net, s, ws, error);
    if (k % (steps / 10) == 0) {
      const double rms = rmsOnGrid(net, probe);
      csv << k << ',' << net.units() << ',' << rms << '\n';
      std::cout << "step " << k << ": " << net.units() << " units, RMS error " << rms << '\n';
    }
  }
  std::cout << "learning curve written to " << (out / "learning_curve.csv").string() << '\n';
  return 0;
} catch (const std::exception& e) {
  std::cerr << "aegsbfn-demo: " << e.what() << '\n';
  return 1;
}
