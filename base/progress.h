#pragma once
// a progress line for long runs: done/total, rate and time left, redrawn on one stderr line when
// stderr is a terminal; silent otherwise (logs, CI).

#include <chrono>
#include <string>

namespace tacksim {

class Progress {
 public:
  /// `unit` names what is counted in the rate: "ep" (episodes), "frames".
  Progress(long total, std::string label, std::string unit = "ep");
  ~Progress();
  /// Redraws (at most every 0.1 s, and at the end) with `done` of the total finished. What was
  /// done before the first tick (a resumed batch's runs) is left out of the rate.
  void Tick(long done);
  /// Ends the line when the count stopped short of the total (a run that ended early).
  void Finish();

 private:
  long total_;
  std::string label_, unit_;
  bool tty_, open_ = false;  // open: a line drawn and not yet ended
  long done0_ = -1;  // done before the first tick
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace tacksim
