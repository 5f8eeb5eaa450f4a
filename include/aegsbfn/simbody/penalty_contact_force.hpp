// aegsbfn/simbody/penalty_contact_force.hpp - PenaltyContactForce: contact of
// the robot's collision spheres with the floor (the plane z = 0) and with a
// finite horizontal chair seat, as one Simbody Force::Custom. No paper
// equation. Simbody 3.7 silently ignores sphere-vs-brick contact and its
// HalfSpace is infinite, so the seat (and, being faster than the contact
// tracker, the floor) are handled here (docs/simulation.md, "Simbody 3.7 traps").
//
// Per sphere (centre p, radius r, multiplicity m) and surface at height h:
// depth d = h + r - p_z (floor: h = 0; seat: only when p lies over the seat
// rectangle and d <= seatCaptureDepth). The contact point c = (p_x, p_y, h)
// is taken as a point of the sphere's body; with v its velocity,
// f_n = m k d^1.5 (1 - 1.5 c_d v_z) (Hunt-Crossley, kept if > 0), and the
// friction f_t = -mu f_n step5(min(|v_t|/v_tr, 1)) v_t/|v_t| (Simbody's
// Stribeck curve without a static peak: zero slope at v_t = 0).
//
// Thread safety: immutable after construction.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "aegsbfn/simbody/plant_options.hpp"
#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn {

class PenaltyContactForce : public SimTK::Force::Custom::Implementation {
 public:
  struct Sphere {
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 station;        ///< centre in the body frame, m
    double radius = 0.0;        ///< m
    double multiplicity = 1.0;  ///< scales the force (lumped models)
  };
  enum class Surface { Floor, Seat };
  /// One active contact: which sphere, on what, where, and the force on the robot.
  struct Contact {
    int sphere = -1;
    Surface surface = Surface::Floor;
    SimTK::Vec3 point;  ///< ground frame, m
    SimTK::Vec3 force;  ///< ground frame, N (force on the robot)
  };

  PenaltyContactForce(const SimTK::SimbodyMatterSubsystem& matter, std::vector<Sphere> spheres,
                      const ContactParams& contact, const ChairSeat& seat)
      : matter_(matter), spheres_(std::move(spheres)), p_(contact), seat_(seat) {}

  [[nodiscard]] const std::vector<Sphere>& spheres() const noexcept { return spheres_; }

  /// Calls f(sphereIndex, surface, contactPointInGround, forceInGround,
  /// mobilizedBody, contactPointStationInBody) for each active contact of
  /// State s (needs Stage::Velocity).
  template <class F>
  void forEachContact(const SimTK::State& s, F&& f) const {
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
      const Sphere& sp = spheres_[i];
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(sp.body);
      const SimTK::Vec3 pc = mb.findStationLocationInGround(s, sp.station);
      const double dFloor = sp.radius - pc[2];
      if (dFloor > 0.0) contactAt(s, mb, static_cast<int>(i), Surface::Floor, pc, 0.0, dFloor, f);
      if (seat_.present) {
        const double dSeat = seat_.height + sp.radius - pc[2];
        if (dSeat > 0.0 && dSeat <= p_.seatCaptureDepth && pc[0] >= seat_.xMin &&
            pc[0] <= seat_.xMax && pc[1] >= seat_.yMin && pc[1] <= seat_.yMax)
          contactAt(s, mb, static_cast<int>(i), Surface::Seat, pc, seat_.height, dSeat, f);
      }
    }
  }

  /// Collects the active contacts of State s into out (cleared first).
  void evaluate(const SimTK::State& s, std::vector<Contact>& out) const {
    out.clear();
    forEachContact(s, [&](int i, Surface surf, const SimTK::Vec3& cp, const SimTK::Vec3& force,
                          const SimTK::MobilizedBody&, const SimTK::Vec3&) {
      out.push_back({i, surf, cp, force});
    });
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    forEachContact(s, [&](int, Surface, const SimTK::Vec3&, const SimTK::Vec3& force,
                          const SimTK::MobilizedBody& mb, const SimTK::Vec3& station) {
      mb.applyForceToBodyPoint(s, station, force, bodyForces);
    });
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  /// Simbody's smooth step: 0 at 0, 1 at 1, zero slope at both ends.
  [[nodiscard]] static double step5(double x) noexcept {
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
  }

 private:
  template <class F>
  void contactAt(const SimTK::State& s, const SimTK::MobilizedBody& mb, int i, Surface surf,
                 const SimTK::Vec3& pc, double h, double depth, F& f) const {
    const SimTK::Vec3 cp(pc[0], pc[1], h);
    const SimTK::Vec3 station = mb.findStationAtGroundPoint(s, cp);
    const SimTK::Vec3 v = mb.findStationVelocityInGround(s, station);
    const double m = spheres_[static_cast<std::size_t>(i)].multiplicity;
    const double fn =
        m * p_.stiffness * depth * std::sqrt(depth) * (1.0 - 1.5 * p_.dissipation * v[2]);
    if (!(fn > 0.0)) return;
    SimTK::Vec3 force(0.0, 0.0, fn);
    const double vt = std::hypot(v[0], v[1]);
    if (vt > 0.0) {
      const double ft = p_.friction * fn * step5(std::min(vt / p_.transitionVelocity, 1.0));
      force[0] = -ft * v[0] / vt;
      force[1] = -ft * v[1] / vt;
    }
    f(i, surf, cp, force, mb, station);
  }

  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<Sphere> spheres_;
  ContactParams p_;
  ChairSeat seat_;
};

}  // namespace aegsbfn
