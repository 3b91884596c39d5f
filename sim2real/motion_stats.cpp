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
  std::vector<double> speed(n, std::numeric_limits<double>::quiet_NaN());  // over the next second
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    ++samples_;
    upwind_ += std::abs(WrapAngle(t.yaw_rad[i] - upwind_rad_)) <= 45.0 * kDegToRad;
    // over the next second (the first sample at least 1 s on, if within 1.5 s).
    j = std::max(j, i);
    while (j < n && t.t_s[j] < t.t_s[i] + 1.0 - 1e-9) ++j;
    if (j < n && t.t_s[j] - t.t_s[i] <= 1.5) {
      const double dt = t.t_s[j] - t.t_s[i];
      speed[i] = (t.p_m[j] - t.p_m[i]).norm() / dt;
      speeds_.push_back(speed[i]);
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
    // the heel on a reach, to leeward positive: a boat heading left of the wind (starboard tack)
    // heels to port, a negative roll.
    const double off = WrapAngle(t.yaw_rad[i] - upwind_rad_), from_wind = std::abs(off) * kRadToDeg;
    if (i < t.roll_rad.size() && std::isfinite(t.roll_rad[i]) && speed[i] >= MotionStats::kSlowMps &&
        from_wind >= MotionStats::kReachFromDeg && from_wind <= MotionStats::kReachToDeg)
      reach_heel_.push_back(off > 0.0 ? -t.roll_rad[i] : t.roll_rad[i]);
  }
  // stays in irons: runs of samples within kIronsDeg of upwind, bounded by samples outside.
  const auto near_wind = [&](size_t i) {
    return std::abs(WrapAngle(t.yaw_rad[i] - upwind_rad_)) < MotionStats::kIronsDeg * kDegToRad;
  };
  for (size_t i = 1; i + 1 < n; ++i) {
    if (!near_wind(i) || near_wind(i - 1)) continue;
    size_t e = i;
    while (e + 1 < n && near_wind(e + 1)) ++e;
    if (e + 1 >= n) break;  // still there when the track ends: not a whole stay
    irons_durations_.push_back(t.t_s[e + 1] - t.t_s[i - 1]);
    std::vector<double> carried;
    for (size_t k = i; k <= e; ++k)
      if (std::isfinite(speed[k])) carried.push_back(speed[k]);
    if (!carried.empty()) irons_speeds_.push_back(Quantile(carried, 0.5));
    irons_crossed_ += (WrapAngle(t.yaw_rad[i - 1] - upwind_rad_) > 0.0) != (WrapAngle(t.yaw_rad[e + 1] - upwind_rad_) > 0.0);
    i = e;
  }
}

MotionStats MotionStatsPool::Stats() const {
  MotionStats s;
  s.samples = samples_;
  s.speed_median_mps = Quantile(speeds_, 0.5);
  s.speed_p90_mps = Quantile(speeds_, 0.9);
  s.speed_p25_mps = Quantile(speeds_, 0.25);
  s.speed_p75_mps = Quantile(speeds_, 0.75);
  long slow = 0;
  for (double v : speeds_) slow += v < MotionStats::kSlowMps;
  s.slow_share = speeds_.empty() ? std::numeric_limits<double>::quiet_NaN()
                                 : static_cast<double>(slow) / static_cast<double>(speeds_.size());
  double heel = 0.0;
  for (double h : reach_heel_) heel += h;
  s.reach_heel_samples = static_cast<long>(reach_heel_.size());
  s.reach_heel_rad = reach_heel_.empty() ? std::numeric_limits<double>::quiet_NaN() : heel / static_cast<double>(reach_heel_.size());
  s.irons_stays = static_cast<long>(irons_durations_.size());
  s.irons_duration_median_s = Quantile(irons_durations_, 0.5);
  s.irons_speed_median_mps = Quantile(irons_speeds_, 0.5);
  s.irons_crossed_share = irons_durations_.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                   : static_cast<double>(irons_crossed_) / static_cast<double>(irons_durations_.size());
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
          {"speed_1s_p25_mps", Finite(speed_p25_mps)},
          {"speed_1s_p75_mps", Finite(speed_p75_mps)},
          {"share_below_0.15mps", Finite(slow_share)},
          {"reach_heel_deg", Finite(reach_heel_rad * kRadToDeg)},
          {"reach_heel_samples", reach_heel_samples},
          {"irons", {{"stays", irons_stays},
                     {"duration_median_s", Finite(irons_duration_median_s)},
                     {"speed_median_mps", Finite(irons_speed_median_mps)},
                     {"crossed_share", Finite(irons_crossed_share)}}},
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
