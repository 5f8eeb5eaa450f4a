// aegsbfn/io/monitor_row.hpp - one row of monitor.csv: the statistics of one
// trial, as plain values (so the log layer does not depend on the learner).
//
// The first three columns are Stable-Baselines3 Monitor's (r, l, t); the rest
// are this project's. See monitor_writer.hpp for the file format.
#pragma once

#include <cstdint>

namespace aegsbfn::io {

struct MonitorRow {
  double r = 0.0;                  ///< return of the trial (sum of rewards)
  std::int64_t l = 0;              ///< length of the trial in control steps
  double t = 0.0;                  ///< s since t_start when the trial ended (wall clock)
  std::uint64_t trial = 0;         ///< trial number, 1-based
  bool success = false;            ///< the task's success() at the end of the trial
  std::int64_t actorUnits = 0;     ///< units in the actor network at the end of the trial
  std::int64_t criticUnits = 0;    ///< units in the critic network at the end of the trial
  std::uint64_t allocations = 0;   ///< units allocated during the trial (both networks)
  std::uint64_t eliminations = 0;  ///< units eliminated during the trial (both networks)

  friend bool operator==(const MonitorRow&, const MonitorRow&) = default;
};

/// Equality of everything but the wall-clock column t (for determinism checks).
[[nodiscard]] inline bool sameExceptTime(const MonitorRow& a, const MonitorRow& b) noexcept {
  MonitorRow x = a;
  x.t = b.t;
  return x == b;
}

}  // namespace aegsbfn::io
