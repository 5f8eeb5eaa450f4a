// trajectory.hpp - Trajectory, one recorded trial read from a trajectory CSV
// (a header row with a time column, `time` or `t`, in seconds, then one row
// per recorded step; other columns are named after what they hold: base
// pose, joint angles in rad, chest_height in m, contact flags). This reads
// the files of aegsbfn::TrajectoryRecorder (t, base_x..base_yaw, one column
// per joint, floor_<body>, seat_<body>) as well as files that carry a
// chest_height column. No paper equation;
// the input of the chest-height (Figs. 10-11) and stick-figure (Fig. 7)
// plots.
//
// Columns are looked up by exact name first; failing that, by suffix
// "_<name>" (so "hip_pitch" finds "r_hip_pitch" in a file with URDF joint
// names; when several columns match, the first in file order is used, i.e.
// the right leg in the HOAP order). Unknown columns are ignored.
//
// Thread safety: immutable after construction.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "csv_table.hpp"

namespace aegsbfn::tools {

class Trajectory {
 public:
  /// Reads a trajectory CSV. Throws std::runtime_error naming the file and
  /// line when it is malformed, has no `time` (or `t`) column, or time
  /// decreases.
  explicit Trajectory(const std::string& path) : table_(CsvTable::read(path)) {
    time_ = table_.numbers(table_.hasColumn("time") || !table_.hasColumn("t") ? "time" : "t");
    for (std::size_t i = 1; i < time_.size(); ++i)
      if (time_[i] < time_[i - 1])
        throw std::runtime_error(concat(path, ":", table_.lineOf(i),
                                        ": column 'time': expected a value >= ", time_[i - 1],
                                        ", got ", time_[i]));
  }

  [[nodiscard]] const std::string& path() const noexcept { return table_.source(); }
  [[nodiscard]] std::size_t rows() const noexcept { return time_.size(); }
  [[nodiscard]] const std::vector<double>& time() const noexcept { return time_; }

  /// The column actually used for name (see the file comment), or none.
  [[nodiscard]] std::optional<std::string> resolve(std::string_view name) const {
    if (table_.hasColumn(name)) return std::string(name);
    const std::string suffix = concat("_", name);
    for (const auto& h : table_.header())
      if (h.size() > suffix.size() &&
          h.compare(h.size() - suffix.size(), suffix.size(), suffix) == 0)
        return h;
    return std::nullopt;
  }
  /// The first of several candidate names that resolves, or none.
  [[nodiscard]] std::optional<std::string> resolveAny(const std::vector<std::string>& names) const {
    for (const auto& n : names)
      if (auto r = resolve(n)) return r;
    return std::nullopt;
  }

  /// A numeric column; throws std::runtime_error naming the file when the
  /// column is missing and file:line for a bad value.
  [[nodiscard]] std::vector<double> column(std::string_view name) const {
    const auto r = resolve(name);
    if (!r)
      throw std::runtime_error(
          concat(path(), ": expected a column '", name, "' (or '*_", name, "'), not found"));
    return table_.numbers(*r);
  }

  /// Chest height per row, m: the chest_height column when there is one, else
  /// the point at (chestX, chestZ) in the base frame (defaults: the HOAP-1
  /// chest_imu frame, 0.027 m behind and 0.114 m above the pelvis) from
  /// base_z and base_pitch (rotation about +y). Throws std::runtime_error
  /// naming the file when neither is available.
  [[nodiscard]] std::vector<double> chestHeight(double chestX = -0.027,
                                                double chestZ = 0.114) const {
    if (table_.hasColumn("chest_height")) return table_.numbers("chest_height");
    if (!table_.hasColumn("base_z") || !table_.hasColumn("base_pitch"))
      throw std::runtime_error(concat(path(),
                                      ": expected a column 'chest_height', or 'base_z' "
                                      "and 'base_pitch' to compute it; not found"));
    std::vector<double> h = table_.numbers("base_z");
    const std::vector<double> p = table_.numbers("base_pitch");
    for (std::size_t i = 0; i < h.size(); ++i)
      h[i] += -chestX * std::sin(p[i]) + chestZ * std::cos(p[i]);
    return h;
  }

  /// Index of the row whose time is nearest to t (the earlier on a tie).
  [[nodiscard]] std::size_t rowAt(double t) const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < time_.size(); ++i)
      if (std::abs(time_[i] - t) < std::abs(time_[best] - t)) best = i;
    return best;
  }

 private:
  CsvTable table_;
  std::vector<double> time_;
};

}  // namespace aegsbfn::tools
