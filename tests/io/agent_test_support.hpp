// agent_test_support.hpp - a small AE-GSBFN actor-critic on MinimalTask for
// the agent checkpoint and resume tests (dt = 0.05 s as the task's).
#pragma once

#include <cstdint>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/io/monitor_row.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/learning/train.hpp"

namespace aegsbfn::test {

using TestAgent = ActorCritic<2, 1, AeGsbfnGrowth, AeGsbfnGrowth, LowPassNoise, double>;

inline TestAgent makeTestAgent(std::uint64_t seed, double gamma = 0.95,
                               GaussianSoftmaxNetworkParams network = {}) {
  ActorCriticParams p;
  p.critic.gamma = gamma;
  p.dt = 0.05;
  p.actor.uMax = {2.0};
  AeGsbfnGrowth::Params g;
  g.tAdd = 0.5;
  g.tErase = 1.0;
  g.xiMax = 3.0;
  g.allocation.deltaMax = 0.05;
  g.allocation.aMin = 0.5;
  LowPassNoise::Params n;
  n.tau = 0.2;
  n.sigma = 0.8;
  using ActorNet = TestAgent::ActorNetwork;
  using CriticNet = TestAgent::CriticNetwork;
  return TestAgent(p, ActorNet(ActorNet::Shape::uniform(2, 4.0), 1, network),
                   CriticNet(CriticNet::Shape::uniform(2, 4.0), 1, network), g, g, n,
                   RandomStream(seed));
}

/// The monitor row of a trial (t = 0: wall time is not compared).
inline io::MonitorRow monitorRow(const TrialStats& s) {
  io::MonitorRow r;
  r.r = s.trialReturn;
  r.l = std::int64_t(s.length);
  r.trial = s.trial + 1;
  r.success = s.success.value_or(false);
  r.actorUnits = std::int64_t(s.actorUnits);
  r.criticUnits = std::int64_t(s.criticUnits);
  r.allocations = s.allocations;
  r.eliminations = s.eliminations;
  return r;
}

}  // namespace aegsbfn::test
