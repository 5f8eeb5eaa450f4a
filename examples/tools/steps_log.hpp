// steps_log.hpp - StepsLog, one logged stamping trial read from the
// `steps-trial-NNNNN.csv` that aegsbfn-stamping writes (docs/stamping.md):
// per control step t (s), the lateral waist position p and its template
// value p_ideal (m), the right hip roll measured and ideal (rad) and the idle
// foot's clearance (m). Other columns (trunk_roll, reward, ...) are ignored.
// No paper equation; the input of the figures of the paper's Figs. 15-16.
//
// Every column used is read when the file is, so a file with a missing
// column, a bad value, no data row or a time that does not increase fails
// before any figure is drawn, with a std::runtime_error naming the file (and
// line).
//
// Thread safety: immutable after construction.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "csv_table.hpp"

namespace aegsbfn::tools {

class StepsLog {
 public:
  /// Reads a steps CSV; throws std::runtime_error naming the file and line.
  explicit StepsLog(const std::string& path) : table_(CsvTable::read(path)) {
    if (table_.rows() == 0) throw std::runtime_error(concat(path, ": no data rows"));
    t_ = table_.numbers("t");
    p_ = table_.numbers("p");
    pIdeal_ = table_.numbers("p_ideal");
    hipRoll_ = table_.numbers("r_hip_roll");
    hipRollIdeal_ = table_.numbers("r_hip_roll_ideal");
    clearance_ = table_.numbers("idle_clearance");
    for (std::size_t i = 1; i < t_.size(); ++i)
      if (!(t_[i] > t_[i - 1]))
        throw std::runtime_error(concat(path, ":", table_.lineOf(i),
                                        ": column 't': expected a value > ", t_[i - 1], ", got ",
                                        t_[i]));
  }

  [[nodiscard]] const std::string& path() const noexcept { return table_.source(); }
  [[nodiscard]] std::size_t rows() const noexcept { return t_.size(); }
  /// Columns t (s), p and p_ideal (m), r_hip_roll and r_hip_roll_ideal
  /// (rad), idle_clearance (m), one value per data row.
  [[nodiscard]] const std::vector<double>& time() const noexcept { return t_; }
  [[nodiscard]] const std::vector<double>& p() const noexcept { return p_; }
  [[nodiscard]] const std::vector<double>& pIdeal() const noexcept { return pIdeal_; }
  [[nodiscard]] const std::vector<double>& hipRoll() const noexcept { return hipRoll_; }
  [[nodiscard]] const std::vector<double>& hipRollIdeal() const noexcept { return hipRollIdeal_; }
  [[nodiscard]] const std::vector<double>& clearance() const noexcept { return clearance_; }

 private:
  CsvTable table_;
  std::vector<double> t_, p_, pIdeal_, hipRoll_, hipRollIdeal_, clearance_;
};

}  // namespace aegsbfn::tools
