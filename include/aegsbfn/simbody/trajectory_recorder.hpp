// aegsbfn/simbody/trajectory_recorder.hpp - TrajectoryRecorder: samples a
// plant after control steps and writes the run as CSV (time, base pose,
// joint angles, contact flags), for replay, plots and comparisons with other
// simulators. No paper equation.
//
// Columns: t, base_x, base_y, base_z (m), base_roll, base_pitch, base_yaw
// (rad, URDF roll-pitch-yaw of the root body), one column per joint (rad,
// named after the joint), then floor_<body> and seat_<body> (0/1) per body.
//
// Thread safety: one thread per object.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/simbody/plant_core.hpp"

namespace aegsbfn {

class TrajectoryRecorder {
 public:
  /// @param plant the plant whose layout (joints, bodies) defines the columns
  /// @param reserveRows rows to reserve (e.g. trial length / control step)
  explicit TrajectoryRecorder(const PlantCore& plant, std::size_t reserveRows = 0) {
    header_ = {"t", "base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw"};
    for (const auto& n : plant.jointNames()) header_.push_back(n);
    for (const auto& b : plant.blueprint().bodies) header_.push_back("floor_" + b.name);
    for (const auto& b : plant.blueprint().bodies) header_.push_back("seat_" + b.name);
    rows_.reserve(reserveRows);
  }

  /// Appends the plant's current instant.
  void record(const PlantCore& plant) {
    std::vector<double> row;
    row.reserve(header_.size());
    row.push_back(plant.time());
    const Eigen::Matrix<double, 6, 1> base = plant.basePose();
    for (Index i = 0; i < 6; ++i) row.push_back(base[i]);
    plant.jointAngles(angles_);
    for (Index i = 0; i < angles_.size(); ++i) row.push_back(angles_[i]);
    plant.contactFlags(flags_);
    for (const bool f : flags_.floor) row.push_back(f ? 1.0 : 0.0);
    for (const bool f : flags_.seat) row.push_back(f ? 1.0 : 0.0);
    if (row.size() != header_.size())
      throwInvalidArgument("TrajectoryRecorder::record", "expected a plant with ", header_.size(),
                           " columns, got ", row.size());
    rows_.push_back(std::move(row));
  }

  void clear() noexcept { rows_.clear(); }
  [[nodiscard]] const std::vector<std::string>& header() const noexcept { return header_; }
  [[nodiscard]] const std::vector<std::vector<double>>& rows() const noexcept { return rows_; }

  /// Writes the CSV (full double precision). Throws std::runtime_error naming
  /// the path if the file cannot be written.
  void writeCsv(const std::string& path) const {
    std::ofstream out(path);
    if (!out)
      throw std::runtime_error(concat("TrajectoryRecorder: cannot open '", path, "' for writing"));
    out.precision(17);
    for (std::size_t i = 0; i < header_.size(); ++i) out << (i ? "," : "") << header_[i];
    out << '\n';
    for (const auto& r : rows_) {
      for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
      out << '\n';
    }
    out.flush();
    if (!out) throw std::runtime_error(concat("TrajectoryRecorder: writing '", path, "' failed"));
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<double>> rows_;
  Eigen::VectorXd angles_;
  ContactFlags flags_;
};

}  // namespace aegsbfn
