// aegsbfn/io/agent_checkpoint.hpp - checkpoints of a whole ActorCritic agent
// (paper eqs. 1-13): both networks with every unit's state, both growth
// policies' state, the noise policy's state, the agent's random stream, its
// counters, and its hyper-parameters (docs/checkpoints.md, "agent file").
//
//   io::saveAgentCheckpoint("run/ckpt.aegc", agent, wallSeconds);
//   Agent fresh = makeAgent(config);                // same Params and policies
//   io::loadAgentCheckpoint("run/ckpt.aegc", fresh);
//   train(fresh, task, {.trials = n, .seed = seed});  // continues exactly
//
// Header: algorithm "actor-critic/<actor growth>+<critic growth>/<noise>",
// state and action dimensions, units per network (actor, critic), every
// hyper-parameter by name, trials and steps, the "agent" random stream.
// Sections: ACTN and CRTN (network records), AGRW and CGRW (growth states),
// NOIS (noise state), AGNT (skipped-update count).
//
// Saving is done between trials only (the agent's trial-local state - the
// current state, V(s(t)), the workspaces - is not stored; train() saves at
// trial ends) and is refused, before any file is touched, when a parameter
// is not finite. Loading requires a target built with the same
// hyper-parameters (checked one by one; a difference is an error naming
// it), decodes and validates everything first, and then replaces the
// target's state with operations that cannot fail (strong guarantee).
// After loading, the next trial starts with beginTrial() as usual.
//
// Thread safety: the agent must not be used elsewhere during save or load.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/io/file_system.hpp"
#include "aegsbfn/io/growth_serializer.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "aegsbfn/io/network_serializer.hpp"
#include "aegsbfn/io/noise_serializer.hpp"
#include "aegsbfn/io/number_text.hpp"
#include "aegsbfn/learning/actor_critic.hpp"

