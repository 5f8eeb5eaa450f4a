// aegsbfn/simbody/external_push_force.hpp - ExternalPushForce: a force held
// in the State (a discrete variable invalidating Stage::Dynamics) applied at
// a point of one body, for push tests and disturbance experiments. No paper
// equation.
//
// Thread safety: immutable after construction.
#pragma once

#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn {

class ExternalPushForce : public SimTK::Force::Custom::Implementation {
 public:
  struct Push {
    int body = -1;                       ///< MobilizedBodyIndex, -1 = no push
    SimTK::Vec3 station{0.0, 0.0, 0.0};  ///< point of application, body frame, m
    SimTK::Vec3 force{0.0, 0.0, 0.0};    ///< ground frame, N
  };

  ExternalPushForce(const SimTK::GeneralForceSubsystem& forces,
                    const SimTK::SimbodyMatterSubsystem& matter)
      : forces_(forces), matter_(matter) {}

  [[nodiscard]] const Push& push(const SimTK::State& s) const {
    return SimTK::Value<Push>::downcast(forces_.getDiscreteVariable(s, index_));
  }
  [[nodiscard]] Push& updPush(SimTK::State& s) const {
    return SimTK::Value<Push>::updDowncast(forces_.updDiscreteVariable(s, index_));
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const Push& p = push(s);
    if (p.body < 0) return;
    matter_.getMobilizedBody(SimTK::MobilizedBodyIndex(p.body))
        .applyForceToBodyPoint(s, p.station, p.force, bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
  void realizeTopology(SimTK::State& s) const override {
    index_ =
        forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics, new SimTK::Value<Push>(Push{}));
  }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  mutable SimTK::DiscreteVariableIndex index_;
};

}  // namespace aegsbfn
