// aegsbfn/io/growth_serializer.hpp - how each growth policy's mutable state
// and parameters go into a checkpoint.
//
// GrowthCodec<Policy> is the extension point: a specialization names the
// policy (id), lists its parameters as named values (they go into the
// checkpoint header), writes its State field by field, and reads a State back
// with validation, without touching any policy. Specializations exist for
// NoGrowth, AGsbfnGrowth and AeGsbfnGrowth (paper eqs. 10-13); a user policy
// becomes checkpointable by adding one.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"

namespace aegsbfn::io {

/// Primary template: undefined, so a policy without a codec fails to compile
/// at the point where it is saved.
template <class Policy>
struct GrowthCodec;

inline void writeGrowthCounters(ByteWriter& w, const GrowthCounters& c) {
  w.u64(c.allocations);
  w.u64(c.eliminations);
  w.u64(c.refusals);
}

inline GrowthCounters readGrowthCounters(ByteReader& r, std::string_view prefix) {
  GrowthCounters c;
  c.allocations = r.u64(concat(prefix, ".allocations"));
  c.eliminations = r.u64(concat(prefix, ".eliminations"));
  c.refusals = r.u64(concat(prefix, ".refusals"));
  return c;
}

inline void allocationParameters(const AllocationCriterion& a, std::string_view prefix,
                                 std::vector<NamedValue>& out) {
  out.push_back({concat(prefix, ".delta_max"), a.deltaMax});
  out.push_back({concat(prefix, ".a_min"), a.aMin});
}

template <>
struct GrowthCodec<NoGrowth> {
  static constexpr const char* id = "none";
  struct State {
    friend bool operator==(const State&, const State&) = default;
  };
  static void parameters(const NoGrowth&, std::string_view, std::vector<NamedValue>&) {}
  static void write(ByteWriter&, const NoGrowth&) {}
  static State read(ByteReader&, std::string_view) { return {}; }
  static void restore(NoGrowth&, const State&) noexcept {}
};

template <>
struct GrowthCodec<AGsbfnGrowth> {
  static constexpr const char* id = "a-gsbfn";
  using State = AGsbfnGrowth::State;
  static void parameters(const AGsbfnGrowth& g, std::string_view prefix,
                         std::vector<NamedValue>& out) {
    allocationParameters(g.params().allocation, prefix, out);
  }
  static void write(ByteWriter& w, const AGsbfnGrowth& g) {
    writeGrowthCounters(w, g.state().counters);
  }
  static State read(ByteReader& r, std::string_view prefix) {
    State s;
    s.counters = readGrowthCounters(r, prefix);
    return s;
  }
  static void restore(AGsbfnGrowth& g, const State& s) noexcept { g.restore(s); }
};

template <>
struct GrowthCodec<AeGsbfnGrowth> {
  static constexpr const char* id = "ae-gsbfn";
  using State = AeGsbfnGrowth::State;
  static void parameters(const AeGsbfnGrowth& g, std::string_view prefix,
                         std::vector<NamedValue>& out) {
    const auto& p = g.params();
    allocationParameters(p.allocation, prefix, out);
    out.push_back({concat(prefix, ".t_add"), p.tAdd});
    out.push_back({concat(prefix, ".eta"), p.eta});
    out.push_back({concat(prefix, ".xi_max"), p.xiMax});
    out.push_back({concat(prefix, ".t_erase"), p.tErase});
    out.push_back({concat(prefix, ".dt"), g.dt()});
  }
  static void write(ByteWriter& w, const AeGsbfnGrowth& g) {
    w.i64(g.state().stepsSinceElimination);
    writeGrowthCounters(w, g.state().counters);
  }
  static State read(ByteReader& r, std::string_view prefix) {
    State s;
    const std::int64_t at = r.offset();
    s.stepsSinceElimination = r.i64(concat(prefix, ".steps_since_elimination"));
    if (s.stepsSinceElimination < 0)
      r.fail(concat(prefix, ".steps_since_elimination"), at,
             concat("expected >= 0, got ", s.stepsSinceElimination));
    s.counters = readGrowthCounters(r, prefix);
    return s;
  }
  static void restore(AeGsbfnGrowth& g, const State& s) { g.restore(s); }
};

/// A RandomStream state as four u64 words.
inline void writeRandomState(ByteWriter& w, const RandomStream::State& s) {
  for (const auto word : s.words) w.u64(word);
}

/// Reads four words and rejects the all-zero state, which xoshiro256** never leaves.
inline RandomStream::State readRandomState(ByteReader& r, std::string_view field) {
  RandomStream::State s;
  const std::int64_t at = r.offset();
  for (auto& word : s.words) word = r.u64(field);
  if ((s.words[0] | s.words[1] | s.words[2] | s.words[3]) == 0)
    r.fail(field, at, "the all-zero xoshiro256** state is invalid");
  return s;
}

}  // namespace aegsbfn::io
