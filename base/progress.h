#pragma once
// a progress line for long runs: done/total, rate and time left, redrawn on one stderr line when
// stderr is a terminal; silent otherwise (logs, CI).

#include <chrono>
#include <string>

namespace tacksim {

class Progress {
 public:
  /// `unit` names what is counted per second ("ep/s").
  Progress(long total, std::string label, std::string unit = "ep/s");
  /// Redraws (at most every 0.1 s, and at the end) with `done` of the total finished.
  void Tick(long done);
  /// `done` were finished before this run began (a resumed batch): the rate leaves them out.
  void SetStart(long done) { done0_ = done; }

 private:
  long total_;
  std::string label_, unit_;
  bool tty_;
  long done0_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace tacksim
