// aegsbfn/io/network_checkpoint.hpp - a checkpoint file holding one
// GaussianSoftmaxNetwork (algorithm id "gsbfn-network"; section "NETW").
//
// Typical use:
//   io::saveNetworkCheckpoint("critic.aegc", net);        // atomic, durable
//   io::loadNetworkCheckpoint("critic.aegc", net);        // all or nothing
// Saving refuses a network with a non-finite parameter (CheckpointError
// naming it) before any file is created. Loading checks the whole file
// (CRC, version, every field) into a new network and only then replaces the
// target, so on any error the target is unchanged.
//
// Thread safety: as for the network (no concurrent mutation while saving).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/io/file_system.hpp"
#include "aegsbfn/io/network_serializer.hpp"
#include "aegsbfn/io/number_text.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn::io {

inline constexpr const char* networkAlgorithmId = "gsbfn-network";

/// Training counters stored with a checkpoint. wallSeconds goes into the
/// info block (outside the deterministic core); NaN omits it.
struct TrainingCounters {
  std::uint64_t trials = 0;
  std::uint64_t steps = 0;
  double wallSeconds = std::numeric_limits<double>::quiet_NaN();
};

namespace detail {
inline void addCounterInfo(Checkpoint& c, const TrainingCounters& counters) {
  c.info = systemInfo();
  if (std::isfinite(counters.wallSeconds))
    c.info.emplace_back("wall_seconds", formatNumber(counters.wallSeconds));
}

template <class Scalar>
void checkScalar(const Checkpoint& c) {
  if (c.header.scalar != scalarCodeOf<Scalar>)
    throw CheckpointError(
        c.source, "header.scalar_type", 38,
        concat("the file holds ", scalarName(c.header.scalar), " parameters, this model uses ",
               scalarName(scalarCodeOf<Scalar>)));
}

inline void checkAlgorithm(const Checkpoint& c, std::string_view expected) {
  if (c.header.algorithm != expected)
    throw CheckpointError(c.source, "header.algorithm", 40,
                          concat("expected '", expected, "', got '", c.header.algorithm, "'"));
}
}  // namespace detail

/// The bytes of a network checkpoint (throws CheckpointError on a non-finite parameter).
template <int StateDim, int OutDim, class Scalar>
[[nodiscard]] std::vector<std::uint8_t> encodeNetworkCheckpoint(
    const GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& net,
    const TrainingCounters& counters = {}) {
  ByteWriter w;
  writeNetwork(w, net, "network");
  Checkpoint c;
  c.header.scalar = scalarCodeOf<Scalar>;
  c.header.scalarSize = sizeof(Scalar);
  c.header.algorithm = networkAlgorithmId;
  c.header.stateDim = std::uint32_t(net.stateDim());
  c.header.actionDim = std::uint32_t(net.outDim());
  c.header.unitsPerNetwork = {std::uint32_t(net.units())};
  c.header.hyperParameters = {{"network.max_units", double(net.params().maxUnits)},
                              {"network.initial_capacity", double(net.params().initialCapacity)}};
  c.header.trials = counters.trials;
  c.header.steps = counters.steps;
  c.sections.push_back({sectionTag("NETW"), w.take(), 0});
  detail::addCounterInfo(c, counters);
  return encodeCheckpoint(c);
}

/// Decodes and validates a network checkpoint into a new network.
/// @tparam Net the GaussianSoftmaxNetwork type to build.
template <class Net>
[[nodiscard]] Net decodeNetworkCheckpoint(std::span<const std::uint8_t> bytes,
                                          const std::string& source) {
  const Checkpoint c = decodeCheckpoint(bytes, source);
  detail::checkAlgorithm(c, networkAlgorithmId);
  detail::checkScalar<typename Net::ScalarType>(c);
  if (c.header.unitsPerNetwork.size() != 1)
    throw CheckpointError(source, "header.network_count", CheckpointError::noOffset,
                          concat("expected 1 network, got ", c.header.unitsPerNetwork.size()));
  const CheckpointSection& s = c.section("NETW");
  ByteReader r = s.reader(source);
  Net net = readNetwork<Net>(r, "network");
  r.expectEnd("network");
  if (std::uint32_t(net.units()) != c.header.unitsPerNetwork[0] ||
      std::uint32_t(net.stateDim()) != c.header.stateDim ||
      std::uint32_t(net.outDim()) != c.header.actionDim)
    throw CheckpointError(
        source, "header.units", CheckpointError::noOffset,
        concat("header says ", c.header.stateDim, " -> ", c.header.actionDim, " with ",
               c.header.unitsPerNetwork[0], " units, the network record has ", net.stateDim(),
               " -> ", net.outDim(), " with ", net.units()));
  return net;
}

/// Writes a network checkpoint atomically; the previous file stays if anything fails.
template <int StateDim, int OutDim, class Scalar>
void saveNetworkCheckpoint(const std::filesystem::path& path,
                           const GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& net,
                           const TrainingCounters& counters = {},
                           FileSystem& fs = posixFileSystem()) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encodeNetworkCheckpoint(net, counters);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path.string(), e.field(), e.offset(), e.problem());
  }
  writeFileAtomically(path, bytes, fs);
}

/// Loads a network checkpoint into target (strong guarantee).
template <int StateDim, int OutDim, class Scalar>
void loadNetworkCheckpoint(const std::filesystem::path& path,
                           GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& target,
                           FileSystem& fs = posixFileSystem()) {
  using Net = GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>;
  const std::vector<std::uint8_t> bytes = readFileBytes(path, fs);
  Net loaded = decodeNetworkCheckpoint<Net>(bytes, path.string());
  target = std::move(loaded);
}

}  // namespace aegsbfn::io
