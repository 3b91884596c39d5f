#include "base/progress.h"

#include <unistd.h>

#include <cstdio>

namespace tacksim {

Progress::Progress(long total, std::string label, std::string unit)
    : total_(total), label_(std::move(label)), unit_(std::move(unit)), tty_(::isatty(2) == 1) {
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { Finish(); }

void Progress::Finish() {
  if (!open_) return;
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  open_ = false;
}

void Progress::Tick(long done) {
  if (done0_ < 0) done0_ = done - 1;
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  const double rate = s > 0 ? (done - done0_) / s : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int fill = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
  std::fprintf(stderr, "\r%s [%s%s] %ld/%ld  %.0f %s/s  ETA %.0f s ", label_.c_str(), std::string(fill, '#').c_str(),
               std::string(kWidth - fill, '.').c_str(), done, total_, rate, unit_.c_str(), eta);
  open_ = true;
  if (done >= total_) Finish();
  std::fflush(stderr);
}

}  // namespace tacksim