namespace aegsbfn::io {

/// "actor-critic/<actor growth>+<critic growth>/<noise>".
template <int S, int A, class AG, class CG, class N, class Scalar>
[[nodiscard]] std::string agentAlgorithmId(const ActorCritic<S, A, AG, CG, N, Scalar>&) {
  return concat("actor-critic/", GrowthCodec<AG>::id, "+", GrowthCodec<CG>::id, "/",
                NoiseCodec<N>::id);
}

/// Every hyper-parameter of the agent, by name, in a fixed order.
template <int S, int A, class AG, class CG, class N, class Scalar>
[[nodiscard]] std::vector<NamedValue> agentHyperParameters(
    const ActorCritic<S, A, AG, CG, N, Scalar>& agent) {
  const auto& p = agent.params();
  std::vector<NamedValue> out{{"gamma", p.critic.gamma},
                              {"alpha", p.actor.alpha},
                              {"beta", p.critic.beta},
                              {"lambda", p.critic.lambda},
                              {"dt", p.dt}};
  for (std::size_t j = 0; j < p.actor.uMax.size(); ++j)
    out.push_back({concat("u_max[", j, "]"), p.actor.uMax[j]});
  out.push_back(
      {"trace_order", p.critic.traceOrder == TraceUpdateOrder::AfterValueUpdate ? 0.0 : 1.0});
  out.push_back({"actor_network.max_units", double(agent.actorNetwork().params().maxUnits)});
  out.push_back(
      {"actor_network.initial_capacity", double(agent.actorNetwork().params().initialCapacity)});
  out.push_back({"critic_network.max_units", double(agent.criticNetwork().params().maxUnits)});
  out.push_back(
      {"critic_network.initial_capacity", double(agent.criticNetwork().params().initialCapacity)});
  GrowthCodec<AG>::parameters(agent.actorGrowth(), "actor_growth", out);
  GrowthCodec<CG>::parameters(agent.criticGrowth(), "critic_growth", out);
  NoiseCodec<N>::parameters(agent.noise(), out);
  return out;
}

/// The bytes of an agent checkpoint. Throws CheckpointError (nothing written)
/// inside a trial or when a parameter is not finite.
/// @param wallSeconds training wall time, s, stored in the info block (NaN: omitted).
template <int S, int A, class AG, class CG, class N, class Scalar>
[[nodiscard]] std::vector<std::uint8_t> encodeAgentCheckpoint(
    const ActorCritic<S, A, AG, CG, N, Scalar>& agent,
    double wallSeconds = std::numeric_limits<double>::quiet_NaN()) {
  if (agent.inTrial())
    throw CheckpointError("", "agent", CheckpointError::noOffset,
                          "the agent is inside a trial; save between trials (after the step "
                          "that ended one), where the checkpoint holds all of its state");
  if (const auto bad = NoiseCodec<N>::firstNonFinite(agent.noise()))
    throw CheckpointError("", *bad, CheckpointError::noOffset,
                          "refusing to save a model with a non-finite parameter");
  Checkpoint c;
  ByteWriter actor, critic, actorGrowth, criticGrowth, noise, counters;
  writeNetwork(actor, agent.actorNetwork(), "actor");
  writeNetwork(critic, agent.criticNetwork(), "critic");
  GrowthCodec<AG>::write(actorGrowth, agent.actorGrowth());
  GrowthCodec<CG>::write(criticGrowth, agent.criticGrowth());
  NoiseCodec<N>::write(noise, agent.noise());
  counters.u64(agent.counters().skippedUpdates);

  c.header.scalar = scalarCodeOf<Scalar>;
  c.header.scalarSize = sizeof(Scalar);
  c.header.algorithm = agentAlgorithmId(agent);
  c.header.stateDim = std::uint32_t(agent.stateDim());
  c.header.actionDim = std::uint32_t(agent.actionDim());
  c.header.unitsPerNetwork = {std::uint32_t(agent.actorNetwork().units()),
                              std::uint32_t(agent.criticNetwork().units())};
  c.header.hyperParameters = agentHyperParameters(agent);
  c.header.trials = agent.counters().trials;
  c.header.steps = agent.counters().steps;
  c.header.randomStreams = {{"agent", agent.rng().state()}};
  c.sections.push_back({sectionTag("ACTN"), actor.take(), 0});
  c.sections.push_back({sectionTag("CRTN"), critic.take(), 0});
  c.sections.push_back({sectionTag("AGRW"), actorGrowth.take(), 0});
  c.sections.push_back({sectionTag("CGRW"), criticGrowth.take(), 0});
  c.sections.push_back({sectionTag("NOIS"), noise.take(), 0});
  c.sections.push_back({sectionTag("AGNT"), counters.take(), 0});
  detail::addCounterInfo(c, {c.header.trials, c.header.steps, wallSeconds});
  return encodeCheckpoint(c);
}

namespace detail {
/// A network's initial capacity only reserves memory: it changes neither the
/// units nor any result, so a file written with another one loads, and the
/// target keeps its own (the file's value is still range-checked).
inline bool isReservation(const std::string& hyperParameter) {
  const std::string suffix = "_network.initial_capacity";
  return hyperParameter.size() > suffix.size() &&
         hyperParameter.compare(hyperParameter.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace detail

/// Decodes an agent checkpoint into target (strong guarantee: on any
/// CheckpointError the target is unchanged). Every hyper-parameter must be
/// the target's but the networks' initial capacities (detail::isReservation).
template <int S, int A, class AG, class CG, class N, class Scalar>
void decodeAgentCheckpoint(std::span<const std::uint8_t> bytes, const std::string& source,
                           ActorCritic<S, A, AG, CG, N, Scalar>& target) {
  using Agent = ActorCritic<S, A, AG, CG, N, Scalar>;
  const Checkpoint c = decodeCheckpoint(bytes, source);
  const auto fail = [&](const std::string& field, const std::string& problem) {
    throw CheckpointError(source, field, CheckpointError::noOffset, problem);
  };
  detail::checkAlgorithm(c, agentAlgorithmId(target));
  detail::checkScalar<Scalar>(c);
  if (c.header.stateDim != std::uint32_t(target.stateDim()) ||
      c.header.actionDim != std::uint32_t(target.actionDim()))
    fail("header.state_dim",
         concat("the file's agent maps ", c.header.stateDim, " -> ", c.header.actionDim,
                ", the target maps ", target.stateDim(), " -> ", target.actionDim()));
  if (c.header.unitsPerNetwork.size() != 2)
    fail("header.network_count",
         concat("expected 2 networks, got ", c.header.unitsPerNetwork.size()));

  const std::vector<NamedValue> want = agentHyperParameters(target);
  const auto& have = c.header.hyperParameters;
  for (std::size_t k = 0; k < std::max(want.size(), have.size()); ++k) {
    if (k >= have.size())
      fail(concat("header.hyper_parameter '", want[k].name, "'"), "missing in the file");
    if (k >= want.size())
      fail(concat("header.hyper_parameter '", have[k].name, "'"),
           "the target agent has no such parameter");
    if (have[k].name != want[k].name)
      fail(concat("header.hyper_parameter[", k, "]"),
           concat("the file has '", have[k].name, "', the target has '", want[k].name, "'"));
    if (have[k].value != want[k].value && !detail::isReservation(have[k].name))
      fail(concat("header.hyper_parameter '", have[k].name, "'"),
           concat("the file has ", formatNumber(have[k].value), ", the target agent has ",
                  formatNumber(want[k].value),
                  " (build the agent with the checkpoint's parameters)"));
  }
  if (c.header.randomStreams.size() != 1 || c.header.randomStreams[0].name != "agent")
    fail("header.random_streams", "expected exactly one stream named 'agent'");

  // The networks are rebuilt with the target's initial capacity (see
  // isReservation): the file's is validated, then not used.
  ByteReader ra = c.section("ACTN").reader(source);
  typename Agent::ActorNetwork actor = readNetwork<typename Agent::ActorNetwork>(
      ra, "actor", target.actorNetwork().params().initialCapacity);
  ra.expectEnd("actor");
  ByteReader rc = c.section("CRTN").reader(source);
  typename Agent::CriticNetwork critic = readNetwork<typename Agent::CriticNetwork>(
      rc, "critic", target.criticNetwork().params().initialCapacity);
  rc.expectEnd("critic");
  if (actor.stateDim() != target.stateDim() || actor.outDim() != target.actionDim() ||
      critic.stateDim() != target.stateDim())
    fail("actor.state_dim", concat("network records map ", actor.stateDim(), " -> ", actor.outDim(),
                                   " and ", critic.stateDim(), " -> 1; the agent maps ",
                                   target.stateDim(), " -> ", target.actionDim()));
  if (std::uint32_t(actor.units()) != c.header.unitsPerNetwork[0] ||
      std::uint32_t(critic.units()) != c.header.unitsPerNetwork[1])
    fail("header.units",
         concat("header says ", c.header.unitsPerNetwork[0], " and ", c.header.unitsPerNetwork[1],
                " units, the records hold ", actor.units(), " and ", critic.units()));
  // The records carry their own unit caps; they must be the target's (the
  // header's copies were compared above), or a load would silently change
  // the agent's configuration. The initial capacity is the target's already.
  const auto checkCapacity = [&](const auto& loaded, const auto& current, const char* name) {
    if (loaded.params().maxUnits != current.params().maxUnits)
      fail(concat(name, ".params"),
           concat("the record has max_units ", loaded.params().maxUnits, "; the target has ",
                  current.params().maxUnits));
  };
  checkCapacity(actor, target.actorNetwork(), "actor");
  checkCapacity(critic, target.criticNetwork(), "critic");
  ByteReader rag = c.section("AGRW").reader(source);
  const auto actorGrowth = GrowthCodec<AG>::read(rag, "actor_growth");
  rag.expectEnd("actor_growth");
  ByteReader rcg = c.section("CGRW").reader(source);
  const auto criticGrowth = GrowthCodec<CG>::read(rcg, "critic_growth");
  rcg.expectEnd("critic_growth");
  ByteReader rn = c.section("NOIS").reader(source);
  const auto noise = NoiseCodec<N>::read(rn, "noise", target.actionDim());
  rn.expectEnd("noise");
  ByteReader rk = c.section("AGNT").reader(source);
  ActorCriticCounters counters;
  counters.skippedUpdates = rk.u64("agent.skipped_updates");
  rk.expectEnd("agent");
  counters.trials = c.header.trials;
  counters.steps = c.header.steps;
  if (counters.skippedUpdates > counters.steps)
    fail("agent.skipped_updates", concat("more skipped updates (", counters.skippedUpdates,
                                         ") than steps (", counters.steps, ")"));

  // Everything is validated; from here on nothing can fail except the noise
  // state's copy (an allocation), which therefore goes first.
  typename NoiseCodec<N>::State noiseCopy = noise;
  target.noise().restore(noiseCopy);
  target.actorNetwork() = std::move(actor);
  target.criticNetwork() = std::move(critic);
  GrowthCodec<AG>::restore(target.actorGrowth(), actorGrowth);
  GrowthCodec<CG>::restore(target.criticGrowth(), criticGrowth);
  target.rng().setState(c.header.randomStreams[0].state);
  target.restoreCounters(counters);
}

/// Saves an agent checkpoint atomically; on any error the previous file stays.
template <int S, int A, class AG, class CG, class N, class Scalar>
void saveAgentCheckpoint(const std::filesystem::path& path,
                         const ActorCritic<S, A, AG, CG, N, Scalar>& agent,
                         double wallSeconds = std::numeric_limits<double>::quiet_NaN(),
                         FileSystem& fs = posixFileSystem()) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encodeAgentCheckpoint(agent, wallSeconds);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path.string(), e.field(), e.offset(), e.problem());
  }
  writeFileAtomically(path, bytes, fs);
}

/// Loads an agent checkpoint into target (strong guarantee).
template <int S, int A, class AG, class CG, class N, class Scalar>
void loadAgentCheckpoint(const std::filesystem::path& path,
                         ActorCritic<S, A, AG, CG, N, Scalar>& target,
                         FileSystem& fs = posixFileSystem()) {
  const std::vector<std::uint8_t> bytes = readFileBytes(path, fs);
  decodeAgentCheckpoint(bytes, path.string(), target);
}

}  // namespace aegsbfn::io
