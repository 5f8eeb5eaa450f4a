// examples/common/trials_csv.hpp - trials.csv, the per-trial diagnostics a
// learning program writes into its --out folder beside monitor.csv (one
// header line, then one row per learning trial, each flushed as it is
// written). On --resume the file is cut back, atomically, to the
// checkpoint's trials: the header and the first `done` rows are kept (a row
// beyond them, torn or whole, is dropped) and the run appends from there;
// the kept rows are handed back so that a program can restore the summary
// figures it derives from them.
//
// Thread safety: one thread per object.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/io/atomic_file.hpp"

namespace aegsbfn::examples {

class TrialsCsv {
 public:
  /// Opens dir/trials.csv for a run that has finished `done` trials: a new
  /// file holding `header` when done == 0, else the file cut back to its
  /// header and first `done` rows (a missing file counts as a header
  /// alone). Throws std::runtime_error when the file holds fewer rows than
  /// `done` or cannot be written.
  TrialsCsv(const std::filesystem::path& dir, const std::string& header, std::uint64_t done)
      : file_(dir / "trials.csv") {
    std::filesystem::create_directories(dir);
    if (done > 0) {
      std::vector<std::string> kept;
      {
        std::ifstream in(file_);
        std::string line;
        while (kept.size() < done + 1 && std::getline(in, line)) kept.push_back(line);
      }
      if (kept.empty()) kept.push_back(header);
      if (kept.size() != done + 1)
        throw std::runtime_error(file_.string() + " holds " + std::to_string(kept.size() - 1) +
                                 " rows, fewer than the checkpoint's " + std::to_string(done) +
                                 " trials");
      std::string text;
      for (const std::string& l : kept) text += l + '\n';
      // atomically: a kill during the cut leaves the old file or the new one
      io::writeFileAtomically(
          file_, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
      kept_.assign(kept.begin() + 1, kept.end());
      out_.open(file_, std::ios::app);
    } else {
      out_.open(file_, std::ios::trunc);
      out_ << header << '\n';
    }
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
  }

  /// The data rows kept on resume (trials 1 to done, in order; empty for a new run).
  [[nodiscard]] const std::vector<std::string>& keptRows() const noexcept { return kept_; }

  /// Appends one row (without its newline) and flushes it.
  void append(const std::string& row) {
    out_ << row << '\n' << std::flush;
    if (!out_) throw std::runtime_error("cannot write " + file_.string());
  }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  std::vector<std::string> kept_;
};

}  // namespace aegsbfn::examples
