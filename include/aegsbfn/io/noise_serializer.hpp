// aegsbfn/io/noise_serializer.hpp - how each exploration-noise policy's
// parameters and mutable state go into a checkpoint.
//
// NoiseCodec<Noise> is the extension point, like GrowthCodec: an id, the
// parameters as named values (header), write(State) and a validating
// read() -> State that touches no policy. Specializations: NoNoise,
// WhiteGaussianNoise, ValueScaledNoise (no state) and LowPassNoise (the
// filter value, one double per action dimension).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/no_noise.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"

namespace aegsbfn::io {

/// Primary template: undefined (a policy without a codec cannot be saved).
template <class Noise>
struct NoiseCodec;

/// Shared by the stateless policies.
template <class Noise>
struct StatelessNoiseCodec {
  using State = typename Noise::State;
  static void write(ByteWriter&, const Noise&) {}
  static State read(ByteReader&, std::string_view, Index) { return {}; }
  static std::optional<std::string> firstNonFinite(const Noise&) { return std::nullopt; }
};

template <>
struct NoiseCodec<NoNoise> : StatelessNoiseCodec<NoNoise> {
  static constexpr const char* id = "none";
  static void parameters(const NoNoise&, std::vector<NamedValue>&) {}
};

template <>
struct NoiseCodec<WhiteGaussianNoise> : StatelessNoiseCodec<WhiteGaussianNoise> {
  static constexpr const char* id = "white-gaussian";
  static void parameters(const WhiteGaussianNoise& n, std::vector<NamedValue>& out) {
    out.push_back({"noise.sigma", n.params().sigma});
  }
};

template <>
struct NoiseCodec<ValueScaledNoise> : StatelessNoiseCodec<ValueScaledNoise> {
  static constexpr const char* id = "value-scaled";
  static void parameters(const ValueScaledNoise& n, std::vector<NamedValue>& out) {
    out.push_back({"noise.sigma0", n.params().sigma0});
    out.push_back({"noise.v0", n.params().v0});
    out.push_back({"noise.v1", n.params().v1});
  }
};

template <>
struct NoiseCodec<LowPassNoise> {
  static constexpr const char* id = "low-pass";
  using State = LowPassNoise::State;
  static void parameters(const LowPassNoise& n, std::vector<NamedValue>& out) {
    out.push_back({"noise.sigma", n.params().sigma});
    out.push_back({"noise.tau", n.params().tau});
    out.push_back({"noise.dt", n.dt()});
  }
  static std::optional<std::string> firstNonFinite(const LowPassNoise& n) {
    const auto& f = n.state().filter;
    for (Index j = 0; j < f.size(); ++j)
      if (!std::isfinite(f(j))) return concat("noise.filter[", j, "] = ", f(j));
    return std::nullopt;
  }
  static void write(ByteWriter& w, const LowPassNoise& n) {
    const auto& f = n.state().filter;
    w.u32(std::uint32_t(f.size()));
    for (Index j = 0; j < f.size(); ++j) w.f64(f(j));
  }
  /// @param actionDim the agent's action dimension (the filter has 0 or that many entries).
  static State read(ByteReader& r, std::string_view prefix, Index actionDim) {
    State s;
    const std::int64_t at = r.offset();
    const std::uint32_t n = r.u32(concat(prefix, ".filter_size"));
    if (n != 0 && Index(n) != actionDim)
      r.fail(concat(prefix, ".filter_size"), at,
             concat("expected 0 or the action dimension ", actionDim, ", got ", n));
    r.require(concat(prefix, ".filter"), std::size_t(n) * 8);
    s.filter.resize(n);
    for (std::uint32_t j = 0; j < n; ++j) s.filter(j) = r.finite<double>(concat(prefix, ".filter"));
    return s;
  }
};

/// ValueScaledLowPassNoise's record: LowPassNoise's (id, parameters, filter
/// state), plus the value scaling's parameters when it is on (the trial
/// scale is not recorded: its schedule sets it again).
template <>
struct NoiseCodec<ValueScaledLowPassNoise> {
  using Noise = ValueScaledLowPassNoise;
  using Base = NoiseCodec<LowPassNoise>;
  static constexpr const char* id = Base::id;
  using State = Base::State;
  static void parameters(const Noise& n, std::vector<NamedValue>& out) {
    Base::parameters(n.lowPass(), out);
    if (n.scaled()) {
      out.push_back({"noise.v0", n.params().v0});
      out.push_back({"noise.v1", n.params().v1});
      out.push_back({"noise.min_scale", n.params().minScale});
    }
  }
  static std::optional<std::string> firstNonFinite(const Noise& n) {
    return Base::firstNonFinite(n.lowPass());
  }
  static void write(ByteWriter& w, const Noise& n) { Base::write(w, n.lowPass()); }
  static State read(ByteReader& r, std::string_view prefix, Index actionDim) {
    return Base::read(r, prefix, actionDim);
  }
};

}  // namespace aegsbfn::io
