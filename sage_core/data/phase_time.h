// Timing of the dataset pipeline's phases (hash, build, write, load): wall-clock and process CPU
// seconds, since CPU time stays meaningful on a machine shared with other jobs.
#pragma once

#include <chrono>
#include <ctime>

namespace sage {

struct PhaseTime {
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

// Wall clock and process CPU time since construction.
class Stopwatch {
 public:
  Stopwatch() : wall_(std::chrono::steady_clock::now()), cpu_(std::clock()) {}
  PhaseTime Elapsed() const {
    PhaseTime t;
    t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
    t.cpu_s = static_cast<double>(std::clock() - cpu_) / CLOCKS_PER_SEC;
    return t;
  }

 private:
  std::chrono::steady_clock::time_point wall_;
  std::clock_t cpu_;
};

}  // namespace sage
