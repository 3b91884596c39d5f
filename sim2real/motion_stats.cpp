#include "sim2real/motion_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/angles.h"
#include "base/quantile.h"

namespace tacksim {
namespace {

nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

// shares of `v` in `bins` bins of `width` from zero, the last one open.
std::vector<double> Histogram(const std::vector<double>& v, double width, int bins) {
  std::vector<double> h(static_cast<size_t>(bins), 0.0);
  for (double x : v) h[static_cast<size_t>(std::clamp(x / width, 0.0, bins - 1.0))] += 1.0;  // clamped before the cast
  for (double& c : h) c /= std::max<double>(1.0, static_cast<double>(v.size()));
  return h;
}

}  // namespace

void MotionStatsPool::Add(const Track& t, const std::vector<double>& rudder) {
  const size_t n = t.t_s.size();
  std::vector<double> heading(n);  // unwrapped
  for (size_t i = 0; i < n; ++i)
    heading[i] = i ? heading[i - 1] + WrapAngle(t.yaw_rad[i] - t.yaw_rad[i - 1]) : t.yaw_rad[0];
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    ++samples_;
    upwind_ += std::abs(WrapAngle(t.yaw_rad[i] - upwind_rad_)) <= 45.0 * kDegToRad;
    // over the next second (the first sample at least 1 s on, if within 1.5 s).
    j = std::max(j, i);
    while (j < n && t.t_s[j] < t.t_s[i] + 1.0 - 1e-9) ++j;
    if (j < n && t.t_s[j] - t.t_s[i] <= 1.5) {
      const double dt = t.t_s[j] - t.t_s[i];
      speeds_.push_back((t.p_m[j] - t.p_m[i]).norm() / dt);
      const double r = std::abs(rudder[i]);
      const double turn = std::abs(heading[j] - heading[i]) / dt;
      yaw_rates_[r < 0.2 ? 0 : r < 0.5 ? 1 : 2].push_back(turn);
      turn_rates_.push_back(turn);
    }
    // a hard-rudder onset, with 8 s of track after it.
    if (i > 0 && std::abs(rudder[i]) >= 0.5 && std::abs(rudder[i - 1]) < 0.5 && t.t_s.back() >= t.t_s[i] + 8.0) {
      ++onsets_;
      for (size_t k = i; k < n && t.t_s[k] <= t.t_s[i] + 8.0; ++k)
        if (std::abs(heading[k] - heading[i]) >= 0.5 * kPi) {
          ++reached_;
          break;
        }
    }
  }
}

MotionStats MotionStatsPool::Stats() const {
  MotionStats s;
  s.samples = samples_;
  s.speed_median_mps = Quantile(speeds_, 0.5);
  s.speed_p90_mps = Quantile(speeds_, 0.9);
  s.upwind_share = samples_ ? static_cast<double>(upwind_) / static_cast<double>(samples_)
                            : std::numeric_limits<double>::quiet_NaN();
  for (int b = 0; b < 3; ++b) s.yaw_rate_median_rps[b] = Quantile(yaw_rates_[b], 0.5);
  s.hard_onsets = onsets_;
  s.onsets_reaching_90 = reached_;
  s.speed_histogram = Histogram(speeds_, MotionStats::kSpeedBin, MotionStats::kSpeedBins);
  s.turn_histogram = Histogram(turn_rates_, MotionStats::kTurnBin, MotionStats::kTurnBins);
  return s;
}

nlohmann::ordered_json MotionStats::ToJson() const {
  return {{"samples", samples},
          {"speed_1s_median_mps", Finite(speed_median_mps)},
          {"speed_1s_p90_mps", Finite(speed_p90_mps)},
          {"share_within_45deg_of_upwind", Finite(upwind_share)},
          {"yaw_rate_median_rps_by_rudder", {{"0-0.2", Finite(yaw_rate_median_rps[0])},
                                             {"0.2-0.5", Finite(yaw_rate_median_rps[1])},
                                             {"0.5-", Finite(yaw_rate_median_rps[2])}}},
          {"hard_rudder_onsets", hard_onsets},
          {"onsets_reaching_90deg_in_8s", onsets_reaching_90},
          {"share_reaching_90deg", hard_onsets ? nlohmann::ordered_json(static_cast<double>(onsets_reaching_90) /
                                                                         static_cast<double>(hard_onsets))
                                               : nlohmann::ordered_json()},
          {"speed_1s_histogram", {{"bin_mps", kSpeedBin}, {"shares", speed_histogram}}},
          {"turn_rate_1s_histogram", {{"bin_rps", kTurnBin}, {"shares", turn_histogram}}}};
}

}  // namespace tacksim
