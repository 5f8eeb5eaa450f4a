// examples/common/startup_note.hpp - a note on stderr for a start-up step
// of a learning program (building the task, reading a checkpoint) that takes
// longer than a second, so that a slow start is never silent:
//
//   aegsbfn-standup: building the task (task.*, agent.dt) ...
//   aegsbfn-standup: building the task (task.*, agent.dt) done in 48.2 s
//
// A watcher thread waits one second; if the step is still running it prints
// the first line, and done() (or the destructor) prints the second. A step
// that ends within the second prints nothing.
//
// Thread safety: one object per step, created and finished on one thread;
// the watcher only writes to stderr.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace aegsbfn::examples {

class StartupNote {
 public:
  /// @param program the prefix of the lines; @param step what is being done.
  StartupNote(std::string program, std::string step)
      : program_(std::move(program)),
        step_(std::move(step)),
        start_(std::chrono::steady_clock::now()),
        watcher_([this] {
          std::unique_lock<std::mutex> lock(mutex_);
          if (!finished_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) {
            std::fprintf(stderr, "%s: %s ...\n", program_.c_str(), step_.c_str());
            std::fflush(stderr);
            printed_ = true;
          }
        }) {}
  StartupNote(const StartupNote&) = delete;
  StartupNote& operator=(const StartupNote&) = delete;
  ~StartupNote() { done(); }

  /// Ends the step (idempotent).
  void done() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (done_) return;
      done_ = true;
    }
    finished_.notify_all();
    watcher_.join();
    if (printed_) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(stderr, "%s: %s done in %.1f s\n", program_.c_str(), step_.c_str(), s);
      std::fflush(stderr);
    }
  }

 private:
  std::string program_, step_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable finished_;
  bool done_ = false;
  bool printed_ = false;  // written by the watcher before it exits, read after join()
  std::thread watcher_;   // last: started once the members above exist
};

}  // namespace aegsbfn::examples
