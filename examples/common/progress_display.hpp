// examples/common/progress_display.hpp - the --progress display of a
// learning program: one live line on a terminal (rewritten in place), plain
// lines now and then when stderr is a pipe or a file.
//
//   trial 120/500  return -812.4  success 35% (last 100)  units a 41 c 39  53.2 trials/s  ETA 7s
//
// Thread safety: not thread-safe; used from the training thread only.
#pragma once

#include <cstdio>
#include <deque>
#include <string>

#include <unistd.h>

namespace aegsbfn::examples {

class ProgressDisplay {
 public:
  /// @param totalTrials trials this run will do; @param enabled --progress given.
  ProgressDisplay(long long firstTrial, long long totalTrials, bool enabled)
      : first_(firstTrial),
        total_(totalTrials),
        enabled_(enabled),
        tty_(::isatty(::fileno(stderr)) == 1) {}

  /// @param trial global index of the trial just ended; @param elapsed seconds since the start.
  void update(long long trial, double trialReturn, bool success, long long actorUnits,
              long long criticUnits, double elapsed) {
    window_.push_back(success);
    successes_ += success ? 1 : 0;
    if (window_.size() > 100) {
      successes_ -= window_.front() ? 1 : 0;
      window_.pop_front();
    }
    if (!enabled_) return;
    const long long done = trial + 1 - first_;
    const bool last = done >= total_;
    const long long every = total_ >= 20 ? total_ / 20 : 1;
    if (!tty_ && !last && done % every != 0) return;
    const double rate = elapsed > 0.0 ? double(done) / elapsed : 0.0;
    const double eta = rate > 0.0 ? double(total_ - done) / rate : 0.0;
    char line[256];
    std::snprintf(line, sizeof line,
                  "trial %lld/%lld  return %.1f  success %.0f%% (last %zu)  units a %lld c %lld  "
                  "%.1f trials/s  ETA %.0fs",
                  trial + 1, first_ + total_, trialReturn,
                  100.0 * double(successes_) / double(window_.size()), window_.size(), actorUnits,
                  criticUnits, rate, eta);
    if (tty_)
      std::fprintf(stderr, "\r%s\033[K%s", line, last ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }

 private:
  long long first_;
  long long total_;
  bool enabled_;
  bool tty_;
  std::deque<bool> window_;
  long long successes_ = 0;
};

}  // namespace aegsbfn::examples
