// Speed of the sagittal HOAP-1 plant in MuJoCo against the Simbody plant,
// measured in one run with the same control loop (10 ms, the same servo law
// and policies), so our speed is reported as a ratio. Benchmark-only;
// MuJoCo (Debian libmujoco-dev 2.2) is optional and only this program
// links it. Run by hand:
//   bench_mujoco [trials]
//
// The MJCF is generated from the same blueprint the Simbody plant uses
// (makeSagittalBlueprint of models/hoap1/hoap1.urdf): MuJoCo's own URDF
// import welds the root to the world and knows nothing of the lumped
// sagittal model, so the trunk gets slide x, slide z and hinge y joints here.
// Differences, stated: MuJoCo's soft-constraint contact (solref 0.005 1,
// friction 0.8, one contact per lumped sphere, multiplicity ignored) instead
// of Hunt-Crossley; Euler with a fixed 1 ms step instead of error-controlled
// SE-Euler2; armature is MuJoCo's exact joint armature instead of a disc.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <mujoco/mujoco.h>

#include "aegsbfn/simbody/sagittal_humanoid.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"

using namespace aegsbfn;

namespace {

std::string mjcf(const PlantBlueprint& bp, const SagittalHumanoidOptions& o) {
  std::ostringstream x;
  x.precision(9);
  const PlantOptions& p = o.plant;
  x << "<mujoco model='hoap1_sagittal'>\n<compiler angle='radian'/>\n"
    << "<option timestep='0.001' gravity='0 0 " << -p.gravity << "' integrator='Euler'/>\n"
    << "<default><geom contype='1' conaffinity='2' friction='" << p.contact.friction
    << " 0.005 0.0001' solref='0.005 1'/></default>\n<worldbody>\n"
    << "<geom name='floor' type='plane' size='2 2 0.1' contype='2' conaffinity='1'/>\n";
  const ChairSeat& c = p.chair;
  x << "<geom name='seat' type='box' contype='2' conaffinity='1' pos='" << 0.5 * (c.xMin + c.xMax)
    << " " << 0.5 * (c.yMin + c.yMax) << " " << c.height - 0.01 << "' size='"
    << 0.5 * (c.xMax - c.xMin) << " " << 0.5 * (c.yMax - c.yMin) << " 0.01'/>\n";
  const auto body = [&](const auto& self, Index i) -> void {
    const BlueprintBody& b = bp.bodies[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d rel = b.parentFrame * b.bodyFrame.inverse();
    const Eigen::Quaterniond q(rel.linear());
    x << "<body name='" << b.name << "' pos='" << rel.translation().transpose() << "' quat='"
      << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << "'>\n";
    x << "<inertial pos='" << b.com.transpose() << "' mass='" << b.mass << "' fullinertia='"
      << b.inertia(0, 0) << " " << b.inertia(1, 1) << " " << b.inertia(2, 2) << " "
      << b.inertia(0, 1) << " " << b.inertia(0, 2) << " " << b.inertia(1, 2) << "'/>\n";
    if (i == 0) {
      x << "<joint name='x' type='slide' axis='1 0 0'/><joint name='z' type='slide' axis='0 0 1'/>"
        << "<joint name='pitch' type='hinge' axis='0 1 0'/>\n";
    } else {
      double motors = 1.0;
      for (const auto& s : bp.servos)
        if (s.body == i) motors = s.motors;
      x << "<joint name='" << b.name << "' type='hinge' pos='"
        << b.bodyFrame.translation().transpose() << "' axis='"
        << b.bodyFrame.linear().col(2).transpose() << "' armature='" << p.armature * motors
        << "'/>\n";
    }
    for (const auto& s : bp.spheres)
      if (s.body == i)
        x << "<geom type='sphere' pos='" << s.station.transpose() << "' size='" << s.radius
          << "'/>\n";
    for (std::size_t k = 0; k < bp.bodies.size(); ++k)
      if (bp.bodies[k].parent == i) self(self, static_cast<Index>(k));
    x << "</body>\n";
  };
  body(body, 0);
  x << "</worldbody>\n</mujoco>\n";
  return x.str();
}

/// The sagittal plant in MuJoCo with the plant's servo law applied as
/// generalized forces before every 1 ms step.
class MujocoSagittal {
 public:
  MujocoSagittal(const SagittalHumanoid& simbody, const std::string& path) {
    char err[1000] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    if (m_ == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + err);
    d_ = mj_makeData(m_);
    saved_ = mj_makeData(m_);
    // Start from the Simbody plant's initial posture (its saved State after
    // settling), then settle 1 s here as well.
    const SimTK::Vector& q = simbody.state().getQ();
    d_->qpos[0] = q[2];  // Planar q: pitch, z, x (see PlantCore::setPlanarBase)
    d_->qpos[1] = q[1];
    d_->qpos[2] = q[0];
    for (int i = 0; i < 3; ++i) d_->qpos[3 + i] = q[3 + i];
    const auto& bp = simbody.blueprint();
    for (int i = 0; i < 3; ++i) {
      const ServoGains g = simbody.options().gainsFor(bp.servos[static_cast<std::size_t>(i)].name);
      kp_[i] = g.kp;
      kd_[i] = g.kd;
      effort_[i] = simbody.effortLimits()[i];
      vmax_[i] = bp.servos[static_cast<std::size_t>(i)].limits.velocity;
    }
    target_ = simbody.sagittalOptions().initialAngles;
    for (int k = 0; k < 100; ++k) advance();
    d_->time = 0.0;
    mj_copyData(saved_, m_, d_);
  }
  MujocoSagittal(const MujocoSagittal&) = delete;
  MujocoSagittal& operator=(const MujocoSagittal&) = delete;
  ~MujocoSagittal() {
    mj_deleteData(saved_);
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }

  void reset() { mj_copyData(d_, m_, saved_); }
  void setTargets(const Eigen::Vector3d& t) { target_ = t; }
  /// Force (world, N) at a trunk point (trunk frame, m); zero clears it.
  void setPush(const Eigen::Vector3d& station, const Eigen::Vector3d& force) {
    push_ = force;
    station_ = station;
  }
  void advance() {
    for (int k = 0; k < 10; ++k) {
      for (int i = 0; i < 3; ++i) {
        const double q = d_->qpos[3 + i], u = d_->qvel[3 + i];
        const double uDes = std::clamp(kp_[i] / kd_[i] * (target_[i] - q), -vmax_[i], vmax_[i]);
        d_->qfrc_applied[3 + i] = std::clamp(kd_[i] * (uDes - u), -effort_[i], effort_[i]);
      }
      mju_zero(d_->xfrc_applied, 6 * m_->nbody);
      if (push_.squaredNorm() > 0.0) {
        const int b = 1;  // the trunk, first body after the world
        const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> r(d_->xmat + 9 * b);
        const Eigen::Vector3d origin(d_->xpos[3 * b], d_->xpos[3 * b + 1], d_->xpos[3 * b + 2]);
        const Eigen::Vector3d com(d_->xipos[3 * b], d_->xipos[3 * b + 1], d_->xipos[3 * b + 2]);
        const Eigen::Vector3d arm = origin + r * station_ - com;
        const Eigen::Vector3d torque = arm.cross(push_);
        for (int j = 0; j < 3; ++j) {
          d_->xfrc_applied[6 * b + j] = push_[j];
          d_->xfrc_applied[6 * b + 3 + j] = torque[j];
        }
      }
      mj_step(m_, d_);
    }
  }
  [[nodiscard]] double hipX() const { return d_->qpos[0]; }
  [[nodiscard]] double pitch() const { return d_->qpos[2]; }
  [[nodiscard]] double hipZ() const { return d_->qpos[1]; }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  mjData* saved_ = nullptr;
  double kp_[3]{}, kd_[3]{}, effort_[3]{}, vmax_[3]{};
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero(), push_ = Eigen::Vector3d::Zero(),
                  station_ = Eigen::Vector3d::Zero();
};

/// Scripted stand-up, as in bench_plant.cpp and the plant test.
Eigen::Vector3d standUpTarget(int k, const Eigen::Vector3d& seated) {
  const double t = (k + 1) * 0.01;
  const Eigen::Vector3d lean(-2.0, seated[1], -0.44);
  const double a = std::clamp(t, 0.0, 1.0), s = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
  if (a < 1.0) return (1.0 - a) * seated + a * lean;
  const double pitch = -lean.sum() * (1.0 - s * s);
  const double knee = (1.0 - s) * lean[1], ankle = (1.0 - s) * lean[2];
  return {std::max(-pitch - knee - ankle, -2.0), knee, ankle};
}

template <class Plant, class Policy>
double rtf(Plant& plant, int trials, int n, Policy&& policy) {
  double wall = 0.0;
  for (int t = 0; t < trials; ++t) {
    (void)plant.reset();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
      policy(k, plant);
      (void)plant.advance();
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return trials * n * 0.01 / wall;
}

}  // namespace

int main(int argc, char** argv) try {
  const int trials = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  SagittalHumanoidOptions o;
  o.plant.chair = ChairSeat::fromModel(readUrdf(AEGSBFN_MODEL_DIR "/hoap1/chair.urdf"));
  const RobotModel model = readUrdf(AEGSBFN_MODEL_DIR "/hoap1/hoap1.urdf");
  SagittalHumanoid sim(model, o);
  const std::string path = "bench_mujoco_hoap1_sagittal.xml";
  std::ofstream(path) << mjcf(sim.blueprint(), o);
  const auto l0 = std::chrono::steady_clock::now();
  MujocoSagittal mj(sim, path);
  std::printf("MuJoCo %s: model built and settled in %.1f ms (MJCF written to %s)\n",
              mj_versionString(),
              1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - l0).count(),
              path.c_str());
  const Eigen::Vector3d seated = o.initialAngles;
  const Eigen::Vector3d head(0.0, 0.0, 0.2125);

  const auto hold = [&](int, auto& p) { p.setTargets(seated); };
  const Eigen::VectorXd lo = sim.lowerLimits(), hi = sim.upperLimits();
  const auto walk = [&] {  // the random walk of bench_plant: +-0.02 rad per step within +-0.5
    return [&, rng = std::mt19937_64(1), t = Eigen::Vector3d(seated)](int k, auto& plant) mutable {
      if (k == 0) t = seated;
      std::uniform_real_distribution<double> u(-0.02, 0.02);
      for (int i = 0; i < 3; ++i)
        t[i] =
            std::clamp(std::clamp(t[i] + u(rng), seated[i] - 0.5, seated[i] + 0.5), lo[i], hi[i]);
      (void)plant.setTargets(t);
    };
  };
  const auto stand = [&](int k, auto& p) { p.setTargets(standUpTarget(k, seated)); };

  struct Row {
    const char* name;
    double s, m;
  };
  Row rows[4];
  rows[0] = {"hold",
             rtf(sim, trials, 1000,
                 [&](int k, SagittalHumanoid& p) {
                   (void)k;
                   (void)p.setTargets(seated);
                 }),
             rtf(mj, trials, 1000, hold)};
  {
    auto ws = walk();
    auto wm = walk();
    rows[1] = {"random walk", rtf(sim, trials, 1000, [&](int k, SagittalHumanoid& p) { ws(k, p); }),
               rtf(mj, trials, 1000, [&](int k, MujocoSagittal& p) { wm(k, p); })};
  }
  rows[2] = {"push",
             rtf(sim, trials, 500,
                 [&](int k, SagittalHumanoid& p) {
                   if (k == 100) p.setPush(0, head, Eigen::Vector3d(30, 0, 0));
                   if (k == 130) p.clearPush();
                   (void)p.setTargets(seated);
                 }),
             rtf(mj, trials, 500, [&](int k, MujocoSagittal& p) {
               if (k == 100) p.setPush(head, Eigen::Vector3d(30, 0, 0));
               if (k == 130) p.setPush(head, Eigen::Vector3d::Zero());
               p.setTargets(seated);
             })};
  const SagittalObservation so = sim.observe();
  std::printf(
      "push end (5 s): Simbody hip x %.4f z %.4f pitch %.4f | MuJoCo trunk x %.4f z %.4f pitch "
      "%.4f\n",
      so.hip.x(), so.hip.y(), so.trunkPitch, mj.hipX(), mj.hipZ(), mj.pitch());
  rows[3] = {"scripted stand-up",
             rtf(sim, trials, 500,
                 [&](int k, SagittalHumanoid& p) { (void)p.setTargets(standUpTarget(k, seated)); }),
             rtf(mj, trials, 500, stand)};
  const SagittalObservation st = sim.observe();
  std::printf(
      "stand-up end (5 s): Simbody hip x %.4f z %.4f pitch %.4f | MuJoCo trunk x %.4f z %.4f pitch "
      "%.4f\n",
      st.hip.x(), st.hip.y(), st.trunkPitch, mj.hipX(), mj.hipZ(), mj.pitch());
  for (const Row& r : rows)
    std::printf("%-18s Simbody RTF %7.1f  MuJoCo RTF %7.1f  Simbody/MuJoCo %.2f\n", r.name, r.s,
                r.m, r.s / r.m);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_mujoco: %s\n", e.what());
  return 1;
}
