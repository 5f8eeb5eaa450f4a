// The HOAP-1 legs built from models/hoap1/hoap1.urdf (through the Simbody-side
// reader) must be the same chains as the ones built from the published numbers.
#include <catch2/catch.hpp>

#include <string>

#include "aegsbfn/kinematics/hoap1_legs.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"
#include "kinematics_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;

TEST_CASE("HOAP-1 legs from the URDF match the direct factory", "[kinematics][hoap1][urdf]") {
  const RobotModel model = readUrdf(std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf");
  RandomStream rng(aegsbfn::test::testSeed(641));
  for (LegSide side : {LegSide::Left, LegSide::Right}) {
    const std::string p = side == LegSide::Left ? "l_" : "r_";
    for (LegDirection dir : {LegDirection::PelvisToFoot, LegDirection::FootToPelvis}) {
      INFO("side " << p << " direction " << int(dir));
      const auto direct = hoap1LegChain(side, dir);
      // Two ways through the model: the foot link plus the sole offset, and
      // the frame-only sole link (its fixed joint folds into the tip).
      const auto viaFoot = hoap1LegChainFromModel(model, "base_link", p + "foot_link", dir);
      const bool down = dir == LegDirection::PelvisToFoot;
      const auto viaSole = down ? SerialChain<6>::fromModel(model, "base_link", p + "sole")
                                : SerialChain<6>::fromModel(model, p + "sole", "base_link");
      for (const auto* chain : {&viaFoot, &viaSole}) {
        for (int i = 0; i < 6; ++i) {
          const auto& a = chain->joints()[static_cast<std::size_t>(i)];
          const auto& b = direct.joints()[static_cast<std::size_t>(i)];
          CHECK(a.name == b.name);
          CHECK((a.axis - b.axis).norm() < 1e-12);
          // The URDF stores limits rounded to 1e-6 rad.
          CHECK(a.lower == Approx(b.lower).margin(1e-6));
          CHECK(a.upper == Approx(b.upper).margin(1e-6));
        }
        auto wa = chain->makeWorkspace();
        auto wb = direct.makeWorkspace();
        for (int trial = 0; trial < 50; ++trial) {
          const Vector<double, 6> q = aegsbfn::test::randomAngles(direct, rng);
          const Eigen::Matrix4d ta = chain->forwardKinematics(q, wa).matrix();
          const Eigen::Matrix4d tb = direct.forwardKinematics(q, wb).matrix();
          CHECK((ta - tb).norm() < 1e-12);
        }
      }
    }
  }
}
