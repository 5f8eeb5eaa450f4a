// Speed of the Simbody humanoid plants (RTF = simulated s per wall s, one
// core) with the 10 ms control loop, and the accuracy of the default
// integrator against a tight-tolerance reference run. Run by hand:
//   bench_plant [trials]
// (a plain timed program; Google Benchmark's repetition model does not fit
// 10 s closed-loop trials). Prints one line per scenario.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <utility>

#include "../examples/stamping/stamping_task.hpp"
#include "aegsbfn/simbody/humanoid_plant.hpp"
#include "aegsbfn/simbody/sagittal_humanoid.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"

using namespace aegsbfn;

namespace {

struct Result {
  double rtf = 0.0;
  int steps = 0;
  int realizations = 0;
  Eigen::Matrix<double, 6, 1> base;
};

/// Runs `trials` trials of `n` control steps from reset with policy(k, plant).
template <class Plant, class Policy>
Result timeTrials(Plant& plant, int trials, int n, Policy&& policy) {
  Result r;
  double wall = 0.0;
  for (int t = 0; t < trials; ++t) {
    (void)plant.reset();
    const int s0 = plant.integrator().getNumStepsTaken();
    const int r0 = plant.integrator().getNumRealizations();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
      policy(k, plant);
      if (!plant.advance()) break;
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.steps = plant.integrator().getNumStepsTaken() - s0;
    r.realizations = plant.integrator().getNumRealizations() - r0;
  }
  r.rtf = trials * n * plant.options().controlStep / wall;
  r.base = plant.basePose();
  return r;
}

void print(const char* name, const Result& r) {
  std::printf("%-44s RTF %7.1f  steps %6d  realizations %6d  base x %.4f z %.4f pitch %.4f\n", name,
              r.rtf, r.steps, r.realizations, r.base[0], r.base[2], r.base[4]);
}

/// The plant's defaults (SagittalHumanoidOptions) with one lever changed;
/// each row names only the levers it changes (designated initializers).
struct Variant {
  const char* name;
  PlantIntegrator integ = PlantIntegrator::SemiExplicitEuler2;
  double acc = 3e-2, vt = 0.03, armature = 2.5e-3, stiffness = 1e6;
  bool ramp = true;
  double dissipation = 1.0, friction = 0.8;
  double effortScale = 1.0;
};

SagittalHumanoidOptions sagittalOptions(const Variant& v) {
  SagittalHumanoidOptions o;
  o.plant.chair = ChairSeat::fromModel(readUrdf(AEGSBFN_MODEL_DIR "/hoap1/chair.urdf"));
  o.plant.integrator = v.integ;
  o.plant.accuracy = v.acc;
  o.plant.contact.transitionVelocity = v.vt;
  o.plant.contact.stiffness = v.stiffness;
  o.plant.armature = v.armature;
  o.plant.rampTargets = v.ramp;
  o.plant.contact.dissipation = v.dissipation;
  o.plant.contact.friction = v.friction;
  o.plant.effortScale = v.effortScale;
  return o;
}

/// Scripted stand-up (the same script as tests/simbody/test_plant_sagittal.cpp):
/// lean over 1 s (hip -2.0 rad, ankle -0.44 rad), then over 2 s extend knee
/// and ankle linearly while the hip holds the trunk pitch at lean (1 - s^2).
Eigen::Vector3d standUpTarget(int k, const Eigen::Vector3d& seated) {
  const double t = (k + 1) * 0.01;
  const Eigen::Vector3d lean(-2.0, seated[1], -0.44);
  const double a = std::clamp(t, 0.0, 1.0), s = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
  if (a < 1.0) return (1.0 - a) * seated + a * lean;
  const double pitch = -lean.sum() * (1.0 - s * s);
  const double knee = (1.0 - s) * lean[1], ankle = (1.0 - s) * lean[2];
  return {std::max(-pitch - knee - ankle, -2.0), knee, ankle};
}

}  // namespace

