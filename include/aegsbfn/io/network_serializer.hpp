// aegsbfn/io/network_serializer.hpp - writes and reads one
// GaussianSoftmaxNetwork field by field: its shape matrix M, capacity
// parameters, id counter, refusal count and every unit's centre c_i, output
// weights, eligibility traces, activation trace xi_i (eq. 13), age psi_i and
// id (docs/checkpoints.md, "network record").
//
// writeNetwork() refuses a network with any non-finite parameter (a
// CheckpointError naming the first one) before it writes a byte.
// readNetwork() validates every field and returns a new network; the caller
// swaps it in only when the whole file has been read (strong guarantee).
//
// Thread safety: the network must not be mutated during writeNetwork().
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/checkpoint_error.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn::io {

/// Name of the first non-finite parameter of a network ("actor.unit[3].weights[1] = nan"),
/// or nullopt when every parameter is finite.
template <int StateDim, int OutDim, class Scalar>
[[nodiscard]] std::optional<std::string> firstNonFinite(
    const GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& net, std::string_view name) {
  const Index n = net.units();
  if (net.weightMatrix().allFinite() && net.eligibility().allFinite() &&
      net.activationTrace().allFinite() && net.shape().matrix().allFinite()) {
    bool centresFinite = true;
    for (Index i = 0; i < n && centresFinite; ++i) centresFinite = net.centre(i).allFinite();
    if (centresFinite) return std::nullopt;
  }
  const auto bad = [&](Index i, const char* what, Index k, Scalar v) {
    return concat(name, ".unit[", i, "].", what, "[", k, "] = ", v, " (unit id ", net.unitId(i),
                  ")");
  };
  for (Index r = 0; r < net.stateDim(); ++r)
    for (Index c = 0; c < net.stateDim(); ++c)
      if (!std::isfinite(net.shape().matrix()(r, c)))
        return concat(name, ".shape(", r, ",", c, ") = ", net.shape().matrix()(r, c));
  for (Index i = 0; i < n; ++i) {
    for (Index k = 0; k < net.stateDim(); ++k)
      if (!std::isfinite(net.centre(i)(k))) return bad(i, "centre", k, net.centre(i)(k));
    for (Index k = 0; k < net.outDim(); ++k)
      if (!std::isfinite(net.weights(i)(k))) return bad(i, "weights", k, net.weights(i)(k));
    for (Index k = 0; k < net.outDim(); ++k)
      if (!std::isfinite(net.eligibility()(i, k)))
        return bad(i, "eligibility", k, net.eligibility()(i, k));
    if (!std::isfinite(net.activationTrace()(i)))
      return bad(i, "activation_trace", 0, net.activationTrace()(i));
  }
  return std::nullopt;
}

/// Throws CheckpointError (no offset) naming the first non-finite parameter.
template <class Net>
void requireFiniteNetwork(const Net& net, std::string_view name) {
  if (const auto bad = firstNonFinite(net, name))
    throw CheckpointError("", *bad, CheckpointError::noOffset,
                          "refusing to save a model with a non-finite parameter");
}

/// Appends the network record (see docs/checkpoints.md).
/// @param name used in the refusal message, e.g. "actor".
template <int StateDim, int OutDim, class Scalar>
void writeNetwork(ByteWriter& w, const GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& net,
                  std::string_view name) {
  requireFiniteNetwork(net, name);
  const Index n = net.stateDim();
  w.u32(std::uint32_t(n));
  w.u32(std::uint32_t(net.outDim()));
  w.u8(net.shape().isDiagonal() ? 0 : 1);
  if (net.shape().isDiagonal()) {
    for (Index k = 0; k < n; ++k) w.scalar(net.shape().diagonalEntries()(k));
  } else {
    for (Index c = 0; c < n; ++c)
      for (Index r = 0; r < n; ++r) w.scalar(net.shape().matrix()(r, c));
  }
  w.i64(std::int64_t(net.params().maxUnits));
  w.i64(std::int64_t(net.params().initialCapacity));
  w.u32(std::uint32_t(net.units()));
  w.u64(net.nextUnitId());
  w.u64(net.refusedAllocations());
  for (Index i = 0; i < net.units(); ++i) {
    w.u64(net.unitId(i));
    w.i64(std::int64_t(net.unitAgeSteps()(i)));
    w.scalar(net.activationTrace()(i));
    for (Index k = 0; k < n; ++k) w.scalar(net.centre(i)(k));
    for (Index k = 0; k < net.outDim(); ++k) w.scalar(net.weights(i)(k));
    for (Index k = 0; k < net.outDim(); ++k) w.scalar(net.eligibility()(i, k));
  }
}

/// Reads and validates a network record into a new network.
/// @tparam Net a GaussianSoftmaxNetwork type (its fixed dimensions must match).
/// @param name field prefix for messages, e.g. "actor".
/// @param initialCapacity when given, the new network's initial capacity
///        instead of the record's (which is validated all the same): a
///        reservation of memory that changes no result (agent_checkpoint.hpp
///        loads into an agent that keeps its own).
template <class Net>
[[nodiscard]] Net readNetwork(ByteReader& r, std::string_view name,
                              std::optional<Index> initialCapacity = std::nullopt) {
  using Scalar = typename Net::ScalarType;
  using L = CheckpointLimits;
  const std::string p(name);
  const auto field = [&](std::string_view leaf) { return concat(p, ".", leaf); };

  std::int64_t at = r.offset();
  const std::uint32_t stateDim = r.u32(field("state_dim"));
  if (stateDim == 0 || stateDim > L::maxDimension)
    r.fail(field("state_dim"), at, concat("expected 1..", L::maxDimension, ", got ", stateDim));
  if (Net::StateDimAtCompileTime != Dynamic &&
      stateDim != std::uint32_t(Net::StateDimAtCompileTime))
    r.fail(field("state_dim"), at,
           concat("this network type has state dimension ", Net::StateDimAtCompileTime,
                  ", the file has ", stateDim));
  at = r.offset();
  const std::uint32_t outDim = r.u32(field("out_dim"));
  if (outDim == 0 || outDim > L::maxDimension)
    r.fail(field("out_dim"), at, concat("expected 1..", L::maxDimension, ", got ", outDim));
  if (Net::OutDimAtCompileTime != Dynamic && outDim != std::uint32_t(Net::OutDimAtCompileTime))
    r.fail(field("out_dim"), at,
           concat("this network type has output dimension ", Net::OutDimAtCompileTime,
                  ", the file has ", outDim));
  at = r.offset();
  const std::uint8_t kind = r.u8(field("shape_kind"));
  if (kind > 1)
    r.fail(field("shape_kind"), at, concat("expected 0 (diagonal) or 1 (full), got ", int(kind)));
  const std::size_t shapeCount = kind == 0 ? stateDim : std::size_t(stateDim) * stateDim;
  r.require(field("shape"), shapeCount * sizeof(Scalar));
  at = r.offset();
  std::optional<typename Net::Shape> shape;
  try {
    if (kind == 0) {
      VectorX<Scalar> d(stateDim);
      for (std::uint32_t k = 0; k < stateDim; ++k) {
        const std::int64_t entryAt = r.offset();
        d(k) = r.finite<Scalar>(field("shape"));
        if (!(d(k) > Scalar(0)))
          r.fail(concat(p, ".shape[", k, "]"), entryAt,
                 concat("expected a width entry > 0, got ", d(k)));
      }
      shape.emplace(Net::Shape::diagonal(d));
    } else {
      MatrixX<Scalar> m(stateDim, stateDim);
      for (std::uint32_t c = 0; c < stateDim; ++c)
        for (std::uint32_t row = 0; row < stateDim; ++row)
          m(row, c) = r.finite<Scalar>(field("shape"));
      shape.emplace(Net::Shape::full(m));
    }
  } catch (const std::invalid_argument& e) {
    r.fail(field("shape"), at, e.what());
  }

  typename Net::Params params;
  at = r.offset();
  params.maxUnits = Index(r.i64(field("max_units")));
  if (params.maxUnits <= 0)
    r.fail(field("max_units"), at, concat("expected > 0, got ", params.maxUnits));
  at = r.offset();
  params.initialCapacity = Index(r.i64(field("initial_capacity")));
  const double slots = double(params.initialCapacity) * double(stateDim + outDim);
  if (params.initialCapacity < 0 || params.initialCapacity > Index(L::maxUnits) ||
      slots > double(1 << 28))
    r.fail(field("initial_capacity"), at,
           concat("expected 0..", L::maxUnits, " (and capacity x dims <= 2^28), got ",
                  params.initialCapacity));
  at = r.offset();
  const std::uint32_t units = r.u32(field("units"));
  if (units > L::maxUnits || Index(units) > params.maxUnits)
    r.fail(field("units"), at,
           concat("expected <= max_units = ", params.maxUnits, " (and <= ", L::maxUnits, "), got ",
                  units));
  const std::int64_t nextIdAt = r.offset();
  const std::uint64_t nextId = r.u64(field("next_unit_id"));
  const std::uint64_t refused = r.u64(field("refused_allocations"));
  const std::size_t perUnit =
      16 + sizeof(Scalar) * (1 + std::size_t(stateDim) + 2 * std::size_t(outDim));
  r.require(concat(p, ".units (", units, " records of ", perUnit, " bytes)"),
            std::size_t(units) * perUnit);

  if (initialCapacity) params.initialCapacity = *initialCapacity;
  Net net(std::move(*shape), Index(outDim), params);
  typename Net::StateVector c(stateDim);
  std::vector<std::uint64_t> ids;
  ids.reserve(units);
  for (std::uint32_t i = 0; i < units; ++i) {
    const std::string u = concat(p, ".unit[", i, "]");
    at = r.offset();
    const std::uint64_t id = r.u64(u + ".id");
    if (id >= nextId)
      r.fail(u + ".id", at, concat("expected an id below next_unit_id = ", nextId, ", got ", id));
    ids.push_back(id);
    at = r.offset();
    const std::int64_t age = r.i64(u + ".age_steps");
    if (age < 0) r.fail(u + ".age_steps", at, concat("expected >= 0, got ", age));
    at = r.offset();
    const Scalar xi = r.finite<Scalar>(u + ".activation_trace");
    if (!(xi >= Scalar(0))) r.fail(u + ".activation_trace", at, concat("expected >= 0, got ", xi));
    for (std::uint32_t k = 0; k < stateDim; ++k) c(k) = r.finite<Scalar>(u + ".centre");
    const Index index = *net.addUnit(c);  // units <= maxUnits was checked
    for (std::uint32_t k = 0; k < outDim; ++k)
      net.weights(index)(k) = r.finite<Scalar>(u + ".weights");
    for (std::uint32_t k = 0; k < outDim; ++k)
      net.eligibility()(index, k) = r.finite<Scalar>(u + ".eligibility");
    net.activationTrace()(index) = xi;
    net.unitAgeSteps()(index) = age;
    net.setUnitId(index, id);
  }
  std::vector<std::uint64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  if (const auto dup = std::adjacent_find(sorted.begin(), sorted.end()); dup != sorted.end())
    r.fail(field("unit.id"), nextIdAt, concat("unit id ", *dup, " appears twice"));
  net.restoreCounters(nextId, refused);
  return net;
}

}  // namespace aegsbfn::io
