#pragma once
// a progress line for long runs: done/total, rate and time left, redrawn on one stderr line when
// stderr is a terminal; silent otherwise (logs, CI).

#include <chrono>
#include <string>

namespace tacksim {

class Progress {
 public:
  Progress(long total, std::string label);
  /// Redraws (at most every 0.1 s, and at the end) with `done` of the total finished. What was
  /// done before the first tick (a resumed batch's runs) is left out of the rate.
  void Tick(long done);

 private:
  long total_;
  std::string label_;
  bool tty_;
  long done0_ = -1;  // done before the first tick
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace tacksim