int main(int argc, char** argv) try {
  const int trials = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const RobotModel model = readUrdf(AEGSBFN_MODEL_DIR "/hoap1/hoap1.urdf");

  // ---- sagittal: integrators and friction transition velocity
  const PlantIntegrator rkm = PlantIntegrator::RungeKuttaMerson;
  const Variant variants[] = {
      {"default: SE-Euler2 3e-2, armature 2.5e-3, ramp"},
      {.name = "no target ramp", .ramp = false},
      {.name = "armature 0 (no rotor inertia)", .armature = 0.0},
      {.name = "before: 1e-2, no armature, no ramp", .acc = 1e-2, .armature = 0.0, .ramp = false},
      {.name = "accuracy 1e-2", .acc = 1e-2},
      {.name = "accuracy 5e-2", .acc = 5e-2},
      {.name = "vt 0.05", .vt = 0.05},
      {.name = "contact k 3e5", .stiffness = 3e5},
      {.name = "RK-Merson 1e-3", .integ = rkm, .acc = 1e-3},
      {.name = "contact dissipation 3", .dissipation = 3.0},
      {.name = "contact dissipation 10", .dissipation = 10.0},
      {.name = "friction 0 (diagnosis only)", .friction = 0.0},
      {.name = "effort limits x10 (diagnosis only)", .effortScale = 10.0},
  };
  for (const Variant& v : variants) {
    SagittalHumanoid plant(model, sagittalOptions(v));
    const Eigen::Vector3d seated = plant.sagittalOptions().initialAngles;
    std::printf("-- sagittal %s\n", v.name);
    print("  hold (constant targets)",
          timeTrials(plant, trials, 1000, [&](int, auto& p) { (void)p.setTargets(seated); }));
    std::mt19937_64 rng(1);
    Eigen::Vector3d t = seated;
    const Eigen::VectorXd lo = plant.lowerLimits(), hi = plant.upperLimits();
    print("  random walk +-0.02 rad/step within +-0.5",
          timeTrials(plant, trials, 1000, [&](int k, auto& p) {
            if (k == 0) t = seated;
            std::uniform_real_distribution<double> u(-0.02, 0.02);
            for (int i = 0; i < 3; ++i)
              t[i] = std::clamp(std::clamp(t[i] + u(rng), seated[i] - 0.5, seated[i] + 0.5), lo[i],
                                hi[i]);
            (void)p.setTargets(t);
          }));
    print("  push 30 N at the head, 1.0-1.3 s",
          timeTrials(plant, trials, 1000, [&](int k, auto& p) {
            if (k == 100) p.setPush(0, Eigen::Vector3d(0, 0, 0.2125), Eigen::Vector3d(30, 0, 0));
            if (k == 130) p.clearPush();
            (void)p.setTargets(seated);
          }));
    print("  scripted stand-up (5 s)", timeTrials(plant, trials, 500, [&](int k, auto& p) {
            (void)p.setTargets(standUpTarget(k, seated));
          }));
  }

  // ---- accuracy: candidates vs a 1e-5 RK-Merson reference (push and stand-up)
  {
    const Variant candidates[] = {
        {"SE-Euler2 3e-2 (default)"},
        {.name = "SE-Euler2 5e-2", .acc = 5e-2},
    };
    SagittalHumanoid ref(model,
                         sagittalOptions(Variant{.name = "reference", .integ = rkm, .acc = 1e-5}));
    // End hip (x, z) and trunk pitch after 5 s of scenario 0 (push) or 1 (stand-up).
    const auto run = [&](SagittalHumanoid& p, int scenario) {
      (void)p.reset();
      const Eigen::Vector3d seated = p.sagittalOptions().initialAngles;
      for (int k = 0; k < 500; ++k) {
        if (scenario == 0 && k == 100)
          p.setPush(0, Eigen::Vector3d(0, 0, 0.2125), Eigen::Vector3d(30, 0, 0));
        if (scenario == 0 && k == 130) p.clearPush();
        (void)p.setTargets(scenario == 0 ? seated : standUpTarget(k, seated));
        (void)p.advance();
      }
      const SagittalObservation o = p.observe();
      return std::pair<Eigen::Vector2d, double>(o.hip, o.trunkPitch);
    };
    const std::pair<Eigen::Vector2d, double> refEnd[2] = {run(ref, 0), run(ref, 1)};
    for (const Variant& v : candidates) {
      SagittalHumanoid p(model, sagittalOptions(v));
      for (int scenario = 0; scenario < 2; ++scenario) {
        const auto [hip, pitch] = run(p, scenario);
        const auto& [rhip, rpitch] = refEnd[scenario];
        std::printf(
            "accuracy %-9s %-22s vs RKM 1e-5: end hip %.4f,%.4f vs %.4f,%.4f m (|d| %.2e m), pitch "
            "%.4f vs %.4f rad\n",
            scenario == 0 ? "push" : "stand-up", v.name, hip.x(), hip.y(), rhip.x(), rhip.y(),
            (hip - rhip).norm(), pitch, rpitch);
      }
    }
  }

  // ---- 3-D 20-DOF
  for (const bool before : {false, true}) {
    HumanoidPlantOptions ho;  // default: SE-Euler2 3e-2, armature 2.5e-3, vt 0.05
    if (before) {
      ho.plant.armature = 0.0;
      ho.plant.accuracy = 1e-2;
    }
    HumanoidPlant plant(model, ho);
    Eigen::VectorXd q0;
    plant.targets(q0);
    std::printf("-- 3-D 20 DOF, vt 0.05, %s\n", before
                                                    ? "before: SE-Euler2 1e-2, no armature"
                                                    : "default: SE-Euler2 3e-2, armature 2.5e-3");
    print("  stand (constant targets)",
          timeTrials(plant, trials, 1000, [&](int, auto& p) { (void)p.setTargets(q0); }));
    Eigen::VectorXd q = q0;
    const Eigen::VectorXd lo = plant.lowerLimits(), hi = plant.upperLimits();
    print("  sway: hip/ankle roll +-0.04 rad at 0.5 Hz",
          timeTrials(plant, trials, 1000, [&](int k, auto& p) {
            const double s = 0.04 * std::sin(2 * 3.141592653589793 * 0.5 * (k + 1) * 0.01);
            q = q0;
            for (Index i = 0; i < p.numJoints(); ++i) {
              const std::string& n = p.jointNames()[static_cast<std::size_t>(i)];
              if (n.find("hip_roll") != std::string::npos)
                q[i] = std::clamp(q0[i] + s, lo[i], hi[i]);
              if (n.find("ankle_roll") != std::string::npos)
                q[i] = std::clamp(q0[i] - s, lo[i], hi[i]);
            }
            (void)p.setTargets(q);
          }));
    std::mt19937_64 rng(2);
    print("  random walk +-0.005 rad/step within +-0.05",
          timeTrials(plant, trials, 1000, [&](int k, auto& p) {
            if (k == 0) q = q0;
            std::uniform_real_distribution<double> u(-0.005, 0.005);
            for (Index i = 0; i < q.size(); ++i)
              q[i] =
                  std::clamp(std::clamp(q[i] + u(rng), q0[i] - 0.05, q0[i] + 0.05), lo[i], hi[i]);
            (void)p.setTargets(q);
          }));
  }
  // ---- 3-D 20 DOF stamping: StampingTask's scripted baseline (IK of both
  // legs and the plant step, 1790 steps = 17.9 s per trial)
  {
    aegsbfn::examples::StampingTask task;
    RandomStream rng(1);
    double wall = 0.0;
    std::int64_t steps = 0;
    for (int t = 0; t < trials; ++t) {
      (void)task.reset(rng);
      const auto t0 = std::chrono::steady_clock::now();
      for (;;) {
        const auto tr = task.step(task.idealAction());
        if (tr.terminal || tr.truncated) break;
      }
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      steps += task.steps();
    }
    std::printf("-- 3-D 20 DOF stamping (StampingTask defaults)\n");
    std::printf("%-44s RTF %7.1f  %s after %.2f s\n", "  stamp: scripted template, IK each step",
                double(steps) * task.params().dt / wall, toString(task.outcome()),
                double(task.steps()) * task.params().dt);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_plant: %s\n", e.what());
  return 1;
}
